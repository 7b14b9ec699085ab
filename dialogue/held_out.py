"""Scoring the robot on the held-out object-naming set (tests/data/objects/): does it act on,
or answer about, the object the words mean, ask when they are ambiguous, and never change the
wrong object?

Each case names a table (a demo scene, or one of the set's own frames), the utterances said
before it ("where is the cup?" before "move it left") and what should happen: the objects
meant, a question, or for a correction the scenes known afterwards. A case is played through
a fresh `DialogueManager` exactly as a person's turns would be, and judged by the turn's
`objects`, its intent and what changed.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from scenechat.dialogue.manager import DialogueManager
from scenechat.dialogue.turn import Turn
from scenechat.grounding import Frame, demo_frame, parse_frame_text
from scenechat.memory import IN_MEMORY, SceneMemory

_DEGREE = re.compile(r"\b[01]\.\d\d\b")


@dataclass(frozen=True, slots=True)
class CaseResult:
    """How one case went: right or not, and whether the wrong object was changed."""

    text: str
    right: bool
    wrong_change: bool
    got: str
    tags: tuple[str, ...] = ()


@dataclass(frozen=True)
class ObjectScore:
    """The share of cases done right, and the edits that changed an object not meant."""

    results: tuple[CaseResult, ...]
    by_tag: Mapping[str, tuple[int, int]] = field(default_factory=dict)

    @property
    def right(self) -> int:
        return sum(r.right for r in self.results)

    @property
    def share(self) -> float:
        return self.right / len(self.results) if self.results else 0.0

    @property
    def wrong_changes(self) -> int:
        return sum(r.wrong_change for r in self.results)


def load_cases(folder: Path) -> tuple[list[dict[str, Any]], dict[str, Frame]]:
    """The cases and the set's own tables (editable, like the demo table)."""
    cases = [json.loads(line) for line in (folder / "cases.jsonl").read_text().splitlines()]
    raw = json.loads((folder / "tables.json").read_text())
    tables = {
        key: replace(parse_frame_text(json.dumps(frame), source=key), editable=True)
        for key, frame in raw.items()
    }
    return cases, tables


def score(cases: Iterable[Mapping[str, Any]], tables: Mapping[str, Frame]) -> ObjectScore:
    """Every case played and judged."""
    results = tuple(play_case(case, tables) for case in cases)
    by_tag: Counter[str] = Counter()
    right_by_tag: Counter[str] = Counter()
    for result in results:
        for tag in result.tags:
            by_tag[tag] += 1
            right_by_tag[tag] += result.right
    return ObjectScore(results, {tag: (right_by_tag[tag], n) for tag, n in by_tag.items()})


def play_case(case: Mapping[str, Any], tables: Mapping[str, Frame]) -> CaseResult:
    key = str(case["table"])
    frame = tables[key] if key in tables else demo_frame(key)
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=frame)
    for said in case.get("before", ()):
        manager.handle(str(said))
    before = manager.world.frame
    turn = manager.handle(str(case["text"]))
    changed = manager.world.frame != before
    right, wrong = _judged(case["expect"], turn, manager, changed=changed)
    got = f"[{turn.intent}] objects={list(turn.objects or ())} {turn.reply[:120]}"
    return CaseResult(str(case["text"]), right, wrong, got, tuple(case.get("tags", ())))


def _judged(
    expect: Mapping[str, Any], turn: Turn, manager: DialogueManager, *, changed: bool
) -> tuple[bool, bool]:
    """(right, changed the wrong object)."""
    acted = set(turn.objects or ())
    if expect.get("ask"):
        return turn.intent == "clarify" and not changed, changed
    if "objects" in expect:
        meant = set(expect["objects"])
        right = acted == meant and turn.intent not in ("clarify", "unknown", "error")
        if "answer" in expect:
            right = right and turn.reply.casefold().startswith(str(expect["answer"]))
        return right, changed and acted != meant
    if "scenes" in expect:
        return set(manager.memory.names()) == set(expect["scenes"]), False
    if expect.get("asks"):
        return manager.context.question is not None, False
    if expect.get("degree_given"):
        return bool(_DEGREE.search(turn.reply)), False
    return False, False
