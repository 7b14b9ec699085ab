"""After any sequence of learn, widen, forget, rename and undo by two robots sharing one memory,
the hierarchy each sees is exact.

A hypothesis state machine drives two memories open on the same store (an SQLite file, or a
database on the test's PostgreSQL server), as two robots would: before each act the acting robot
brings its view up to date, as the dialogue does before every turn. After every step both views,
brought up to date incrementally, must hold the same names and the hierarchy computed from
scratch over the live classes, and so must a freshly opened memory.
"""

from __future__ import annotations

import contextlib
import tempfile
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import (
    RuleBasedStateMachine,
    initialize,
    invariant,
    rule,
    run_state_machine_as_test,
)

from scenechat.memory import MemoryConflictError, SceneMemory, SceneNameError
from scenechat.reasoner import ClassTable, GeneralisationError, SceneIndividual, hierarchy_of
from tests import strategies as sst

NAMES = ("a", "b", "c", "d", "e")
ROBOTS = st.sampled_from((0, 1))


class MemoryMachine(RuleBasedStateMachine):
    def __init__(self, new_location: Callable[[], str]) -> None:
        super().__init__()
        self.new_location = new_location

    @initialize()
    def open_memory(self) -> None:
        self.location = self.new_location()
        self.robots = [SceneMemory.open(self.location, robot=f"robot{k}") for k in (0, 1)]

    def teardown(self) -> None:
        for memory in getattr(self, "robots", []):
            memory.close()

    def acting(self, robot: int) -> SceneMemory:
        memory = self.robots[robot]
        memory.refresh()
        return memory

    @rule(robot=ROBOTS, name=st.sampled_from(NAMES), example=sst.individuals(min_size=1))
    def learn(self, robot: int, name: str, example: SceneIndividual) -> None:
        memory = self.acting(robot)
        if name not in memory.names():
            memory.learn(name, example)

    @rule(robot=ROBOTS, name=st.sampled_from(NAMES), example=sst.individuals(min_size=1))
    def widen(self, robot: int, name: str, example: SceneIndividual) -> None:
        memory = self.acting(robot)
        if name in memory.names():
            with contextlib.suppress(GeneralisationError):
                memory.widen(name, example)

    @rule(robot=ROBOTS, name=st.sampled_from(NAMES))
    def forget(self, robot: int, name: str) -> None:
        memory = self.acting(robot)
        if name in memory.names():
            memory.forget(name)

    @rule(robot=ROBOTS, name=st.sampled_from(NAMES), new=st.sampled_from(NAMES))
    def rename(self, robot: int, name: str, new: str) -> None:
        memory = self.acting(robot)
        if name in memory.names() and new not in memory.names():
            memory.rename(name, new)

    @rule(robot=ROBOTS)
    def undo(self, robot: int) -> None:
        with contextlib.suppress(MemoryConflictError, SceneNameError):
            self.acting(robot).undo()  # refused when the other robot changed that scene since

    @invariant()
    def hierarchy_is_exact(self) -> None:
        if not hasattr(self, "robots"):
            return
        first, second = self.robots
        first.refresh()
        second.refresh()
        classes = {name: first.scene_class(name) for name in first.names()}
        expected = dict(hierarchy_of(ClassTable.from_classes(classes)))
        assert dict(first.hierarchy) == expected
        assert second.names() == first.names()
        assert {n: second.scene_class(n) for n in second.names()} == classes
        assert dict(second.hierarchy) == expected
        reopened = SceneMemory.open(self.location)
        try:
            assert reopened.names() == first.names()
            assert dict(reopened.hierarchy) == expected
        finally:
            reopened.close()


@pytest.mark.parametrize("store", ["sqlite", "postgres"])
def test_two_robots_keep_the_hierarchy_exact(store: str, request: pytest.FixtureRequest) -> None:
    folder = tempfile.TemporaryDirectory()
    count = iter(range(10**6))
    if store == "postgres":
        server = request.getfixturevalue("postgres_server")

        def new_location() -> str:
            return str(server.uri(server.new_database()))
    else:

        def new_location() -> str:
            return str(Path(folder.name) / f"memory{next(count)}.sqlite")

    with folder:
        run_state_machine_as_test(
            lambda: MemoryMachine(new_location),  # type: ignore[arg-type]
            settings=settings(
                max_examples=40 if store == "sqlite" else 20,  # a server's connections cost more
                stateful_step_count=15,
                deadline=None,
            ),
        )
