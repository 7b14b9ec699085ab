"""A finished dialogue turn: what was said, what it was understood as, and what was answered.

`Turn` is what the JSON output prints; `TurnEvent` adds the state observers (the recording) need
to draw it, so that they never have to reach into the manager.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, overload

from scenechat.grounding import GroundedScene
from scenechat.reasoner import Hierarchy, SceneClass


@dataclass(frozen=True, slots=True)
class Match:
    name: str
    degree: float


@dataclass(frozen=True, slots=True)
class Subsumption:
    sub: str
    sup: str
    degree: float


class Edges(Sequence[Subsumption]):
    """Every pair of a hierarchy snapshot, strongest first, made into objects only when read:
    a memory of 10,000 scenes has a million pairs, and only `--json` output reads them all."""

    def __init__(self, hierarchy: Hierarchy) -> None:
        self._hierarchy = hierarchy
        self._items: tuple[Subsumption, ...] | None = None

    def __len__(self) -> int:
        return len(self._hierarchy)

    @overload
    def __getitem__(self, index: int) -> Subsumption: ...
    @overload
    def __getitem__(self, index: slice) -> Sequence[Subsumption]: ...
    def __getitem__(self, index: int | slice) -> Subsumption | Sequence[Subsumption]:
        if self._items is None:
            self._items = tuple(Subsumption(*e) for e in self._hierarchy.strongest_first())
        return self._items[index]


@dataclass(frozen=True)
class Turn:
    """One turn, in the shape of docs/interfaces.md's JSON turn output."""

    number: int
    user: str
    intent: str
    reply: str
    ms: float
    scene: Mapping[str, float] | None = None
    matches: tuple[Match, ...] | None = None
    learned: str | None = None
    scenes: tuple[str, ...] | None = None
    hierarchy: Sequence[Subsumption] | None = None
    error: str | None = None
    objects: tuple[str, ...] | None = None
    """The objects the turn acted on or answered about, as the person picked them out ("the
    left book" -> B): what a robot would point at."""
    understood: Mapping[str, Any] | None = None
    """How the utterance was read: intent, confidence and slots (INTERFACES' `understood`)."""
    internal: bool = False
    """An `error` turn caused by a bug of ours, not by what was said or given."""
    voice: str | None = None
    """Whose speech it answered (a ROS4HRI voice id, `serve --hri`); None for one speaker."""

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
        if self.objects is not None:
            data["objects"] = list(self.objects)
        if self.error is not None:
            data["error"] = self.error
        if self.internal:
            data["internal"] = True
        if self.understood is not None:
            data["understood"] = dict(self.understood)
        if self.voice is not None:
            data["voice"] = self.voice
        data["ms"] = self.ms
        return data

    def json_line(self) -> str:
        """The turn as one line of JSON Lines, as `--json` prints it."""
        return json.dumps(self.to_json(), ensure_ascii=False)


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
    threshold: float = 0.97
    """Theta: the degree from which a scene is recognised as a class (the recording draws it)."""
