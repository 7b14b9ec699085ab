"""A pytest plugin: every `*.dialogue` file under the tests is a test of its own.

A dialogue file is a dialogue script (docs/interfaces.md). pytest plays it against a fresh memory
that keeps nothing (`:memory:`) on the demo table, paths relative to the file, and fails the
test with the line, the expectation and the actual reply of every expectation that did not
hold. Installed with scenechat (the `pytest11` entry point), so a project that uses scenechat
gets it too.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from scenechat.dialogue import DialogueManager, Failure, play
from scenechat.memory import IN_MEMORY, SceneMemory

SUFFIX = ".dialogue"


def pytest_collect_file(parent: pytest.Collector, file_path: Path) -> pytest.Collector | None:
    if file_path.suffix == SUFFIX:
        collected: pytest.Collector = DialogueFile.from_parent(parent, path=file_path)
        return collected
    return None


class DialogueFile(pytest.File):
    def collect(self) -> Iterator[pytest.Item]:
        yield DialogueItem.from_parent(self, name=self.path.stem)


class DialogueScriptError(Exception):
    def __init__(self, failures: list[Failure], turns: int) -> None:
        super().__init__(f"{len(failures)} expectation(s) did not hold")
        self.failures = failures
        self.turns = turns


class DialogueItem(pytest.Item):
    def runtest(self) -> None:
        memory = SceneMemory.open(IN_MEMORY)
        try:
            result = play(DialogueManager(memory), self.path)
        finally:
            memory.close()
        if result.failures:
            raise DialogueScriptError(result.failures, len(result.turns))

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> str:
        if isinstance(excinfo.value, DialogueScriptError):
            return "\n".join(f.message() for f in excinfo.value.failures)
        return str(super().repr_failure(excinfo, style))

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, f"dialogue: {self.path.name}"
