"""Slots resolved against what exists: the learned scene names and the things on a table.

A template cuts a slot by the words around it; what the words name is decided here. A name
phrase that ends in a learned name is that name, two names said side by side are cut after the
learned one, and an object phrase with no word for anything a table holds ("Rome") is not
about the table at all.
"""

from __future__ import annotations

import re
from collections.abc import Collection
from dataclasses import replace

from scenechat.dialogue.reading_model import Names
from scenechat.dialogue.request import Intent
from scenechat.dialogue.slot_reading import ARTICLES, DEMONSTRATIVES, SlotReading
from scenechat.dialogue.wording import Wording, is_slip


def ending_in_names(
    slot_readings: dict[str, SlotReading], known: Names, *, about: Collection[Intent]
) -> dict[str, SlotReading]:
    """Readings about learned scenes whose name phrase is not a learned name but ends in one,
    with that name: in "is this anything like a breakfast table" the template of "is this a
    [breakfast table](name)" took "anything like a breakfast table" for the name."""
    mended = dict(slot_readings)
    for intent, reading in slot_readings.items():
        if intent not in about:
            continue
        slots = dict(reading.slots)
        for slot in ("name", "other"):
            said = str(slots.get(slot, "")).casefold()
            if said and said not in known.folded and (name := _known_ending(said, known)):
                slots[slot] = " ".join(str(slots[slot]).split()[-len(name.split()) :])
        if slots != reading.slots:
            mended[intent] = replace(reading, slots=slots)
    return mended


def renamed_apart(
    slot_readings: dict[str, SlotReading], wording: Wording, known: Names
) -> dict[str, SlotReading]:
    """A rename whose two names were said side by side ("call the tea corner tea nook"), cut
    after the longest learned name they begin with rather than after the first word."""
    reading = slot_readings.get("rename")
    if reading is None or "name" not in reading.slots or "new_name" not in reading.slots:
        return slot_readings
    name, new_name = str(reading.slots["name"]), str(reading.slots["new_name"])
    side_by_side = f"{name} {new_name}".casefold()
    if name.casefold() in known.folded or side_by_side not in wording.typed.casefold():
        return slot_readings
    words = side_by_side.split(" ")
    typed = f"{name} {new_name}".split(" ")
    for k in range(len(words) - 1, 0, -1):
        if " ".join(words[:k]) in known.folded:
            rest = clean_name(" ".join(typed[k:]).lstrip("-=>: ")).split(" ")
            while len(rest) > 1 and rest[0].casefold() in ARTICLES | DEMONSTRATIVES:
                rest = rest[1:]  # "call the tea corner the tea nook": not "the tea nook"
            new = " ".join(rest)
            slots = {**reading.slots, "name": " ".join(typed[:k]), "new_name": new}
            return {**slot_readings, "rename": replace(reading, slots=slots)}
    return slot_readings


def _known_ending(said: str, known: Names) -> str | None:
    """The longest learned name that the phrase `said` ends in, after a word boundary."""
    words = said.split()
    return next(
        (" ".join(words[k:]) for k in range(1, len(words)) if " ".join(words[k:]) in known.folded),
        None,
    )


STAND_INS = frozenset(
    {"one", "ones", "thing", "things", "object", "objects", "item", "items", "it", "them"}
)
"""Words that stand for an object without naming its kind ("the red one")."""


_OBJECT_ID = re.compile(r"[a-z]\d*")


def names_a_thing(*phrases: str | None, things: frozenset[str]) -> bool:
    """Whether the object and landmark phrases have a word for something on a table: a kind
    of thing, even misspelt ("bok"), an object id ("B2"), or a word standing for one. No
    phrase at all names nothing to check, so it passes."""
    said = " ".join(p for p in phrases if p).casefold().split()
    return (
        not said
        or bool(set(said) & (things | STAND_INS))
        or any(_OBJECT_ID.fullmatch(word) for word in said)
        or any(len(word) > 2 and _misspelt_thing(word, things) for word in said)
    )


def _misspelt_thing(word: str, things: frozenset[str]) -> bool:
    from rapidfuzz import process  # noqa: PLC0415 - loaded with the first unknown word
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    near = process.extract(word, things, scorer=OSA.distance, score_cutoff=1, limit=3)
    return any(is_slip(word, str(thing)) for thing, _, _ in near)


def clean_name(raw: str) -> str:
    """A scene name as the person wrote it, without quotes or white space at its ends."""
    return " ".join(raw.split()).strip("\"'`\u201c\u201d\u2018\u2019").strip()
