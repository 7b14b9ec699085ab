"""ROS 2 through rclpy over Fast DDS on loopback (ROS 2 Jazzy's wheels): the issue's two goals.

1. Detections: a detector process (bench/rclpy_detector.py) publishes 100 detections (sensor
   QoS) at 30 Hz, through Fast DDS on loopback, to a subscription as RclpyNode.detections makes
   it, while a DialogueManager takes a turn every 100 ms.
   Measured: the callback's decoding, mapping and validation per message, grounding a frame,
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
import struct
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
from scenechat.memory import IN_MEMORY, SceneMemory

RATE_HZ = 30.0
TURN_EVERY_S = 0.1
GOAL_GROUND_MS = 5.0
GOAL_REPLY_P95_MS = 50.0


def _start_detector(count: int, *, seconds: float) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "bench.rclpy_detector", "--count", str(count),
         "--seconds", str(seconds), "--rate-hz", str(RATE_HZ)],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip


def _stamp_ns(raw: bytes) -> int:
    """The header stamp of a little-endian CDR Detection3DArray (sec int32, nanosec uint32)."""
    sec, nanosec = struct.unpack_from("<iI", raw, 4)
    return int(sec) * 1_000_000_000 + int(nanosec)


class _Node:
    """An rclpy node of its own context, spun on a thread."""

    def __init__(self, name: str) -> None:
        import rclpy  # noqa: PLC0415
        from rclpy.executors import SingleThreadedExecutor  # noqa: PLC0415

        self.rclpy = rclpy
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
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


def run_detections(*, seconds: float, count: int = 100) -> dict[str, Any]:
    """scenechat's subscription as RclpyNode.detections makes it (CDR decoded by rosbags), with
    the callback timed; the detector is a process of its own, as on a robot."""
    from rclpy.qos import qos_profile_sensor_data  # noqa: PLC0415
    from vision_msgs.msg import Detection3DArray  # noqa: PLC0415

    scenechat = _Node("scenechat_bench")
    source = LiveFrameSource(
        "/detections", endpoint="rclpy", synonyms=DEFAULT_SYNONYMS, report=lambda _: None
    )
    handled_ms: list[float] = []
    handled_cpu_ms: list[float] = []
    delays_ms: list[float] = []

    def timed(raw: bytes) -> None:
        started, cpu = time.perf_counter(), time.thread_time()
        source.take_cdr(raw)
        handled_ms.append((time.perf_counter() - started) * 1000.0)
        handled_cpu_ms.append((time.thread_time() - cpu) * 1000.0)
        delays_ms.append((time.time_ns() - _stamp_ns(raw)) / 1e6)

    scenechat.node.create_subscription(
        Detection3DArray, "/detections", timed, qos_profile_sensor_data, raw=True
    )
    detector = _start_detector(count, seconds=seconds + 1.0)
    assert detector.stdout is not None
    detector.stdout.readline()  # matched
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), feed=source.latest)
    frames: list[Frame] = []
    ended = time.monotonic() + seconds
    while time.monotonic() < ended:
        time.sleep(TURN_EVERY_S)
        manager.handle("what do you see?")
        frames.append(manager.world.frame)
    out, _ = detector.communicate(timeout=30)
    published = int(out.split()[-1])
    time.sleep(0.3)
    scenechat.close()
    ground_ms, ground_cpu_ms = [], []
    for frame in frames[-20:]:
        started, cpu = time.perf_counter(), time.thread_time()
        ground(frame)
        ground_ms.append((time.perf_counter() - started) * 1000.0)
        ground_cpu_ms.append((time.thread_time() - cpu) * 1000.0)
    per_message = statistics.median(handled_ms) + statistics.median(ground_ms)
    third = max(1, len(delays_ms) // 3)
    return {
        "detections": count,
        "rate_hz": RATE_HZ,
        "published": published,
        "handled": len(handled_ms),
        "decode_map_validate_ms": {
            "median": statistics.median(handled_ms),
            "p95": percentile(handled_ms, 0.95),
        },
        "ground_ms_median": statistics.median(ground_ms),
        "decoded_and_grounded_ms": per_message,
        # the same work in CPU time of its thread: what it costs, without the waits for a CPU
        # that a loaded machine adds to the wall-clock figures
        "decoded_and_grounded_cpu_ms": statistics.median(handled_cpu_ms)
        + statistics.median(ground_cpu_ms),
        "load_average_1min": os.getloadavg()[0],
        "publish_to_slot_ms": {
            "median": statistics.median(delays_ms),
            "p95": percentile(delays_ms, 0.95),
            "max": max(delays_ms),
        },
        # every message handled, and the delay does not grow with time
        "no_backlog": len(handled_ms) >= published - 1
        and statistics.median(delays_ms[-third:])
        <= statistics.median(delays_ms[:third]) + 1000.0 / RATE_HZ,
        "goal_met": per_message <= GOAL_GROUND_MS,
    }


def run_replies(*, utterances: int, scenes: int) -> dict[str, Any]:
    from std_msgs.msg import String  # noqa: PLC0415

    robot = _Node("bench_planner")
    folder = Path(tempfile.mkdtemp(prefix="scenechat-bench-"))
    memory_path = folder / "memory.db"
    memory = SceneMemory.open(str(memory_path))
    memory.learn_many(
        (f"s{i}", s) for i, s in enumerate(workload.scenes(scenes, kind="typical", seed=5))
    )
    memory.close()
    detector = _start_detector(6, seconds=3600.0)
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
    detector.terminate()
    detector.communicate(timeout=30)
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
        "load_average_1min": os.getloadavg()[0],
    }


def run(*, quick: bool = False) -> dict[str, Any]:
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # for this and every child
    os.environ.setdefault("ROS_DOMAIN_ID", str(random.Random(os.getpid()).randint(20, 200)))
    detections = run_detections(seconds=3.0 if quick else 10.0)
    replies = run_replies(utterances=50 if quick else 200, scenes=1000)
    d, r = detections, replies["utterance_to_reply_ms"]
    print(
        f"\nThrough rclpy over Fast DDS on loopback, {d['detections']} detections at"
        f" {RATE_HZ:g} Hz for the detections run:\n"
        f"  decode+map+validate in the callback: median"
        f" {d['decode_map_validate_ms']['median']:.2f} ms,"
        f" p95 {d['decode_map_validate_ms']['p95']:.2f};"
        f" ground: median {d['ground_ms_median']:.2f} ms;"
        f" decoded and grounded: {d['decoded_and_grounded_ms']:.2f} ms"
        f" ({d['decoded_and_grounded_cpu_ms']:.2f} ms of CPU; goal <= {GOAL_GROUND_MS:g});"
        f" load average {d['load_average_1min']:.1f} on {os.cpu_count()} CPUs\n"
        f"  publish -> frame ready: median {d['publish_to_slot_ms']['median']:.2f} ms,"
        f" p95 {d['publish_to_slot_ms']['p95']:.2f}, max {d['publish_to_slot_ms']['max']:.2f}\n"
        f"  {d['published']} published, {d['handled']} handled; no backlog: {d['no_backlog']}\n"
        f"Utterance -> reply through serve --middleware rclpy, {replies['scenes']} learned scenes,"
        f" {replies['utterances']} utterances: median {r['median']:.2f} ms, p95 {r['p95']:.2f},"
        f" max {r['max']:.2f} (goal p95 <= {GOAL_REPLY_P95_MS:g})"
    )
    return {"detections": detections, "replies": replies}
