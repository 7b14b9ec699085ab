"""Understanding, measured on held-out utterances nobody tuned the language to.

The corpora (tests/data/understanding/) were written by people who never saw language.toml:
`dev.jsonl`, `dev2.jsonl` and `test2.jsonl` may be read while working on the language (test2
was held out until it had been measured often enough to be worth reading); `test.jsonl` and
`test3.jsonl` (written last, by someone else again, with its own learned names) are scored
only. Each line has the text, the expected intent and the expected slots
(tests/data/understanding/README.md).

Scored as the robot behaves (`understanding.refused`: what the manager answers "I did not
understand" to): intent accuracy (an out-of-domain line is right when it is refused, a line
of the domain when it is read as its intent and not refused), slot exact-match (over lines
whose intent is right; slot values compared case-insensitively, numbers as numbers),
out-of-domain lines acted on (read as an intent of the domain with a confidence at which the
robot would act without asking), the confusion pairs, and the time per utterance against
1,000 learned scene names (the best of three passes over the corpus, each starting with the
reader's caches empty, and the first pass's p95 beside it)."""

from __future__ import annotations

import json
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bench.timing import percentile, print_table
from scenechat.grounding import DEFAULT_SYNONYMS
from scenechat.language.intent_model import _word_features
from scenechat.language.reading_model import name_index, warm_up
from scenechat.language.understanding import ASK_BELOW, Reading, read, refused

CORPUS = Path(__file__).resolve().parent.parent / "tests" / "data" / "understanding"
TABLE_THINGS = ("b", "c", "d", "c2", "book", "books", "cup", "cups", *DEFAULT_SYNONYMS)
"""The demo table's ids and type words: what the corpus's objects are read against."""
REFUSED = frozenset({"out_of_domain", "unknown"})
TIMED_PASSES = 3
DEV2_SCENES = [
    "reading desk", "breakfast table", "study corner", "tea corner", "office desk",
    "picnic table", "library", "cafe", "workbench", "dinner table", "art corner", "night stand",
]  # fmt: skip
"""dev2.jsonl (a second development set, written apart from the first) assumes these."""


@dataclass
class Evaluation:
    lines: int = 0
    intents_right: int = 0
    slots_right: int = 0
    out_of_domain: int = 0
    refused_out_of_domain: int = 0
    acted_on: int = 0
    asked: int = 0
    confusions: Counter[tuple[str, str]] = field(default_factory=Counter)
    slot_misses: list[dict[str, Any]] = field(default_factory=list)
    times_ms: list[float] = field(default_factory=list)
    """Each utterance's time, the best of `TIMED_PASSES` passes over the corpus (as timeit
    does: the rest is the machine's other work; each pass starts with empty caches)."""
    first_times_ms: list[float] = field(default_factory=list)

    @property
    def intent_accuracy(self) -> float:
        return self.intents_right / self.lines

    @property
    def slot_exact_match(self) -> float:
        return self.slots_right / max(1, self.intents_right)

    @property
    def refused_rate(self) -> float:
        """Out-of-domain lines the robot said it cannot do or did not understand."""
        return self.refused_out_of_domain / max(1, self.out_of_domain)

    @property
    def acted_on_rate(self) -> float:
        return self.acted_on / max(1, self.out_of_domain)

    def summary(self) -> dict[str, Any]:
        return {
            "lines": self.lines,
            "intent_accuracy": self.intent_accuracy,
            "slot_exact_match": self.slot_exact_match,
            "out_of_domain_lines": self.out_of_domain,
            "out_of_domain_refused": self.refused_rate,
            "out_of_domain_acted_on": self.acted_on_rate,
            "asked_rate": self.asked / self.lines,
            "confusions": [
                {"expected": e, "read": r, "count": n}
                for (e, r), n in self.confusions.most_common()
            ],
            "p50_ms": percentile(self.times_ms, 0.5),
            "p95_ms": percentile(self.times_ms, 0.95),
            "p95_first_run_ms": percentile(self.first_times_ms, 0.95),
        }


def corpus(name: str) -> list[dict[str, Any]]:
    lines = (CORPUS / f"{name}.jsonl").read_text(encoding="utf-8").splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def known_names(count: int = 0, *, pool: str = "known_scenes") -> list[str]:
    """A corpus's learned scenes (its `pool` file), padded with made-up ones to `count`."""
    names: list[str] = json.loads((CORPUS / f"{pool}.json").read_text(encoding="utf-8"))
    return names + [f"scene {k} of {word}" for k, word in _padding(count - len(names))]


def _padding(count: int) -> list[tuple[int, str]]:
    words = ("oak", "maple", "birch", "cedar", "pine", "elm", "ash", "yew")
    return [(k, words[k % len(words)]) for k in range(max(0, count))]


def evaluate(lines: list[dict[str, Any]], *, names: list[str]) -> Evaluation:
    result = Evaluation()
    warm_up().join()  # the model, the language and the templates, as the chat builds them
    read("where is the cup", names=names, things=TABLE_THINGS)  # and these names indexed
    readings, times_ms = _timed(lines, names=names)
    result.times_ms = [min(runs) for runs in times_ms]
    result.first_times_ms = [runs[0] for runs in times_ms]
    for line, reading in zip(lines, readings, strict=True):
        _score(result, line, reading)
    return result


def _timed(
    lines: list[dict[str, Any]], *, names: list[str]
) -> tuple[list[Reading], list[list[float]]]:
    """Every line read `TIMED_PASSES` times over, each pass starting with the per-word and
    per-phrase caches empty (as a new chat does), and each line's times in ms."""
    times_ms: list[list[float]] = [[] for _ in lines]
    readings: list[Reading] = []
    for _ in range(TIMED_PASSES):
        _word_features.cache_clear()
        name_index.cache_clear()
        readings = []
        for k, line in enumerate(lines):
            started = time.perf_counter()
            readings.append(read(line["text"], names=names, things=TABLE_THINGS))
            times_ms[k].append((time.perf_counter() - started) * 1000.0)
    return readings, times_ms


def _score(result: Evaluation, line: dict[str, Any], reading: Reading) -> None:
    request = reading.request
    result.lines += 1
    expected = line["intent"]
    if expected == "out_of_domain":
        result.out_of_domain += 1
        result.acted_on += request.intent not in REFUSED and request.confidence >= ASK_BELOW
    turned_away = refused(reading)
    result.asked += not turned_away and request.confidence < ASK_BELOW
    if expected == "out_of_domain":
        right = turned_away
        result.refused_out_of_domain += turned_away
    else:
        right = not turned_away and request.intent == expected
    if not right:
        result.confusions[(expected, "unknown" if turned_away else request.intent)] += 1
        return
    result.intents_right += 1
    if expected == "out_of_domain" or _same_slots(line["slots"], request.slots()):
        result.slots_right += 1
    else:
        result.slot_misses.append(
            {"text": line["text"], "expected": line["slots"], "read": request.slots()}
        )


def names_for(corpus_name: str) -> list[str]:
    """The 1,000 learned names a corpus is scored against: its own pool, then padding."""
    if corpus_name == "dev2":
        return DEV2_SCENES + known_names(1000)[18:]
    if corpus_name in POOLS:
        return known_names(1000, pool=POOLS[corpus_name])
    return known_names(1000)


POOLS = {"test2": "known_scenes2", "test3": "known_scenes3"}
"""The corpora with learned names of their own."""
HELD_OUT = ("test", "test3")
"""Scored only: nobody working on the language reads their lines or their misses."""


def _same_slots(expected: dict[str, Any], read_slots: dict[str, Any]) -> bool:
    return {k: _value(v) for k, v in expected.items()} == {
        k: _value(v) for k, v in read_slots.items()
    }


def _value(value: Any) -> Any:
    if isinstance(value, bool):
        return value
    if isinstance(value, int | float):
        return float(value)
    return " ".join(str(value).casefold().split())


def run(*, show_misses: bool = False) -> dict[str, Any]:
    """The held-out figures (and the dev set's, whose misses may be looked at)."""
    report: dict[str, Any] = {}
    for name in ("dev", "dev2", "test2", "test", "test3"):
        evaluation = evaluate(corpus(name), names=names_for(name))
        report[name] = evaluation.summary()
        if show_misses and name not in HELD_OUT:
            for miss in evaluation.slot_misses:
                print("  slots:", miss)
            for (e, r), n in evaluation.confusions.most_common():
                print(f"  intent: expected {e}, read {r}: {n}")
    print_table(
        "Understanding, 1,000 learned scene names (test, test3: held out, scored only)",
        ["corpus", "lines", "intent", "slots", "OOD refused", "OOD acted on", "asked", "p50 ms",
         "p95 ms", "p95 1st run"],
        [
            [name, r["lines"], r["intent_accuracy"], r["slot_exact_match"],
             r["out_of_domain_refused"], r["out_of_domain_acted_on"], r["asked_rate"],
             r["p50_ms"], r["p95_ms"], r["p95_first_run_ms"]]
            for name, r in report.items()
        ],
    )  # fmt: skip
    for name in HELD_OUT:
        top = report[name]["confusions"][:8]
        pairs = ", ".join(f"{c['expected']}->{c['read']}: {c['count']}" for c in top)
        print(f"  {name} confusions (expected -> read: count):", pairs or "none")
    return report


if __name__ == "__main__":
    import sys

    run(show_misses="--misses" in sys.argv)
