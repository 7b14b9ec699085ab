"""The words of object phrases: the vocabulary `parse_object_phrase` reads, and what each word
says on its own.

Relation phrases ("left of", "on top of"), side words ("left", "rear", "leftmost", "on the far
left"), ordinals ("second", "2nd", "last"), counts and quantifiers ("both", "two", "all"),
empty heads ("one", "things"), pronouns and demonstratives, and the words that are dropped
(articles, fillers, relative-clause openings). Here are the tables and the word-level readings
(`tokens`, `ordinal_of`, `looks_like_id`, `is_plural_word`); how the words combine into an
`ObjectPhrase` is the parser's (`grounding/object_phrase.py`). Nothing here knows a table, a
type or an id.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Literal

Side = Literal["left", "right", "front", "back", "middle"]
"""The observer's sides: front is nearer the robot, back further away."""
Pronoun = Literal["it", "them", "other"]

RELATION_PHRASES: tuple[tuple[str, str], ...] = (
    ("in front of", "in_front_of"),
    ("left of", "left_of"),
    ("right of", "right_of"),
    ("to the left of", "left_of"),
    ("to the right of", "right_of"),
    ("on the left of", "left_of"),
    ("on the right of", "right_of"),
    ("behind", "behind"),
    ("in back of", "behind"),
    ("at the back of", "behind"),
    ("above", "above"),
    ("over", "above"),
    ("on", "above"),
    ("on top of", "above"),
    ("onto", "above"),
    ("atop", "above"),
    ("below", "below"),
    ("under", "below"),
    ("underneath", "below"),
    ("beneath", "below"),
    ("near", "near"),
    ("next to", "near"),
    ("beside", "near"),
    ("besides", "near"),
    ("by", "near"),
    ("close to", "near"),
)
"""Spoken places -> relation words: one vocabulary for referring ("the book left of the cup")
and for what people ask and tell ("what is under the plate?", "put a cup on the book").
Defined here, with the other words of object phrases; `grounding.referring` exports it too."""

LEADING_ARTICLE = re.compile(r"^(?:the|a|an|that|this)\s+", re.IGNORECASE)
"""An article or demonstrative opening a phrase, with its space ("the ", "that ")."""

# -- words dropped before reading --------------------------------------------------------------
ARTICLES = frozenset({"the", "a", "an"})
DEMONSTRATIVES: Mapping[str, str] = {"this": "it", "that": "it", "these": "them", "those": "them"}
"""Alone, a pronoun (the one each stands for); before a noun, an article."""
FILLERS = frozenset({"um", "umm", "uh", "uhh", "er", "erm", "hmm", "like", "please", "just"})
"""Words dropped wherever they are said."""
FILLER_RUNS: tuple[tuple[str, ...], ...] = (
    ("i", "mean"),
    ("you", "know"),
    ("kind", "of"),
    ("sort", "of"),
    ("over", "there"),
    ("over", "here"),
    ("there",),
    ("here",),
)
"""Runs of words dropped wherever they are said."""
RELATIVE_RUNS: tuple[tuple[str, ...], ...] = (
    ("that", "is"),
    ("that", "are"),
    ("which", "is"),
    ("which", "are"),
    ("who", "is"),
    ("that's",),
    ("which's",),
    ("sitting",),
    ("standing",),
    ("lying",),
)
"""A relative clause's opening, dropped after the first word: "the book that is on the left"."""

# -- sides -------------------------------------------------------------------------------------
SIDE_WORDS: Mapping[str, Side] = {
    "left": "left",
    "right": "right",
    "front": "front",
    "back": "back",
    "rear": "back",
    "middle": "middle",
    "centre": "middle",
    "center": "middle",
    "central": "middle",
}
"""Words that name a side, as adjectives ("the left book") or in places ("on the left")."""
ADJECTIVE_SIDES: Mapping[str, Side] = {
    "near": "front",
    "nearer": "front",
    "closer": "front",
    "far": "back",
    "farther": "back",
    "further": "back",
}
"""Before a noun, nearness is a side: "the near cup" is the front one."""
SUPERLATIVES: Mapping[str, Side] = {
    "leftmost": "left",
    "rightmost": "right",
    "frontmost": "front",
    "foremost": "front",
    "nearest": "front",
    "closest": "front",
    "backmost": "back",
    "rearmost": "back",
    "hindmost": "back",
    "furthest": "back",
    "farthest": "back",
    "middlemost": "middle",
    "centremost": "middle",
    "centermost": "middle",
}
"""A side said as a superlative (the phrase's `extreme` as well)."""
EXTREME_MODIFIERS = frozenset({"far", "very", "extreme", "furthest", "farthest", "most"})
"""Words that make a side extreme: "the far left", "on the very left", "furthest left"."""
SIDE_PREPOSITIONS = frozenset({"on", "at", "to", "in", "towards", "toward", "over", "by"})
"""Words that open a side place: "on the left", "at the back", "to the right"."""
SIDE_SUFFIXES = frozenset({"side", "hand", "end", "edge"})
"""Words that may close a side place: "on the left side", "the right hand end"."""
OPPOSITE_SIDES: Mapping[Side, Side] = {
    "left": "right",
    "right": "left",
    "front": "back",
    "back": "front",
    "middle": "middle",
}

# -- ordinals, counts, plurals -------------------------------------------------------------------
ORDINAL_WORDS: Mapping[str, int] = {
    "first": 1,
    "second": 2,
    "third": 3,
    "fourth": 4,
    "fifth": 5,
    "sixth": 6,
    "seventh": 7,
    "eighth": 8,
    "ninth": 9,
    "tenth": 10,
    "last": -1,
    "penultimate": -2,
    "second-to-last": -2,
}
"""1-based positions; -1 is "last", -2 "second to last" (`tokens` joins its spellings)."""
_ORDINAL_DIGITS = re.compile(r"(\d+)(?:st|nd|rd|th)")
COUNT_WORDS: Mapping[str, int] = {
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
}
"""How many were said ("both" is 2 as well, and a digit before a noun is a count)."""
EVERY = frozenset({"all", "every", "each"})
EMPTY_HEADS: Mapping[str, bool] = {
    "one": False,
    "ones": True,
    "thing": False,
    "things": True,
    "object": False,
    "objects": True,
    "item": False,
    "items": True,
}
"""Words that name no type ("the left one"), with whether they are plural."""
SUPERLATIVE_RELATIONS: tuple[tuple[str, str], ...] = (
    ("nearest to", "near"),
    ("closest to", "near"),
    ("nearest", "near"),
    ("closest", "near"),
)
"""The cup nearest the book: near, and `extreme`; only after a head ("the nearest cup" is a
side)."""

# -- ids -----------------------------------------------------------------------------------------
SHORT_WORDS = frozenset(
    {
        "i", "am", "as", "be", "do", "go", "he", "if", "is", "it", "me", "my", "no", "of", "oh",
        "ok", "or", "so", "up", "us", "we", "at", "by", "in", "on", "to", "an", "ah", "eh", "hi",
    }
)  # fmt: skip
"""Two-letter English words that are never read as ids, though ids are often that short."""
VOCABULARY = frozenset(
    {
        *ARTICLES, *DEMONSTRATIVES, *FILLERS, *SIDE_WORDS, *ADJECTIVE_SIDES, *SUPERLATIVES,
        *EXTREME_MODIFIERS, *SIDE_PREPOSITIONS, *SIDE_SUFFIXES, *ORDINAL_WORDS,
        *COUNT_WORDS, *EVERY, *EMPTY_HEADS, *SHORT_WORDS,
        "both", "other", "others", "them", "they", "between", "and", "from", "number",
    }
)  # fmt: skip
"""Every word of the phrase vocabulary (casefolded): none of them is read as an id."""
_ID_SHAPES = (
    re.compile(r"[A-Za-z]{1,2}\d*"),  # b, D, C2, bk12
    re.compile(r"[A-Za-z_-]*\d[\w-]*"),  # cup_3, mug3, o10, 7
    re.compile(r"\w*_\w*"),  # any token with an underscore
)
PLACE_STARTS = frozenset(
    {p.split()[0] for p, _ in RELATION_PHRASES} | {"from", "and", "nearest", "closest"}
)
"""Words that may follow a side place ("on the left next to the cup"): another place."""

_PUNCTUATION = re.compile(r"[?!.,;:\"()\[\]]")
_HYPHENATED = (
    (re.compile(r"\b(left|right|front|back|rear|middle|center|centre)-most\b", re.I), r"\1most"),
    (re.compile(r"\b(left|right)-hand(?:ed)?\b", re.I), r"\1 hand"),
    (re.compile(r"\b(second|next)[ -]to[ -]last\b", re.I), "second-to-last"),
    (re.compile(r"\bsecond[ -]last\b", re.I), "second-to-last"),
    (re.compile(r"\b(nearest|closest)(?: to)? (?:me|you|us|the robot)\b", re.I), r"\1"),
    (
        re.compile(r"\b(furthest|farthest)(?: away)?(?: from)? (?:me|you|us|the robot)\b", re.I),
        r"\1",
    ),
)


# -- reading single words --------------------------------------------------------------------
def tokens(text: str) -> list[str]:
    """Words as said, without punctuation, fillers or relative-clause openings."""
    cleaned = _PUNCTUATION.sub(" ", text.replace("\u2019", "'"))
    for pattern, replacement in _HYPHENATED:
        cleaned = pattern.sub(replacement, cleaned)
    words = cleaned.split()
    words = _without_runs(words, FILLER_RUNS, first=0)
    words = _without_runs(words, RELATIVE_RUNS, first=1)
    return [w for w in words if w.casefold() not in FILLERS]


def _without_runs(words: list[str], runs: Sequence[tuple[str, ...]], *, first: int) -> list[str]:
    """`words` with every occurrence of a run removed, from index `first` on."""
    kept: list[str] = []
    i = 0
    while i < len(words):
        run = _run_at(words, i, runs) if i >= first else None
        if run is None:
            kept.append(words[i])
            i += 1
        else:
            i += len(run)
    return kept


def _run_at(
    words: Sequence[str], i: int, runs: Sequence[tuple[str, ...]]
) -> tuple[str, ...] | None:
    low = [w.casefold() for w in words[i : i + 2]]
    for run in runs:
        if tuple(low[: len(run)]) == run:
            return run
    return None


def ordinal_of(word: str) -> int | None:
    """The position a (casefolded) word names: "second" 2, "2nd" 2, "last" -1; else None."""
    if word in ORDINAL_WORDS:
        return ORDINAL_WORDS[word]
    digits = _ORDINAL_DIGITS.fullmatch(word)
    return int(digits[1]) if digits and int(digits[1]) > 0 else None


def looks_like_id(word: str) -> bool:
    """Whether a word as said may be an object's id ("D", "c2", "cup_3"): shaped like one
    and no word of the vocabulary ("a" only when it is still there, i.e. was said last)."""
    folded = word.casefold()
    if folded in VOCABULARY and folded != "a":  # an "a" still here was said last: an id
        return False
    return any(shape.fullmatch(word) for shape in _ID_SHAPES)


def is_plural_word(head: str | None) -> bool:
    """A heuristic, since the parser knows no types: "books", "glasses", not "glass", "bus"."""
    if head is None:
        return False
    word = head.split()[-1].casefold()
    return len(word) > 2 and word.endswith("s") and not word.endswith(("ss", "us", "is"))


# -- spoken places -------------------------------------------------------------------------
def split_relation(phrase: str) -> tuple[str, str, str] | None:
    """("book", "left_of", "the cup") from "the book left of the cup", or None."""
    text = LEADING_ARTICLE.sub("", phrase.strip())
    for words, relation in sorted(RELATION_PHRASES, key=lambda item: -len(item[0])):
        match = re.match(rf"(?P<head>.+?)\s+{words}\s+(?P<landmark>.+)$", text, re.IGNORECASE)
        if match:
            return match["head"], relation, match["landmark"]
    return None
