"""ROS 2 through rclpy over Fast DDS on loopback (ROS 2 Jazzy's wheels): the issue's two goals.

1. Detections: a node of this process publishes 100 detections (vision_msgs, sensor-data QoS)
   at 30 Hz to scenechat's RclpyNode (another rclpy context, so the samples go through Fast DDS
   on loopback, not intra-process) while a DialogueManager takes a turn every 100 ms.
   Measured: the callback's mapping and validation per message, grounding of each frame,
   publish -> frame in the slot, and whether every message was handled (no backlog).
   Goal: decoded and grounded <= 5 ms each, no backlog.
2. Utterance -> reply: `scenechat serve --middleware rclpy` (a process of its own) with 1,000
   learned scenes and a detector at 30 Hz; a planner node publishes "what scene is this?" and
   waits for the reply, 200 times. Goal: p95 <= 50 ms.
Every process discovers on loopback only (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST).
"""

from __future__ import annotations

import os
import random
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from bench import workload
from bench.timing import percentile
from scenechat.dialogue import DialogueManager
from scenechat.grounding import DEFAULT_SYNONYMS, Frame, ground
from scenechat.grounding.live_source import LiveFrameSource
from scenechat.grounding.newest import NewestFrame
from scenechat.memory import IN_MEMORY, SceneMemory

RATE_HZ = 30.0
TURN_EVERY_S = 0.1
GOAL_GROUND_MS = 5.0
GOAL_REPLY_P95_MS = 50.0
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(random.Random(os.getpid()).randint(20, 200)))


def _detections(count: int, *, seed: int) -> Any:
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


class _Publisher:
    """A node of its own context, spun on a thread."""

    def __init__(self) -> None:
        import rclpy  # noqa: PLC0415
        from rclpy.executors import SingleThreadedExecutor  # noqa: PLC0415

        self.rclpy = rclpy
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node("bench_robot", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # noqa: BLE001 - shut down under the executor
                return

    def close(self) -> None:
        self.node.destroy_node()
        self.rclpy.shutdown(context=self.context)
        self.thread.join(2.0)


class _TimedSlot(NewestFrame):
    def __init__(self) -> None:
        super().__init__()
        self.arrived_ns: dict[int, int] = {}

    def put(self, frame: Frame) -> None:
        self.arrived_ns[int(frame.source.rsplit(" ", 1)[1])] = time.time_ns()
        super().put(frame)


def run_detections(*, seconds: float, count: int = 100) -> dict[str, Any]:
    from rclpy.qos import qos_profile_sensor_data  # noqa: PLC0415
    from vision_msgs.msg import Detection3DArray  # noqa: PLC0415

    from scenechat.rclpy_node import RclpyNode  # noqa: PLC0415

    robot = _Publisher()
    scenechat = RclpyNode(name="scenechat_bench")
    # the subscription RclpyNode.detections makes, with the callback timed
    source = LiveFrameSource(
        "/detections", endpoint="rclpy", synonyms=DEFAULT_SYNONYMS, report=lambda _: None
    )
    slot = _TimedSlot()
    source.slot = slot
    handled_ms: list[float] = []
    take = source.take_message

    def timed(message: Any) -> None:
        started = time.perf_counter()
        take(message)
        handled_ms.append((time.perf_counter() - started) * 1000.0)

    scenechat.node.create_subscription(
        Detection3DArray, "/detections", timed, qos_profile_sensor_data
    )
    publisher = robot.node.create_publisher(
        Detection3DArray, "/detections", qos_profile_sensor_data
    )
    while publisher.get_subscription_count() < 1:
        time.sleep(0.01)
    time.sleep(0.5)  # discovery settles both ways
    payloads = [_detections(count, seed=k) for k in range(8)]
    published_ns: list[int] = []
    stop = threading.Event()

    def detector() -> None:
        next_at = time.monotonic()
        while not stop.is_set():
            published_ns.append(time.time_ns())
            publisher.publish(payloads[len(published_ns) % len(payloads)])
            next_at += 1.0 / RATE_HZ
            stop.wait(max(0.0, next_at - time.monotonic()))

    manager = DialogueManager(SceneMemory.open(IN_MEMORY), feed=source.latest)
    thread = threading.Thread(target=detector, daemon=True)
    thread.start()
    frames: list[Frame] = []
    ended = time.monotonic() + seconds
    while time.monotonic() < ended:
        time.sleep(TURN_EVERY_S)
        manager.handle("what do you see?")
        frames.append(manager.world.frame)
    stop.set()
    thread.join(1.0)
    time.sleep(0.3)
    ground_ms = []
    for frame in frames[:20]:
        started = time.perf_counter()
        ground(frame)
        ground_ms.append((time.perf_counter() - started) * 1000.0)
    delays = [
        (slot.arrived_ns[n] - published_ns[n - 1]) / 1e6
        for n in sorted(slot.arrived_ns)
        if n - 1 < len(published_ns)
    ]
    scenechat.close()
    robot.close()
    per_message = statistics.median(handled_ms) + statistics.median(ground_ms)
    return {
        "detections": count,
        "rate_hz": RATE_HZ,
        "published": len(published_ns),
        "handled": slot.delivered,
        "map_validate_ms": {
            "median": statistics.median(handled_ms),
            "p95": percentile(handled_ms, 0.95),
        },
        "ground_ms_median": statistics.median(ground_ms),
        "decoded_and_grounded_ms": per_message,
        "publish_to_slot_ms": {
            "median": statistics.median(delays),
            "p95": percentile(delays, 0.95),
            "max": max(delays),
        },
        "no_backlog": slot.delivered == len(published_ns)
        and percentile(delays, 0.95) < 1000.0 / RATE_HZ,
        "goal_met": per_message <= GOAL_GROUND_MS,
    }


def run_replies(*, utterances: int, scenes: int) -> dict[str, Any]:
    from std_msgs.msg import String  # noqa: PLC0415

    robot = _Publisher()
    folder = Path(tempfile.mkdtemp(prefix="scenechat-bench-"))
    memory_path = folder / "memory.db"
    memory = SceneMemory.open(str(memory_path))
    memory.learn_many(
        (f"s{i}", s) for i, s in enumerate(workload.scenes(scenes, kind="typical", seed=5))
    )
    memory.close()
    from rclpy.qos import qos_profile_sensor_data  # noqa: PLC0415
    from vision_msgs.msg import Detection3DArray  # noqa: PLC0415

    table = robot.node.create_publisher(Detection3DArray, "/detections", qos_profile_sensor_data)
    table_message = _detections(6, seed=1)
    timer = robot.node.create_timer(1.0 / RATE_HZ, lambda: table.publish(table_message))
    got: list[int] = []
    robot.node.create_subscription(
        String, "/scenechat/reply", lambda _: got.append(time.time_ns()), 10
    )
    say = robot.node.create_publisher(String, "/scenechat/utterance", 10)
    serve = subprocess.Popen(
        [str(Path(sys.executable).with_name("scenechat")), "serve", "--middleware", "rclpy",
         "--memory", str(memory_path), "--no-record", "--percepts", "ros2:/detections"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    assert serve.stderr is not None
    serve.stderr.readline()
    while say.get_subscription_count() < 1 or robot.node.count_publishers("/scenechat/reply") < 1:
        time.sleep(0.02)
    time.sleep(1.0)
    delays_ms: list[float] = []
    for k in range(utterances + 5):
        before = len(got)
        sent = time.time_ns()
        say.publish(String(data="what scene is this?"))
        deadline = time.monotonic() + 10.0
        while len(got) == before and time.monotonic() < deadline:
            time.sleep(0.0005)
        if len(got) > before and k >= 5:  # the first few warm the reader up
            delays_ms.append((got[before] - sent) / 1e6)
    serve.send_signal(signal.SIGTERM)
    serve.communicate(timeout=30)
    timer.cancel()
    robot.close()
    p95 = percentile(delays_ms, 0.95)
    return {
        "scenes": scenes,
        "utterances": len(delays_ms),
        "utterance_to_reply_ms": {
            "median": statistics.median(delays_ms),
            "p95": p95,
            "max": max(delays_ms),
        },
        "goal_met": p95 <= GOAL_REPLY_P95_MS,
    }


def run(*, quick: bool = False) -> dict[str, Any]:
    detections = run_detections(seconds=3.0 if quick else 10.0)
    replies = run_replies(utterances=50 if quick else 200, scenes=1000)
    d, r = detections, replies["utterance_to_reply_ms"]
    print(
        f"\nThrough rclpy over Fast DDS on loopback, {d['detections']} detections at"
        f" {RATE_HZ:g} Hz for the detections run:\n"
        f"  map+validate in the callback: median {d['map_validate_ms']['median']:.2f} ms,"
        f" p95 {d['map_validate_ms']['p95']:.2f}; ground: median {d['ground_ms_median']:.2f} ms;"
        f" decoded and grounded: {d['decoded_and_grounded_ms']:.2f} ms"
        f" (goal <= {GOAL_GROUND_MS:g})\n"
        f"  publish -> frame ready: median {d['publish_to_slot_ms']['median']:.2f} ms,"
        f" p95 {d['publish_to_slot_ms']['p95']:.2f}, max {d['publish_to_slot_ms']['max']:.2f}\n"
        f"  {d['published']} published, {d['handled']} handled; no backlog: {d['no_backlog']}\n"
        f"Utterance -> reply through serve --middleware rclpy, {replies['scenes']} learned scenes,"
        f" {replies['utterances']} utterances: median {r['median']:.2f} ms, p95 {r['p95']:.2f},"
        f" max {r['max']:.2f} (goal p95 <= {GOAL_REPLY_P95_MS:g})"
    )
    return {"detections": detections, "replies": replies}
