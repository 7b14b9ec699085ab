"""`python -m scenechat.language evaluate`: the reader scored on held-out and development sets,
and each batch of examples left out in turn and read by a reader trained on the rest.

The corpora (tests/data/understanding/, one JSON object a line: text, intent, slots) were
written by people who saw neither the examples nor the code. A line is scored as the robot
behaves: an out-of-domain line is right when it is refused, a line of the domain when it is
read as its intent and not refused; its slots are right when they equal the expected ones
(case-insensitive, numbers as numbers); "together" counts the lines whose intent and slots
are both right. An out-of-domain line is "acted on" when it is read as a request of the domain
sure enough to act on without asking. Leave-one-batch-out keeps the legacy batch (whose
writers' marks were lost) always in training and leaves out each marked batch in turn: a
batch is one writer's voice, so this is how well the language carries over to a new voice.
"""

from __future__ import annotations

import json
import tempfile
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from scenechat.language import weights_cache
from scenechat.language.description import Description
from scenechat.language.language_model import LanguageModel
from scenechat.language.reader import Reader
from scenechat.language.settings import ReaderSettings
from scenechat.language.understanding import Reading

DATA = Path(__file__).resolve().parent.parent / "tests" / "data" / "understanding"
TABLE_THINGS = ("b", "c", "d", "c2", "book", "books", "cup", "cups", "mug", "glass", "novel")
"""The demo table's ids and type words: what the corpora's objects are read against."""
REFUSED = frozenset({"out_of_domain", "unknown"})
LEARNED_NAMES = 1_000
"""Each corpus is read against its own learned names, padded to this many."""
POOLS = {
    "dev2": "known_scenes_dev2",
    "test2": "known_scenes2",
    "test3": "known_scenes3",
    "test4": "known_scenes4",
    "dev5": "known_scenes5",
}
"""The corpora with learned names of their own (the rest use known_scenes.json)."""
HELD_OUT = ("test", "test3", "test4")
"""Scored only: nobody working on the language reads their lines or their misses."""
CORPORA = ("dev", "dev2", "test2", "dev5", "test", "test3", "test4")
ALWAYS_TRAINED = frozenset({"legacy", "maintainer"})


@dataclass
class Evaluation:
    """How a reader did on one corpus."""

    lines: int = 0
    intents_right: int = 0
    slots_right: int = 0
    out_of_domain: int = 0
    refused_out_of_domain: int = 0
    acted_on: int = 0
    confusions: Counter[tuple[str, str]] = field(default_factory=Counter)
    slot_misses: list[dict[str, Any]] = field(default_factory=list)
    times_ms: list[float] = field(default_factory=list)

    @property
    def intent_accuracy(self) -> float:
        return self.intents_right / max(1, self.lines)

    @property
    def slot_exact_match(self) -> float:
        return self.slots_right / max(1, self.intents_right)

    @property
    def together(self) -> float:
        """Lines whose intent and slots are both right."""
        return self.slots_right / max(1, self.lines)

    def summary(self) -> dict[str, Any]:
        times = sorted(self.times_ms)
        return {
            "lines": self.lines,
            "intent_accuracy": self.intent_accuracy,
            "slot_exact_match": self.slot_exact_match,
            "intent_and_slots": self.together,
            "out_of_domain_lines": self.out_of_domain,
            "out_of_domain_refused": self.refused_out_of_domain / max(1, self.out_of_domain),
            "out_of_domain_acted_on": self.acted_on / max(1, self.out_of_domain),
            "p95_ms": times[int(0.95 * (len(times) - 1))] if times else 0.0,
            "confusions": [
                {"expected": e, "read": r, "count": n}
                for (e, r), n in self.confusions.most_common()
            ],
        }


def corpus(name: str, *, data: Path = DATA) -> list[dict[str, Any]]:
    lines = (data / f"{name}.jsonl").read_text(encoding="utf-8").splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def learned_names(name: str, *, data: Path = DATA, count: int = LEARNED_NAMES) -> list[str]:
    """A corpus's learned scenes (its pool file), padded with made-up ones to `count`."""
    pool = data / f"{POOLS.get(name, 'known_scenes')}.json"
    names: list[str] = json.loads(pool.read_text(encoding="utf-8")) if pool.exists() else []
    words = ("oak", "maple", "birch", "cedar", "pine", "elm", "ash", "yew")
    return names + [f"scene {k} of {words[k % len(words)]}" for k in range(count - len(names))]


def evaluate_lines(
    reader: Reader, lines: Sequence[dict[str, Any]], *, names: Sequence[str]
) -> Evaluation:
    """Every line read once (after one warm-up line) and scored as the robot behaves."""
    reader.read("where is the cup", names=names, things=TABLE_THINGS)
    result = Evaluation()
    for line in lines:
        started = time.perf_counter()
        reading = reader.read(line["text"], names=names, things=TABLE_THINGS)
        result.times_ms.append((time.perf_counter() - started) * 1000.0)
        score_line(result, line, reading, reader=reader)
    return result


def score_line(
    result: Evaluation, line: dict[str, Any], reading: Reading, *, reader: Reader
) -> None:
    request, expected = reading.request, line["intent"]
    result.lines += 1
    turned_away = reader.refused(reading)
    if expected == "out_of_domain":
        result.out_of_domain += 1
        result.refused_out_of_domain += turned_away
        sure = request.confidence >= reader.settings.ask_below
        result.acted_on += request.intent not in REFUSED and sure
        right = turned_away
    else:
        right = not turned_away and request.intent == expected
    if not right:
        result.confusions[(expected, "unknown" if turned_away else request.intent)] += 1
        return
    result.intents_right += 1
    if expected == "out_of_domain" or same_slots(line.get("slots", {}), request.slots()):
        result.slots_right += 1
    else:
        result.slot_misses.append(
            {"text": line["text"], "expected": line["slots"], "read": request.slots()}
        )


def same_slots(expected: dict[str, Any], read: dict[str, Any]) -> bool:
    return {k: _value(v) for k, v in expected.items()} == {k: _value(v) for k, v in read.items()}


def _value(value: Any) -> Any:
    if isinstance(value, bool):
        return value
    if isinstance(value, int | float):
        return float(value)
    return " ".join(str(value).casefold().split())


# -- leave one batch out --------------------------------------------------------------------
def leave_one_batch_out(description: Description, settings: ReaderSettings) -> dict[str, Any]:
    """Each marked batch read by a reader trained on every other batch: its lines' intents
    and slots, as `evaluate_lines` scores them (the batch's own marks are the answers)."""
    batches = sorted({ex.batch for f in description.forms for ex in f.examples} - ALWAYS_TRAINED)
    figures: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as cache, weights_cache.kept_in(cache):
        for batch in batches:  # the folds' models are thrown away after
            figures[batch] = _fold(description, settings, batch).summary()
    return figures


def _fold(description: Description, settings: ReaderSettings, batch: str) -> Evaluation:
    kept = tuple(
        replace(form, examples=tuple(ex for ex in form.examples if ex.batch != batch))
        for form in description.forms
    )
    trained = Description(
        f"{description.text}\n# without batch {batch}", forms=kept, things=description.things
    )
    reader = Reader(LanguageModel(trained, linear_weight=settings.linear_weight), settings=settings)
    lines = [
        {"text": ex.text, "intent": form.intent, "slots": _slots_of(form.fixed, ex.slots)}
        for form in description.forms
        for ex in form.examples
        if ex.batch == batch
    ]
    return evaluate_lines(reader, lines, names=[])


def _slots_of(fixed: Any, marked: Sequence[tuple[str, str]]) -> dict[str, Any]:
    """The slots an example's marks give, as a reading would have them."""
    from scenechat.language.slot_values import word_slot  # noqa: PLC0415

    slots: dict[str, Any] = {k: v for k, v in dict(fixed).items() if k != "missing"}
    for slot, value in marked:
        if slot == "attribute":
            continue  # a detail of describe, not a slot the held-out sets mark
        if slot in ("relation", "direction", "scene_number", "distance_cm", "distance_m", "region"):
            try:
                slots.update(word_slot(slot, value.casefold()))
            except (KeyError, ValueError):
                slots[slot] = value
        else:
            slots[slot] = value
    return slots


# -- the command ---------------------------------------------------------------------------
def evaluate(*, corpora: Sequence[str] | None, folds: bool, out: str | None) -> int:
    """Score the corpora (all of them by default) and, with `folds`, every left-out batch."""
    reader = Reader.shipped()
    report: dict[str, Any] = {"corpora": {}, "held_out": list(HELD_OUT)}
    print(f"{'corpus':10} {'lines':>5} {'intent':>7} {'slots':>7} {'both':>7} "
          f"{'OOD ref':>7} {'OOD act':>7} {'p95 ms':>7}")  # fmt: skip
    for name in corpora or CORPORA:
        figures = evaluate_lines(reader, corpus(name), names=learned_names(name)).summary()
        report["corpora"][name] = figures
        _print_row(name, figures)
    if folds:
        report["leave_one_batch_out"] = leave_one_batch_out(
            reader.model.description, reader.settings
        )
        for batch, figures in report["leave_one_batch_out"].items():
            _print_row(f"-{batch}", figures)
    if out:
        Path(out).write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    return 0


def _print_row(name: str, f: dict[str, Any]) -> None:
    print(
        f"{name:10} {f['lines']:>5} {f['intent_accuracy']:>7.1%} {f['slot_exact_match']:>7.1%} "
        f"{f['intent_and_slots']:>7.1%} {f['out_of_domain_refused']:>7.1%} "
        f"{f['out_of_domain_acted_on']:>7.1%} {f['p95_ms']:>7.2f}"
    )
