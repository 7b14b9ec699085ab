"""A yes/no (or name) question the robot asked and is waiting to have answered."""

from __future__ import annotations

from dataclasses import dataclass

from scenechat.reasoner import SceneIndividual


@dataclass(frozen=True, slots=True)
class Pending:
    """A question the robot asked: widen `name` with `example`, forget `name`, or name it."""

    kind: str
    name: str
    example: SceneIndividual
