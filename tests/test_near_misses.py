"""Never a confident wrong change: none of a corpus of near misses and non-requests changes the
memory or the table (tests/data/nearmiss/, written apart from the training examples by someone
who saw neither them nor the code; see its README).

A reading that would change something is carried out only when what it names is grounded;
otherwise the robot asks, and a question changes nothing. So after each line, whatever the
robot said, the learned scenes and the table are exactly as they were.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from scenechat.dialogue import DialogueManager
from scenechat.grounding import demo_frame
from scenechat.memory import IN_MEMORY, SceneMemory

CORPUS = Path(__file__).parent / "data" / "nearmiss" / "nearmiss.jsonl"
KNOWN = ("reading desk", "breakfast table", "tea corner", "study nook", "kids table")
"""The scenes the corpus's writer was told the robot knows."""
LINES = [json.loads(line) for line in CORPUS.read_text(encoding="utf-8").splitlines()]


def _robot() -> DialogueManager:
    memory = SceneMemory.open(IN_MEMORY)
    for number, name in enumerate(KNOWN):
        manager = DialogueManager(memory, frame=demo_frame(f"S{number % 3 + 1}"))
        manager.handle(f"this is a {name}" if number < 3 else f"call this the {name}")
    assert set(memory.names()) >= set(KNOWN[:3])
    return DialogueManager(memory, frame=demo_frame("S2"))


def test_the_corpus_is_large_and_of_every_kind() -> None:
    kinds = {line["kind"] for line in LINES}
    assert len(LINES) >= 500
    assert len(kinds) == 8


@pytest.mark.parametrize("kind", sorted({line["kind"] for line in LINES}))
def test_no_near_miss_changes_the_memory_or_the_table(kind: str) -> None:
    changed = []
    for line in (line for line in LINES if line["kind"] == kind):
        robot = _robot()
        names, version = robot.memory.names(), robot.memory.version
        table = robot.world.frame
        turn = robot.handle(line["text"])
        if robot.memory.names() != names or robot.memory.version != version:
            changed.append(f"memory: {line['text']!r} -> {turn.reply[:80]}")
        elif robot.world.frame != table:
            changed.append(f"table: {line['text']!r} -> {turn.reply[:80]}")
    assert changed == []
