"""Live percepts from a ROS 2 detections topic, whatever middleware carries the messages.

A transport (Zenoh in zenoh_source.py, rclpy in scenechat's rclpy_node.py) hands each message
to `take_cdr` (CDR bytes, decoded here with rosbags) or `take_message` (a message already
typed); it is mapped (detections.py) and validated on the transport's thread, then put into
the newest-frame slot the dialogue takes from. A bad message is skipped with one warning
(skip_log.py); the last good frame stays.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from scenechat.grounding import ros_messages
from scenechat.grounding.detections import frame_from_detections
from scenechat.grounding.errors import FrameError
from scenechat.grounding.newest import MessageFrames, NewestFrame
from scenechat.grounding.skip_log import Reporter, SkipLog


class LiveFrameSource(MessageFrames):
    """Frames from Detection3DArray messages on one topic; `latest()` as FrameStream's."""

    def __init__(
        self, topic: str, *, endpoint: str, synonyms: Mapping[str, str], report: Reporter
    ) -> None:
        self.topic = topic
        self.endpoint = endpoint
        """Where the messages come from, as a person would name it (a router, a middleware)."""
        self.name = f"ros2:{topic}"
        self.slot = NewestFrame()
        self.log = SkipLog(report)
        self._synonyms = dict(synonyms)
        self._count = 0
        self._on_close: list[Callable[[], None]] = []

    # -- the interface the dialogue sees (as FrameStream's; the rest is MessageFrames') -----
    def close(self) -> None:
        while self._on_close:
            self._on_close.pop()()

    # -- the transport's threads -------------------------------------------------------------
    def take_cdr(self, raw: bytes) -> None:
        """One message as CDR bytes (with the encapsulation header)."""
        self._take(
            lambda source: ros_messages.decode(raw, ros_messages.DETECTIONS_TYPE, source=source)
        )

    def take_message(self, message: Any) -> None:
        """One message already typed (an rclpy vision_msgs/msg/Detection3DArray)."""
        self._take(lambda _: message)

    def _take(self, decoded: Callable[[str], Any]) -> None:
        self._count += 1
        source = f"{self.name} message {self._count}"
        try:
            mapped = frame_from_detections(decoded(source), source=source, synonyms=self._synonyms)
        except FrameError as error:
            self.log.skip(str(error).replace(f" message {self._count}", "", 1))
            return
        except Exception as error:  # noqa: BLE001 - the transport's thread must never die of one message
            self.log.skip(f"{self.name}: a message could not be read ({type(error).__name__})")
            return
        for note in mapped.notes:
            self.log.say(f"{self.name}: {note}")
        self.slot.put(mapped.frame)
