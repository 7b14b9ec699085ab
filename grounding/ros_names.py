"""ROS 2 names checked as ROS 2 checks them, before anything is opened with them.

A name ROS 2 would refuse (rcl's topic name validation, rmw's node name and namespace
validation) is one RosNameError naming the name, the rule and what to write instead, instead of
an error deep inside a middleware after sockets are open: a trailing `/` once ended that way,
in a process that never exited. Only what scenechat's options take is allowed: plain names
of letters, digits, `_` and `/` (no `~` private names, no `{}` substitutions).

`resolve` then gives the fully qualified name, as ROS 2 expands a relative name against the
node's namespace, so both transports put a topic at the same place.
"""

from __future__ import annotations

import re

from scenechat.grounding.errors import RosNameError

MAX_NODE_NAME = 255
_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_ALLOWED = re.compile(r"[A-Za-z0-9_/]*\Z")


def _tokens_problem(name: str) -> str | None:
    """What is wrong with the `/`-separated tokens of `name`, or None."""
    if not _ALLOWED.match(name):
        bad = next(c for c in name if not (c.isascii() and (c.isalnum() or c in "_/")))
        return f"{bad!r} is not allowed (only letters, digits, '_' and '/')"
    if name.endswith("/") and name != "/":
        return "it ends with '/'"
    if "//" in name:
        return "it has '//' (an empty part)"
    for token in name.strip("/").split("/"):
        if token and token[0].isdigit():
            return f"its part {token!r} starts with a digit"
    return None


def check_topic(name: str, *, option: str) -> str:
    """A topic name as ROS 2 allows it (absolute, or relative to the node's namespace)."""
    problem = "it is empty" if not name.strip("/") else _tokens_problem(name)
    if problem is not None:
        raise RosNameError(
            f"{option}: {name!r} is not a ROS 2 topic name ({problem}); write it as"
            " /detections or robot/detections"
        )
    return name


def check_node_name(name: str, *, option: str = "--node-name") -> str:
    """A node name: one token of letters, digits and '_', not starting with a digit."""
    if not _TOKEN.match(name) or len(name) > MAX_NODE_NAME:
        raise RosNameError(
            f"{option}: {name!r} is not a ROS 2 node name (expected letters, digits and '_',"
            f" not starting with a digit, at most {MAX_NODE_NAME}); for example scenechat"
        )
    return name


def check_namespace(name: str, *, option: str = "--ros-namespace") -> str:
    """A node namespace: absolute (a leading '/' is added when missing), '/' alone the root."""
    absolute = name if name.startswith("/") else "/" + name
    problem = _tokens_problem(absolute)
    if problem is not None:
        raise RosNameError(
            f"{option}: {name!r} is not a ROS 2 namespace ({problem}); write it as /robot1"
        )
    return absolute


def resolved_topic(name: str, *, namespace: str = "/") -> str:
    """The fully qualified name: an absolute name as it is, a relative one under `namespace`."""
    if name.startswith("/"):
        return name
    return f"{namespace.rstrip('/')}/{name}"
