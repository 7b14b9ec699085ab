"""Utterance understanding: from a line of text to a request the manager can act on.

A small set of anchored patterns per intent, tried in order, over a normalised utterance
(case folded, white space collapsed, closing punctuation dropped). Scene names keep the spelling
the person typed. Anything else is `unknown`, and the reply says what the robot does understand.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import replace

from scenechat.dialogue.request import INTENTS, Request
from scenechat.grounding.referring import relation_named

MAX_UTTERANCE_CHARS = 2_000

_ARTICLE = r"(?:(?:a|an|the|my|our)\s+)?"
_NAME = r"(?P<name>.+)"


_PATTERNS: tuple[tuple[str, re.Pattern[str]], ...] = tuple(
    (intent, re.compile(pattern, re.IGNORECASE))
    for intent, pattern in (
        ("help", r"(?:help|\?|what can (?:i|you) (?:say|do)|commands)"),
        ("quit", r"(?:quit|exit|bye|goodbye|good bye|q)"),
        (
            "list",
            r"(?:what do you know|what (?:scenes )?have you (?:learned|learnt)|list(?: scenes)?"
            r"|which scenes do you know|what scenes do you know|show (?:me )?(?:the )?hierarchy)",
        ),
        (
            "recognise",
            r"(?:what does (?:this|it) look like|what (?:is|'s) (?:this|it)(?: scene)?|what's this"
            r"|recogni[sz]e(?: this)?(?: scene)?|what scene is this|what do you think this is)",
        ),
        (
            "edit",
            r"(?:show|use|switch to|load|go to)(?: me)?(?: the)?(?: demo)?(?: scene| table)?\s*"
            r"(?P<argument>s?\s*[1-3]|one|two|three)",
        ),
        (
            "move_to",  # an object already on the table, to a place by another one
            r"(?:move|put|place|set)\s+(?!(?:a|an|another|one more)\s)(?P<name>.+?)\s+"
            r"(?P<argument>to the right of|right of|to the left of|left of|in front of|behind"
            r"|on top of|onto|on|near|next to|beside)\s+(?P<landmark>.+)",
        ),
        (
            "put",
            r"(?:put|place|add|set)\s+(?:a|an|another|one more)?\s*(?P<name>[a-z]+)"
            r"(?:\s+(?P<argument>to the right of|right of|to the left of|left of|in front of"
            r"|behind|on top of|on|near|next to|beside)\s+(?P<landmark>.+))?",
        ),
        (
            "move",
            r"move\s+(?P<name>.+?)\s+(?P<argument>left|right|forward|back|backwards|closer|away"
            r"|up|down)(?:\s+by\s+(?P<landmark>\d+)\s*cm)?",
        ),
        ("remove", r"(?:remove|take away|take off|delete)\s+(?P<name>.+?)(?: from the table)?"),
        (
            "describe",
            r"(?:what do you see|what can you see|describe (?:the |this )?(?:table|scene)"
            r"|what(?: is|'s) on the table|show me the table|look at the table)",
        ),
        (
            "locate",
            r"what(?: is|'s)\s+(?P<argument>left of|right of|in front of|behind|above|below|near"
            r"|next to|under|on)\s+(?P<name>.+)",
        ),
        ("locate", r"where(?: is|'s| are)\s+(?P<name>.+)"),
        ("undo", r"(?:undo(?: that| it| the last (?:thing|change|step))?|take (?:that|it) back)"),
        ("yes", r"(?:yes|y|yeah|yep|sure|ok|okay|do it|please do|go ahead)"),
        ("no", r"(?:no|n|nope|don't|do not|cancel|never mind|leave it)"),
        (
            "rename",
            rf"rename\s+{_ARTICLE}(?P<name>.+?)\s+(?:to|as|into)\s+{_ARTICLE}(?P<argument>.+)",
        ),
        (
            "similarity",
            rf"how (?:alike|similar|related|close) are\s+{_ARTICLE}(?P<name>.+?)\s+and\s+"
            rf"{_ARTICLE}(?P<argument>.+)",
        ),
        (
            "similarity",
            rf"how (?:is|are)\s+{_ARTICLE}(?P<name>.+?)\s+related to\s+{_ARTICLE}(?P<argument>.+)",
        ),
        (
            "similarity",
            rf"(?:is (?:this|it)|does (?:this|it) look like|how (?:similar|close|alike) is "
            rf"(?:this|it) to|how much is (?:this|it) like|is (?:this|it) like)"
            rf"\s+{_ARTICLE}{_NAME}",
        ),
        (
            "missing",
            rf"(?:what would make (?:this|it)|what (?:is|'s) missing for (?:this|it) to be|what "
            rf"does (?:this|it) need to be|how (?:can|could|would) (?:this|it) become)\s+"
            rf"{_ARTICLE}{_NAME}",
        ),
        (
            "explain",
            rf"why(?: not| isn't (?:this|it)| is (?:this|it) not| is (?:this|it))?"
            rf"\s+{_ARTICLE}{_NAME}",
        ),
        ("explain", r"(?:why|how come|explain(?: that)?|why so|why is that)"),
        ("forget", rf"forget(?: about)?\s+{_ARTICLE}{_NAME}"),
        (
            "teach",
            rf"(?:this is|this's|it's|it is|that is|that's|call this|call it|name this"
            rf"|learn this as|remember this as|this scene is)\s+{_ARTICLE}{_NAME}",
        ),
    )
)

_NUMBER_WORDS = {"one": "1", "two": "2", "three": "3"}


def normalise(text: str) -> str:
    """Case-insensitive matching form: collapsed white space, no closing punctuation."""
    return re.sub(r"\s+", " ", text).strip().rstrip(".!?").strip()


def clean_name(raw: str) -> str:
    """A scene name as the person wrote it, without quotes or white space at its ends."""
    return re.sub(r"\s+", " ", raw).strip().strip("\"'`\u201c\u201d\u2018\u2019").strip()


_KEY_WORDS_TEXT = """
    what does this look like is it scene recognise recognize know learned learnt list which
    scenes show hierarchy help quit exit bye goodbye forget about rename into call name learn
    remember undo that take back yes yeah why not how similar alike related close are and would
    make missing need become explain the use switch load demo table one two three think can say
    commands much see describe where left right front behind above below near put place add
    move remove
"""
KEYWORDS = frozenset(_KEY_WORDS_TEXT.split())
TYPO_SCORE = 0.75
"""A word this close to a key word (1 - edits / length, a swap of two letters one edit) is it."""


def understand(text: str) -> Request:
    """The request an utterance makes; `unknown` when no pattern fits it, even with typos fixed."""
    request = _matched(normalise(text))
    if request.intent != "unknown":
        return request
    corrected = _with_key_words_fixed(normalise(text))
    if corrected == normalise(text):
        return request
    fixed = _matched(corrected)
    if fixed.intent == "unknown":
        return request
    original = normalise(text)
    return replace(
        fixed,
        corrected=corrected,
        name=_as_said(fixed.name, corrected, original),
        other=_as_said(fixed.other, corrected, original),
        new_name=_as_said(fixed.new_name, corrected, original),
        object=_as_said(fixed.object, corrected, original),
        landmark=_as_said(fixed.landmark, corrected, original),
    )


def _with_key_words_fixed(utterance: str) -> str:
    """Each word that is a typo of a key word replaced by it (word for word, so names align)."""
    from rapidfuzz import process  # noqa: PLC0415 - only for utterances not understood
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    fixed = []
    for word in utterance.split(" "):
        bare = word.strip("?!.,'").casefold()
        best = None
        if len(bare) >= 3 and bare not in KEYWORDS:
            best = process.extractOne(bare, KEYWORDS, scorer=OSA.normalized_similarity)
        if best is not None and best[1] >= TYPO_SCORE:
            fixed.append(word.casefold().replace(bare, best[0]))
        else:
            fixed.append(word)
    return " ".join(fixed)


def _as_said(part: str | None, corrected: str, original: str) -> str | None:
    """A name found in the corrected utterance, in the words the person actually typed."""
    if part is None:
        return None
    start = corrected.casefold().find(part.casefold())
    if start < 0:
        return part
    first = corrected[:start].count(" ")
    words = original.split(" ")[first : first + part.count(" ") + 1]
    return clean_name(" ".join(words))


def _matched(utterance: str) -> Request:
    for intent, pattern in _PATTERNS:
        match = pattern.fullmatch(utterance)
        if match is not None:
            return _request(intent, match.groupdict())
    return Request("unknown")


def _request(pattern: str, groups: dict[str, str | None]) -> Request:
    """The request a pattern's groups make (the patterns' group names predate the slots)."""
    name = clean_name(groups["name"] or "") if groups.get("name") else None
    argument = clean_name(groups["argument"] or "") if groups.get("argument") else None
    landmark = groups.get("landmark")
    if pattern in _EDITS:
        return _EDITS[pattern](name and strip_article(name), argument, landmark)
    if pattern == "locate" and argument:
        return Request(
            "locate", relation=relation_named(argument), landmark=strip_article(name or "")
        )
    if pattern == "locate":
        return Request("locate", object=strip_article(name or ""))
    if pattern == "rename":
        return Request("rename", name=name, new_name=argument)
    if pattern == "similarity":
        return Request("similarity", name=name, other=argument)
    intent = next(i for i in INTENTS if i == pattern.replace("missing", "explain"))
    return Request(intent, name=name, missing=pattern == "missing")


def _show(_: str | None, argument: str | None, __: str | None) -> Request:
    digits = (argument or "").lower().replace("s", "").strip()
    return Request("edit", action="show", scene_number=int(_NUMBER_WORDS.get(digits, digits)))


def _put(thing: str | None, argument: str | None, landmark: str | None) -> Request:
    relation = relation_named(argument) if argument and landmark else None
    place = strip_article(clean_name(landmark)) if landmark else None
    return Request("edit", action="put", object=thing, relation=relation, landmark=place)


def _move_to(thing: str | None, argument: str | None, landmark: str | None) -> Request:
    relation = relation_named(argument or "")
    place = strip_article(clean_name(landmark or ""))
    return Request("edit", action="move", object=thing, relation=relation, landmark=place)


def _move(thing: str | None, argument: str | None, landmark: str | None) -> Request:
    direction = {"backwards": "back"}.get(argument or "", argument or "left")
    distance_cm = float(landmark) if landmark else None
    return Request(
        "edit", action="move", object=thing, direction=direction, distance_cm=distance_cm
    )


def _remove(thing: str | None, _: str | None, __: str | None) -> Request:
    return Request("edit", action="remove", object=thing)


_EDITS: dict[str, Callable[[str | None, str | None, str | None], Request]] = {
    "edit": _show,
    "put": _put,
    "move_to": _move_to,
    "move": _move,
    "remove": _remove,
}


def strip_article(text: str) -> str:
    """`reading desk` from `this is a reading desk` or `the reading desk`."""
    return re.sub(
        r"^(?:it'?s|it is|that'?s|this is)?\s*(?:a|an|the)\s+", "", text.strip(), flags=re.I
    )
