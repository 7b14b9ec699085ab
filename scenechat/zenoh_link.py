"""The Zenoh transport of chat and serve: one ZenohNode, messages decoded and encoded with rosbags.

The same methods as rclpy_node.RclpyNode, so that serve and the percepts do not know which
middleware carries them. Heard in both key forms; answers go out in `form` (rmw_zenoh's by
default, with the attachment its subscribers read, or zenoh-bridge-ros2dds's).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from scenechat.grounding import (
    RMW_ZENOH,
    FrameError,
    LiveFrameSource,
    Reporter,
    ZenohFrameSource,
    ZenohNode,
    ros_messages,
)


class ZenohLink:
    """chat's and serve's topics over one Zenoh session, on the graph as one node."""

    def __init__(
        self,
        endpoint: str,
        *,
        domain_id: int,
        name: str,
        namespace: str,
        form: str = RMW_ZENOH,
        report: Reporter,
    ) -> None:
        self.node = ZenohNode(endpoint, domain_id=domain_id, name=name, namespace=namespace)
        self.description = f"{endpoint} (domain {domain_id}, {form} keys)"
        self.form = form
        self._report = report

    def resolve(self, topic: str) -> str:
        return self.node.resolve(topic)

    def detections(
        self, topic: str, *, synonyms: Mapping[str, str], report: Reporter
    ) -> LiveFrameSource:
        return ZenohFrameSource(topic, synonyms=synonyms, report=report, node=self.node)

    def strings_in(self, topic: str, on_text: Callable[[str], None]) -> None:
        self._typed_in(topic, ros_messages.STRING_TYPE, lambda m: on_text(str(m.data)))

    def strings_out(self, topic: str) -> Callable[[str], None]:
        publisher = self.node.publisher(
            self.resolve(topic), ros_messages.STRING_TYPE, form=self.form
        )

        def publish(text: str) -> None:
            publisher.publish(ros_messages.string_message(text))

        return publish

    def ids_in(self, topic: str, on_ids: Callable[[list[str]], None]) -> None:
        self._typed_in(topic, ros_messages.IDS_LIST_TYPE, lambda m: on_ids([str(i) for i in m.ids]))

    def speech_in(self, topic: str, on_speech: Callable[[Any], None]) -> None:
        self._typed_in(topic, ros_messages.LIVE_SPEECH_TYPE, on_speech)

    def close(self) -> None:
        self.node.close()

    def _typed_in(self, topic: str, typename: str, deliver: Callable[[Any], None]) -> None:
        """Messages of `typename` on `topic`, decoded; anything else is named and dropped."""
        topic = self.resolve(topic)
        expected = ros_messages.dds_type_name(typename)

        def on_bridge(sample: Any) -> None:
            try:
                raw = bytes(sample.payload.to_bytes())
                message = ros_messages.decode(raw, typename, source=topic)
            except FrameError as error:
                self._report(f"{error}; that message is skipped")
                return
            except Exception as error:  # noqa: BLE001 - Zenoh's thread must not die of one message
                self._report(f"{topic}: unreadable message ({type(error).__name__})")
                return
            deliver(message)

        def on_rmw_zenoh(sample: Any) -> None:
            type_chunk = str(sample.key_expr).split("/")[-2]
            if type_chunk != expected:
                self._report(f"{topic}: a {type_chunk} message, expected {typename}")
                return
            on_bridge(sample)

        self.node.subscribe(topic, typename, on_rmw_zenoh=on_rmw_zenoh, on_bridge=on_bridge)
