"""On the ROS graph over Zenoh, and wrong names at start-up.

The liveliness tokens serve declares are decoded here with rmw_zenoh's own format, written out
from its liveliness_utils.cpp (not from scenechat's code): `/`-separated, `%` for `/` in names,
the QoS relative to rmw_zenoh's default. A loopback router (tests/ros_support.py) plays the
robot's rmw_zenohd.
"""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.helpers import SCENECHAT, scenechat
from tests.ros_support import DETECTIONS_HASH, STRING_HASH, Chat, router, wait_until

STRING = "std_msgs::msg::dds_::String_"
DETECTIONS = "vision_msgs::msg::dds_::Detection3DArray_"


def decoded(key: str) -> dict[str, object]:
    """A liveliness key as rmw_zenoh's Entity::make(keyexpr) reads it."""
    parts = key.split("/")
    assert len(parts) in (9, 13), key
    assert all(parts), f"an empty part: {key}"
    admin, domain, zid, nid, eid, kind, enclave, namespace, node = parts[:9]
    entity: dict[str, object] = {
        "admin": admin, "domain": int(domain), "zid": zid, "nid": nid, "id": eid, "kind": kind,
        "enclave": enclave.replace("%", "/"), "namespace": namespace.replace("%", "/"),
        "node": node.replace("%", "/"),
    }  # fmt: skip
    if len(parts) == 13:
        topic, type_name, type_hash, qos = parts[9:]
        reliability, durability, history, deadline, lifespan, liveliness = qos.split(":")
        entity |= {
            "topic": topic.replace("%", "/"),
            "type": type_name,
            "hash": type_hash,
            "reliability": reliability or "1",  # empty: rmw_zenoh's default, reliable
            "durability": durability or "1",  # transient local
            "depth": history.split(",")[1] or "42",
            "rest": (deadline, lifespan, liveliness),
        }
    return entity


def tokens(session: object) -> list[dict[str, object]]:
    replies = session.liveliness().get("@ros2_lv/**", timeout=2.0)  # type: ignore[attr-defined]
    return [decoded(str(reply.ok.key_expr)) for reply in replies if reply.ok is not None]


def test_serve_over_zenoh_is_on_the_graph_in_rmw_zenohs_token_format(tmp_path: Path) -> None:
    with router() as (robot, endpoint):
        serve = subprocess.Popen(
            [str(SCENECHAT), "serve", "--zenoh-connect", endpoint, "--memory",
             str(tmp_path / "m.db"), "--no-record", "--percepts", "ros2:detections",
             "--node-name", "table_talk", "--ros-namespace", "robot1", "--ros-domain-id", "3"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )  # fmt: skip
        try:
            assert serve.stderr is not None
            assert "serving at" in serve.stderr.readline()
            assert wait_until(lambda: len(tokens(robot.session)) == 5, 10.0)
            found = tokens(robot.session)
        finally:
            serve.send_signal(signal.SIGTERM)
            serve.communicate(timeout=30)
        assert wait_until(lambda: tokens(robot.session) == [], 10.0)
    assert serve.returncode == 0
    assert {(e["admin"], e["domain"], e["enclave"], e["namespace"], e["node"]) for e in found} == {
        ("@ros2_lv", 3, "/", "/robot1", "table_talk")
    }
    assert len({e["zid"] for e in found}) == 1  # one session: one node
    (node,) = [e for e in found if e["kind"] == "NN"]
    endpoints = {(e["kind"], e["topic"], e["type"], e["hash"]) for e in found if e is not node}
    assert endpoints == {
        ("MS", "/robot1/detections", DETECTIONS, DETECTIONS_HASH),
        ("MS", "/robot1/scenechat/utterance", STRING, STRING_HASH),
        ("MP", "/robot1/scenechat/reply", STRING, STRING_HASH),
        ("MP", "/robot1/scenechat/turn", STRING, STRING_HASH),
    }
    qos = {
        e["topic"]: (e["reliability"], e["durability"], e["depth"]) for e in found if e is not node
    }
    assert qos["/robot1/detections"] == ("2", "2", "5")  # sensor data: best effort, volatile, 5
    assert qos["/robot1/scenechat/reply"] == ("1", "2", "10")  # ROS 2's default: reliable, volatile
    assert len({e["id"] for e in found if e is not node}) == 4


@pytest.mark.parametrize(
    ("option", "bad"),
    [
        (["--percepts", "ros2:/detections/"], "'/detections/'"),
        (["--percepts", "ros2://detections"], "'//detections'"),
        (["--percepts", "ros2:/2d/detections"], "'/2d/detections'"),
        (["--percepts", "ros2:/detections-3d"], "'/detections-3d'"),
        (["--node-name", "scene-chat"], "'scene-chat'"),
        (["--ros-namespace", "/robot1/"], "'/robot1/'"),
    ],
)
def test_a_bad_ros_name_exits_2_with_one_line_before_anything_is_opened(
    option: list[str], bad: str
) -> None:
    # nothing listens at this endpoint: were anything opened first, the error would be another
    started = time.monotonic()
    result = scenechat(
        "serve", "--zenoh-connect", "tcp/127.0.0.1:9", "--no-record", *option, stdin=""
    )
    assert result.returncode == 2
    (line,) = result.stderr.splitlines()
    assert bad in line
    assert "ROS 2" in line
    assert time.monotonic() - started < 60  # bounded: it did not hang on an open subscriber


def test_a_failing_start_up_step_closes_what_was_opened_and_exits(tmp_path: Path) -> None:
    (tmp_path / "memory.db").mkdir()  # the memory cannot be opened: after the link and percepts
    with router() as (robot, endpoint):
        result = scenechat(
            "serve", "--zenoh-connect", endpoint, "--percepts", "ros2:/detections",
            "--memory", str(tmp_path / "memory.db"), "--no-record",
        )  # fmt: skip
        assert wait_until(lambda: tokens(robot.session) == [], 10.0)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr


def test_chat_over_zenoh_is_a_node_with_its_detections_subscription(tmp_path: Path) -> None:
    with router() as (robot, endpoint):
        chat = Chat(
            "--zenoh-connect", endpoint, "--percepts", "ros2:/detections", "--memory",
            str(tmp_path / "m.db"), "--no-record",
        )  # fmt: skip
        try:
            chat.turn("help")  # started and answering
            assert wait_until(lambda: len(tokens(robot.session)) == 2, 10.0)
            found = tokens(robot.session)
        finally:
            status = chat.close()
        assert wait_until(lambda: tokens(robot.session) == [], 10.0)
    assert status == 0
    assert sorted((e["kind"], e.get("topic")) for e in found) == [
        ("MS", "/detections"),
        ("NN", None),
    ]
    assert {e["node"] for e in found} == {"scenechat"}
