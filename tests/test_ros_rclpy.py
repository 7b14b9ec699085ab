"""`scenechat serve --middleware rclpy` among real ROS 2 nodes (rclpy, Fast DDS on loopback).

This process is the robot: a detector publishing vision_msgs/Detection3DArray at 30 Hz with
the sensor-data QoS, a planner publishing utterances, a ROS4HRI recogniser publishing voices and
their speech, and a listener of the replies. The ROS graph is the judge of being seen.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
from pathlib import Path

import pytest

from scenechat.grounding import ros_messages as rm
from tests.helpers import SCENECHAT, scenechat
from tests.rclpy_support import (
    DOMAIN_ID,
    Detection3DArray,
    IdsList,
    LiveSpeech,
    RosTestNode,
    String,
    ids,
    ros_node,
    speech,
    table_message,
    text,
    wait_until,
)
from tests.ros_support import DETECTIONS_HASH


@pytest.fixture(autouse=True)
def own_domain(monkeypatch: pytest.MonkeyPatch) -> None:
    """This module's ROS 2 domain, for its nodes and the scenechat processes they talk to."""
    monkeypatch.setenv("ROS_DOMAIN_ID", DOMAIN_ID)


# INTERFACES.md's scene in base_link (x forward, y left): a book ahead, a mug to its right
BOOK_AND_CUP_RIGHT = [("B", "book", 1.0, (0.40, 0.0, 0.02)), ("D", "mug", 0.9, (0.42, -0.30, 0.02))]


def start_serve(memory: Path, *extra: str) -> subprocess.Popen[str]:
    process = subprocess.Popen(
        [str(SCENECHAT), "serve", "--middleware", "rclpy", "--json", "--memory", str(memory),
         "--no-record", "--percepts", "ros2:/detections", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    assert process.stderr is not None
    ready = process.stderr.readline()
    assert "serving at" in ready, ready + process.stderr.read()
    return process


def stop(process: subprocess.Popen[str]) -> tuple[int, str, str]:
    process.send_signal(signal.SIGTERM)
    out, err = process.communicate(timeout=30)
    return process.returncode, out, err


def seen(robot: RosTestNode, namespace: str = "/") -> bool:
    prefix = namespace.rstrip("/")
    return (
        ("scenechat", namespace) in robot.nodes()
        and robot.node.count_subscribers(f"{prefix}/scenechat/utterance") >= 1
        and robot.node.count_subscribers("/detections") >= 1
        and robot.topics().get(f"{prefix}/scenechat/reply") == ["std_msgs/msg/String"]
        and robot.topics().get(f"{prefix}/scenechat/turn") == ["std_msgs/msg/String"]
    )


def test_every_ros2_process_of_the_tests_discovers_on_loopback_only(tmp_path: Path) -> None:
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    with ros_node():
        serve = start_serve(tmp_path / "memory.db")
        try:
            environ = Path(f"/proc/{serve.pid}/environ").read_bytes().split(b"\0")
        finally:
            status, _, err = stop(serve)
    assert b"ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST" in environ
    assert f"ROS_DOMAIN_ID={DOMAIN_ID}".encode() in environ
    assert status == 0, err


def test_serve_through_rclpy_is_on_the_graph_and_answers_a_real_node(tmp_path: Path) -> None:
    with ros_node() as robot:
        replies = robot.collect(String, "/scenechat/reply")
        turns = robot.collect(String, "/scenechat/turn")
        say = robot.publisher(String, "/scenechat/utterance")
        stop_detector = robot.detector("/detections", table_message(BOOK_AND_CUP_RIGHT))
        serve = start_serve(tmp_path / "memory.db")
        try:
            assert wait_until(lambda: seen(robot)), (robot.nodes(), robot.topics())
            say.publish(text("this is tidy"))
            assert wait_until(lambda: len(turns) == 1)
            say.publish(text("what scene is this"))
            assert wait_until(lambda: len(turns) == 2)
        finally:
            stop_detector()
            status, out, err = stop(serve)
        assert wait_until(lambda: ("scenechat", "/") not in robot.nodes(), 10.0)
    assert status == 0, err
    assert "Traceback" not in err
    assert "learned 'tidy'" in replies[0].data
    first, second = (json.loads(t.data) for t in turns)
    assert (first["intent"], first["learned"]) == ("teach", "tidy")
    assert second["matches"][0] == {"name": "tidy", "degree": 1.0}
    assert "voice" not in first
    assert [json.loads(line)["user"] for line in out.splitlines()] == [
        "this is tidy",
        "what scene is this",
    ]


def test_speech_as_ros4hri_sends_it_one_conversation_per_voice(tmp_path: Path) -> None:
    namespace = "/robot1"
    with ros_node() as robot:
        turns = robot.collect(String, f"{namespace}/scenechat/turn")
        replies = robot.collect(String, f"{namespace}/scenechat/reply")
        tracked = robot.publisher(IdsList, "/humans/voices/tracked")
        anna = robot.publisher(LiveSpeech, "/humans/voices/anna/speech")
        ben = robot.publisher(LiveSpeech, "/humans/voices/ben/speech")
        stop_detector = robot.detector("/detections", table_message(BOOK_AND_CUP_RIGHT))
        serve = start_serve(tmp_path / "memory.db", "--hri", "--ros-namespace", namespace)
        try:
            assert wait_until(lambda: seen(robot, namespace))
            assert wait_until(lambda: robot.node.count_subscribers("/humans/voices/tracked") >= 1)
            tracked.publish(ids("anna", "ben"))
            assert wait_until(
                lambda: (
                    robot.node.count_subscribers("/humans/voices/anna/speech") >= 1
                    and robot.node.count_subscribers("/humans/voices/ben/speech") >= 1
                )
            )
            anna.publish(speech(incremental="this is"))  # still being heard: not acted on
            anna.publish(speech("this is tidy", confidence=0.9))
            assert wait_until(lambda: len(turns) == 1)
            ben.publish(speech("forget tidy", confidence=0.2))  # unsure: asked again
            assert wait_until(lambda: len(turns) == 2)
            ben.publish(speech("what scene is this", confidence=0.8))
            assert wait_until(lambda: len(turns) == 3)
        finally:
            stop_detector()
            status, _, err = stop(serve)
    assert status == 0, err
    taught, unsure, asked = (json.loads(t.data) for t in turns)
    assert (taught["voice"], taught["intent"], taught["learned"]) == ("anna", "teach", "tidy")
    assert taught["user"] == "this is tidy"
    assert unsure["voice"] == "ben"
    assert replies[1].data.endswith("?")
    assert (unsure["intent"], unsure["understood"]["confidence"]) == ("clarify", 0.2)
    assert (asked["voice"], asked["matches"][0]["name"]) == ("ben", "tidy")  # nothing forgotten
    assert [t["turn"] for t in (taught, asked)] == [1, 2]


def test_the_zenoh_paths_type_hashes_are_those_rosidl_generates() -> None:
    # rosidl (the PyPI generators, from grounding/msg) puts its hash on the graph; the Zenoh
    # path computes its own with rosbags from the same definitions: they must agree
    kinds = {
        rm.DETECTIONS_TYPE: Detection3DArray,
        rm.LIVE_SPEECH_TYPE: LiveSpeech,
        rm.IDS_LIST_TYPE: IdsList,
        rm.STRING_TYPE: String,
    }
    with ros_node() as robot:
        for index, kind in enumerate(kinds.values()):
            robot.publisher(kind, f"/hash_check_{index}")
        assert wait_until(
            lambda: all(robot.node.get_publishers_info_by_topic(f"/hash_check_{i}")
                        for i in range(len(kinds)))
        )  # fmt: skip
        hashes = {
            typename: str(
                robot.node.get_publishers_info_by_topic(f"/hash_check_{i}")[0].topic_type_hash
            )
            for i, typename in enumerate(kinds)
        }
    assert hashes == {typename: rm.type_hash(typename) for typename in kinds}
    assert hashes[rm.DETECTIONS_TYPE] == DETECTIONS_HASH


def test_run_plays_a_script_against_live_detections_through_rclpy(tmp_path: Path) -> None:
    script = tmp_path / "tidy.dialogue"
    script.write_text(
        "this is tidy\n< learned 'tidy'\nwhat scene is this?\n< tidy\n", encoding="utf-8"
    )
    with ros_node() as robot:
        stop_detector = robot.detector("/detections", table_message(BOOK_AND_CUP_RIGHT))
        try:
            result = scenechat(
                "run", str(script), "--middleware", "rclpy", "--percepts", "ros2:/detections",
                "--memory", str(tmp_path / "m.db"), "--no-record",
            )  # fmt: skip
        finally:
            stop_detector()
    assert result.returncode == 0, result.stderr
    assert "2 of 2 expectations held" in result.stderr


def test_without_rclpy_the_middleware_says_so_in_one_line_and_exits_2(tmp_path: Path) -> None:
    # the one way to take rclpy away from this installation: a package of that name that
    # cannot be imported, first on the path
    hidden = tmp_path / "no-ros" / "rclpy"
    hidden.mkdir(parents=True)
    (hidden / "__init__.py").write_text("raise ImportError('no ROS 2 here')\n", encoding="utf-8")
    environment = {**os.environ, "PYTHONPATH": str(hidden.parent)}
    result = subprocess.run(
        [str(SCENECHAT), "serve", "--middleware", "rclpy", "--no-record"],
        capture_output=True, text=True, timeout=60, env=environment, check=False,
    )  # fmt: skip
    assert result.returncode == 2
    (line,) = result.stderr.splitlines()
    assert "rclpy" in line
    assert "pip install 'ros-jazzy-rclpy[fastrtps]'" in line
