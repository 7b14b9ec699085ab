"""Objects as people name them: the held-out object-naming sets (tests/data/objects2/, written
in session 7, and tests/data/objects/, scored four times before it; both scored only, never
read while working) and the development set (tests/data/objects-dev/), played
through the dialogue as a person's turns would be (`scenechat.dialogue.held_out`): the share
of cases where the object meant was acted on or answered about (or the robot asked when the
words were ambiguous), by form, and the edits that changed an object not meant."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bench.timing import print_table
from scenechat.dialogue.held_out import load_cases, score

DATA = Path(__file__).resolve().parent.parent / "tests" / "data"
SETS = {
    "objects2 (held out, new)": "objects2",
    "objects (held out, scored before)": "objects",
    "objects-dev": "objects-dev",
}


def run() -> dict[str, Any]:
    report: dict[str, Any] = {}
    for label, folder in SETS.items():
        cases, tables = load_cases(DATA / folder)
        result = score(cases, tables)
        report[folder] = {
            "cases": len(result.results),
            "right": result.share,
            "wrong_changes": result.wrong_changes,
            "by_tag": {tag: {"right": r, "cases": n} for tag, (r, n) in result.by_tag.items()},
        }
        print_table(
            f"Object naming: {label}",
            ["form", "right", "cases"],
            [["all", result.share, len(result.results)],
             ["wrong objects changed", result.wrong_changes, ""],
             *[[tag, r / n, n] for tag, (r, n) in sorted(result.by_tag.items())]],
        )  # fmt: skip
    return report
