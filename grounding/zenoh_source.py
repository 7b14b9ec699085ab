"""Live percepts from a ROS 2 topic over Zenoh, without a ROS installation.

The topic is heard in both key forms (zenoh_node.py): rmw_zenoh's, whose key names the type,
so that a wrong type on the topic is named rather than silently unheard, and
zenoh-bridge-ros2dds's. The payload is CDR with its encapsulation header in both; what happens
to a message then is live_source.py's, as for every transport.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

from scenechat.grounding import ros_messages
from scenechat.grounding.live_source import LiveFrameSource
from scenechat.grounding.ros_graph import SENSOR_DATA_QOS
from scenechat.grounding.skip_log import Reporter
from scenechat.grounding.zenoh_node import (
    DEFAULT_ENDPOINT,
    ZenohNode,
    bridge_key,
    client_config,
    open_session,
    rmw_zenoh_key,
    topic_path,
)

__all__ = [
    "DEFAULT_ENDPOINT",
    "ZenohFrameSource",
    "bridge_key",
    "client_config",
    "domain_id_from_env",
    "open_session",
    "rmw_zenoh_key",
    "topic_path",
]


def domain_id_from_env() -> int:
    """$ROS_DOMAIN_ID as ROS 2 reads it, else 0."""
    text = os.environ.get("ROS_DOMAIN_ID", "").strip()
    return int(text) if text.isdigit() else 0


class ZenohFrameSource(LiveFrameSource):
    """Frames from Detection3DArray messages on one topic over Zenoh.

    With `node`, the subscription is that node's (and closing the source leaves the node
    open); without, the source opens a node of its own and closes it with itself.
    """

    def __init__(
        self,
        topic: str,
        *,
        endpoint: str = DEFAULT_ENDPOINT,
        domain_id: int = 0,
        synonyms: Mapping[str, str],
        report: Reporter,
        node: ZenohNode | None = None,
    ) -> None:
        if node is None:
            node = ZenohNode(endpoint, domain_id=domain_id)
            owned = node
        else:
            owned = None
        topic = node.resolve(topic)
        super().__init__(topic, endpoint=node.endpoint, synonyms=synonyms, report=report)
        if owned is not None:
            self._on_close.append(owned.close)
        self._expected_type = ros_messages.dds_type_name(ros_messages.DETECTIONS_TYPE)
        self._expected_hash = ros_messages.type_hash(ros_messages.DETECTIONS_TYPE)
        try:
            node.subscribe(
                topic,
                ros_messages.DETECTIONS_TYPE,
                on_rmw_zenoh=self._on_rmw_zenoh,
                on_bridge=self._on_bridge,
                qos=SENSOR_DATA_QOS,
            )
        except BaseException:
            self.close()
            raise

    def _on_rmw_zenoh(self, sample: Any) -> None:  # zenoh.Sample
        chunks = str(sample.key_expr).split("/")
        type_chunk, hash_chunk = chunks[-2], chunks[-1]
        if type_chunk != self._expected_type:
            self.log.skip(
                f"topic {self.topic} carries {type_chunk} messages, expected "
                f"{self._expected_type} (vision_msgs/msg/Detection3DArray); they are ignored"
            )
            return
        if hash_chunk != self._expected_hash:
            self.log.say(
                f"topic {self.topic}: type hash {hash_chunk} is not vision_msgs 4.x's "
                f"{self._expected_hash}; decoding anyway"
            )
        self._on_bridge(sample)

    def _on_bridge(self, sample: Any) -> None:  # zenoh.Sample
        try:
            raw = bytes(sample.payload.to_bytes())
        except Exception as error:  # noqa: BLE001 - Zenoh's thread must never die of one message
            self.log.skip(f"{self.name}: a message could not be read ({type(error).__name__})")
            return
        self.take_cdr(raw)
