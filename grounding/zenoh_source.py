"""Live percepts from a ROS 2 topic over Zenoh, without a ROS installation.

Two key forms are subscribed at once, so the same command works against either way a robot
puts ROS 2 on Zenoh:

- rmw_zenoh (ROS 2's Zenoh middleware): `<domain>/<topic>/<pkg>::msg::dds_::<Type>_/<RIHS01>`,
  the topic without its leading and trailing `/`. The key is subscribed with wildcards for the
  type and hash, so that a wrong type on the topic is named rather than silently unheard.
- zenoh-bridge-ros2dds: `<topic>` without its leading `/`.

The payload is CDR with its encapsulation header in both. Each message is decoded, mapped
(detections.py) and validated on Zenoh's thread, then put into the newest-frame slot the
dialogue takes from. A bad message is skipped with one warning (the same warning is then
counted, not repeated); the last good frame stays.

The session is a client: it connects to the given endpoint, never listens, never scouts by
multicast or gossip.
"""

from __future__ import annotations

import json
import os
import threading
from collections.abc import Callable, Mapping
from typing import Any

from scenechat.grounding import ros_messages
from scenechat.grounding.detections import frame_from_detections
from scenechat.grounding.errors import FrameError, MiddlewareError
from scenechat.grounding.frame import Frame
from scenechat.grounding.newest import NewestFrame

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
"""Where rmw_zenoh's router (rmw_zenohd) listens by default."""
CONNECT_TIMEOUT_MS = 3_000

Reporter = Callable[[str], None]


def domain_id_from_env() -> int:
    """$ROS_DOMAIN_ID as ROS 2 reads it, else 0."""
    text = os.environ.get("ROS_DOMAIN_ID", "").strip()
    return int(text) if text.isdigit() else 0


def topic_path(topic: str) -> str:
    """A ROS 2 topic name as it appears inside key expressions: no leading or trailing `/`."""
    return topic.strip("/")


def rmw_zenoh_key(topic: str, *, domain_id: int, typename: str) -> str:
    """The key rmw_zenoh publishes `typename` messages of `topic` on."""
    return (
        f"{domain_id}/{topic_path(topic)}/{ros_messages.dds_type_name(typename)}/"
        f"{ros_messages.type_hash(typename)}"
    )


def bridge_key(topic: str) -> str:
    """The key zenoh-bridge-ros2dds routes `topic` on (without a bridge namespace)."""
    return topic.lstrip("/")


def client_config(endpoint: str) -> dict[str, object]:
    """A Zenoh configuration that connects to `endpoint` only: no listener, no scouting."""
    return {
        "mode": "client",
        "connect": {"endpoints": [endpoint], "timeout_ms": CONNECT_TIMEOUT_MS},
        "listen": {"endpoints": []},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
    }


def open_session(endpoint: str) -> Any:  # zenoh.Session
    """A Zenoh client session to `endpoint`; one MiddlewareError when nothing answers there."""
    ros_messages.require_ros()
    import zenoh  # noqa: PLC0415 - the optional extra

    try:
        config = zenoh.Config.from_json5(json.dumps(client_config(endpoint)))
        return zenoh.open(config)
    except zenoh.ZError as error:
        detail = (str(error).splitlines() or ["no answer"])[0].split(" at /")[0][:160]
        raise MiddlewareError(
            f"cannot reach a Zenoh router at {endpoint} ({detail}); start one there (with ROS 2:"
            " `ros2 run rmw_zenoh_cpp rmw_zenohd`), or give its address with --zenoh-connect"
        ) from None


class ZenohFrameSource:
    """Frames from Detection3DArray messages on one topic; `latest()` as FrameStream's."""

    def __init__(
        self,
        topic: str,
        *,
        endpoint: str = DEFAULT_ENDPOINT,
        domain_id: int = 0,
        synonyms: Mapping[str, str],
        report: Reporter,
    ) -> None:
        self.topic = "/" + topic_path(topic)
        self.endpoint = endpoint
        self.name = f"ros2:{self.topic}"
        self.slot = NewestFrame()
        self.skipped = 0
        self._synonyms = dict(synonyms)
        self._report = report
        self._said: set[str] = set()
        self._said_lock = threading.Lock()
        self._count = 0
        self._expected_type = ros_messages.dds_type_name(ros_messages.DETECTIONS_TYPE)
        self._expected_hash = ros_messages.type_hash(ros_messages.DETECTIONS_TYPE)
        self._session = open_session(endpoint)
        ros_key = f"{domain_id}/{topic_path(topic)}/*/*"
        self._subscribers = [
            self._session.declare_subscriber(ros_key, self._on_rmw_zenoh),
            self._session.declare_subscriber(bridge_key(topic), self._on_bridge),
        ]

    # -- the interface the dialogue sees (as FrameStream's) ---------------------------------
    def latest(self) -> Frame | None:
        return self.slot.take()

    def wait_for_first(self, timeout_s: float) -> bool:
        return self.slot.wait(timeout_s)

    def close(self) -> None:
        for subscriber in self._subscribers:
            subscriber.undeclare()
        self._session.close()

    # -- Zenoh's threads ---------------------------------------------------------------------
    def _on_rmw_zenoh(self, sample: Any) -> None:  # zenoh.Sample
        chunks = str(sample.key_expr).split("/")
        type_chunk, hash_chunk = chunks[-2], chunks[-1]
        if type_chunk != self._expected_type:
            self._skip(
                f"topic {self.topic} carries {type_chunk} messages, expected "
                f"{self._expected_type} (vision_msgs/msg/Detection3DArray); they are ignored"
            )
            return
        if hash_chunk != self._expected_hash:
            self._say(
                f"topic {self.topic}: type hash {hash_chunk} is not vision_msgs 4.x's "
                f"{self._expected_hash}; decoding anyway"
            )
        self._take(sample)

    def _on_bridge(self, sample: Any) -> None:  # zenoh.Sample
        self._take(sample)

    def _take(self, sample: Any) -> None:  # zenoh.Sample
        try:
            self._count += 1
            source = f"{self.name} message {self._count}"
            raw = bytes(sample.payload.to_bytes())
            message = ros_messages.decode(raw, ros_messages.DETECTIONS_TYPE, source=source)
            mapped = frame_from_detections(message, source=source, synonyms=self._synonyms)
        except FrameError as error:
            self._skip(str(error).replace(f" message {self._count}", "", 1))
            return
        except Exception as error:  # noqa: BLE001 - Zenoh's thread must never die of one message
            self._skip(f"{self.name}: a message could not be read ({type(error).__name__})")
            return
        for note in mapped.notes:
            self._say(f"{self.name}: {note}")
        self.slot.put(mapped.frame)

    def _skip(self, message: str) -> None:
        self.skipped += 1
        self._say(f"{message}; skipped, the percepts stay as they were")

    def _say(self, message: str) -> None:
        """Each distinct warning once; repeats are only counted (`skipped`)."""
        with self._said_lock:
            if message in self._said:
                return
            self._said.add(message)
        self._report(message)
