"""The interactive terminal chat: a prompt, the robot's replies, and a clean way out."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from scenechat.dialogue import GOODBYE, DialogueManager, Turn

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
    history: Path | None = None,
    on_prompt: Callable[[], None] = lambda: None,
) -> int:
    """Talk until the person quits or input ends; returns the exit status.

    On a terminal the line editor is prompt_toolkit's (history in `history`, completion of
    phrases and scene names); otherwise lines are read plainly, and the prompt is still
    printed unless the output is JSON. `on_prompt` is called once the first prompt shows
    (on a terminal, once prompt_toolkit has drawn it): slow background work starts then.
    """
    source = stdin or sys.stdin
    out = stdout or sys.stdout
    terminal = None
    if source is sys.stdin and source.isatty() and out.isatty() and not as_json:
        from scenechat.terminal import TerminalInput  # noqa: PLC0415 - only for a real terminal

        terminal = TerminalInput(
            prompt=PROMPT,
            history=history,
            names=manager.memory.names,
            things=lambda: _things_on_the_table(manager),
            on_shown=on_prompt,
        )
    if not as_json:
        print(greeting(manager, percepts=percepts), file=out, flush=True)
    if terminal is None:
        on_prompt()  # no line editor to draw: the prompt is printed at once
    while not manager.finished:
        line = terminal.read() if terminal else _read(source, out, show_prompt=not as_json)
        if line is None:
            if not as_json:
                print(GOODBYE, file=out, flush=True)
            break
        if not line.strip():
            continue
        _show(manager.handle(line), out, as_json=as_json)
    return 0


def _read(source: TextIO, out: TextIO, *, show_prompt: bool) -> str | None:
    """One line from a pipe or file, or None at its end."""
    if show_prompt:
        print(PROMPT, end="", file=out, flush=True)
    try:
        line = source.readline()
    except KeyboardInterrupt:
        return None
    return line.rstrip("\n") if line else None


def _show(turn: Turn, out: TextIO, *, as_json: bool) -> None:
    if as_json:
        print(turn.json_line(), file=out, flush=True)
    else:
        print(f"robot: {turn.reply}", file=out, flush=True)


def _things_on_the_table(manager: DialogueManager) -> list[str]:
    """Object ids and type words of the current percepts, for completion."""
    objects = manager.world.frame.objects
    return [*(o.id for o in objects), *(t.lower() for t in manager.world.type_names)]
