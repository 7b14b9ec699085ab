"""ROS 2 percepts: decoding, mapping and grounding Detection3DArray messages, and the delay
from a detector's publish to the frame the next turn uses.

1. One Detection3DArray of 20, 100 and 300 detections (Type0..Type9 class ids, positions
   over a 2 m table, base_link axes): CDR decode (rosbags), mapping and validation into a frame,
   grounding, and a recognition turn against 1,000 learned scenes (bench/workload.py).
   Goal: 100 detections decoded and grounded in <= 5 ms.
2. End to end on loopback: a router-mode Zenoh session publishes 100 detections at 30 Hz
   (rmw_zenoh's key) while a DialogueManager takes a turn every 100 ms, as a person talking.
   Measured: publish -> frame in the newest-frame slot (Zenoh delivery, decode, map,
   validate), the age of the frame each turn uses, frames dropped (replaced before a turn
   took them), and whether every published message was handled (no backlog).
"""

from __future__ import annotations

import json
import statistics
import threading
import time
from typing import Any

import numpy as np

from bench import workload
from bench.timing import median_ms, percentile, print_table
from scenechat.dialogue import DialogueManager
from scenechat.grounding import DEFAULT_SYNONYMS, Frame, ground
from scenechat.grounding import ros_messages as rm
from scenechat.grounding.detections import frame_from_detections
from scenechat.grounding.newest import NewestFrame
from scenechat.grounding.zenoh_source import ZenohFrameSource, rmw_zenoh_key
from scenechat.memory import IN_MEMORY, SceneMemory

GOAL_MS = 5.0
RATE_HZ = 30.0
TURN_EVERY_S = 0.1


def detections(count: int, *, seed: int) -> bytes:
    rng = np.random.default_rng(seed)
    detected = [
        rm.Detected(
            id=f"o{i}",
            hypotheses=((f"type{int(rng.integers(0, 10))}", float(rng.uniform(0.3, 1.0))),),
            centre_m=(float(rng.uniform(0.2, 2.2)), float(rng.uniform(-1, 1)), 0.05),
            size_m=(0.1, 0.1, 0.1),
        )
        for i in range(count)
    ]
    return rm.encode(rm.detections_message(detected, stamp_ns=time.time_ns()), rm.DETECTIONS_TYPE)


def run_decoding(sizes: list[int], *, scenes: int) -> list[dict[str, Any]]:
    memory = SceneMemory.open(IN_MEMORY)
    memory.learn_many(
        (f"s{i}", s) for i, s in enumerate(workload.scenes(scenes, kind="typical", seed=5))
    )
    manager = DialogueManager(memory)
    rows = []
    for count in sizes:
        raw = detections(count, seed=count)

        def decode(raw: bytes = raw) -> Any:
            return rm.decode(raw, rm.DETECTIONS_TYPE, source="bench")

        def mapped(raw: bytes = raw) -> Frame:
            message = decode(raw)
            return frame_from_detections(message, source="bench", synonyms=DEFAULT_SYNONYMS).frame

        decode()  # rosbags generates its decoder on first use
        decode_ms = median_ms(decode, repeats=50)
        message = decode()

        def map_only(message: Any = message) -> Frame:
            return frame_from_detections(message, source="bench", synonyms=DEFAULT_SYNONYMS).frame

        map_ms = median_ms(map_only, repeats=50)
        frame = map_only()

        def grounded(frame: Frame = frame) -> object:
            return ground(frame)

        ground_ms = median_ms(grounded, repeats=20)
        turns = []
        for _ in range(5):  # a new frame each time: the manager caches a frame's recognition
            manager.set_frame(mapped())
            turns.append(manager.handle("what scene is this?"))
        recognise_ms = statistics.median(t.ms for t in turns)
        rows.append(
            {
                "detections": count,
                "cdr_bytes": len(raw),
                "decode_ms": decode_ms,
                "map_validate_ms": map_ms,
                "ground_ms": ground_ms,
                "decode_map_ground_ms": decode_ms + map_ms + ground_ms,
                "recognise_turn_ms": recognise_ms,
                "scenes": len(memory),
            }
        )
    memory.close()
    print_table(
        f"One Detection3DArray against {scenes} learned scenes (median ms; goal: 100 detections"
        f" decoded and grounded in <= {GOAL_MS:g} ms)",
        ["detections", "CDR bytes", "decode", "map+validate", "ground", "sum", "recognise turn"],
        [
            [r["detections"], r["cdr_bytes"], r["decode_ms"], r["map_validate_ms"],
             r["ground_ms"], r["decode_map_ground_ms"], r["recognise_turn_ms"]]
            for r in rows
        ],
    )  # fmt: skip
    return rows


class _TimedSlot(NewestFrame):
    """Records when each message's frame reached the slot (message numbers are in `source`)."""

    def __init__(self) -> None:
        super().__init__()
        self.arrived_ns: dict[int, int] = {}

    def put(self, frame: Frame) -> None:
        self.arrived_ns[int(frame.source.rsplit(" ", 1)[1])] = time.time_ns()
        super().put(frame)


def run_end_to_end(*, seconds: float, count: int = 100) -> dict[str, Any]:
    import zenoh  # noqa: PLC0415

    port = _free_port()
    config = {
        "mode": "router",
        "listen": {"endpoints": [f"tcp/127.0.0.1:{port}"]},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
    }
    router: Any = zenoh.open(zenoh.Config.from_json5(json.dumps(config)))
    source = ZenohFrameSource(
        "/detections",
        endpoint=f"tcp/127.0.0.1:{port}",
        synonyms=DEFAULT_SYNONYMS,
        report=lambda _: None,
    )
    slot = _TimedSlot()
    source.slot = slot
    publisher: Any = router.declare_publisher(
        rmw_zenoh_key("/detections", domain_id=0, typename=rm.DETECTIONS_TYPE)
    )
    while not publisher.matching_status.matching:
        time.sleep(0.01)
    published_ns: list[int] = []
    payloads = [detections(count, seed=k) for k in range(8)]
    stop = threading.Event()

    def detector() -> None:
        next_at = time.monotonic()
        while not stop.is_set():
            published_ns.append(time.time_ns())
            publisher.put(payloads[len(published_ns) % len(payloads)])
            next_at += 1.0 / RATE_HZ
            stop.wait(max(0.0, next_at - time.monotonic()))

    manager = DialogueManager(SceneMemory.open(IN_MEMORY), feed=source.latest)
    thread = threading.Thread(target=detector, daemon=True)
    thread.start()
    ages_ms: list[float] = []
    turn_ms: list[float] = []
    ended = time.monotonic() + seconds
    while time.monotonic() < ended:
        time.sleep(TURN_EVERY_S)
        turn = manager.handle("what do you see?")
        turn_ms.append(turn.ms)
        number = int(manager.world.frame.source.rsplit(" ", 1)[1])
        ages_ms.append((time.time_ns() - published_ns[number - 1]) / 1e6)
    stop.set()
    thread.join(1.0)
    time.sleep(0.2)
    delays = [
        (slot.arrived_ns[n] - published_ns[n - 1]) / 1e6
        for n in sorted(slot.arrived_ns)
        if n - 1 < len(published_ns)
    ]
    source.close()
    router.close()
    result: dict[str, Any] = {
        "detections": count,
        "rate_hz": RATE_HZ,
        "published": len(published_ns),
        "handled": slot.delivered,
        "dropped": slot.dropped,
        "turns": len(turn_ms),
        "publish_to_slot_ms": {
            "median": statistics.median(delays),
            "p95": percentile(delays, 0.95),
            "max": max(delays),
        },
        "frame_age_at_turn_ms": {
            "median": statistics.median(ages_ms),
            "p95": percentile(ages_ms, 0.95),
            "max": max(ages_ms),
        },
        "turn_ms_median": statistics.median(turn_ms),
        # no backlog: every message handled, and the delay does not grow with time
        "no_backlog": slot.delivered == len(published_ns)
        and percentile(delays, 0.95) < 1000.0 / RATE_HZ
        and statistics.median(delays[-(len(delays) // 3) :])
        <= statistics.median(delays[: len(delays) // 3]) + 1000.0 / RATE_HZ,
    }
    print(
        f"\nEnd to end, {count} detections at {RATE_HZ:g} Hz over loopback Zenoh, a turn every"
        f" {TURN_EVERY_S * 1000:.0f} ms for {seconds:g} s:\n"
        f"  publish -> frame ready: median {result['publish_to_slot_ms']['median']:.2f} ms,"
        f" p95 {result['publish_to_slot_ms']['p95']:.2f}, max {max(delays):.2f}\n"
        f"  age of the frame a turn uses: median {result['frame_age_at_turn_ms']['median']:.1f}"
        f" ms, p95 {result['frame_age_at_turn_ms']['p95']:.1f}, max {max(ages_ms):.1f}\n"
        f"  {result['published']} published, {result['handled']} handled, {result['dropped']}"
        f" dropped (replaced before a turn took them); {result['turns']} turns;"
        f" no backlog: {result['no_backlog']}"
    )
    return result


def _free_port() -> int:
    import socket  # noqa: PLC0415

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def run_smoke() -> dict[str, Any]:
    """The tiniest sizes: that decoding and the end-to-end path run at all."""
    return {
        "decoding": run_decoding([5], scenes=10),
        "end_to_end": run_end_to_end(seconds=0.5, count=5),
    }


def run(*, quick: bool = False) -> dict[str, Any]:
    sizes = [20, 100] if quick else [20, 100, 300]
    return {
        "decoding": run_decoding(sizes, scenes=100 if quick else 1000),
        "end_to_end": run_end_to_end(seconds=2.0 if quick else 10.0),
    }
