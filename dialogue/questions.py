"""The question the robot is waiting to have answered: one tagged value, one kind at a time.

A robot that asked something takes the next utterance as the answer when it fits (a yes or
no, a name, an object picked) and as a new utterance otherwise; either way the question is
then settled. Each kind carries exactly what answering it needs.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenechat.dialogue.choice import Choice
from scenechat.language.request import Request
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


@dataclass(frozen=True, slots=True)
class ConfirmRequest:
    """ "Shall I forget the scene 'cafe'?": a reading that would change the memory, asked about
    because it was not clear; yes carries it out."""

    request: Request


@dataclass(frozen=True, slots=True)
class ChooseReading:
    """ "Do you want me to learn this as 'tea corner', or to compare it with 'tea table'?"."""

    readings: tuple[Request, Request]


Question = (
    ConfirmReading | ConfirmWiden | ConfirmForget | AskName | Choice | ConfirmRequest
    | ChooseReading
)  # fmt: skip
"""Everything the robot may be waiting on; `Choice` is "which one do you mean?"."""
