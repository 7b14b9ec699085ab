"""Utterance understanding: from a line of text to a request the manager can act on.

A small set of anchored patterns per intent, tried in order, over a normalised utterance
(case folded, white space collapsed, closing punctuation dropped). Scene names keep the spelling
the person typed. Anything else is `unknown`, and the reply says what the robot does understand.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

MAX_UTTERANCE_CHARS = 2_000
MAX_NAME_CHARS = 80

_ARTICLE = r"(?:(?:a|an|the|my|our)\s+)?"
_NAME = r"(?P<name>.+)"


@dataclass(frozen=True, slots=True)
class Request:
    """What an utterance asks for: an intent and, for some, a scene name or an argument."""

    intent: str
    name: str | None = None
    argument: str | None = None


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
        ("undo", r"(?:undo(?: that| it| the last (?:thing|change|step))?|take (?:that|it) back)"),
        ("yes", r"(?:yes|y|yeah|yep|sure|ok|okay|do it|please do|go ahead)"),
        ("no", r"(?:no|n|nope|don't|do not|cancel|never mind|leave it)"),
        (
            "rename",
            rf"rename\s+{_ARTICLE}(?P<name>.+?)\s+(?:to|as|into)\s+{_ARTICLE}(?P<argument>.+)",
        ),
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


def understand(text: str) -> Request:
    """The request an utterance makes; `unknown` when no pattern fits it."""
    utterance = normalise(text)
    for intent, pattern in _PATTERNS:
        match = pattern.fullmatch(utterance)
        if match is None:
            continue
        groups = match.groupdict()
        name = clean_name(groups["name"]) if groups.get("name") else None
        argument = groups.get("argument")
        if argument is not None and intent == "rename":
            argument = clean_name(argument)
        elif argument is not None:
            digits = argument.lower().replace("s", "").strip()
            argument = "S" + _NUMBER_WORDS.get(digits, digits)
        return Request(intent, name=name, argument=argument)
    return Request("unknown")
