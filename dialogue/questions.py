"""The question the robot is waiting to have answered: one tagged value, one kind at a time.

A robot that asked something takes the next utterance as the answer when it fits (a yes or
no, a name, an object picked) and as a new utterance otherwise; either way the question is
then settled. Each kind carries exactly what answering it needs.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenechat.dialogue.choice import Choice
from scenechat.language import Request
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


@dataclass(frozen=True, slots=True)
class Picked:
    """ "Which one?" answered: while the utterance that asked it is answered again, `phrase`
    refers to `object_id`, whatever else it fits."""

    phrase: str
    object_id: str


Question = (
    ConfirmReading | ConfirmWiden | ConfirmForget | AskName | Choice | ConfirmRequest
    | ChooseReading | Picked
)  # fmt: skip
"""Everything the robot may be waiting on; `Choice` is "which one do you mean?", `Picked` its
answer while the question's utterance is answered again."""


@dataclass(frozen=True, slots=True)
class Replay:
    """An answer that says to answer an earlier utterance again, as if said now: a confirmed
    reading, or the utterance that asked "which one?" with the object `picked`."""

    utterance: str
    said: str
    """What the person said now (the turn's `user`)."""
    picked: Picked | None = None


@dataclass(frozen=True, slots=True)
class Perform:
    """An answer that says to carry out a reading the person chose or confirmed, as read."""

    said: str
    request: Request
