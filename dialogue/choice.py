"""Answers to "which one do you mean: C (1.00) or C2 (1.00)?".

The robot asks when a phrase fits several objects about equally; the person then answers with
an id ("C2"), a position in the list ("the second", "2", "the last one"), or a phrase that
singles one out ("the one near D", "the cup behind the book"). A `Choice` remembers the
question so the manager can answer the original utterance with that object.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from scenechat.grounding import GroundedScene, resolve

ORDINALS: Mapping[str, int] = {
    "first": 0,
    "1st": 0,
    "1": 0,
    "second": 1,
    "2nd": 1,
    "2": 1,
    "third": 2,
    "3rd": 2,
    "3": 2,
    "last": -1,
}
_FILLER = re.compile(r"^(?:i mean\s+|the\s+)+|\s+(?:one|please)$|[?!.,]", re.IGNORECASE)


@dataclass(frozen=True, slots=True)
class Choice:
    """A "which one" question: the utterance that asked it, its phrase, the objects offered."""

    utterance: str
    phrase: str
    offered: tuple[str, ...]

    def fitting(
        self, answer: str, *, world: GroundedScene, synonyms: Mapping[str, str]
    ) -> tuple[str, ...]:
        """The offered objects the answer fits: one is the pick; several, still undecided;
        none, the answer is a new utterance."""
        text = _FILLER.sub("", answer.strip()).strip()
        by_id = {object_id.casefold(): object_id for object_id in self.offered}
        if text.casefold() in by_id:
            return (by_id[text.casefold()],)
        if (position := ORDINALS.get(text.casefold())) is not None:
            return (self.offered[position],) if position < len(self.offered) else ()
        return self._described(text, world=world, synonyms=synonyms)

    def _described(
        self, text: str, *, world: GroundedScene, synonyms: Mapping[str, str]
    ) -> tuple[str, ...]:
        """ "one near D" (the phrase's own head put back for "one") or "the cup behind B"."""
        head = _FILLER.sub("", self.phrase).split(" ")[0]
        phrase = re.sub(r"^one\b", head, text, flags=re.IGNORECASE)
        found = resolve(world, phrase, synonyms=synonyms)
        among = [(o, d) for o, d in found.candidates if o in self.offered]
        if len(among) > 1 and among[0][1] > among[1][1]:
            return (among[0][0],)
        return tuple(o for o, _ in among)
