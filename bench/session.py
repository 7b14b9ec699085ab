"""How cost grows with the number of turns: one long session, recorded, on a file memory.

A person teaches, asks, edits the demo table and undoes, turn after turn, with the recording on
and the memory on disk, as a long teaching session would. Reported per window of turns: the
median and slowest turn (as each turn reports its `ms`, plus the recorder's share, timed around
it), the scenes learned so far, the process's resident memory and the recording's size. A
session that leaks or slows down shows it here as rising columns.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from bench.timing import print_table
from scenechat.dialogue import DialogueManager, TurnEvent
from scenechat.memory import SceneMemory
from scenechat.viz.recorder import open_recorder

ROUND = (
    "show scene {k}",
    "what is this?",
    "this is scene {n}",
    "what do you see?",
    "where is the book?",
    "put a cup near B",
    "what is near the books?",
    "why?",
    "how alike are scene {n} and scene 0?",
    "remove the cup",
    "undo",
    "this is scene {n}",
)
"""One round of a session: twelve turns, one or two scenes learned."""


def run(*, turns: int = 2400, window: int = 400, degree_plots: int = 100) -> list[dict[str, Any]]:
    with tempfile.TemporaryDirectory() as folder:
        results = _session(Path(folder), turns=turns, window=window, degree_plots=degree_plots)
    print_table(
        f"A long recorded session on a file memory, by window of {window} turns (ms;"
        f" --degree-plots {degree_plots})",
        ["turns", "median", "slowest", "recorder median", "scenes", "RSS MB", "rrd MB"],
        [
            [
                r["turns"],
                r["median_ms"],
                r["slowest_ms"],
                r["recorder_median_ms"],
                r["scenes"],
                r["rss_mb"],
                r["recording_mb"],
            ]
            for r in results
        ],
    )
    return results


def _session(folder: Path, *, turns: int, window: int, degree_plots: int) -> list[dict[str, Any]]:
    memory = SceneMemory.open(folder / "memory.sqlite")
    manager = DialogueManager(memory)
    recording = folder / "session.rrd"
    recorder = open_recorder(recording, degree_plots=degree_plots)
    recorder_ms: list[float] = []

    def timed(event: TurnEvent) -> None:
        started = time.perf_counter()
        recorder(event)
        recorder_ms.append((time.perf_counter() - started) * 1000)

    manager.observe(timed)
    turn_ms: list[float] = []
    results: list[dict[str, Any]] = []
    for number in range(turns):
        utterance = ROUND[number % len(ROUND)].format(k=number % 3 + 1, n=number // len(ROUND))
        turn_ms.append(manager.handle(utterance).ms + recorder_ms[-1])
        if (number + 1) % window == 0:
            results.append(
                {
                    "turns": number + 1,
                    "median_ms": statistics.median(turn_ms[-window:]),
                    "slowest_ms": max(turn_ms[-window:]),
                    "recorder_median_ms": statistics.median(recorder_ms[-window:]),
                    "scenes": len(memory),
                    "rss_mb": _rss_mb(),
                    "recording_mb": recording.stat().st_size / 1e6,
                }
            )
    recorder.close()
    memory.close()
    return results


def _rss_mb() -> float:
    """This process's resident memory now (Linux), or 0 where /proc is not there."""
    try:
        status = Path("/proc/self/status").read_text()
    except OSError:
        return 0.0
    return int(status.split("VmRSS:")[1].split()[0]) / 1024
