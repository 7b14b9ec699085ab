"""The command line on live ROS 2 detections, as a person uses it, with a stand-in robot.

A Zenoh router-mode session on a loopback port plays the robot; a detector thread publishes a
table at 30 Hz while the person talks to `scenechat chat --json --percepts ros2:/detections`.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.helpers import read_until, say, scenechat
from tests.ros_support import (
    BOOK_AND_CUP_LEFT,
    BOOK_AND_CUP_RIGHT,
    TCP_LISTEN,
    Chat,
    Detector,
    Robot,
    free_port,
    open_router,
    rmw_key,
    router,
    sockets_of,
    table,
)


def test_a_person_teaches_and_recognises_scenes_on_live_detections(tmp_path: Path) -> None:
    memory, recording = tmp_path / "memory.db", tmp_path / "session.rrd"
    with router() as (robot, endpoint):
        chat = Chat(
            "--percepts", "ros2:/detections", "--zenoh-connect", endpoint,
            "--memory", str(memory), "--record", str(recording),
        )  # fmt: skip
        detector = Detector(robot, key=rmw_key(), raw=table(BOOK_AND_CUP_RIGHT), rate_hz=30.0)
        try:
            taught = chat.turn("this is tidy")
            time.sleep(0.3)  # ~9 frames come while the person thinks
            detector.raw = table(BOOK_AND_CUP_LEFT)
            time.sleep(0.3)
            other = chat.turn("this is messy")
            detector.raw = table(BOOK_AND_CUP_RIGHT)
            time.sleep(0.3)
            recognised = chat.turn("what scene is this")
        finally:
            detector.stop()
            errors = chat.stderr()
    assert chat.process.returncode == 0
    assert taught["intent"] == "teach"
    # D (a mug: Cup) is right of B (a book), as seen from the robot
    assert "hasCupRight" in taught["scene"]
    assert "hasBookLeft" in taught["scene"]
    assert "hasCupLeft" in other["scene"]
    assert "hasCupRight" not in other["scene"]
    assert recognised["matches"][0]["name"] == "tidy"
    assert recognised["matches"][0]["degree"] == 1.0
    assert "Traceback" not in errors
    review = scenechat("review", str(recording))
    assert review.returncode == 0, review.stderr
    dropped = [line for line in review.stdout.splitlines() if "frames dropped" in line]
    assert dropped, review.stdout
    # frames came at 30 Hz but turns took only three: most were replaced before a turn looked
    assert int(dropped[0].rsplit(":", 1)[1]) >= 10


def live_chat(endpoint: str) -> Chat:
    """The chat on live detections from `endpoint`, keeping nothing and recording nothing."""
    return Chat(
        "--percepts", "ros2:/detections", "--zenoh-connect", endpoint,
        "--memory", ":memory:", "--no-record",
    )  # fmt: skip


def test_the_router_going_away_and_back_the_chat_goes_on_and_says_how_old() -> None:
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    session = open_router(port)
    robot = Robot(session)
    chat = live_chat(endpoint)
    try:
        robot.put("detections", table(BOOK_AND_CUP_RIGHT))  # the bridge's key form
        assert chat.turn("this is tidy")["intent"] == "teach"
        session.close()  # the robot's router goes away
        time.sleep(2.5)
        during = chat.turn("what scene is this")
        session = open_router(port)  # and comes back
        robot = Robot(session)
        robot.put("detections", table(BOOK_AND_CUP_LEFT))
        time.sleep(0.2)
        after = chat.turn("what scene is this")
    finally:
        errors = chat.stderr()
        session.close()
    assert during["matches"][0] == {"name": "tidy", "degree": 1.0}  # the last frame
    assert "s old: nothing new has come from /detections at " + endpoint in errors
    assert "hasCupLeft" in after["scene"]  # the new frame, after the router came back
    assert "Traceback" not in errors


def test_an_endpoint_with_nothing_behind_it_is_one_message_and_exit_2() -> None:
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    result = scenechat(
        "chat", "--percepts", "ros2:/detections", "--zenoh-connect", endpoint, stdin="hello\n"
    )
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert f"cannot reach a Zenoh router at {endpoint}" in lines[0]


def test_before_the_first_frame_an_utterance_that_needs_percepts_waits_then_errs() -> None:
    with router() as (_, endpoint):
        chat = Chat("--percepts", "ros2:/detections", "--zenoh-connect", endpoint,
                    "--percepts-wait", "2", "--memory", ":memory:", "--no-record")  # fmt: skip
        try:
            helped = chat.turn("help")
            waited = chat.turn("what scene is this")
        finally:
            chat.close()
    assert helped["intent"] == "help"
    assert helped["ms"] < 2000  # help needs no percepts: it did not wait the 2 s
    assert waited["intent"] == "error"
    assert waited["ms"] >= 2000
    assert f"no percepts have come from /detections at {endpoint} in 2 s" in waited["error"]


def test_the_chat_connects_to_loopback_only_and_never_listens_or_scouts() -> None:
    with router() as (robot, endpoint):
        chat = live_chat(endpoint)
        try:
            robot.put(rmw_key(), table(BOOK_AND_CUP_RIGHT))
            assert chat.turn("what do you see")["intent"] == "describe"
            held = sockets_of(chat.process.pid)
        finally:
            chat.close()
    assert held, "the chat holds its connection to the router"
    port = endpoint.rsplit(":", 1)[1]
    for protocol, local, remote, state in held:
        assert protocol.startswith("tcp"), f"a {protocol} socket (scouting?): {local}"
        assert state != TCP_LISTEN, f"a listening socket on {local}"
        assert remote in (f"127.0.0.1:{port}", f"::ffff:127.0.0.1:{port}"), remote


def test_without_the_ros_extra_the_ros_options_say_how_to_install_it() -> None:
    hide = (
        "import sys; sys.modules['zenoh'] = None; sys.modules['rosbags'] = None; "
        "sys.modules['rosbags.typesys'] = None; "
        "from scenechat.cli import main; sys.exit(main(sys.argv[1:]))"
    )
    for args in (
        ["chat", "--percepts", "ros2:/detections"],
        ["run", "--zenoh-connect", "tcp/127.0.0.1:7447", "x.txt"],
        ["serve"],
    ):
        result = subprocess.run(
            [sys.executable, "-c", hide, *args], capture_output=True, text=True, timeout=60,
            env={**os.environ}, check=False,
        )  # fmt: skip
        assert result.returncode == 2, (args, result.stderr)
        assert "pip install 'scenechat[ros]'" in result.stderr
        assert "Traceback" not in result.stderr


def test_the_example_detector_drives_a_chat() -> None:
    """examples/detector.py as the README's two terminals use it (on a free loopback port)."""
    from tests.helpers import EXAMPLES  # noqa: PLC0415

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    detector = subprocess.Popen(
        [sys.executable, str(EXAMPLES / "detector.py"), "--listen", endpoint, "--rate", "30"],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert detector.stdout is not None
        assert "publishing 'cup-right'" in detector.stdout.readline()
        chat = Chat("--percepts", "ros2:/detections", "--zenoh-connect", endpoint,
                    "--memory", ":memory:", "--no-record")  # fmt: skip
        try:
            seen = chat.turn("what do you see")
            say(detector, "cup-left\n")
            assert "now publishing 'cup-left'" in read_until(detector, "cup-left'")
            time.sleep(0.3)
            moved = chat.turn("what do you see")
        finally:
            chat.close()
    finally:
        detector.stdin.close()  # type: ignore[union-attr]
        detector.wait(10)
    assert "book1" in seen["reply"]
    assert "mug1" in seen["reply"]
    assert "hasCupRight" in seen["scene"]
    assert "hasCupLeft" in moved["scene"]
    assert detector.returncode == 0


def test_bad_messages_change_neither_the_percepts_nor_the_memory(tmp_path: Path) -> None:
    memory = tmp_path / "memory.db"
    wrong_type = "0/detections/std_msgs::msg::dds_::String_/RIHS01_x"
    with router() as (robot, endpoint):
        chat = Chat("--percepts", "ros2:/detections", "--zenoh-connect", endpoint,
                    "--memory", str(memory), "--no-record")  # fmt: skip
        try:
            robot.put(rmw_key(), table(BOOK_AND_CUP_RIGHT))
            assert chat.turn("this is tidy")["intent"] == "teach"
            for _ in range(2):
                robot.put("detections", b"\x00\x01\x00\x00\xff\xff")  # malformed CDR
                robot.put(rmw_key(), table([("B", "book", 1.0, (float("nan"), 0.0, 0.0))]))
                robot.put(rmw_key(), table([("B", "book", 1.0, (0.4, 0, 0))] * 2))  # same id
                robot.put(wrong_type, b"\x00\x01\x00\x00\x03\x00\x00\x00hi\x00")
            time.sleep(0.3)
            recognised = chat.turn("what scene is this")
            listed = chat.turn("what do you know")
        finally:
            errors = chat.stderr()
    assert recognised["matches"] == [{"name": "tidy", "degree": 1.0}]  # the last good frame
    assert listed["scenes"] == ["tidy"]
    warnings = [line for line in errors.splitlines() if "skipped, the percepts stay" in line]
    assert len(warnings) == 4, errors  # one per kind of problem, each said once
    assert "8 messages from ros2:/detections were skipped in all" in errors
    assert "Traceback" not in errors


def test_the_domain_defaults_to_ros_domain_id(monkeypatch: pytest.MonkeyPatch) -> None:
    from scenechat.grounding.zenoh_source import domain_id_from_env  # noqa: PLC0415

    monkeypatch.setenv("ROS_DOMAIN_ID", "42")
    assert domain_id_from_env() == 42
    monkeypatch.delenv("ROS_DOMAIN_ID")
    assert domain_id_from_env() == 0
