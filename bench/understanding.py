"""Understanding, measured on held-out utterances nobody tuned the language to, with the
timing the benchmark report keeps (best of three passes, first pass beside it).

The scoring is the language's own (`scenechat.language.evaluation`, which
`python -m scenechat.language evaluate` runs too): intent accuracy as the robot behaves, slot
exact-match, both together, out-of-domain lines refused and acted on. `test`, `test3` and
`test4` are held out (scored only); the others may be read while working on the language.
"""

from __future__ import annotations

import time
from typing import Any

from bench.timing import percentile, print_table
from scenechat.language import Reader, default_reader
from scenechat.language.evaluation import (
    CORPORA,
    HELD_OUT,
    TABLE_THINGS,
    Evaluation,
    corpus,
    learned_names,
    score_line,
)

TIMED_PASSES = 3
DEV2_SCENES = learned_names("dev2", count=12)
"""dev2.jsonl (a second development set, written apart from the first) assumes these."""


def evaluate(lines: list[dict[str, Any]], *, names: list[str]) -> tuple[Evaluation, list[float]]:
    """Every line read `TIMED_PASSES` times, each pass with a new reader of the same built
    model (empty name index, as a new chat has); scored on the last pass, with each line's
    best time, and beside it each line's time on the first pass."""
    model = default_reader().model
    model.build()
    result = Evaluation()
    best: list[float] = [float("inf")] * len(lines)
    first: list[float] = []
    for passed in range(TIMED_PASSES):
        reader = Reader(model, settings=default_reader().settings)
        reader.read("where is the cup", names=names, things=TABLE_THINGS)
        for k, line in enumerate(lines):
            started = time.perf_counter()
            reading = reader.read(line["text"], names=names, things=TABLE_THINGS)
            elapsed_ms = (time.perf_counter() - started) * 1000.0
            best[k] = min(best[k], elapsed_ms)
            if passed == 0:
                first.append(elapsed_ms)
            if passed == TIMED_PASSES - 1:
                score_line(result, line, reading, reader=reader)
    result.times_ms = best
    return result, first


def run(*, show_misses: bool = False) -> dict[str, Any]:
    """The held-out figures (and the dev sets', whose misses may be looked at)."""
    report: dict[str, Any] = {}
    for name in CORPORA:
        evaluation, first_ms = evaluate(corpus(name), names=learned_names(name))
        report[name] = evaluation.summary()
        report[name]["p50_ms"] = percentile(evaluation.times_ms, 0.5)
        report[name]["p95_ms"] = percentile(evaluation.times_ms, 0.95)
        report[name]["p95_first_run_ms"] = percentile(first_ms, 0.95)
        if show_misses and name not in HELD_OUT:
            for miss in evaluation.slot_misses:
                print("  slots:", miss)
            for (e, r), n in evaluation.confusions.most_common():
                print(f"  intent: expected {e}, read {r}: {n}")
    print_table(
        "Understanding, 1,000 learned scene names (test, test3, test4: held out, scored only)",
        ["corpus", "lines", "intent", "slots", "both", "OOD refused", "OOD acted on", "p50 ms",
         "p95 ms", "p95 1st run"],
        [
            [name, r["lines"], r["intent_accuracy"], r["slot_exact_match"], r["intent_and_slots"],
             r["out_of_domain_refused"], r["out_of_domain_acted_on"], r["p50_ms"], r["p95_ms"],
             r["p95_first_run_ms"]]
            for name, r in report.items()
        ],
    )  # fmt: skip
    return report


if __name__ == "__main__":
    import sys

    run(show_misses="--misses" in sys.argv)
