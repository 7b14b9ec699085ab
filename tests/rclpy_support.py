"""Real ROS 2 nodes for the tests: rclpy (ROS 2 Jazzy's wheels, Fast DDS) in this process.

The node stands where the robot's own would: a detector publishing vision_msgs at 30 Hz, a
speech recogniser or planner publishing utterances and ROS4HRI speech, and a listener of the
replies; its graph (get_node_names, count_subscribers, get_topic_names_and_types) judges
whether scenechat is seen. The ROS 2 domain is one of this run's own, so that parallel test
runs on one machine do not hear each other.
"""

from __future__ import annotations

import os
import random
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import pytest

rclpy = pytest.importorskip(
    "rclpy",
    reason="rclpy is not importable: the ROS 2 Jazzy wheels are not installed (bash .ci/ros2-jazzy"
    " installs them into .venv)",
)
pytest.importorskip("vision_msgs", reason="vision_msgs is not built (bash .ci/ros2-jazzy)")
pytest.importorskip("hri_msgs", reason="hri_msgs is not built (bash .ci/ros2-jazzy)")

from hri_msgs.msg import IdsList, LiveSpeech  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.qos import qos_profile_sensor_data  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from vision_msgs.msg import (  # noqa: E402
    BoundingBox3D,
    Detection3D,
    Detection3DArray,
    ObjectHypothesis,
    ObjectHypothesisWithPose,
)

__all__ = ["Detection3DArray", "IdsList", "LiveSpeech", "String"]

DOMAIN_ID = str(random.Random(os.getpid()).randint(20, 200))
"""The rclpy tests' ROS 2 domain: set (by their fixture, test_ros_rclpy.py) for this
process's nodes and every scenechat they start, and only for them (the Zenoh tests' keys are
in domain 0)."""


class RosTestNode:
    """One rclpy node spun on a thread: publishers, subscriptions that collect, and the graph."""

    def __init__(self, name: str = "scenechat_test") -> None:
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self._executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - shut down under the executor
                return

    def collect(self, kind: Any, topic: str) -> list[Any]:
        got: list[Any] = []

        def on(message: Any) -> None:
            with self._lock:
                got.append(message)

        self.node.create_subscription(kind, topic, on, 10)
        return got

    def publisher(self, kind: Any, topic: str, qos: Any = 10) -> Any:
        return self.node.create_publisher(kind, topic, qos)

    def detector(self, topic: str, message: Any, *, rate_hz: float = 30.0) -> Callable[[], None]:
        publisher = self.publisher(Detection3DArray, topic, qos_profile_sensor_data)
        timer = self.node.create_timer(1.0 / rate_hz, lambda: publisher.publish(message))
        cancel: Callable[[], None] = timer.cancel
        return cancel

    def topics(self) -> dict[str, list[str]]:
        return dict(self.node.get_topic_names_and_types())

    def nodes(self) -> list[tuple[str, str]]:
        return list(self.node.get_node_names_and_namespaces())

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
        self._thread.join(2.0)


@contextmanager
def ros_node() -> Iterator[RosTestNode]:
    node = RosTestNode()
    try:
        yield node
    finally:
        node.close()


def table_message(objects: list[tuple[str, str, float, tuple[float, float, float]]]) -> Any:
    """A Detection3DArray in base_link: (id, class_id, score, centre) per detection."""
    message = Detection3DArray()
    message.header.frame_id = "base_link"
    for object_id, class_id, score, (x, y, z) in objects:
        detection = Detection3D()
        detection.id = object_id
        hypothesis = ObjectHypothesisWithPose()
        hypothesis.hypothesis = ObjectHypothesis(class_id=class_id, score=score)
        detection.results = [hypothesis]
        box = BoundingBox3D()
        box.center.position.x, box.center.position.y, box.center.position.z = x, y, z
        box.center.orientation.w = 1.0
        box.size.x = box.size.y = box.size.z = 0.1
        detection.bbox = box
        message.detections.append(detection)
    return message


def speech(final: str = "", *, incremental: str = "", confidence: float = 1.0) -> Any:
    return LiveSpeech(final=final, incremental=incremental, confidence=confidence, locale="en_GB")


def ids(*voices: str) -> Any:
    return IdsList(ids=list(voices))


def text(message: str) -> Any:
    return String(data=message)


def wait_until(condition: Callable[[], bool], timeout_s: float = 20.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return bool(condition())
