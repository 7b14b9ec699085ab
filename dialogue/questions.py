"""The question the robot is waiting to have answered: one tagged value, one kind at a time.

A robot that asked something takes the next utterance as the answer when it fits (a yes or
no, a name, an object picked) and as a new utterance otherwise; either way the question is
then settled. Each kind carries exactly what answering it needs.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenechat.dialogue.choice import Choice
from scenechat.reasoner import SceneIndividual


@dataclass(frozen=True, slots=True)
class ConfirmReading:
    """ "Did you mean 'what is this'?": yes answers `utterance` as if it had been said."""

    utterance: str


@dataclass(frozen=True, slots=True)
class ConfirmWiden:
    """ "Shall I widen 'desk' to cover both?": yes widens `name` with `example`."""

    name: str
    example: SceneIndividual


@dataclass(frozen=True, slots=True)
class ConfirmForget:
    """ "Did you mean 'desk'?" about a name to forget: yes forgets `name`."""

    name: str


@dataclass(frozen=True, slots=True)
class AskName:
    """ "What is it? Tell me its name.": a bare name in reply teaches the scene by it."""

    example: SceneIndividual


Question = ConfirmReading | ConfirmWiden | ConfirmForget | AskName | Choice
"""Everything the robot may be waiting on; `Choice` is "which one do you mean?"."""
