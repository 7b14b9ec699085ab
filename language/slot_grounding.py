"""Slots resolved against what exists: the learned scene names and the things on a table.

A template cuts a slot by the words around it; what the words name is decided here, step by
step (`grounded`):
- a name phrase that ends in, holds or is part of a learned name the person said is that name;
  two names said side by side in a rename are cut after the learned one;
- a question about learned scenes that no template read takes the learned names it says, in
  order ("I wonder how close this is to the library"), and a rename the name after "called";
- words saying how a scene is named ("saved as", "what I'd call") are not its name;
- "the table" or "the current layout" compared with a scene is the table in front of the robot;
- an object phrase is cut to the words that name things ("could you shift the plate" ->
  "plate"), and one with no word for anything a table holds ("Rome") is not about the table.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Sequence
from dataclasses import replace

from scenechat.grounding import within_edits
from scenechat.language.description import Form
from scenechat.language.name_index import Names
from scenechat.language.request import Intent
from scenechat.language.slot_spans import ARTICLES, DEMONSTRATIVES, trimmed
from scenechat.language.slot_templates import TemplateMatch
from scenechat.language.wording import Wording, is_slip, words_of


def grounded(
    matches: dict[str, TemplateMatch],
    wording: Wording,
    known: Names,
    *,
    things: frozenset[str],
    language: frozenset[str],
    about: Collection[Intent],
    likely: Collection[Intent],
    forms: Sequence[Form],
) -> dict[str, TemplateMatch]:
    """The templates' readings with their slots resolved against what exists, every step
    below in turn; `about` are the intents about learned scenes, `likely` those to read."""
    readings = ending_in_names(matches, known, about=about)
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
    matches: dict[str, TemplateMatch], known: Names
) -> dict[str, TemplateMatch]:
    """A comparison of two scenes one of which is the table in front of the robot ("how close
    is the table to the library"): the current table compared with the other."""
    matched = matches.get("similarity")
    if matched is None or "other" not in matched.slots:
        return matches
    name, other = str(matched.slots["name"]), str(matched.slots["other"])
    for here, scene in ((name, other), (other, name)):
        words = set(here.casefold().split())
        if here.casefold() not in known.folded and words <= THIS_TABLE:
            slots = {k: v for k, v in matched.slots.items() if k != "other"} | {"name": scene}
            return {**matches, "similarity": replace(matched, slots=slots)}
    return matches


OBJECT_PHRASES = ("object", "landmark")


def objects_cut_to_things(
    matches: dict[str, TemplateMatch], *, things: frozenset[str], language: frozenset[str]
) -> dict[str, TemplateMatch]:
    """Object phrases cut to the words that name a thing: not "you shift the plate" but
    "plate", not "c2 back" or "notebook been put" but "c2" and "notebook". Only words of the
    language are cut after the thing: "book nook" is something else than a book. A phrase
    that goes on to another thing ("book left of the cup") is whole; one that names none is
    left."""
    mended = dict(matches)
    for intent, matched in matches.items():
        slots = dict(matched.slots)
        for slot in OBJECT_PHRASES:
            said = slots.get(slot)
            if isinstance(said, str):
                slots[slot] = cut_to_things(said, things, language)
        if slots != matched.slots:
            mended[intent] = replace(matched, slots=slots)
    return mended


def _names_thing(word: str, things: frozenset[str]) -> bool:
    return word in things or word in STAND_INS or _OBJECT_ID.fullmatch(word) is not None


def cut_to_things(said: str, things: frozenset[str], language: frozenset[str]) -> str:
    words = said.split(" ")
    folded = [w.casefold().strip(".,!?") for w in words]
    marks = [
        k
        for k, w in enumerate(folded)
        if _names_thing(w, things)
        and (w not in ARTICLES or (k > 0 and w in things and folded[k - 1] in things))
    ]  # "a" is an article before it is object A, unless a kind said it is ("book A")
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
    near = within_edits(word, things, most_edits=1, limit=3)
    return any(is_slip(word, thing) for thing, _ in near)


# -- learned names -------------------------------------------------------------------------
def ending_in_names(
    matches: dict[str, TemplateMatch], known: Names, *, about: Collection[Intent]
) -> dict[str, TemplateMatch]:
    """Readings about learned scenes whose name phrase is not a learned name but ends in one,
    with that name: in "is this anything like a breakfast table" the template of "is this a
    [breakfast table](name)" took "anything like a breakfast table" for the name."""
    mended = dict(matches)
    for intent, matched in matches.items():
        if intent not in about:
            continue
        slots = dict(matched.slots)
        for slot in ("name", "other"):
            said = str(slots.get(slot, "")).casefold()
            if said and said not in known.folded and (name := _known_ending(said, known)):
                slots[slot] = " ".join(str(slots[slot]).split()[-len(name.split()) :])
        if slots != matched.slots:
            mended[intent] = replace(matched, slots=slots)
    return mended


def renamed_apart(
    matches: dict[str, TemplateMatch], wording: Wording, known: Names
) -> dict[str, TemplateMatch]:
    """A rename whose two names were said side by side ("call the tea corner tea nook"), cut
    after the longest learned name they begin with rather than after the first word."""
    matched = matches.get("rename")
    if matched is None or "name" not in matched.slots or "new_name" not in matched.slots:
        return matches
    name, new_name = str(matched.slots["name"]), str(matched.slots["new_name"])
    side_by_side = f"{name} {new_name}".casefold()
    if name.casefold() in known.folded or side_by_side not in wording.typed.casefold():
        return matches
    words = side_by_side.split(" ")
    typed = f"{name} {new_name}".split(" ")
    for k in range(len(words) - 1, 0, -1):
        if " ".join(words[:k]) in known.folded:
            rest = clean_name(" ".join(typed[k:]).lstrip("-=>: ")).split(" ")
            # "call the tea corner the tea nook": not "the tea nook"
            new = " ".join(_without_leading(rest, ARTICLES | DEMONSTRATIVES))
            slots = {**matched.slots, "name": " ".join(typed[:k]), "new_name": new}
            return {**matches, "rename": replace(matched, slots=slots)}
    return matches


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
    matches: dict[str, TemplateMatch],
    wording: Wording,
    known: Names,
    *,
    spans: Spans,
    about: Collection[Intent],
) -> dict[str, TemplateMatch]:
    """Readings about learned scenes whose name phrase is not a learned name but holds one the
    utterance says, or is part of one, with that name: a template cut "tea room basically the"
    or "desk" (of "zen desk rename to calm desk") where the person said a learned name."""
    said_names = [wording.span(first, last) for first, last in spans]
    if not said_names:
        return matches
    mended = dict(matches)
    for intent, matched in matches.items():
        if intent not in about:
            continue
        slots = dict(matched.slots)
        for slot in ("name", "other"):
            said = str(slots.get(slot, ""))
            if said and said.casefold() not in known.folded:
                snapped = _snapped(said, said_names)
                slots[slot] = snapped if snapped is not None else said
        if slots != matched.slots and slots.get("name") != slots.get("other"):
            mended[intent] = replace(matched, slots=slots)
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
    matches: dict[str, TemplateMatch], known: Names, *, language: frozenset[str]
) -> dict[str, TemplateMatch]:
    """Names that begin with words of the language up to "as" ("known as cup parade",
    "it as maths homework"), without them: those words say how it is named, not the name."""
    mended = dict(matches)
    for intent, matched in matches.items():
        slots = dict(matched.slots)
        for slot in NAMED_SLOTS:
            said = str(slots.get(slot, ""))
            if said and said.casefold() not in known.folded:
                slots[slot] = name_after_lead_in(said, language)
        if slots != matched.slots:
            mended[intent] = replace(matched, slots=slots)
    return mended


def name_after_lead_in(said: str, language: frozenset[str]) -> str:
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
    matches: dict[str, TemplateMatch],
    wording: Wording,
    *,
    spans: Spans,
    intents: Collection[Intent],
    forms: Sequence[Form],
) -> dict[str, TemplateMatch]:
    """For likely intents about learned scenes that no template could read, the learned names
    the utterance says, in order: "I wonder how close this is to the library" compares with
    the library however the question was put. A name is a name only as a whole learned name."""
    wanted = [i for i in intents if i in NAMES_SAID_FORMS and i not in matches]
    if not wanted or not spans or len(spans) > 2:
        return matches
    mended = dict(matches)
    for intent in wanted:
        form = _form(forms, NAMES_SAID_FORMS[intent][len(spans) - 1])
        if form is None:
            continue
        said = [clean_name(wording.span(first, last)) for first, last in spans]
        slots = dict(zip(("name", "other"), said, strict=False))
        inside = frozenset(k for first, last in spans for k in range(first, last + 1))
        mended[intent] = TemplateMatch(form, {**form.fixed, **slots}, 0, FOUND_NAME_FIT, inside)
    return mended


RENAMED_TO = frozenset({"to", "as", "called", "named", "into"})
"""Words after a learned name that the new name follows ("... were called the book nook")."""


def renamed_after_name(
    matches: dict[str, TemplateMatch],
    wording: Wording,
    *,
    spans: Spans,
    intents: Collection[Intent],
    forms: Sequence[Form],
) -> dict[str, TemplateMatch]:
    """A likely rename no template read, of the one learned name it says, to what follows the
    first of `RENAMED_TO` after it: "I'd rather the reading corner were called the book nook"."""
    if "rename" not in intents or "rename" in matches:
        return matches
    form = _form(forms, "rename")
    if len(spans) != 1 or form is None:
        return matches
    first, last = spans[0]
    after = [k for k in range(last + 1, len(wording.words)) if wording.words[k].text in RENAMED_TO]
    if not after or after[0] + 1 >= len(wording.words):
        return matches
    new = list(range(after[0] + 1, len(wording.words)))
    new_name = trimmed(wording, new)
    if not new_name:
        return matches
    slots = {"name": clean_name(wording.span(first, last)), "new_name": new_name}
    inside = frozenset(range(first, last + 1)) | frozenset(new)
    matched = TemplateMatch(form, {**form.fixed, **slots}, 0, FOUND_NAME_FIT, inside)
    return {**matches, "rename": matched}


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
