"""Dialogue scripts: conversations written down, played back, and checked.

Format (docs/interfaces.md): `#` comments and blank lines are ignored; `!percepts PATH` or
`!percepts {...}` replaces the percepts (a path is relative to the script; `!percepts BAG#N` is
the N-th detections message of a rosbag2 bag, `!percepts BAG` its last); `< TEXT` expects the
reply to the previous utterance to contain TEXT (case-insensitive, white space folded); any other
line is an utterance. A failed directive is reported as an `error` turn and the script goes on.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from scenechat.dialogue.errors import ScriptError
from scenechat.dialogue.manager import DialogueManager
from scenechat.dialogue.turn import Turn
from scenechat.grounding import (
    Frame,
    GroundingError,
    bag_frame,
    is_bag,
    load_frame,
    parse_frame_text,
    read_text_file,
)

MAX_SCRIPT_BYTES = 10_000_000


@dataclass(frozen=True, slots=True)
class Step:
    """One meaningful line of a script."""

    line_number: int
    kind: str  # "utterance", "expect" or "percepts"
    text: str


@dataclass(frozen=True, slots=True)
class Failure:
    """An expectation that did not hold, with everything needed to see why."""

    script: str
    line_number: int
    expected: str
    utterance: str | None
    reply: str | None
    internal: bool = False
    """The step hit a bug of ours: a failure with or without an expectation after it."""

    def message(self) -> str:
        where = f"{self.script}:{self.line_number}"
        if self.internal:
            return f"{where}: {self.utterance!r} hit an internal error: {self.reply!r}"
        if self.utterance is None:
            return f"{where}: expected {self.expected!r}, but no utterance came before it"
        return (
            f"{where}: expected the reply to {self.utterance!r} to contain {self.expected!r}\n"
            f"    the reply was: {self.reply!r}"
        )


@dataclass
class ScriptResult:
    script: str
    turns: list[Turn] = field(default_factory=list)
    expectations: int = 0
    failures: list[Failure] = field(default_factory=list)


def read_script(path: Path) -> list[Step]:
    """The steps of a script file; an unreadable file is one ScriptError."""
    text = read_text_file(
        path,
        what="script",
        expected="a dialogue script",
        error=ScriptError,
        max_bytes=MAX_SCRIPT_BYTES,
    )
    return list(parse_script(text))


def parse_script(text: str) -> Iterator[Step]:
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("<"):
            yield Step(number, "expect", line[1:].strip())
        elif line.startswith("!percepts"):
            yield Step(number, "percepts", line[len("!percepts") :].strip())
        elif line.startswith("!"):
            yield Step(number, "directive", line)
        else:
            yield Step(number, "utterance", line)


def fold(text: str) -> str:
    """The form expectations compare in: case folded, white space collapsed."""
    return re.sub(r"\s+", " ", text).strip().casefold()


def play(
    manager: DialogueManager,
    path: Path,
    *,
    on_turn: Callable[[Turn], None] = lambda _turn: None,
) -> ScriptResult:
    """Play one script through `manager`, reporting each turn as it happens."""
    result = ScriptResult(script=str(path))
    last: Turn | None = None
    for step in read_script(path):
        if step.kind == "expect":
            result.expectations += 1
            failure = _check(result.script, step, last)
            if failure is not None:
                result.failures.append(failure)
            continue
        if step.kind == "utterance":
            last = manager.handle(step.text)
            if last.internal:
                result.failures.append(_internal(result.script, step, last))
        else:
            last = _directive(manager, path, step)
            if last is None:
                continue
        result.turns.append(last)
        on_turn(last)
        if manager.finished:
            break
    return result


def _check(script: str, step: Step, last: Turn | None) -> Failure | None:
    if last is not None and fold(step.text) in fold(last.reply):
        return None
    return Failure(
        script=script,
        line_number=step.line_number,
        expected=step.text,
        utterance=last.user if last else None,
        reply=last.reply if last else None,
    )


def _internal(script: str, step: Step, turn: Turn) -> Failure:
    return Failure(
        script=script,
        line_number=step.line_number,
        expected="no internal error",
        utterance=turn.user,
        reply=turn.reply,
        internal=True,
    )


def _directive(manager: DialogueManager, script: Path, step: Step) -> Turn | None:
    """Apply a directive; None when it worked, an error turn when it did not."""
    line = f"!percepts {step.text}" if step.kind == "percepts" else step.text
    try:
        if step.kind != "percepts":
            raise ScriptError(f"unknown directive {step.text.split()[0]!r}; scripts know !percepts")
        manager.set_frame(_frame(script, step, manager))
    except (GroundingError, ScriptError) as error:
        where = f"{script}:{step.line_number}"
        return manager.report_error(line, f"{where}: {error}")
    return None


def _frame(script: Path, step: Step, manager: DialogueManager) -> Frame:
    if not step.text:
        raise ScriptError("!percepts needs a frame file path or an inline JSON frame")
    if step.text.startswith("{"):
        return parse_frame_text(step.text, source=f"{script.name}:{step.line_number}")
    bag, _, number = step.text.rpartition("#") if "#" in step.text else (step.text, "", "")
    if is_bag(script.parent / bag):
        if number and not number.isdigit():
            raise ScriptError(f"!percepts {step.text}: expected BAG#N with N a number from 0")
        index = int(number) if number else None
        return bag_frame(script.parent / bag, index, topic=None, synonyms=manager.synonyms)
    return load_frame(script.parent / step.text)
