"""Learned scene names in what a person said: a name phrase that a template cut is resolved
against the names the robot has learned.

- a name phrase that ends in, holds or is part of a learned name the person said is that name;
  two names said side by side in a rename are cut after the learned one;
- a question about learned scenes that no template read takes the learned names it says, in
  order ("I wonder how close this is to the library"), and a rename the name after "called";
- words saying how a scene is named ("saved as", "what I'd call") are not its name.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import replace

from scenechat.language.description import Form
from scenechat.language.reading_model import Names
from scenechat.language.request import Intent
from scenechat.language.slot_reading import SlotReading, trimmed
from scenechat.language.slot_templates import ARTICLES, DEMONSTRATIVES
from scenechat.language.wording import Wording, words_of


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
            # "call the tea corner the tea nook": not "the tea nook"
            new = " ".join(_without_leading(rest, ARTICLES | DEMONSTRATIVES))
            slots = {**reading.slots, "name": " ".join(typed[:k]), "new_name": new}
            return {**slot_readings, "rename": replace(reading, slots=slots)}
    return slot_readings


FOUND_NAME_FIT = 0.0
"""How well a reading from learned names alone fits: less than any template that matched."""
NAMES_SAID_FORMS: dict[Intent, tuple[str, str]] = {
    "similarity": ("similarity_current", "similarity_pair"),
    "explain": ("explain_why", "explain_why"),
    "forget": ("forget", ""),
}
"""Intents whose slots are learned names, and the form a reading of one and of two is."""


Spans = list[tuple[int, int]]
"""Where whole learned names stand in an utterance: (first, last) word, in order."""


def learned_spans(wording: Wording, known: Names) -> Spans:
    """Where whole learned names stand in the utterance, longest first at each place, not
    overlapping (found once per utterance; the steps below share them)."""
    words = [w.text for w in wording.words]
    spans, i = [], 0
    while i < len(words):
        length = known.longest_at(words, i)
        if not length:
            i += 1
            continue
        spans.append((i, i + length - 1))
        i += length
    return spans


def snapped_to_names(
    slot_readings: dict[str, SlotReading],
    wording: Wording,
    known: Names,
    *,
    spans: Spans,
    about: Collection[Intent],
) -> dict[str, SlotReading]:
    """Readings about learned scenes whose name phrase is not a learned name but holds one the
    utterance says, or is part of one, with that name: a template cut "tea room basically the"
    or "desk" (of "zen desk rename to calm desk") where the person said a learned name."""
    said_names = [wording.span(first, last) for first, last in spans]
    if not said_names:
        return slot_readings
    mended = dict(slot_readings)
    for intent, reading in slot_readings.items():
        if intent not in about:
            continue
        slots = dict(reading.slots)
        for slot in ("name", "other"):
            said = str(slots.get(slot, ""))
            if said and said.casefold() not in known.folded:
                snapped = _snapped(said, said_names)
                slots[slot] = snapped if snapped is not None else said
        if slots != reading.slots and slots.get("name") != slots.get("other"):
            mended[intent] = replace(reading, slots=slots)
    return mended


def _snapped(said: str, said_names: list[str]) -> str | None:
    """The learned name said inside the phrase (the longest), or the one learned name that
    holds the whole phrase."""
    phrase = f" {' '.join(said.casefold().split())} "
    inside = [n for n in said_names if f" {n.casefold()} " in phrase]
    if inside:
        return max(inside, key=len)
    holding = [n for n in said_names if phrase in f" {n.casefold()} "]
    return holding[0] if len(holding) == 1 else None


LEAD_INS = frozenset({"as", "called", "named"})
"""Words after which a name starts: "this should be known as cup parade", "saved as X"."""
LEAD_IN_VERBS = frozenset({"call", "name"})
"""And these, after a word of the language ("what I'd call my reading corner"): alone
they may begin a name ("name tag corner")."""
NAMED_SLOTS = ("name", "other", "new_name")


def after_lead_ins(
    slot_readings: dict[str, SlotReading], known: Names, *, language: frozenset[str]
) -> dict[str, SlotReading]:
    """Names that begin with words of the language up to "as" ("known as cup parade",
    "it as maths homework"), without them: those words say how it is named, not the name."""
    mended = dict(slot_readings)
    for intent, reading in slot_readings.items():
        slots = dict(reading.slots)
        for slot in NAMED_SLOTS:
            said = str(slots.get(slot, ""))
            if said and said.casefold() not in known.folded:
                slots[slot] = _after_lead_in(said, language)
        if slots != reading.slots:
            mended[intent] = replace(reading, slots=slots)
    return mended


def _after_lead_in(said: str, language: frozenset[str]) -> str:
    words = said.split(" ")
    folded = [clean_name(w).casefold() for w in words]
    for k in range(min(len(words) - 1, MAX_LEAD_IN), 0, -1):
        leads = folded[k - 1] in LEAD_INS or (k > 1 and folded[k - 1] in LEAD_IN_VERBS)
        if leads and all(_of_language(w, language) for w in folded[:k]):
            rest = clean_name(" ".join(words[k:])).split(" ")
            return " ".join(_without_leading(rest, ARTICLES))
    return said


MAX_LEAD_IN = 5


def _of_language(typed: str, language: frozenset[str]) -> bool:
    """Whether a typed word is the language's, spelt out ("i'd" is "i would")."""
    plain = words_of(typed, language=frozenset(), fix=False).words
    return bool(plain) and all(w.text in language for w in plain)


def with_names_said(
    slot_readings: dict[str, SlotReading],
    wording: Wording,
    *,
    spans: Spans,
    intents: Collection[Intent],
    forms: Sequence[Form],
) -> dict[str, SlotReading]:
    """For likely intents about learned scenes that no template could read, the learned names
    the utterance says, in order: "I wonder how close this is to the library" compares with
    the library however the question was put. A name is a name only as a whole learned name."""
    wanted = [i for i in intents if i in NAMES_SAID_FORMS and i not in slot_readings]
    if not wanted or not spans or len(spans) > 2:
        return slot_readings
    mended = dict(slot_readings)
    for intent in wanted:
        form = _form(forms, NAMES_SAID_FORMS[intent][len(spans) - 1])
        if form is None:
            continue
        said = [clean_name(wording.span(first, last)) for first, last in spans]
        slots = dict(zip(("name", "other"), said, strict=False))
        inside = frozenset(k for first, last in spans for k in range(first, last + 1))
        mended[intent] = SlotReading(form, {**form.fixed, **slots}, 0, FOUND_NAME_FIT, inside)
    return mended


RENAMED_TO = frozenset({"to", "as", "called", "named", "into"})
"""Words after a learned name that the new name follows ("... were called the book nook")."""


def renamed_after_name(
    slot_readings: dict[str, SlotReading],
    wording: Wording,
    *,
    spans: Spans,
    intents: Collection[Intent],
    forms: Sequence[Form],
) -> dict[str, SlotReading]:
    """A likely rename no template read, of the one learned name it says, to what follows the
    first of `RENAMED_TO` after it: "I'd rather the reading corner were called the book nook"."""
    if "rename" not in intents or "rename" in slot_readings:
        return slot_readings
    form = _form(forms, "rename")
    if len(spans) != 1 or form is None:
        return slot_readings
    first, last = spans[0]
    after = [k for k in range(last + 1, len(wording.words)) if wording.words[k].text in RENAMED_TO]
    if not after or after[0] + 1 >= len(wording.words):
        return slot_readings
    new = list(range(after[0] + 1, len(wording.words)))
    new_name = trimmed(wording, new)
    if not new_name:
        return slot_readings
    slots = {"name": clean_name(wording.span(first, last)), "new_name": new_name}
    inside = frozenset(range(first, last + 1)) | frozenset(new)
    reading = SlotReading(form, {**form.fixed, **slots}, 0, FOUND_NAME_FIT, inside)
    return {**slot_readings, "rename": reading}


def _without_leading(words: list[str], drop: frozenset[str]) -> list[str]:
    """`words` without the `drop` words they begin with, never all of them."""
    while len(words) > 1 and words[0].casefold() in drop:
        words = words[1:]
    return words


def _form(forms: Sequence[Form], form_id: str) -> Form | None:
    return next((f for f in forms if f.id == form_id), None)


def _known_ending(said: str, known: Names) -> str | None:
    """The longest learned name that the phrase `said` ends in, after a word boundary."""
    words = said.split()
    return next(
        (" ".join(words[k:]) for k in range(1, len(words)) if " ".join(words[k:]) in known.folded),
        None,
    )


def clean_name(raw: str) -> str:
    """A scene name as the person wrote it, without quotes or white space at its ends."""
    return " ".join(raw.split()).strip("\"'`\u201c\u201d\u2018\u2019").strip()
