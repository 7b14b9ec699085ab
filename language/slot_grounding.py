"""Slots resolved against what exists: the learned scene names and the things on a table.

A template cuts a slot by the words around it; what the words name is decided here, step by
step (`grounded`): the learned names first (name_grounding.py), then
- "the table" or "the current layout" compared with a scene is the table in front of the robot;
- an object phrase is cut to the words that name things ("could you shift the plate" ->
  "plate"), and one with no word for anything a table holds ("Rome") is not about the table.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Sequence
from dataclasses import replace

from scenechat.language.description import Form
from scenechat.language.name_grounding import (
    after_lead_ins,
    ending_in_names,
    learned_spans,
    renamed_after_name,
    renamed_apart,
    snapped_to_names,
    with_names_said,
)
from scenechat.language.reading_model import Names
from scenechat.language.request import Intent
from scenechat.language.slot_reading import SlotReading
from scenechat.language.slot_templates import ARTICLES, DEMONSTRATIVES
from scenechat.language.wording import Wording, is_slip


def grounded(
    slot_readings: dict[str, SlotReading],
    wording: Wording,
    known: Names,
    *,
    things: frozenset[str],
    language: frozenset[str],
    about: Collection[Intent],
    likely: Collection[Intent],
    forms: Sequence[Form],
) -> dict[str, SlotReading]:
    """The templates' readings with their slots resolved against what exists, every step
    below in turn; `about` are the intents about learned scenes, `likely` those to read."""
    readings = ending_in_names(slot_readings, known, about=about)
    readings = renamed_apart(readings, wording, known)
    readings = objects_cut_to_things(readings, things=things, language=language)
    readings = this_table_compared(readings, known)
    readings = after_lead_ins(readings, known, language=language)
    spans = learned_spans(wording, known)
    readings = snapped_to_names(readings, wording, known, spans=spans, about=about)
    readings = with_names_said(readings, wording, spans=spans, intents=likely, forms=forms)
    return renamed_after_name(readings, wording, spans=spans, intents=likely, forms=forms)


THIS_TABLE = frozenset(
    {"table", "current", "present", "this", "it", "here", "now", "layout", "arrangement",
     "setup", "set", "up", "scene", "configuration", "one", "what", "you", "see", "are",
     "seeing", "looking", "at", "in", "front", "of", "the", "whole", "thing", "desk"}
)  # fmt: skip
"""Words that, all together, say the table in front of the robot ("the current layout")."""


def this_table_compared(
    slot_readings: dict[str, SlotReading], known: Names
) -> dict[str, SlotReading]:
    """A comparison of two scenes one of which is the table in front of the robot ("how close
    is the table to the library"): the current table compared with the other."""
    reading = slot_readings.get("similarity")
    if reading is None or "other" not in reading.slots:
        return slot_readings
    name, other = str(reading.slots["name"]), str(reading.slots["other"])
    for here, scene in ((name, other), (other, name)):
        words = set(here.casefold().split())
        if here.casefold() not in known.folded and words <= THIS_TABLE:
            slots = {k: v for k, v in reading.slots.items() if k != "other"} | {"name": scene}
            return {**slot_readings, "similarity": replace(reading, slots=slots)}
    return slot_readings


OBJECT_PHRASES = ("object", "landmark")


def objects_cut_to_things(
    slot_readings: dict[str, SlotReading], *, things: frozenset[str], language: frozenset[str]
) -> dict[str, SlotReading]:
    """Object phrases cut to the words that name a thing: not "you shift the plate" but
    "plate", not "c2 back" or "notebook been put" but "c2" and "notebook". Only words of the
    language are cut after the thing: "book nook" is something else than a book. A phrase
    that goes on to another thing ("book left of the cup") is whole; one that names none is
    left."""
    mended = dict(slot_readings)
    for intent, reading in slot_readings.items():
        slots = dict(reading.slots)
        for slot in OBJECT_PHRASES:
            said = slots.get(slot)
            if isinstance(said, str):
                slots[slot] = _cut_to_things(said, things, language)
        if slots != reading.slots:
            mended[intent] = replace(reading, slots=slots)
    return mended


def _names_thing(word: str, things: frozenset[str]) -> bool:
    return word in things or word in STAND_INS or _OBJECT_ID.fullmatch(word) is not None


def _cut_to_things(said: str, things: frozenset[str], language: frozenset[str]) -> str:
    words = said.split(" ")
    folded = [w.casefold().strip(".,!?") for w in words]
    marks = [
        k for k, w in enumerate(folded) if _names_thing(w, things) and w not in ARTICLES
    ]  # "a" is an article before it is object A
    if not marks:
        return said
    last = marks[-1]
    tail = " ".join(folded[last + 1 :])
    said_after = [w for w in folded[last + 1 :] if not _MEASURE.fullmatch(w)]
    if not all(w in language for w in said_after) or _MODIFIER_TAIL.match(tail):
        last = len(words) - 1  # "book nook", "book on the left": what is meant goes on
    first = 0
    for k in range(1, marks[0]):
        if folded[k] in ARTICLES | DEMONSTRATIVES:
            first = k + 1  # "i'd like a bowl": what comes after the last article before it
    if first >= 3 and folded[first - 2] == "of" and folded[first - 3] in _ONE_OF:
        first -= 3  # "one of the books" is one book, not the books
    if first and folded[first - 1] in _POINTING and folded[first:] in (["one"], ["ones"]):
        first -= 1  # "that one", "the other one": the pointing word is the reference
    return " ".join(words[first : last + 1]) or said


_MODIFIER_TAIL = re.compile(
    r"(?:on|to|at|in|from|towards?|nearest|closest)\s+(?:the\s+)?(?:very\s+|far\s+)?"
    r"(?:left|right|middle|centre|center|front|back|end|rear|side)\b"
)
"""What may follow the thing in an object phrase and picks it out: a side or an end ("the book
on the left", "the cup at the back", "the second one from the right")."""
_MEASURE = re.compile(
    r"\d+(?:\.\d+)?|cm|m|mm|centimet(?:er|re)s?|met(?:er|re)s?|inch(?:es)?|"
    r"one|two|three|four|five|six|seven|eight|nine|ten|fifteen|twenty|thirty|forty|fifty|"
    r"for|to|by|um|uh"
)
"""A distance after the thing ("b 3 cm back", "cup twenty centimetres"): not part of it."""
_ONE_OF = frozenset({"one", "either", "any", "neither"})
_POINTING = frozenset({"that", "this", "other", "those", "these"})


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
        or any(_names_thing(word, things) for word in said)
        or any(len(word) > 2 and _misspelt_thing(word, things) for word in said)
    )


def _misspelt_thing(word: str, things: frozenset[str]) -> bool:
    from rapidfuzz import process  # noqa: PLC0415 - loaded with the first unknown word
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    near = process.extract(word, things, scorer=OSA.distance, score_cutoff=1, limit=3)
    return any(is_slip(word, str(thing)) for thing, _, _ in near)
