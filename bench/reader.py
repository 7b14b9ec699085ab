"""The reader's speed as a person meets it: one utterance against many learned names, a teach
when the robot already knows thousands of scenes, and the first answer after starting.

- reading: every line of the development sets read against 10,000 learned names, the best of
  three passes (each with a new reader over the one built model, so its name index starts
  empty as a new chat's does), p50 and p95;
- teaching: "this is scene N" through the dialogue manager with 1,000 / 3,000 / 10,000 scenes
  in memory: the turn's own time, which includes the name index following the memory (it
  grows by the one name, never rebuilt from all of them);
- first answer: a new process that reads one utterance from a pipe, with the user's cache
  empty (a fresh machine: the package's shipped files are all it has) and again after that
  (a warm cache).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from bench import workload
from bench.timing import percentile, print_table
from scenechat.dialogue import DialogueManager
from scenechat.language import Reader, default_reader
from scenechat.language.evaluation import TABLE_THINGS, corpus, learned_names
from scenechat.memory import IN_MEMORY, SceneMemory

TARGETS = {"read_p95_ms": 1.0, "teach_ms": 20.0, "first_answer_fresh_s": 1.5,
           "first_answer_warm_s": 0.8}  # fmt: skip
READ_CORPORA = ("dev", "dev2", "test2", "dev5")
PASSES = 3


def reading(*, names: int = 10_000) -> dict[str, float]:
    """p50/p95 of reading one utterance against `names` learned names."""
    model = default_reader().model
    model.build()
    learned = learned_names("dev", count=names)
    lines = [line["text"] for name in READ_CORPORA for line in corpus(name)]
    best = [float("inf")] * len(lines)
    for _ in range(PASSES):
        reader = Reader(model, settings=default_reader().settings)
        reader.read("where is the cup", names=learned, things=TABLE_THINGS)
        for k, text in enumerate(lines):
            started = time.perf_counter()
            reader.read(text, names=learned, things=TABLE_THINGS)
            best[k] = min(best[k], (time.perf_counter() - started) * 1000.0)
    return {"names": names, "lines": len(lines), "read_p50_ms": percentile(best, 0.5),
            "read_p95_ms": percentile(best, 0.95)}  # fmt: skip


def teaching(scenes: int) -> dict[str, float]:
    """The median turn of "this is scene N" with `scenes` scenes already learned."""
    memory = SceneMemory.open(IN_MEMORY)
    known = workload.scenes(scenes, kind="typical", seed=1)
    memory.learn_many((f"scene {i} of oak", s) for i, s in enumerate(known))
    manager = DialogueManager(memory)
    manager.handle("what is this?")  # the reader built and the names indexed, as in a chat
    times = []
    for k in range(12):
        manager.handle("show scene 2" if k % 2 else "show scene 3")
        turn = manager.handle(f"this is new scene {k}")
        times.append(turn.ms)
    memory.close()
    return {"scenes": scenes, "teach_ms": statistics.median(times[2:]), "teach_max_ms": max(times)}


def first_answer_s(*, cache: Path) -> float:
    """Seconds from starting `scenechat run` on a one-line script to its answer."""
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder) / "one.txt"
        script.write_text("what is this?\n", encoding="utf-8")
        env = {**os.environ, "SCENECHAT_CACHE_DIR": str(cache)}
        started = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "scenechat.cli", "run", str(script), "--memory", ":memory:",
             "--no-record"],
            check=True, capture_output=True, env=env, timeout=120,
        )  # fmt: skip
        return time.perf_counter() - started


def run(*, quick: bool = False) -> dict[str, Any]:
    report: dict[str, Any] = {"reading": reading(names=1_000 if quick else 10_000)}
    report["teaching"] = [teaching(n) for n in ((1_000,) if quick else (1_000, 3_000, 10_000))]
    with tempfile.TemporaryDirectory() as cache:
        fresh = [first_answer_s(cache=Path(cache) / f"fresh{k}") for k in range(3)]
        first = first_answer_s(cache=Path(cache) / "warm")
        warm = [first_answer_s(cache=Path(cache) / "warm") for _ in range(3)]
    report["first_answer_fresh_s"] = min(fresh)
    report["first_answer_warm_s"] = min(warm)
    report["first_answer_first_run_s"] = first
    report["targets"] = TARGETS
    read = report["reading"]
    print_table(
        "The reader: reading, teaching at scale, first answer",
        ["measure", "figure", "target"],
        [
            [f"read p50 ms ({read['names']} names)", read["read_p50_ms"], ""],
            [f"read p95 ms ({read['names']} names)", read["read_p95_ms"], TARGETS["read_p95_ms"]],
            *[[f"teach ms at {t['scenes']} scenes", t["teach_ms"], TARGETS["teach_ms"]]
              for t in report["teaching"]],
            ["first answer s, empty cache", report["first_answer_fresh_s"],
             TARGETS["first_answer_fresh_s"]],
            ["first answer s, warm cache", report["first_answer_warm_s"],
             TARGETS["first_answer_warm_s"]],
        ],
    )  # fmt: skip
    return report
