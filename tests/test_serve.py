"""`scenechat serve` driven over ROS 2 topics by another process, as a speech recogniser would.

The test is the robot: a Zenoh router on a loopback port, a detector publishing the table, a
client publishing utterances (std_msgs/String, CDR) and listening for replies and turns.
"""

from __future__ import annotations

import json
import signal
import subprocess
import threading
import time
from pathlib import Path
from typing import Any

import pytest
import zenoh
from zenoh.ext import Int64, UInt8, z_deserialize

from scenechat.grounding import ros_messages as rm
from tests.helpers import SCENECHAT, scenechat
from tests.ros_support import (
    BOOK_AND_CUP_RIGHT,
    STRING_HASH,
    TCP_LISTEN,
    Detector,
    Robot,
    rmw_key,
    router,
    sockets_of,
    table,
    wait_until,
)

STRING_DDS = "std_msgs::msg::dds_::String_"


class Listener:
    """Every sample on a key expression: (key, text, attachment bytes or None)."""

    def __init__(self, session: Any, key: str) -> None:
        self.samples: list[tuple[str, str, bytes | None]] = []
        self._lock = threading.Lock()
        self._subscriber = session.declare_subscriber(key, self._on)

    def _on(self, sample: Any) -> None:
        text = rm.decode(bytes(sample.payload.to_bytes()), rm.STRING_TYPE, source="test").data
        attachment = None if sample.attachment is None else bytes(sample.attachment.to_bytes())
        with self._lock:
            self.samples.append((str(sample.key_expr), str(text), attachment))


def start_serve(endpoint: str, memory: Path, *extra: str) -> subprocess.Popen[str]:
    process = subprocess.Popen(
        [str(SCENECHAT), "serve", "--json", "--zenoh-connect", endpoint, "--memory", str(memory),
         "--no-record", "--percepts", "ros2:/detections", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    assert process.stderr is not None
    ready = process.stderr.readline()
    assert "serving at" in ready, ready + process.stderr.read()
    return process


def utterance(robot: Robot, key: str, text: str) -> None:
    robot.put(key, rm.encode(rm.string_message(text), rm.STRING_TYPE))


def stop(process: subprocess.Popen[str], number: int) -> tuple[int, str, str]:
    process.send_signal(number)
    out, err = process.communicate(timeout=30)
    return process.returncode, out, err


def learned_scenes(memory: Path) -> list[str]:
    result = scenechat("chat", "--json", "--memory", str(memory), "--no-record", stdin="list\n")
    return list(json.loads(result.stdout)["scenes"])


@pytest.mark.parametrize("number", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_serve_answers_utterances_on_topics_in_rmw_zenohs_form(tmp_path: Path, number: int) -> None:
    memory = tmp_path / "memory.db"
    utterance_key = f"0/scenechat/utterance/{STRING_DDS}/{STRING_HASH}"
    with router() as (robot, endpoint):
        replies = Listener(robot.session, "0/scenechat/reply/*/*")
        turns = Listener(robot.session, "0/scenechat/turn/*/*")
        serve = start_serve(endpoint, memory)
        detector = Detector(robot, key=rmw_key(), raw=table(BOOK_AND_CUP_RIGHT), rate_hz=30.0)
        try:
            before_ns = time.time_ns()
            utterance(robot, utterance_key, "this is tidy")
            utterance(robot, utterance_key, "what scene is this")
            assert wait_until(lambda: len(turns.samples) == 2, 30.0), serve.stderr
            utterance(robot, utterance_key, "list")
            time.sleep(0.05)
            status, out, err = stop(serve, number)  # with "list" just heard or under way
        finally:
            detector.stop()
            if serve.poll() is None:
                serve.kill()
    assert status == 0, err
    assert "Traceback" not in err
    assert "stopped; what was learned is in the memory" in err
    keys = {key for key, _, _ in replies.samples}
    assert keys == {f"0/scenechat/reply/{STRING_DDS}/{STRING_HASH}"}
    texts = [text for _, text, _ in replies.samples]
    assert "learned 'tidy'" in texts[0]
    assert "tidy" in texts[1]
    first, second = (json.loads(text) for _, text, _ in turns.samples[:2])
    assert (first["turn"], first["intent"], first["learned"]) == (1, "teach", "tidy")
    assert second["matches"][0] == {"name": "tidy", "degree": 1.0}
    # stdout carries the same JSON turns as the topic
    assert [json.loads(line)["user"] for line in out.splitlines()][:2] == [
        "this is tidy",
        "what scene is this",
    ]
    # rmw_zenoh's attachment: sequence number from 1, source timestamp (ns), 16-byte GID
    decoded = [
        z_deserialize(tuple[Int64, Int64, list[UInt8]], zenoh.ZBytes(a))
        for _, _, a in replies.samples
        if a is not None
    ]
    assert len(decoded) == len(replies.samples)
    assert [int(seq) for seq, _, _ in decoded] == list(range(1, len(decoded) + 1))
    assert all(before_ns <= int(stamp) <= time.time_ns() for _, stamp, _ in decoded)
    gids = {bytes(int(b) for b in gid) for _, _, gid in decoded}
    assert len(gids) == 1
    assert len(next(iter(gids))) == 16
    assert "tidy" in learned_scenes(memory)


def test_serve_in_the_bridge_form_hears_and_answers_on_plain_topic_keys(tmp_path: Path) -> None:
    memory = tmp_path / "memory.db"
    with router() as (robot, endpoint):
        replies = Listener(robot.session, "scenechat/reply")
        turns = Listener(robot.session, "scenechat/turn")
        serve = start_serve(endpoint, memory, "--ros-bridge", "ros2dds")
        detector = Detector(robot, key="detections", raw=table(BOOK_AND_CUP_RIGHT))
        try:
            utterance(robot, "scenechat/utterance", "what do you see")
            robot.put("scenechat/utterance", b"\x00\x01\x00\x00\xff")  # not a String
            utterance(robot, "scenechat/utterance", "help")
            assert wait_until(lambda: len(turns.samples) == 2, 30.0)
            held = sockets_of(serve.pid)
            status, _, err = stop(serve, signal.SIGTERM)
        finally:
            detector.stop()
            if serve.poll() is None:
                serve.kill()
    assert status == 0
    assert [key for key, _, _ in replies.samples] == ["scenechat/reply", "scenechat/reply"]
    assert all(attachment is None for _, _, attachment in replies.samples)
    assert "I see 2 objects" in replies.samples[0][1]
    assert [json.loads(t)["intent"] for _, t, _ in turns.samples] == ["describe", "help"]
    assert err.count("that message is skipped") == 1
    # serve connects (percepts and topics) to the router on loopback; it never listens or scouts
    port = endpoint.rsplit(":", 1)[1]
    assert held
    for protocol, local, remote, state in held:
        assert protocol.startswith("tcp"), f"a {protocol} socket (scouting?): {local}"
        assert state != TCP_LISTEN, f"a listening socket on {local}"
        assert remote == f"127.0.0.1:{port}", remote


def test_a_stop_signal_lets_the_turn_in_progress_finish_and_answer(tmp_path: Path) -> None:
    utterance_key = f"0/scenechat/utterance/{STRING_DDS}/{STRING_HASH}"
    with router() as (robot, endpoint):
        turns = Listener(robot.session, "0/scenechat/turn/*/*")
        # no detector: the turn waits 1.5 s for a first frame, and the signal comes meanwhile
        serve = start_serve(endpoint, tmp_path / "memory.db", "--percepts-wait", "1.5")
        try:
            utterance(robot, utterance_key, "what scene is this")
            time.sleep(0.5)
            status, _, err = stop(serve, signal.SIGTERM)
        finally:
            if serve.poll() is None:
                serve.kill()
    assert status == 0, err
    (turn,) = [json.loads(text) for _, text, _ in turns.samples]
    assert turn["intent"] == "error"
    assert "no percepts have come from /detections" in turn["error"]


def _hri(typename: str, **fields: Any) -> bytes:
    types = rm.typestore().types
    header = types["std_msgs/msg/Header"](
        stamp=types["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id=""
    )
    return rm.encode(types[typename](header=header, **fields), typename)


def hri_key(topic: str, typename: str, type_hash: str) -> str:
    """rmw_zenoh's key for a hri_msgs topic, written out from its documented form."""
    name = typename.rsplit("/", maxsplit=1)[-1]
    return f"0/{topic.strip('/')}/hri_msgs::msg::dds_::{name}_/{type_hash}"


# rosidl's hashes of hri_msgs 2.3.x, as generated from grounding/msg (build/ros2-msgs)
IDS_LIST_HASH = "RIHS01_7e0812d1ac945c98fd3e393568d581ad0ab567f37b24eff633eab778c1bfe62d"
LIVE_SPEECH_HASH = "RIHS01_2cfdf359eed836b1d32ac2d62e1476f2048212e7ed79a17c0a594b04c33f8783"
TWO_CUPS = [
    ("B", "book", 1.0, (0.40, 0.0, 0.02)),
    ("C", "mug", 0.9, (0.42, -0.30, 0.02)),
    ("C2", "mug", 0.9, (0.42, 0.30, 0.02)),
]


def test_hri_over_zenoh_a_question_asked_one_voice_is_answered_by_that_voice_only(
    tmp_path: Path,
) -> None:
    def said(voice: str, final: str, confidence: float = 0.9) -> None:
        robot.put(
            hri_key(f"/humans/voices/{voice}/speech", "LiveSpeech", LIVE_SPEECH_HASH),
            _hri(rm.LIVE_SPEECH_TYPE, incremental="", final=final, confidence=confidence,
                 locale="en_GB"),
        )  # fmt: skip

    with router() as (robot, endpoint):
        turns = Listener(robot.session, "0/scenechat/turn/*/*")
        serve = start_serve(endpoint, tmp_path / "memory.db", "--hri")
        detector = Detector(robot, key=rmw_key(), raw=table(TWO_CUPS), rate_hz=30.0)
        try:
            robot.put(
                hri_key("/humans/voices/tracked", "IdsList", IDS_LIST_HASH),
                _hri(rm.IDS_LIST_TYPE, ids=["anna", "ben"]),
            )
            said("anna", "where is the cup?")
            assert wait_until(lambda: len(turns.samples) == 1, 30.0), serve.stderr
            said("ben", "the second one")
            assert wait_until(lambda: len(turns.samples) == 2, 30.0)
            said("anna", "the second one")
            assert wait_until(lambda: len(turns.samples) == 3, 30.0)
            status, _, err = stop(serve, signal.SIGTERM)
        finally:
            detector.stop()
            if serve.poll() is None:
                serve.kill()
    assert status == 0, err
    asked, other, answered = (json.loads(text) for _, text, _ in turns.samples)
    assert (asked["voice"], other["voice"], answered["voice"]) == ("anna", "ben", "anna")
    assert asked["reply"].startswith("Which one do you mean")
    assert "C2" not in other.get("objects", [])  # ben was asked nothing
    assert answered["objects"] == ["C2"]
    assert "left of" in answered["reply"] or "C2" in answered["reply"]
    assert [t["turn"] for t in (asked, other, answered)] == [1, 2, 3]
