"""After any sequence of learn, widen, forget, rename and undo, the stored hierarchy is exact.

A hypothesis state machine drives a file memory and checks, after every step, that the
incremental hierarchy equals the one computed from scratch over the live classes, both in the
open memory and in a freshly reopened copy of the file.
"""

from __future__ import annotations

import contextlib
import tempfile
from pathlib import Path

from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, rule

from scenechat.memory import SceneMemory
from scenechat.reasoner import ClassTable, GeneralisationError, SceneIndividual, hierarchy_of
from tests import strategies as sst

NAMES = ("a", "b", "c", "d", "e")


class MemoryMachine(RuleBasedStateMachine):
    @initialize()
    def open_memory(self) -> None:
        self.folder = tempfile.TemporaryDirectory()
        self.path = Path(self.folder.name) / "memory.sqlite"
        self.memory = SceneMemory.open(self.path)

    def teardown(self) -> None:
        self.memory.close()
        self.folder.cleanup()

    @rule(name=st.sampled_from(NAMES), example=sst.individuals(min_size=1))
    def learn(self, name: str, example: SceneIndividual) -> None:
        if name not in self.memory.names():
            self.memory.learn(name, example)

    @rule(name=st.sampled_from(NAMES), example=sst.individuals(min_size=1))
    def widen(self, name: str, example: SceneIndividual) -> None:
        if name in self.memory.names():
            with contextlib.suppress(GeneralisationError):
                self.memory.widen(name, example)

    @rule(name=st.sampled_from(NAMES))
    def forget(self, name: str) -> None:
        if name in self.memory.names():
            self.memory.forget(name)

    @rule(name=st.sampled_from(NAMES), new=st.sampled_from(NAMES))
    def rename(self, name: str, new: str) -> None:
        if name in self.memory.names() and new not in self.memory.names():
            self.memory.rename(name, new)

    @rule()
    def undo(self) -> None:
        self.memory.undo()

    @invariant()
    def hierarchy_is_exact(self) -> None:
        classes = {name: self.memory.scene_class(name) for name in self.memory.names()}
        expected = dict(hierarchy_of(ClassTable.from_classes(classes)))
        assert dict(self.memory.hierarchy) == expected
        reopened = SceneMemory.open(self.path)
        try:
            assert reopened.names() == self.memory.names()
            assert dict(reopened.hierarchy) == expected
        finally:
            reopened.close()


MemoryMachine.TestCase.settings = settings(max_examples=40, stateful_step_count=15, deadline=None)
TestMemoryHierarchy = MemoryMachine.TestCase
