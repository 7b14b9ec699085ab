"""ROS names as ROS 2 checks them (rcl's topic name and rmw's node name and namespace rules),
and their resolution against a namespace, as `ros2` resolves a relative name."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scenechat.grounding.errors import RosNameError
from scenechat.grounding.ros_names import (
    check_namespace,
    check_node_name,
    check_topic,
    resolved_topic,
)


@pytest.mark.parametrize(
    "name", ["/detections", "detections", "/robot1/camera/detections_3d", "_x"]
)
def test_names_ros2_accepts_pass(name: str) -> None:
    assert check_topic(name, option="--percepts") == name


@pytest.mark.parametrize(
    ("name", "rule"),
    [
        ("/detections/", "ends with '/'"),
        ("//detections", "'//'"),
        ("/robot//detections", "'//'"),
        ("/3d/detections", "starts with a digit"),
        ("/detections-3d", "'-' is not allowed"),
        ("/détections", "'é' is not allowed"),
        ("~/detections", "'~' is not allowed"),
        ("/{ns}/detections", "'{' is not allowed"),
        ("/", "empty"),
        ("", "empty"),
    ],
)
def test_names_ros2_refuses_are_named_with_the_rule(name: str, rule: str) -> None:
    with pytest.raises(RosNameError, match="not a ROS 2 topic name") as refused:
        check_topic(name, option="--percepts ros2:TOPIC")
    assert rule in str(refused.value)
    assert repr(name) in str(refused.value)
    assert "--percepts ros2:TOPIC" in str(refused.value)


@pytest.mark.parametrize("name", ["scene-chat", "9lives", "", "scene/chat", "a" * 256])
def test_node_names_are_one_token(name: str) -> None:
    with pytest.raises(RosNameError, match="not a ROS 2 node name"):
        check_node_name(name)


def test_namespaces_are_made_absolute_and_checked() -> None:
    assert check_namespace("/") == "/"
    assert check_namespace("robot1") == "/robot1"
    assert check_namespace("/fleet/robot1") == "/fleet/robot1"
    for bad in ("/robot1/", "//robot1", "/1robot"):
        with pytest.raises(RosNameError, match="not a ROS 2 namespace"):
            check_namespace(bad)


def test_resolution_as_ros2_does_it() -> None:
    assert resolved_topic("scenechat/reply", namespace="/") == "/scenechat/reply"
    assert resolved_topic("scenechat/reply", namespace="/robot1") == "/robot1/scenechat/reply"
    assert resolved_topic("/humans/voices/tracked", namespace="/robot1") == "/humans/voices/tracked"


token = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,6}", fullmatch=True)
names = st.lists(token, min_size=1, max_size=4).map("/".join)
namespaces = st.lists(token, max_size=3).map(lambda parts: "/" + "/".join(parts))


@given(name=names, namespace=namespaces)
def test_a_resolved_name_is_absolute_valid_and_resolves_to_itself(
    name: str, namespace: str
) -> None:
    resolved = resolved_topic(name, namespace=namespace)
    assert resolved.startswith("/")
    assert resolved.endswith("/" + name)
    assert check_topic(resolved, option="t") == resolved
    assert resolved_topic(resolved, namespace="/elsewhere") == resolved
