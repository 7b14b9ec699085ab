"""Questions that leave out what is asked: "where is the cup?" ... "and the other one?".

After a question about an object (where it is, what it is, whether it stands so), an
utterance that is only "and" (or "what about") and an object phrase asks the same question
about that object. Only questions are carried over: a change is never repeated on a new
object without being asked for in full.
"""

from __future__ import annotations

import re
from dataclasses import replace

from scenechat.grounding import parse_object_phrase
from scenechat.language import Request

CARRIED = frozenset({"locate", "describe", "check"})
"""The questions an elided utterance may repeat."""
_ELIDED = re.compile(
    r"^\W*(?:(?:ok(?:ay)?|so|right|hmm|um|and then)\W+)*(?:and|what about|how about|same for)"
    r"\s+(?P<phrase>[^?!.]+?)\s*(?:then|now|too)?\s*[?!.]*\s*$",
    re.IGNORECASE,
)


_REGION = re.compile(r"\b(left|right|front|back|middle)\b", re.IGNORECASE)


def elided(utterance: str, previous: Request | None) -> Request | None:
    """The previous question asked again about the object this utterance names, or None."""
    found = _ELIDED.match(utterance)
    if found is None or previous is None or previous.intent not in CARRIED:
        return None
    phrase = found["phrase"].strip()
    if previous.region is not None and previous.object is None and previous.landmark is None:
        region = _REGION.search(phrase)  # "what is on the left?" ... "and on the right?"
        return replace(previous, region=region[1].casefold()) if region else None
    phrase = _with_kind(phrase, previous.object or previous.landmark or "")
    parsed = parse_object_phrase(phrase)
    if parsed.is_empty:
        return None
    if previous.object is not None:
        return replace(previous, object=phrase, object_phrase=parsed, confidence=1.0)
    return replace(previous, landmark=phrase, landmark_phrase=parsed, confidence=1.0)


_ONE = re.compile(r"\b(?:one|ones)\b", re.IGNORECASE)


def _with_kind(phrase: str, before: str) -> str:
    """ "the other one" after "where is the front book?" is the other book: a phrase that
    names no kind takes the kind the question was about ("the other" too)."""
    parsed, earlier = parse_object_phrase(phrase), parse_object_phrase(before)
    if parsed.head is not None or parsed.object_id is not None or earlier.head is None:
        return phrase
    if parsed.pronoun in ("it", "them"):
        return phrase
    if _ONE.search(phrase):
        return _ONE.sub(earlier.head, phrase, count=1)
    if parsed.pronoun == "other" or parsed.side is not None:
        return f"{phrase} {earlier.head}"  # "the other", "the front" -> "the other book"
    return phrase
