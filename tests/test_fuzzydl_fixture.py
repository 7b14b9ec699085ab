"""Recognition degrees recorded from the fuzzyDL reasoner (fuzzy_sit), reproduced exactly.

The data is a slim copy of shared/fixtures/fuzzysit-recognition.json (see data/fuzzysit-README.md
for the rule; data/make_fuzzysit_fixture.py for how the copy was made). Classes are given by
explicit shoulders with fuzzy_sit's own lower breakpoint recipe, computed here independently of
the reasoner; the tolerance 0.004 is the one the fixture's README states.
"""

from __future__ import annotations

import gzip
import json
from decimal import ROUND_CEILING, Decimal
from functools import cache
from typing import Any

import pytest

from scenechat.reasoner import ClassTable, SceneClass, SceneIndividual, recognition_degrees
from tests.helpers import DATA

TOLERANCE = 0.004
SKIPPED_KINDS = {"after_empty", "after_missing_own_class"}


@cache
def fixture() -> dict[str, Any]:
    with gzip.open(DATA / "fuzzysit-recognition.json.gz", "rt", encoding="utf-8") as file:
        data: dict[str, Any] = json.load(file)
    return data


def ceil2_lower(b: float) -> float:
    """a_f = ceil2(b - (40*b)/100): in doubles, then ceiling of the shortest decimal string."""
    value = b - (40 * b) / 100
    return float(Decimal(repr(value)).quantize(Decimal("0.01"), rounding=ROUND_CEILING))


def fixture_class(features: dict[str, float]) -> SceneClass:
    return SceneClass.of({f: (ceil2_lower(b), b) for f, b in features.items()})


def test_lower_breakpoint_recipe_matches_the_readme_examples_and_table() -> None:
    assert ceil2_lower(0.8) == 0.49
    assert ceil2_lower(0.45) == 0.27
    for b_text, a in fixture()["a_of_b"].items():
        assert ceil2_lower(float(b_text)) == a


def exceptions(kinds: set[str]) -> set[tuple[str, int]]:
    return {(e["run"], e["index"]) for e in fixture()["known_exceptions"] if e["kind"] in kinds}


def comparisons() -> list[tuple[float, float]]:
    """(expected, computed) for every (scene, class) pair of every run, before and after."""
    skipped = exceptions(SKIPPED_KINDS)
    pairs: list[tuple[float, float]] = []
    for run in fixture()["runs"]:
        classes: dict[str, SceneClass] = {}
        for scene in run["scenes"]:
            individual = SceneIndividual.of(scene["features"])
            pairs += compare(classes, individual, scene["recognised_before"])
            classes[f"Scene{scene['index']}"] = fixture_class(scene["features"])
            if (run["run"], scene["index"]) not in skipped:
                pairs += compare(classes, individual, scene["recognised_after"])
    return pairs


def compare(
    classes: dict[str, SceneClass], individual: SceneIndividual, logged: dict[str, float]
) -> list[tuple[float, float]]:
    if not classes:
        return []
    table = ClassTable.from_classes(classes)
    computed = recognition_degrees(table, individual)
    return [
        (logged.get(name, 0.0), float(degree))
        for name, degree in zip(table.names, computed, strict=True)
    ]


def test_every_recorded_fuzzydl_degree_is_reproduced_within_its_tolerance() -> None:
    pairs = comparisons()
    assert len(pairs) == 18_649 + 20_211  # before and after learning, as the README counts them
    worst = max(abs(expected - computed) for expected, computed in pairs)
    assert worst <= TOLERANCE


def test_the_reproduction_is_not_vacuous() -> None:
    """Most pairs are 0 in random scenes: check that many positive degrees were compared too."""
    positive = [(e, c) for e, c in comparisons() if e > 0.0]
    assert len(positive) > 2_000
    assert sum(1 for e, _ in positive if 0.0 < e < 0.99) > 200


@pytest.mark.parametrize("b", [0.0, 0.06])
def test_a_zero_shoulder_recognises_any_positive_count_and_never_zero(b: float) -> None:
    """The `zero_feature` scenes: b = 0 counts as 1 for v > 0 and as 0 for v = 0."""
    scene_class = SceneClass.of({"Stop.Long": (0.0, 0.0), "Move.After": (0.1, 0.3)})
    table = ClassTable.from_classes({"C": scene_class})
    degree = recognition_degrees(table, SceneIndividual.of({"Stop.Long": b, "Move.After": 0.3}))
    assert float(degree[0]) == (1.0 if b > 0 else 0.0)
