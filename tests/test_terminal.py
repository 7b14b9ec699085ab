"""The real chat under a pseudo-terminal: the prompt, a reply, completion, Ctrl-C and Ctrl-D."""

from __future__ import annotations

import os
import pty
import re
import select
import subprocess
import sys
import time
from pathlib import Path

import pytest
from prompt_toolkit.completion import CompleteEvent
from prompt_toolkit.document import Document

from scenechat.terminal import SceneCompleter


class Terminal:
    """scenechat running on a pseudo-terminal, as a person at a keyboard would run it."""

    def __init__(self, home: Path) -> None:
        self.leader, follower = pty.openpty()
        environment = {
            **os.environ,
            "SCENECHAT_HOME": str(home),
            "TERM": "xterm",
            "PROMPT_TOOLKIT_NO_CPR": "1",
        }
        self.process = subprocess.Popen(
            [
                str(Path(sys.executable).with_name("scenechat")),
                "--memory",
                ":memory:",
                "--no-record",
            ],
            stdin=follower,
            stdout=follower,
            stderr=follower,
            env=environment,
            close_fds=True,
        )
        os.close(follower)
        self.screen = ""
        self._seen = 0

    def wait_for(self, text: str, timeout_s: float = 30.0) -> None:
        """Wait until `text` appears after everything waited for so far."""
        deadline = time.monotonic() + timeout_s
        while text not in self.text()[self._seen :]:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise AssertionError(f"never saw {text!r}; the screen was:\n{self.text()}")
            ready, _, _ = select.select([self.leader], [], [], remaining)
            if ready:
                try:
                    self.screen += os.read(self.leader, 4096).decode("utf-8", "replace")
                except OSError:  # the program ended
                    break
        self._seen = self.text().index(text, self._seen) + len(text)

    def text(self) -> str:
        """The screen without terminal control sequences."""
        return re.sub(r"\x1b\[[0-9;?]*[A-Za-z]|\x1b[=>]|\r", "", self.screen)

    def type(self, keys: str) -> None:
        os.write(self.leader, keys.encode())

    def close(self) -> int:
        code = self.process.wait(timeout=30)
        os.close(self.leader)
        return code


@pytest.fixture
def terminal(tmp_path: Path) -> Terminal:
    return Terminal(tmp_path / "home")


def test_the_chat_prompts_answers_and_quits_cleanly_on_ctrl_d(
    terminal: Terminal, tmp_path: Path
) -> None:
    terminal.wait_for("you>")
    terminal.type("this is a reading desk\r")
    terminal.wait_for("I learned 'reading desk' from hasBookRight 0.80.")
    terminal.wait_for("you>")
    terminal.type("half a line that I do not want\x03")  # Ctrl-C drops the line
    terminal.wait_for("you>")
    terminal.type("what is this?\r")
    terminal.wait_for("This is reading desk (definitely, 1.00).")
    terminal.wait_for("you>")
    terminal.type("\x04")  # Ctrl-D
    terminal.wait_for("Goodbye")
    assert terminal.close() == 0
    assert "I did not understand" not in terminal.text()
    history = (tmp_path / "home" / "history").read_text()
    assert "this is a reading desk" in history  # kept for the next session


def test_tab_completes_phrases_and_scene_names(terminal: Terminal) -> None:
    terminal.wait_for("you>")
    terminal.type("this is a breakfast table\r")
    terminal.wait_for("I learned 'breakfast table'")
    terminal.wait_for("you>")
    terminal.type("is this a brea\t")
    terminal.wait_for("is this a breakfast table")  # completion runs in the background
    terminal.type("\r")
    terminal.wait_for("Yes: this is breakfast table (definitely, 1.00).")
    terminal.wait_for("you>")
    terminal.type("where is the bo\t")  # the demo table's books: B 1.00, D .80
    terminal.wait_for("where is the book")  # completion runs in the background: wait for it
    terminal.type("\r")
    terminal.wait_for("Which one do you mean: B (1.00) or D (0.80)?")  # two books: it asks
    terminal.type("the left one\r")
    terminal.wait_for("B (a book, 1.00) is left of D (0.90).")
    terminal.wait_for("you>")
    terminal.type("quit\r")
    terminal.wait_for("Goodbye")
    assert terminal.close() == 0


def test_the_completer_offers_table_phrases_then_the_objects_on_the_table() -> None:
    completer = SceneCompleter(lambda: ["reading desk"], lambda: ["B", "C2", "book", "cup"])

    def offered(text: str) -> list[str]:
        return [c.text for c in completer.get_completions(Document(text), CompleteEvent())]

    assert "where is the " in offered("wh")
    assert offered("where is the c") == ["C2", "cup"]
    assert offered("remove the ") == ["B", "C2", "book", "cup"]
    assert offered("is this a rea") == ["reading desk"]  # scene names after scene phrases
    assert offered("where is the cup near the ") == []  # only right after the phrase
