"""Matching the scene names a person says against the ones the robot knows (by resemblance).

"the reading dsk" is the reading desk when nothing else comes close; when two known names come
close, the robot asks rather than guesses; a name unlike every known one is unknown.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from scenechat.grounding import resemblance

SURE_SCORE = 88.0
"""A fuzzy match at least this good (0-100) is taken..."""
CLEAR_MARGIN = 8.0
"""...when the next best is at least this much worse; otherwise the robot asks."""
CANDIDATE_SCORE = 70.0
"""Matches this good are offered as "did you mean"."""


@dataclass(frozen=True, slots=True)
class NameMatch:
    """`name` when the match is clear (exact or close); else the `candidates` to ask about."""

    name: str | None
    candidates: tuple[str, ...] = ()


def match_name(said: str, known: Sequence[str]) -> NameMatch:
    folded = said.casefold()
    for name in known:
        if name.casefold() == folded:
            return NameMatch(name)
    if not known or not said.strip():
        return NameMatch(None)
    close = resemblance(said, known, least=CANDIDATE_SCORE, limit=3)
    if not close:
        return NameMatch(None)
    best, score = close[0]
    runner_up = close[1][1] if len(close) > 1 else 0.0
    if score >= SURE_SCORE and score - runner_up >= CLEAR_MARGIN:
        return NameMatch(best)
    return NameMatch(None, candidates=tuple(name for name, _ in close))
