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
    parsed = parse_object_phrase(phrase)
    if parsed.is_empty:
        return None
    if previous.object is not None:
        return replace(previous, object=phrase, object_phrase=parsed, confidence=1.0)
    return replace(previous, landmark=phrase, landmark_phrase=parsed, confidence=1.0)
