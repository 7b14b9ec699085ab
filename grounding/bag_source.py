"""Percepts from a rosbag2 bag (MCAP or SQLite storage): replayed, or one message picked.

A bag is its folder (with `metadata.yaml`) or its `.mcap` / `.db3` file. Its
`vision_msgs/msg/Detection3DArray` messages are mapped by detections.py exactly as live ones
are. `BagReplay` puts them into the newest-frame slot at their recorded pace, on a thread,
like a detector would; `bag_frame` gives the N-th one (a script's `!percepts BAG#N`).
A bad message is skipped with one warning; a bag that cannot be read is one MiddlewareError.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from scenechat.grounding import ros_messages
from scenechat.grounding.detections import MappedFrame, frame_from_detections
from scenechat.grounding.errors import FrameError, MiddlewareError
from scenechat.grounding.frame import Frame
from scenechat.grounding.newest import MessageFrames, NewestFrame
from scenechat.grounding.skip_log import Reporter, SkipLog

BAG_SUFFIXES = (".mcap", ".db3")


def is_bag(path: Path) -> bool:
    """A rosbag2 folder, or one storage file of a bag."""
    return (path.is_dir() and (path / "metadata.yaml").is_file()) or path.suffix in BAG_SUFFIXES


@dataclass(frozen=True, slots=True)
class BagMessage:
    stamp_ns: int
    raw: bytes


def read_detections(path: Path, *, topic: str | None) -> list[BagMessage]:
    """The bag's Detection3DArray messages (of `topic` when given), in recorded order."""
    ros_messages.require_ros()
    from rosbags.highlevel import AnyReader  # noqa: PLC0415 - the optional extra

    if not path.exists():
        raise MiddlewareError(f"bag {path}: no such file or folder; give a rosbag2 bag")
    try:
        with AnyReader([path], default_typestore=ros_messages.typestore()) as reader:
            wanted = [
                c
                for c in reader.connections
                if c.msgtype == ros_messages.DETECTIONS_TYPE
                and (topic is None or c.topic == "/" + topic.strip("/"))
            ]
            if not wanted:
                raise MiddlewareError(_no_topic(path, topic, reader.connections))
            topics = sorted({c.topic for c in wanted})
            if topic is None and len(topics) > 1:
                raise MiddlewareError(
                    f"bag {path}: Detection3DArray messages on {', '.join(topics)}; pick one"
                    " with --topic"
                )
            return [BagMessage(stamp, bytes(raw)) for _, stamp, raw in reader.messages(wanted)]
    except MiddlewareError:
        raise
    except Exception as error:  # noqa: BLE001 - rosbags raises many kinds on a broken bag
        detail = str(error).splitlines()[0][:120] if str(error) else type(error).__name__
        raise MiddlewareError(
            f"bag {path}: cannot be read ({detail}); is it a complete rosbag2 bag (MCAP or"
            " SQLite)? A bag whose recording was cut off may need `ros2 bag reindex`"
        ) from None


def _no_topic(path: Path, topic: str | None, connections: object) -> str:
    seen = sorted({f"{c.topic} ({c.msgtype})" for c in connections})  # type: ignore[attr-defined]
    where = f" on {'/' + topic.strip('/')}" if topic else ""
    listed = ", ".join(seen) if seen else "none"
    return f"bag {path}: no {ros_messages.DETECTIONS_TYPE} messages{where}; its topics: {listed}"


def decode_frame(message: BagMessage, *, source: str, synonyms: Mapping[str, str]) -> MappedFrame:
    decoded = ros_messages.decode(message.raw, ros_messages.DETECTIONS_TYPE, source=source)
    return frame_from_detections(decoded, source=source, synonyms=synonyms)


def bag_frame(
    path: Path, index: int | None, *, topic: str | None, synonyms: Mapping[str, str]
) -> Frame:
    """The frame of the `index`-th (from 0) detections message, or of the last one."""
    messages = read_detections(path, topic=topic)
    chosen = len(messages) - 1 if index is None else index
    if not 0 <= chosen < len(messages):
        raise FrameError(
            f"bag {path}: has {len(messages)} detections messages (#0 to #{len(messages) - 1});"
            f" there is no #{index}"
        )
    return decode_frame(messages[chosen], source=f"{path}#{chosen}", synonyms=synonyms).frame


class BagReplay(MessageFrames):
    """Replays a bag's detections at their recorded pace; `latest()` as FrameStream's."""

    def __init__(
        self,
        path: Path,
        *,
        topic: str | None,
        synonyms: Mapping[str, str],
        report: Reporter,
    ) -> None:
        self.name = str(path)
        self.slot = NewestFrame()
        self.log = SkipLog(report)
        self._messages = read_detections(path, topic=topic)
        self._synonyms = dict(synonyms)
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._run, name="scenechat-bag", daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._stopped.set()
        self._thread.join(1.0)

    def _run(self) -> None:
        started = time.monotonic()
        first_ns = self._messages[0].stamp_ns
        for index, message in enumerate(self._messages):
            due = started + (message.stamp_ns - first_ns) / 1e9
            if self._stopped.wait(max(0.0, due - time.monotonic())):
                return
            source = f"{self.name}#{index}"
            try:
                mapped = decode_frame(message, source=source, synonyms=self._synonyms)
            except FrameError as error:
                self.log.skip(str(error).replace(f"#{index}", "", 1))
                continue
            for note in mapped.notes:
                self.log.say(f"{self.name}: {note}")
            self.slot.put(mapped.frame)
