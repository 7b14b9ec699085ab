"""The small vocabularies some slots are read in: places, directions, numbers, scene numbers.

A template matches these slots only with a word of their vocabulary, and reads the word as its
value: "to the left of" as `left_of`, "closer" as `back`, "thirty" as 30, "0.2 m" as 20 cm.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

from scenechat.grounding import RELATION_PHRASES

DIRECTIONS: Mapping[str, str] = {
    "left": "left",
    "to the left": "left",
    "right": "right",
    "to the right": "right",
    "forward": "forward",
    "ahead": "forward",
    "away": "forward",
    "further away": "forward",
    "farther away": "forward",
    "away from me": "forward",
    "back": "back",
    "backwards": "back",
    "closer": "back",
    "towards me": "back",
    "nearer": "back",
    "to the front": "back",
    "towards the front": "back",
    "to the back": "forward",
    "towards the back": "forward",
    "up": "up",
    "down": "down",
}
NUMBERS: Mapping[str, float] = {
    "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
    "nine": 9, "ten": 10, "fifteen": 15, "twenty": 20, "thirty": 30, "forty": 40,
    "fifty": 50, "first": 1, "second": 2, "third": 3, "a": 1, "an": 1,
}  # fmt: skip


def _alternatives(phrases: Sequence[str]) -> str:
    return "|".join(re.escape(p) for p in sorted(phrases, key=len, reverse=True))


PLACES: tuple[tuple[str, str], ...] = (
    *RELATION_PHRASES,
    ("between", "between"),
    ("in between", "between"),
    ("closer to", "closer_to"),
    ("nearer to", "closer_to"),
    ("nearer", "closer_to"),
    ("away from", "away_from"),
    ("further from", "away_from"),
    ("farther from", "away_from"),
)
"""Spoken places: the relations, and the places an edit composes from others ("between the
books", "closer to D", "away from B"), which are no relation a scene is described by."""
REGIONS: Mapping[str, str] = {
    "left": "left",
    "left hand": "left",
    "left-hand": "left",
    "right": "right",
    "right hand": "right",
    "right-hand": "right",
    "front": "front",
    "back": "back",
    "rear": "back",
    "far": "back",
    "near": "front",
    "middle": "middle",
    "centre": "middle",
    "center": "middle",
}
"""Sides of the table as people name them ("on the right-hand side", "in the centre")."""
ATTRIBUTES: Mapping[str, str] = {
    "size": "size", "big": "size", "large": "size", "small": "size", "huge": "size",
    "tall": "height", "high": "height",
    "wide": "width", "narrow": "width", "long": "length",
    "thick": "thickness", "thin": "thickness",
    "heavy": "weight",
    "colour": "colour", "color": "colour", "coloured": "colour", "colored": "colour",
    "full": "contents", "empty": "contents", "inside": "contents",
    "clean": "condition", "dirty": "condition", "broken": "condition",
    "whose": "owner",
    "kind": "kind", "type": "kind", "sort": "kind", "brand": "kind", "made of": "material",
}  # fmt: skip
"""What people ask about one object ("how big is the cup?", "what colour is it?")."""

_NUMBER = r"\d+(?:\.\d+)?|" + _alternatives(list(NUMBERS))
SLOT_PATTERNS: Mapping[str, str] = {
    "relation": _alternatives([p for p, _ in PLACES]),
    "region": _alternatives(list(REGIONS)),
    "attribute": _alternatives(list(ATTRIBUTES)),
    "direction": "(?<!from )(?<!from the )(?:" + _alternatives(list(DIRECTIONS)) + ")",
    # "the third book from the left to the front": "left" is where it is counted from
    "scene_number": r"s?[123]|one|two|three|first|second|third",
    "distance_cm": _NUMBER,
    "distance_m": _NUMBER,
}


WORD_VALUES: Mapping[str, Mapping[str, Any]] = {
    "relation": dict(PLACES),
    "region": REGIONS,
    "direction": DIRECTIONS,
    "attribute": ATTRIBUTES,
}
"""The slots whose word is looked up as its value."""


def word_slot(name: str, value: str) -> dict[str, Any]:
    if name in WORD_VALUES:
        return {name: WORD_VALUES[name][value]}
    number = float(value) if value[0].isdigit() else NUMBERS.get(value, 1.0)
    if name == "scene_number":
        digits = value.lstrip("s")
        return {"scene_number": int(digits) if digits.isdigit() else int(NUMBERS[value])}
    if name == "distance_m":
        return {"distance_cm": number * 100.0}
    return {"distance_cm": number}
