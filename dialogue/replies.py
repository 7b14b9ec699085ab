"""How the robot words degrees and names: one place, so every reply reads the same way.

Degrees are shown with two decimals everywhere (the JSON output keeps full precision), each
with a word: definitely (from .97), mostly (from .7), somewhat (from .4), slightly (above 0).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from scenechat.reasoner import Shoulder

_WORDS: tuple[tuple[float, str], ...] = (
    (0.97, "definitely"),
    (0.7, "mostly"),
    (0.4, "somewhat"),
    (0.0, "slightly"),
)


def degree_text(degree: float) -> str:
    """`0.80`: the one way a degree is written in a reply."""
    return f"{degree:.2f}"


def degree_word(degree: float) -> str:
    for floor, word in _WORDS:
        if degree >= floor and degree > 0.0:
            return word
    return "not at all"


def graded(name: str, degree: float) -> str:
    """`Scene2 (mostly, 0.67)`."""
    return f"{name} ({degree_word(degree)}, {degree_text(degree)})"


def cut(items: list[str], limit: int, *, more: str = "{} more") -> list[str]:
    """The first items, and `more` (with the count) for the rest: never "1 more" in place of
    the one item it would stand for."""
    if len(items) <= limit:
        return items
    return [*items[: limit - 1], more.format(len(items) - limit + 1)]


def joined(items: Sequence[str]) -> str:
    """`a`, `a and b`, `a, b and c`."""
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def alternatives(items: Sequence[str]) -> str:
    """`a`, `a or b`, `a, b or c`."""
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " or " + items[-1]


FEATURES_SHOWN = 16
"""A reply names at most this many features; a crowded table's scene has seventy."""


def features_text(counts: Sequence[tuple[str, float]]) -> str:
    """`hasBookRight 1.20, hasCupRight 0.50`, or the first 15 and `and 55 more`."""
    said = [f"{name} {degree_text(value)}" for name, value in counts]
    return ", ".join(cut(said, FEATURES_SHOWN, more="and {} more"))


def table_features_text(counts: Sequence[tuple[str, float]]) -> str:
    """What a table gives, as `features_text` says it, or "no features"."""
    return features_text(counts) or "no features"


def class_text(scene_class: Mapping[str, Shoulder]) -> str:
    """`hasBookRight >= 0.80 and hasCupRight >= 0.50`: what a class asks for in full."""
    return joined([f"{f} >= {degree_text(s.upper)}" for f, s in scene_class.items()])


def dropped_text(before: Mapping[str, Shoulder], after: Mapping[str, Shoulder]) -> str:
    """` (no longer hasCupRight)` for features a widening gives up, or nothing."""
    dropped = [f for f in before if f not in after]
    return f" (no longer {joined(dropped)})" if dropped else ""


GOODBYE = "Goodbye. I keep what I learned."
WHAT_TO_DO_WITH_THE_TABLE = (
    "What should I do on the table? Say, for example, 'show scene 2', 'put a cup left "
    "of B', 'move C to the right' or 'remove C'."
)
NOT_UNDERSTOOD = "I did not understand that. Say 'help' to hear what I understand."
OUT_OF_DOMAIN = (
    "That is not something I can do: I learn scenes on the table and recognise them. Say "
    "'this is a ...' to teach me one, or ask 'what does this look like?'; 'help' says more."
)


def place_words(relation: str) -> str:
    """A place as said: "left of" for left_of, "closer to" for closer_to."""
    return relation.replace("_", " ")
