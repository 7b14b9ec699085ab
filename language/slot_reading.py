"""Reading slots: the language's examples as templates (slot_templates.py) matched against an
utterance.

Anything before a template is allowed ("ok robot, could you forget the cafe"). The template
that matches with the most of its own words wins; free slots (names, object phrases) are then
cut from the typed text, without the articles and fillers at their ends, and the others
(places, directions, numbers) are read as their vocabulary's values.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from scenechat.language.description import FREE_SLOTS, Form
from scenechat.language.slot_templates import (
    ARTICLES,
    DEMONSTRATIVES,
    TAIL,
    Template,
    Templates,
)
from scenechat.language.slot_values import word_slot
from scenechat.language.wording import Wording

EDGE_FILLERS = frozenset(
    {"please", "thanks", "now", "again", "then", "robot", "ok", "so", "just", "one", "ones"}
)
"""Words that are never the first or last word of a name or an object phrase."""
OBJECT_SLOTS = frozenset({"object", "landmark"})
TAIL_COST = 0.5
"""An edit may end in a few words its template does not have ("move C right again", "shift
C2 back a little bit"); each costs the template this much of its fit."""
LEAST_FIT = -1.5
"""A template reading whose free slots swallowed this many more words of the language than
the template has of its own ("how similar is this to" read as a scene "similar is this
to") is no reading."""
SWALLOWED_COST = 0.75
"""What a word of the language inside a name or object phrase costs a template's fit."""
LEADING_WORDS = frozenset(
    {"scene", "setup", "arrangement", "layout", "called", "named", "one", "thing"}
    | {"is", "are", "was", "were", "do", "does", "did", "has", "have", "had"}
)
"""Words before a name that are not part of it ("the scene called library", "this setup the
office desk", "where did the blue mug end up"), unless they are all there is."""
PRONOUNS = frozenset({"it", "this", "that", "them", "these", "those", "one", "here", "there"})
NEVER_FIRST_IN_A_NAME = frozenset(
    {"me", "us", "you", "him", "them", "i", "we"}
    | {"to", "for", "with", "about", "from", "of", "at", "by", "into"}
)
"""A scene name is a noun phrase: it never starts with a person or a preposition ("teach me
some spanish", "remember to call the dentist" name no scene)."""
NAME_SLOTS = frozenset({"name", "other", "new_name"})
FUNCTION_WORDS = (
    ARTICLES
    | DEMONSTRATIVES
    | PRONOUNS
    | frozenset(
        {
            "is",
            "are",
            "was",
            "be",
            "to",
            "of",
            "in",
            "on",
            "at",
            "for",
            "with",
            "and",
            "or",
            "me",
            "you",
            "i",
            "we",
            "what",
            "where",
            "which",
            "who",
            "how",
            "do",
            "does",
            "did",
            "can",
            "could",
            "would",
            "will",
        }
    )
)
"""A name or object phrase of these words alone names nothing."""
TRAILING_PHRASES = (
    ("for", "me"),
    ("from", "memory"),
    ("from", "your", "memory"),
    ("thank", "you"),
    ("scene",),
    ("from", "the", "table"),
    ("off", "the", "table"),
    ("any", "more"),
    ("anymore",),
    ("to", "you"),
    ("for", "you"),
    ("entirely",),
    ("thing",),
    ("at", "all"),
    ("from", "now", "on"),
    ("instead",),
    ("right", "now"),
    ("end", "up"),
    ("go",),
    ("on", "the", "table"),
    ("too",),
    ("lol",),
    ("right", "there"),
    ("as", "well"),
)


@dataclass(frozen=True, slots=True)
class SlotReading:
    """What a template read: the form, its slots, and how much of the utterance it explained."""

    form: Form
    slots: Mapping[str, Any]
    literal_words: int
    fit: float
    """Its own words, less the language's words its free slots swallowed: the best fit wins."""
    slot_words: frozenset[int] = frozenset()
    """The utterance's words (by index) inside names and object phrases: never corrected."""


def read_slots(
    wording: Wording,
    intents: Sequence[str],
    *,
    language: frozenset[str],
    templates: Templates,
    things: frozenset[str],
) -> dict[str, SlotReading]:
    """For each of `intents`, the best template reading of the utterance (if any matched):
    the one with most of its own words, less the `language` words its free slots took."""
    kept = [i for i, w in enumerate(wording.words) if w.text != "please"]
    text = " ".join(wording.words[i].text for i in kept) + " "
    starts = _word_starts(text)
    present = frozenset(text.split())
    best: dict[str, SlotReading] = {}
    for intent in intents:
        known = templates.get(intent)
        reading = _best_reading(
            wording,
            known.candidates(present) if known is not None else [],
            text,
            starts,
            kept,
            present=present,
            language=language,
            templates=templates,
            objects=things,
        )
        if reading is not None:
            best[intent] = reading
    return best


def _best_reading(
    wording: Wording,
    candidates: Sequence[Template],
    text: str,
    starts: list[int],
    kept: list[int],
    *,
    present: frozenset[str],
    language: frozenset[str],
    templates: Templates,
    objects: frozenset[str],
) -> SlotReading | None:
    best: SlotReading | None = None
    for template in candidates:
        if best is not None and best.fit >= template.literal_words:
            break  # most specific first: no later template can fit better
        if not template.needs <= present:
            continue
        match = templates.pattern(template).fullmatch(text)
        if match is None:
            continue
        slots = _slots(wording, match, starts, kept)
        if slots is None:
            continue
        inside = frozenset(
            kept[k]
            for name, value in match.groupdict().items()
            if value is not None and name in FREE_SLOTS
            for k in range(starts.index(match.start(name)), starts.index(match.start(name))
                           + value.count(" ") + 1)
        )  # fmt: skip
        groups = match.groupdict()
        swallowed = sum(
            word in language
            and word not in ARTICLES
            and not (name in OBJECT_SLOTS and (word in objects or word in PHRASE_WORDS))
            for name in FREE_SLOTS & slots.keys()
            for word in str(slots[name]).casefold().split()
        )  # what the slot kept, not what its clause's comma cut off; an object word in an
        # object phrase is where it belongs
        fit = template.literal_words - SWALLOWED_COST * swallowed
        fit -= TAIL_COST * len((groups.get(TAIL) or "").split())
        if fit < LEAST_FIT:
            continue
        if best is None or fit > best.fit:
            fixed = template.form.fixed
            best = SlotReading(
                template.form, {**fixed, **slots}, template.literal_words, fit, inside
            )
    return best


def _word_starts(text: str) -> list[int]:
    return [m.start() for m in re.finditer(r"\S+", text)]


def _slots(
    wording: Wording, match: re.Match[str], starts: list[int], kept: list[int]
) -> dict[str, Any] | None:
    slots: dict[str, Any] = {}
    for name, value in match.groupdict().items():
        if value is None or name == TAIL:
            continue
        if name in FREE_SLOTS:
            first = starts.index(match.start(name))
            last = first + value.count(" ")
            indices = kept[first : last + 1]
            if name in NAME_SLOTS:
                indices = _before_a_clause(wording, indices)
            cut = trimmed(wording, indices, pointing=name in OBJECT_SLOTS)
            if cut is None or (
                name in NAME_SLOTS and cut.split()[0].casefold() in NEVER_FIRST_IN_A_NAME
            ):
                return None
            slots[name] = cut
        else:
            slots.update(word_slot(name, value))
    return slots


def trimmed(wording: Wording, indices: list[int], *, pointing: bool = False) -> str | None:
    """The typed words at `indices`, without articles and fillers at either end, up to a
    clause's comma ("a breakfast table, please remember it"); never only a pronoun, except
    for an object phrase (`pointing`): "move it left", "remove that one", "swap them"."""
    indices = _first_clause(wording, indices)
    words = [wording.words[i].text for i in indices]
    if pointing and (_POINTER.fullmatch(" ".join(words)) or _ONE_OF.match(" ".join(words))):
        return wording.span(indices[0], indices[-1]).strip(" \"'`?!.,;:")
    before = indices[0] - 1
    pointed = before >= 0 and wording.words[before].text in _POINTING_WORDS
    if pointing and words in (["one"], ["ones"]) and pointed:
        return wording.span(before, indices[-1]).strip(" \"'`?!.,;:")  # "remove that one"
    while words and (
        words[0] in ARTICLES | DEMONSTRATIVES
        or words[0] in EDGE_FILLERS
        or (words[0] in LEADING_WORDS and len(words) > 1)
    ):
        words, indices = words[1:], indices[1:]
    trimmed = True
    while words and trimmed:
        trimmed = False
        if words[-1] in EDGE_FILLERS:
            words, indices, trimmed = words[:-1], indices[:-1], True
        for tail in TRAILING_PHRASES:
            if len(words) > len(tail) and tuple(words[-len(tail) :]) == tail:
                words, indices, trimmed = words[: -len(tail)], indices[: -len(tail)], True
    if not indices or all(word in FUNCTION_WORDS for word in words):
        return None  # "where is the": no object named yet
    typed = wording.span(indices[0], indices[-1]).strip(" \"'`\u201c\u201d\u2018\u2019?!.,;:")
    return typed[:-2] if typed.endswith(("'s", "\u2019s")) and len(typed) > 2 else typed


PHRASE_WORDS = frozenset(
    {"both", "all", "two", "three", "first", "second", "third", "fourth", "last", "left",
     "right", "leftmost", "rightmost", "middle", "centre", "center", "front", "back", "other",
     "from", "of", "on", "at", "in", "and", "between", "next", "to", "near", "nearest",
     "closest", "furthest", "farthest", "far", "behind", "side", "end", "one", "ones"}
)  # fmt: skip
"""Words an object phrase picks its object out by ("the second book from the left"): part of
the phrase, not words of the language it swallowed."""
_ONE_OF = re.compile(r"(?:one|either|any|neither) of \S")
"""One of several, not which: "remove one of the books" asks which."""
_POINTING_WORDS = frozenset({"that", "this", "those", "these", "other"})
_POINTER = re.compile(
    r"it|them|that|this|those|these|(?:that|this|the other|the same) ones?|the other|"
    r"(?:both|all) of them|(?:the )?(?:two|both) (?:of them|ones)"
)
"""An object phrase that points back at what was said before instead of naming a kind."""


_CLAUSE_OPENERS = frozenset(
    {"if", "before", "after", "because", "since", "when", "while", "though", "although",
     "unless", "until"}
)  # fmt: skip
"""Words that open a clause after a name ("as" does not: "save this as my desk")."""
_CLAUSE_SUBJECTS = frozenset(
    {"i", "you", "he", "she", "it", "we", "they", "that", "this", "there", "my", "your", "the",
     "its", "it's", "i'm", "you're", "we're", "they're", "she's", "he's"}
)  # fmt: skip


def _before_a_clause(wording: Wording, indices: list[int]) -> list[int]:
    """A name's words up to a clause that follows it ("creative desk before she sees it",
    "sewing table if it isn't too much bother"): a conjunction and then a subject."""
    words = [wording.words[i].text for i in indices]
    for k in range(1, len(words) - 1):
        if words[k] in _CLAUSE_OPENERS and words[k + 1] in _CLAUSE_SUBJECTS:
            return indices[:k]
    return indices


_CLAUSE_MARKS = (",", ";", ".", "?", "!")
"""What ends a clause between two words: a name never runs on past one ("writing bureau?
Thank you ever so much")."""


def _first_clause(wording: Wording, indices: list[int]) -> list[int]:
    """The words up to the first mark that ends a clause typed between them."""
    for k in range(1, len(indices)):
        between = wording.typed[wording.words[indices[k - 1]].end : wording.words[indices[k]].start]
        if any(mark in between for mark in _CLAUSE_MARKS):
            return indices[:k]
    return indices
