"""The interactive terminal chat: a prompt, the robot's replies, and a clean way out."""

from __future__ import annotations

import json
import sys
from typing import TextIO

from dialogue.manager import DialogueManager
from dialogue.turn import Turn

PROMPT = "you> "


def greeting(manager: DialogueManager, *, percepts: str) -> str:
    known = len(manager.memory.names())
    memory = (
        f"I remember {known} scene{'s' if known != 1 else ''}" if known else "I know no scenes yet"
    )
    return (
        f"scenechat: I am looking at {percepts}. {memory}.\n"
        "Say 'help' for what I understand, 'quit' (or Ctrl-D) to leave."
    )


def chat(
    manager: DialogueManager,
    *,
    percepts: str,
    as_json: bool = False,
    stdin: TextIO | None = None,
    stdout: TextIO | None = None,
) -> int:
    """Talk until the person quits or input ends; returns the exit status."""
    source = stdin or sys.stdin
    out = stdout or sys.stdout
    interactive = source.isatty()
    if interactive:
        import readline  # noqa: F401, PLC0415 - gives input() line editing and history
    if not as_json:
        print(greeting(manager, percepts=percepts), file=out, flush=True)
    while not manager.finished:
        line = _read(source, out, show_prompt=not as_json, interactive=interactive)
        if line is None:
            break
        if not line.strip():
            continue
        _show(manager.handle(line), out, as_json=as_json)
    return 0


def _read(source: TextIO, out: TextIO, *, show_prompt: bool, interactive: bool) -> str | None:
    """One line, or None at the end of input; Ctrl-C abandons the line being typed."""
    while True:
        try:
            if show_prompt and interactive:
                return input(PROMPT)
            if show_prompt:
                print(PROMPT, end="", file=out, flush=True)
            line = source.readline()
            return line.rstrip("\n") if line else None
        except KeyboardInterrupt:
            print(file=out)
        except EOFError:
            print(file=out)
            return None


def _show(turn: Turn, out: TextIO, *, as_json: bool) -> None:
    if as_json:
        print(json.dumps(turn.to_json(), ensure_ascii=False), file=out, flush=True)
    else:
        print(f"robot: {turn.reply}", file=out, flush=True)
