"""Which transport reaches the robot, opened once for a command and closed whatever happens.

`--middleware zenoh` (the default) is a ZenohLink: a Zenoh client session to the router, on the
ROS graph through rmw_zenoh's liveliness tokens. `--middleware rclpy` is an RclpyNode of the
environment's ROS 2. Both are one ROS 2 node (`--node-name`, `--ros-namespace`), shared by the
percepts and serve's topics. The ROS names of the command line are checked first, before
anything is opened (`check_ros_names`).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from scenechat.grounding import (
    DEFAULT_ENDPOINT,
    RMW_ZENOH,
    check_namespace,
    check_node_name,
    check_topic,
    domain_id_from_env,
    require_ros,
)
from scenechat.session import ROS_PREFIX, report_percepts

ZENOH = "zenoh"
RCLPY = "rclpy"


def check_ros_names(options: argparse.Namespace) -> None:
    """Every ROS name given, as ROS 2 checks it; the namespace is made absolute in place."""
    percepts = options.percepts or ""
    if percepts.startswith(ROS_PREFIX):
        check_topic(percepts[len(ROS_PREFIX) :], option="--percepts ros2:TOPIC")
    if getattr(options, "topic", None) is not None:
        check_topic(options.topic, option="--topic")
    check_node_name(options.node_name)
    options.ros_namespace = check_namespace(options.ros_namespace)


@contextmanager
def open_link(options: argparse.Namespace, *, serving: bool = False) -> Iterator[Any]:
    """The command's transport (None when nothing is read from or said to ROS 2), closed on
    the way out, also when a later start-up step fails."""
    if not serving and not (options.percepts or "").startswith(ROS_PREFIX):
        yield None
        return
    link = _open(options)
    try:
        yield link
    finally:
        link.close()


def _open(options: argparse.Namespace) -> Any:
    if options.middleware == RCLPY:
        from scenechat.rclpy_node import RclpyNode  # noqa: PLC0415 - only when asked for

        return RclpyNode(name=options.node_name, namespace=options.ros_namespace)
    from scenechat.zenoh_link import ZenohLink  # noqa: PLC0415

    require_ros()
    domain = options.ros_domain_id if options.ros_domain_id is not None else domain_id_from_env()
    return ZenohLink(
        options.zenoh_connect or DEFAULT_ENDPOINT,
        domain_id=domain,
        name=options.node_name,
        namespace=options.ros_namespace,
        form=getattr(options, "ros_bridge", RMW_ZENOH),
        report=report_percepts,
    )
