"""`scenechat serve`: the robot-side mode, talking over ROS 2 topics instead of a terminal.

Utterances come on `/scenechat/utterance` (std_msgs/msg/String, from a speech recogniser or a
task planner); each is answered, in arrival order, with the reply text on `/scenechat/reply`
and the turn's JSON object (as `--json` prints it) on `/scenechat/turn`, both std_msgs/String.

Utterances are heard in both key forms (rmw_zenoh's and zenoh-bridge-ros2dds's); answers are
published in one: rmw_zenoh's by default, with the attachment its subscribers read, or the
bridge's (`--ros-bridge ros2dds`, no attachment). SIGINT or SIGTERM stops it after the turn in
progress, with the memory and the recording closed as in chat.

The attachment, as rmw_zenoh (1.x, for Jazzy and later) writes it with zenoh-ext's serializer:
the sequence number (int64, little-endian), the source timestamp (int64 nanoseconds since the
epoch, little-endian), then the 16-byte source GID as a zenoh-ext sequence (its length as a
LEB128 varint, 16 = 0x10, then the bytes): 33 bytes.
"""

from __future__ import annotations

import json
import os
import queue
import secrets
import signal
import struct
import sys
import threading
import time
from collections.abc import Callable
from types import FrameType
from typing import Any

from scenechat.dialogue import DialogueManager, Turn
from scenechat.grounding import (
    FrameError,
    bridge_key,
    open_session,
    rmw_zenoh_key,
    ros_messages,
    topic_path,
)

UTTERANCE_TOPIC = "/scenechat/utterance"
REPLY_TOPIC = "/scenechat/reply"
TURN_TOPIC = "/scenechat/turn"
GID_BYTES = 16
"""RMW_GID_STORAGE_SIZE since ROS 2 Iron."""
KEY_FORMS = ("rmw_zenoh", "ros2dds")
POLL_S = 0.1


def rmw_attachment(sequence_number: int, *, source_timestamp_ns: int, gid: bytes) -> bytes:
    """rmw_zenoh's per-sample attachment (see the module's docstring)."""
    if len(gid) != GID_BYTES:
        raise ValueError(f"a source GID has {GID_BYTES} bytes, got {len(gid)}")
    return struct.pack("<qq", sequence_number, source_timestamp_ns) + bytes([GID_BYTES]) + gid


class StringPublisher:
    """std_msgs/String messages on one topic, in one key form."""

    def __init__(self, session: Any, topic: str, *, form: str, domain_id: int) -> None:
        self.form = form
        self.key = (
            rmw_zenoh_key(topic, domain_id=domain_id, typename=ros_messages.STRING_TYPE)
            if form == "rmw_zenoh"
            else bridge_key(topic)
        )
        self._publisher = session.declare_publisher(self.key)
        self._gid = secrets.token_bytes(GID_BYTES)
        self._sequence = 0

    def publish(self, text: str) -> None:
        payload = ros_messages.encode(ros_messages.string_message(text), ros_messages.STRING_TYPE)
        self._sequence += 1
        attachment = None
        if self.form == "rmw_zenoh":
            attachment = rmw_attachment(
                self._sequence, source_timestamp_ns=time.time_ns(), gid=self._gid
            )
        self._publisher.put(payload, attachment=attachment)

    def close(self) -> None:
        self._publisher.undeclare()


class Utterances:
    """Utterances heard on the topic in either key form, queued in arrival order."""

    def __init__(self, session: Any, *, domain_id: int, report: Callable[[str], None]) -> None:
        self.queue: queue.Queue[str] = queue.Queue()
        self._report = report
        self._expected = ros_messages.dds_type_name(ros_messages.STRING_TYPE)
        path = topic_path(UTTERANCE_TOPIC)
        self._subscribers = [
            session.declare_subscriber(f"{domain_id}/{path}/*/*", self._on_rmw_zenoh),
            session.declare_subscriber(bridge_key(UTTERANCE_TOPIC), self._on_sample),
        ]

    def _on_rmw_zenoh(self, sample: Any) -> None:
        type_chunk = str(sample.key_expr).split("/")[-2]
        if type_chunk != self._expected:
            self._report(f"{UTTERANCE_TOPIC}: a {type_chunk} message, expected std_msgs/String")
            return
        self._on_sample(sample)

    def _on_sample(self, sample: Any) -> None:
        try:
            raw = bytes(sample.payload.to_bytes())
            message = ros_messages.decode(raw, ros_messages.STRING_TYPE, source=UTTERANCE_TOPIC)
        except FrameError as error:
            self._report(f"{error}; that utterance is skipped")
            return
        except Exception as error:  # noqa: BLE001 - Zenoh's thread must not die of one message
            self._report(f"{UTTERANCE_TOPIC}: unreadable message ({type(error).__name__})")
            return
        self.queue.put(str(message.data))

    def close(self) -> None:
        for subscriber in self._subscribers:
            subscriber.undeclare()


def serve(
    manager: DialogueManager,
    *,
    endpoint: str,
    domain_id: int,
    form: str,
    on_turn: Callable[[Turn], None],
    report: Callable[[str], None],
) -> int:
    """Answer utterances from the topic until SIGINT or SIGTERM; returns the exit status."""
    stop = threading.Event()
    previous = _on_signals(lambda *_: stop.set())
    session = open_session(endpoint)
    try:
        heard = Utterances(session, domain_id=domain_id, report=report)
        replies = StringPublisher(session, REPLY_TOPIC, form=form, domain_id=domain_id)
        turns = StringPublisher(session, TURN_TOPIC, form=form, domain_id=domain_id)
        report(
            f"serving at {endpoint} (domain {domain_id}, pid {os.getpid()}): utterances on"
            f" {UTTERANCE_TOPIC}, replies on {REPLY_TOPIC} and {TURN_TOPIC} ({form} keys);"
            " Ctrl-C or SIGTERM stops"
        )
        while not stop.is_set():
            try:
                utterance = heard.queue.get(timeout=POLL_S)
            except queue.Empty:
                continue
            turn = manager.handle(utterance)
            manager.finished = False  # "quit" from a topic is answered, but serve goes on
            replies.publish(turn.reply)
            turns.publish(_json(turn))
            on_turn(turn)
        heard.close()
        replies.close()
        turns.close()
    finally:
        session.close()
        _restore(previous)
    report("stopped; what was learned is in the memory")
    return 0


def _json(turn: Turn) -> str:
    return json.dumps(turn.to_json(), ensure_ascii=False)


Handler = Callable[[int, FrameType | None], Any] | int | None


def _on_signals(handler: Callable[[int, FrameType | None], None]) -> dict[int, Handler]:
    previous: dict[int, Handler] = {}
    for number in (signal.SIGINT, signal.SIGTERM):
        previous[number] = signal.signal(number, handler)
    return previous


def _restore(previous: dict[int, Handler]) -> None:
    for number, handler in previous.items():
        signal.signal(number, handler if handler is not None else signal.SIG_DFL)


def report_serve(message: str) -> None:
    print(f"scenechat serve: {message}", file=sys.stderr, flush=True)
