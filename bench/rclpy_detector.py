"""A detector of its own process for bench/ros_rclpy.py: N detections at R Hz through rclpy.

Each message's header stamp is the wall-clock time of its publish (ns), so the receiver can
tell how long it took to reach it. Runs until killed, or for --seconds.

    python -m bench.rclpy_detector --count 100 --rate-hz 30 [--seconds S]
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from typing import Any


def detections(count: int, *, seed: int) -> Any:
    """A Detection3DArray in base_link: Type0..Type9 class ids over a 2 m table."""
    from vision_msgs.msg import (  # noqa: PLC0415
        Detection3D,
        Detection3DArray,
        ObjectHypothesis,
        ObjectHypothesisWithPose,
    )

    rng = random.Random(seed)
    message = Detection3DArray()
    message.header.frame_id = "base_link"
    for i in range(count):
        detection = Detection3D(id=f"o{i}")
        hypothesis = ObjectHypothesisWithPose()
        hypothesis.hypothesis = ObjectHypothesis(
            class_id=f"type{rng.randrange(10)}", score=rng.uniform(0.3, 1.0)
        )
        detection.results = [hypothesis]
        centre = detection.bbox.center
        centre.position.x, centre.position.y, centre.position.z = (
            rng.uniform(0.2, 2.2), rng.uniform(-1, 1), 0.05,
        )  # fmt: skip
        centre.orientation.w = 1.0
        detection.bbox.size.x = detection.bbox.size.y = detection.bbox.size.z = 0.1
        message.detections.append(detection)
    return message


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--rate-hz", type=float, default=30.0)
    parser.add_argument("--seconds", type=float, default=3600.0)
    parser.add_argument("--topic", default="/detections")
    options = parser.parse_args()
    import rclpy  # noqa: PLC0415
    from rclpy.qos import qos_profile_sensor_data  # noqa: PLC0415
    from vision_msgs.msg import Detection3DArray  # noqa: PLC0415

    rclpy.init()
    node = rclpy.create_node("bench_detector")
    publisher = node.create_publisher(Detection3DArray, options.topic, qos_profile_sensor_data)
    messages = [detections(options.count, seed=k) for k in range(8)]
    while publisher.get_subscription_count() < 1:
        time.sleep(0.01)
    print("matched", flush=True)
    sent = 0
    next_at = time.monotonic()
    ended = next_at + options.seconds
    try:
        while time.monotonic() < ended:
            message = messages[sent % len(messages)]
            now = time.time_ns()
            message.header.stamp.sec, message.header.stamp.nanosec = divmod(now, 1_000_000_000)
            try:
                publisher.publish(message)
            except Exception:  # noqa: BLE001 - terminated: rclpy shut the context down
                break
            sent += 1
            next_at += 1.0 / options.rate_hz
            time.sleep(max(0.0, next_at - time.monotonic()))
    except KeyboardInterrupt:
        pass
    print(f"published {sent}", flush=True)
    node.destroy_node()
    if rclpy.ok():  # a SIGTERM has shut it down already
        rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
