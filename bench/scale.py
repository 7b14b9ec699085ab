"""Recognition, learning, the hierarchy update and opening a memory, against its size.

Each figure is the median over many runs; "numpy pass" is one plain vectorised pass over the
same class data (every shoulder evaluated once, min per class, no pruning): the cost of merely
touching the data, which the pruned code can approach (ratio near 1) or beat (ratio below 1).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from bench import workload
from bench.timing import median_ms, percentile, print_table, samples_ms
from scenechat.memory import SceneMemory
from scenechat.reasoner import (
    ClassTable,
    SceneIndividual,
    learn_class,
    pairs_with,
    ranked,
    recognition_degrees,
)

TARGETS_MS = {
    ("typical", "recognise"): 2.0,
    ("typical", "learn"): 20.0,
    ("worst", "recognise"): 10.0,
    ("worst", "learn"): 100.0,
}
OPEN_TARGET_S = 1.0
RSS_TARGET_MB = 200.0


def _recognise(table: ClassTable, scene: SceneIndividual) -> Any:
    return ranked(table, recognition_degrees(table, scene))


def numpy_pass(table: ClassTable, individual: SceneIndividual) -> Any:
    """One unpruned pass: every class's shoulders at the scene's counts, min per class."""
    x = np.array([individual.get(f, 0.0) for f in table.features])
    lower, upper = table.lower(), table.upper()
    width = np.where(upper > lower, upper - lower, 1.0)
    return np.where(table.mask(), np.clip((x - lower) / width, 0.0, 1.0), 1.0).min(axis=1)


def run(sizes: list[int], *, kinds: tuple[str, ...] = ("typical", "worst")) -> list[dict[str, Any]]:
    results = []
    for kind in kinds:
        for size in sizes:
            results.append(_measure(size, kind))
    _print(results)
    return results


def _measure(size: int, kind: str) -> dict[str, Any]:
    known = workload.scenes(size, kind=kind, seed=1)
    queries = workload.scenes(200, kind=kind, seed=2)
    extra = workload.scenes(21, kind=kind, seed=3)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "memory.sqlite"
        memory = SceneMemory.open(path)
        imported = samples_ms(
            [lambda: memory.learn_many((f"s{i}", s) for i, s in enumerate(known))]
        )[0]
        table = memory.table
        recognise = [median_ms(partial(_recognise, table, q), repeats=3) for q in queries]
        baseline = [median_ms(partial(numpy_pass, table, q), repeats=3) for q in queries]
        learn = samples_ms([partial(memory.learn, f"new{i}", e) for i, e in enumerate(extra)])
        update = _hierarchy_update_ms(memory.table, extra[0])
        pairs = len(memory.hierarchy)
        memory.close()
        opened = _open_in_fresh_process(path)
    recognise_ms, baseline_ms = float(np.median(recognise)), float(np.median(baseline))
    learn_ms = float(np.median(learn[1:]))  # the first also warms caches up
    return {
        "kind": kind,
        "scenes": size,
        "hierarchy_pairs": pairs,
        "import_ms": imported,
        "recognise_ms": recognise_ms,
        "recognise_p95_ms": percentile(recognise, 0.95),
        "numpy_pass_ms": baseline_ms,
        "recognise_ratio": recognise_ms / baseline_ms,
        "learn_ms": learn_ms,
        "learn_ratio": learn_ms / baseline_ms,
        "hierarchy_update_ms": update,
        "hierarchy_update_ratio": update / baseline_ms,
        "open_s": opened["open_s"],
        "hierarchy_load_s": opened["hierarchy_load_s"],
        "rss_mb": opened["rss_mb"],
        "targets_met": _targets_met(kind, size, recognise_ms, learn_ms, opened),
    }


def _hierarchy_update_ms(table: ClassTable, example: SceneIndividual) -> float:
    grown, row = table.with_class("probe", learn_class(example))
    return median_ms(lambda: pairs_with(grown, row), repeats=20)


def _open_in_fresh_process(path: Path) -> dict[str, float]:
    """Open time and peak resident memory of a new process that opens the memory."""
    program = (
        "import json, time\n"
        "t0 = time.perf_counter()\n"
        "from scenechat.memory import SceneMemory\n"
        "t1 = time.perf_counter()\n"
        f"m = SceneMemory.open({str(path)!r})\n"
        "t2 = time.perf_counter()\n"
        "pairs = len(m.hierarchy)\n"
        "t3 = time.perf_counter()\n"
        "status = open('/proc/self/status').read().split('VmHWM:')[1]\n"
        "rss = int(status.split()[0]) / 1024  # peak RSS of this process (ru_maxrss is inherited)\n"
        "print(json.dumps({'open_s': t2 - t1, 'hierarchy_load_s': t3 - t2, 'rss_mb': rss}))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", program], capture_output=True, text=True, check=True
    )
    result: dict[str, float] = json.loads(out.stdout)
    return result


def _targets_met(
    kind: str, size: int, recognise_ms: float, learn_ms: float, opened: dict[str, float]
) -> bool | None:
    if size != 10_000:
        return None
    return bool(
        recognise_ms <= TARGETS_MS[(kind, "recognise")]
        and learn_ms <= TARGETS_MS[(kind, "learn")]
        and opened["open_s"] + opened["hierarchy_load_s"] <= OPEN_TARGET_S
        and opened["rss_mb"] <= RSS_TARGET_MB
    )


def _print(results: list[dict[str, Any]]) -> None:
    print_table(
        "Recognition and learning against the number of learned scenes (median ms)",
        [
            "workload",
            "scenes",
            "recognise",
            "p95",
            "numpy pass",
            "ratio",
            "learn",
            "ratio",
            "hier. update",
            "ratio",
            "open s",
            "+hier. s",
            "RSS MB",
            "pairs",
            "targets",
        ],
        [
            [
                r["kind"],
                r["scenes"],
                r["recognise_ms"],
                r["recognise_p95_ms"],
                r["numpy_pass_ms"],
                r["recognise_ratio"],
                r["learn_ms"],
                r["learn_ratio"],
                r["hierarchy_update_ms"],
                r["hierarchy_update_ratio"],
                r["open_s"],
                r["hierarchy_load_s"],
                r["rss_mb"],
                r["hierarchy_pairs"],
                {None: "", True: "met", False: "MISSED"}[r["targets_met"]],
            ]
            for r in results
        ],
    )
    print(
        "  targets at 10,000 scenes: typical recognise <= 2 ms, learn <= 20 ms; worst <= 10 ms"
        " and <= 100 ms; open <= 1 s; RSS <= 200 MB (after the hierarchy is read too)."
        "\n  'open s' reads the classes (all recognition and learning need); '+hier. s' is the"
        " first read of the stored hierarchy, done when something asks for it."
    )
