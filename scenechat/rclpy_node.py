"""`--middleware rclpy`: scenechat as an ordinary ROS 2 node of the environment's client library.

On a robot whose ROS 2 runs a DDS middleware (Fast DDS, Cyclone DDS: the defaults), a node of
rclpy is the conventional way on: it is on the graph, matched and introspected like any other,
over whatever RMW the environment chose, with no bridge. The percepts and the dialogue are the
same as over Zenoh; only this transport differs: messages arrive typed (rclpy's), and go
through the same mapping (grounding/live_source.py) and the same serve loop.

rclpy, std_msgs, vision_msgs and (for --hri) hri_msgs are imported here only, and only when
asked for: nothing else needs a ROS installation. The node runs its own rclpy context and
executor on a thread, and installs no signal handlers (serve keeps its own); `close()`
destroys the node and shuts the context down, so the process always exits.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Mapping
from typing import Any

from scenechat.grounding import (
    LiveFrameSource,
    RclpyMissingError,
    Reporter,
    RosExtraMissingError,
    require_ros,
    resolved_topic,
)

INSTALL = (
    "source a ROS 2 Jazzy (or later) setup, e.g. `source /opt/ros/jazzy/setup.bash`, or install"
    " the ROS 2 Jazzy wheels: pip install 'ros-jazzy-rclpy[fastrtps]' ros-jazzy-std-msgs"
)
PACKAGES = {
    "std_msgs": "ros-jazzy-std-msgs",
    "vision_msgs": "ros-jazzy-vision-msgs",
    "hri_msgs": "ros-jazzy-hri-msgs",
}
"""The message packages asked for, and what a Jazzy robot installs them as (apt)."""
SPIN_TIMEOUT_S = 0.1


def require_rclpy() -> None:
    """One message when rclpy is not importable (the caller exits 2)."""
    try:
        import rclpy  # noqa: F401, PLC0415 - the environment's, only when asked for
    except ImportError:
        raise RclpyMissingError(
            f"--middleware rclpy needs ROS 2's Python client library (rclpy), which is not"
            f" importable here; {INSTALL}"
        ) from None


def message_type(package: str, name: str) -> Any:
    """`package.msg.name`, or one message saying which package to install."""
    try:
        module = __import__(f"{package}.msg", fromlist=[name])
    except ImportError:
        raise RclpyMissingError(
            f"--middleware rclpy: the ROS 2 message package {package} is not importable here;"
            f" install it (on ROS 2 Jazzy: apt install {PACKAGES.get(package, package)}) and"
            " source its setup"
        ) from None
    return getattr(module, name)


def _has_rosbags() -> bool:
    try:
        require_ros()
    except RosExtraMissingError:
        return False
    return True


class RclpyNode:
    """One rclpy node on its own context, spun on a thread until `close()`."""

    def __init__(self, *, name: str = "scenechat", namespace: str = "/") -> None:
        require_rclpy()
        import rclpy  # noqa: PLC0415
        from rclpy.executors import SingleThreadedExecutor  # noqa: PLC0415
        from rclpy.signals import SignalHandlerOptions  # noqa: PLC0415

        self._rclpy = rclpy
        self.namespace = namespace
        self._context = rclpy.context.Context()
        rclpy.init(context=self._context, signal_handler_options=SignalHandlerOptions.NO)
        self._node: Any = None
        self._thread: threading.Thread | None = None
        try:
            self._node = rclpy.create_node(name, namespace=namespace, context=self._context)
            self.description = (
                f"the ROS 2 graph through rclpy ({rclpy.get_rmw_implementation_identifier()})"
            )
            self._executor = SingleThreadedExecutor(context=self._context)
            self._executor.add_node(self._node)
        except BaseException:
            self.close()
            raise
        self._thread = threading.Thread(target=self._spin, name="scenechat-rclpy", daemon=True)
        self._thread.start()

    @property
    def node(self) -> Any:  # rclpy.node.Node
        return self._node

    def resolve(self, topic: str) -> str:
        return resolved_topic(topic, namespace=self.namespace)

    # -- what serve and the percepts use --------------------------------------------------
    def detections(
        self, topic: str, *, synonyms: Mapping[str, str], report: Reporter
    ) -> LiveFrameSource:
        """Frames from `topic`, subscribed with the sensor-data QoS (best effort, which
        hears reliable and best-effort detectors alike).

        With the `ros` extra installed, the subscription takes the CDR bytes and rosbags
        decodes them, as over Zenoh: for 100 detections that is about four times faster than
        rclpy's own deserialisation into Python objects (bench/ros_rclpy.py). Without it,
        rclpy's typed messages go through the same mapping."""
        from rclpy.qos import qos_profile_sensor_data  # noqa: PLC0415

        kind = message_type("vision_msgs", "Detection3DArray")
        topic = self.resolve(topic)
        rmw = self._rclpy.get_rmw_implementation_identifier()
        source = LiveFrameSource(topic, endpoint=f"rclpy ({rmw})", synonyms=synonyms, report=report)
        raw = _has_rosbags()
        self._node.create_subscription(
            kind,
            topic,
            source.take_cdr if raw else source.take_message,
            qos_profile_sensor_data,
            raw=raw,
        )
        return source

    def strings_in(self, topic: str, on_text: Callable[[str], None]) -> None:
        kind = message_type("std_msgs", "String")
        self._node.create_subscription(
            kind, self.resolve(topic), lambda message: on_text(str(message.data)), 10
        )

    def strings_out(self, topic: str) -> Callable[[str], None]:
        kind = message_type("std_msgs", "String")
        publisher = self._node.create_publisher(kind, self.resolve(topic), 10)

        def publish(text: str) -> None:
            publisher.publish(kind(data=text))

        return publish

    def ids_in(self, topic: str, on_ids: Callable[[list[str]], None]) -> None:
        kind = message_type("hri_msgs", "IdsList")
        self._node.create_subscription(
            kind, self.resolve(topic), lambda message: on_ids([str(i) for i in message.ids]), 10
        )

    def speech_in(self, topic: str, on_speech: Callable[[Any], None]) -> None:
        kind = message_type("hri_msgs", "LiveSpeech")
        self._node.create_subscription(kind, self.resolve(topic), on_speech, 10)

    def close(self) -> None:
        """Shuts the context down (the spinning thread ends), then destroys the node."""
        if self._context.ok():
            self._rclpy.shutdown(context=self._context)
        if self._thread is not None:
            self._thread.join(2.0)
            self._thread = None
        if self._node is not None:
            self._node.destroy_node()
            self._node = None

    def _spin(self) -> None:
        try:
            while self._context.ok():
                self._executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
        except Exception:  # noqa: BLE001 - the context was shut down under the executor
            pass
