"""What the recording costs a turn: milliseconds (logging and flushing) and bytes on disk.

A session on a table of N objects (positions only, so most pairs have a directional relation)
asks "what is this?" turn after turn, once with the same percepts (the world is drawn only when
it changes) and once with a new frame every turn (what a perception stream does). The
recorder's share of each turn is timed around its call, including the flush; the file's growth
is divided by the number of turns. Arrows are drawn for relations above 0.1 (the default), each
once and at most turn_logging.MAX_ARROWS of them.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from bench.m1 import geometry_frame
from bench.timing import print_table
from scenechat.dialogue import DialogueManager, TurnEvent
from scenechat.memory import IN_MEMORY, SceneMemory
from scenechat.viz import turn_logging
from scenechat.viz.recorder import open_recorder

TURNS = 40


def run(object_counts: list[int]) -> list[dict[str, Any]]:
    results = [_measure(n) for n in object_counts]
    print_table(
        f"Recording cost per turn ({TURNS} recognition turns; median ms, mean bytes)",
        ["objects", "arrows drawn", "same percepts: ms", "bytes", "new percepts: ms", "bytes"],
        [
            [
                r["objects"],
                r["arrows"],
                r["same_percepts"]["ms_per_turn"],
                r["same_percepts"]["bytes_per_turn"],
                r["new_percepts"]["ms_per_turn"],
                r["new_percepts"]["bytes_per_turn"],
            ]
            for r in results
        ],
    )
    return results


def _measure(objects: int) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "session.rrd"
        recorder = open_recorder(path)
        manager = DialogueManager(
            SceneMemory.open(IN_MEMORY), frame=geometry_frame(objects, seed=objects)
        )
        timings: list[float] = []
        strongest = manager.world.statements(limit=turn_logging.MAX_ARROWS)
        arrows = sum(1 for r in strongest if r.degree > 0.1)

        def timed(event: TurnEvent) -> None:
            started = time.perf_counter()
            recorder(event)
            timings.append((time.perf_counter() - started) * 1000)

        manager.observe(timed)
        manager.handle("this is a busy table")
        manager.handle("what is this?")  # rerun is imported and the file opened by now
        timings.clear()
        same = _turns(manager, path, timings, new_percepts=False)
        new = _turns(manager, path, timings, new_percepts=True)
        recorder.close()
    return {"objects": objects, "arrows": arrows, "same_percepts": same, "new_percepts": new}


def _turns(
    manager: DialogueManager, path: Path, timings: list[float], *, new_percepts: bool
) -> dict[str, float]:
    """Median ms and mean bytes per turn over TURNS recognition turns."""
    timings.clear()
    frame = manager.world.frame
    before = path.stat().st_size
    for _ in range(TURNS):
        if new_percepts:
            manager.set_frame(frame)  # a perception pipeline sends a frame every turn
        manager.handle("what is this?")
    return {
        "ms_per_turn": statistics.median(timings),
        "bytes_per_turn": (path.stat().st_size - before) / TURNS,
    }
