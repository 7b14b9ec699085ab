"""`scenechat serve`: the robot-side mode, talking over ROS 2 topics instead of a terminal.

Utterances come on `scenechat/utterance` (std_msgs/msg/String, from a speech recogniser or a
task planner; under the node's namespace, `/scenechat/utterance` by default); each is answered,
in arrival order, with the reply text on `scenechat/reply` and the turn's JSON object (as
`--json` prints it) on `scenechat/turn`, both std_msgs/String. The transport is a link
(zenoh_link.ZenohLink or rclpy_node.RclpyNode): this loop does not know which.

With `--hri`, speech also comes as ROS4HRI (REP 155) sends it: the voices tracked on
`/humans/voices/tracked` (hri_msgs/IdsList), each voice's `/humans/voices/<id>/speech`
(hri_msgs/LiveSpeech). Only `final` results are acted on (never `incremental`); one below
`--min-speech-confidence` is answered with a request to say it again and changes nothing. Each
voice has its own conversation (voices.py) over the shared memory and percepts, and its turns
name it (`"voice"`).

SIGINT or SIGTERM stops it after the turn in progress, with the memory and the recording closed
as in chat.
"""

from __future__ import annotations

import json
import os
import queue
import signal
import sys
import threading
from collections.abc import Callable
from types import FrameType
from typing import Any, Protocol

from scenechat.dialogue import DialogueManager, Turn
from scenechat.voices import Heard, Voices

UTTERANCE_TOPIC = "scenechat/utterance"
REPLY_TOPIC = "scenechat/reply"
TURN_TOPIC = "scenechat/turn"
POLL_S = 0.1


class Link(Protocol):
    """What serve needs of a transport (ZenohLink, RclpyNode)."""

    description: str

    def resolve(self, topic: str) -> str: ...
    def strings_in(self, topic: str, on_text: Callable[[str], None]) -> None: ...
    def strings_out(self, topic: str) -> Callable[[str], None]: ...
    def ids_in(self, topic: str, on_ids: Callable[[list[str]], None]) -> None: ...
    def speech_in(self, topic: str, on_speech: Callable[[Any], None]) -> None: ...


def serve(
    manager: DialogueManager,
    *,
    link: Link,
    on_turn: Callable[[Turn], None],
    report: Callable[[str], None],
    voices: Voices | None = None,
) -> int:
    """Answer utterances from the topics until SIGINT or SIGTERM; returns the exit status."""
    stop = threading.Event()
    previous = _on_signals(lambda *_: stop.set())
    try:
        heard: queue.Queue[Heard] = queue.Queue()
        link.strings_in(UTTERANCE_TOPIC, lambda text: heard.put(Heard(text=text)))
        replies = link.strings_out(REPLY_TOPIC)
        turns = link.strings_out(TURN_TOPIC)
        if voices is not None:
            voices.listen(link, heard.put)
        speech = " and ROS4HRI voices on /humans/voices/*/speech" if voices else ""
        report(
            f"serving at {link.description} (pid {os.getpid()}): utterances on"
            f" {link.resolve(UTTERANCE_TOPIC)}{speech}, replies on {link.resolve(REPLY_TOPIC)}"
            f" and {link.resolve(TURN_TOPIC)}; Ctrl-C or SIGTERM stops"
        )
        while not stop.is_set():
            try:
                said = heard.get(timeout=POLL_S)
            except queue.Empty:
                continue
            turn = voices.answer(said) if voices is not None else _answer(manager, said.text)
            replies(turn.reply)
            turns(json.dumps(turn.to_json(), ensure_ascii=False))
            on_turn(turn)
    finally:
        _restore(previous)
    report("stopped; what was learned is in the memory")
    return 0


def _answer(manager: DialogueManager, text: str) -> Turn:
    turn = manager.handle(text)
    manager.finished = False  # "quit" from a topic is answered, but serve goes on
    return turn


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
