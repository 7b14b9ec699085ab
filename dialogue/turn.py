"""A finished dialogue turn: what was said, what it was understood as, and what was answered.

`Turn` is what the JSON output prints; `TurnEvent` adds the state observers (the recording) need
to draw it, so that they never have to reach into the manager.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from grounding import GroundedScene
from reasoner import Hierarchy, SceneClass


@dataclass(frozen=True, slots=True)
class Match:
    name: str
    degree: float


@dataclass(frozen=True, slots=True)
class Subsumption:
    sub: str
    sup: str
    degree: float


@dataclass(frozen=True)
class Turn:
    """One turn, in the shape of INTERFACES.md's JSON turn output."""

    number: int
    user: str
    intent: str
    reply: str
    ms: float
    scene: Mapping[str, float] | None = None
    matches: tuple[Match, ...] | None = None
    learned: str | None = None
    scenes: tuple[str, ...] | None = None
    hierarchy: tuple[Subsumption, ...] | None = None
    error: str | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The JSON object of this turn: required keys always, optional ones when they apply."""
        data: dict[str, Any] = {
            "turn": self.number,
            "user": self.user,
            "intent": self.intent,
            "reply": self.reply,
        }
        if self.scene is not None:
            data["scene"] = dict(self.scene)
        if self.matches is not None:
            data["matches"] = [{"name": m.name, "degree": m.degree} for m in self.matches]
        if self.learned is not None:
            data["learned"] = self.learned
        if self.scenes is not None:
            data["scenes"] = list(self.scenes)
        if self.hierarchy is not None:
            data["hierarchy"] = [
                {"sub": s.sub, "sup": s.sup, "degree": s.degree} for s in self.hierarchy
            ]
        if self.error is not None:
            data["error"] = self.error
        data.update(self.extra)
        data["ms"] = self.ms
        return data


@dataclass(frozen=True)
class TurnEvent:
    """A turn with the world and knowledge as they stood at its end, for observers."""

    turn: Turn
    world: GroundedScene | None
    scene_names: tuple[str, ...]
    hierarchy: Hierarchy
    degrees: Mapping[str, float]
    """The current scene's degree in every learned class (0 included)."""
    knowledge_changed: bool = True
    """Whether the learned scenes or the hierarchy changed since the previous event."""
    class_of: Callable[[str], SceneClass] | None = None
    """The class a learned scene now has (read on demand)."""
