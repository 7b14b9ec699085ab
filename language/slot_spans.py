"""Where a free slot's words begin and end: a name or an object phrase cut from the typed
text without the articles, fillers and trailing phrases at its ends, up to the clause it
belongs to ("a breakfast table, please remember it" -> "breakfast table").

Templates (slot_templates.py) say roughly where a slot is by the words around it; these rules
say exactly which of the words in that stretch are the slot's.
"""

from __future__ import annotations

import re

from scenechat.language.wording import Wording

ARTICLES = frozenset({"a", "an", "the", "my", "our", "your"})
"""Words a template takes any of in their place ("this is a desk", "this is the desk")."""
DEMONSTRATIVES = frozenset({"this", "that", "these", "those"})
"""Never the first word of a name or object phrase, but words of their own in a template:
"this is a desk" is not "is a desk"."""
EDGE_FILLERS = frozenset(
    {"please", "thanks", "now", "again", "then", "robot", "ok", "so", "just", "one", "ones"}
)
"""Words that are never the first or last word of a name or an object phrase."""
LEADING_WORDS = frozenset(
    {"scene", "setup", "arrangement", "layout", "called", "named", "one", "thing"}
    | {"is", "are", "was", "were", "do", "does", "did", "has", "have", "had"}
)
"""Words before a name that are not part of it ("the scene called library", "this setup the
office desk", "where did the blue mug end up"), unless they are all there is."""
HEADS = frozenset({"one", "thing"})
"""Words that lead a name in ("this one is called ...") but head an object phrase ("the thing
on the far right"): kept there."""
PRONOUNS = frozenset({"it", "this", "that", "them", "these", "those", "one", "here", "there"})
NEVER_FIRST_IN_A_NAME = frozenset(
    {"me", "us", "you", "him", "them", "i", "we"}
    | {"to", "for", "with", "about", "from", "of", "at", "by", "into"}
)
"""A scene name is a noun phrase: it never starts with a person or a preposition ("teach me
some spanish", "remember to call the dentist" name no scene)."""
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
    if pointing and len(words) == 1 and wording.words[indices[0]].typed == "A":
        return "A"  # "put a cup next to A": object A, not the article it is spelt as
    while words and (
        words[0] in ARTICLES | DEMONSTRATIVES
        or words[0] in EDGE_FILLERS
        or (words[0] in LEADING_WORDS and len(words) > 1 and not (pointing and words[0] in HEADS))
    ):
        words, indices = words[1:], indices[1:]
    trimmed = True
    while words and trimmed:
        trimmed = False
        head_one = pointing and words[-1] in ("one", "ones") and len(words) > 1
        if words[-1] in EDGE_FILLERS and not head_one:  # "the rightmost one" keeps its head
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


def before_a_clause(wording: Wording, indices: list[int]) -> list[int]:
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
