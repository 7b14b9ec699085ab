"""Shared fixtures: a private scenechat home per test, and rerun kept quiet and strict."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

os.environ.setdefault("CI", "1")  # rerun: no analytics from tests
os.environ["SCENECHAT_RERUN_STRICT"] = "1"  # recordings made by the tests use strict mode
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(autouse=True)
def private_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """No test reads or writes the person's real memory or recordings."""
    home = tmp_path / "scenechat-home"
    monkeypatch.setenv("SCENECHAT_HOME", str(home))
    return home


SCENECHAT = Path(sys.executable).with_name("scenechat")
"""The installed console script, beside this interpreter."""


def scenechat(
    *args: str, stdin: str = "", cwd: Path | None = None
) -> subprocess.CompletedProcess[str]:
    """Run the command line to its end, as a user would, with `stdin` as its input."""
    return subprocess.run(
        [str(SCENECHAT), *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=120,
        cwd=cwd,
        check=False,
    )


def start_scenechat(*args: str) -> subprocess.Popen[str]:
    """Start the command line with pipes, to talk to it while it runs."""
    return subprocess.Popen(
        [str(SCENECHAT), *args],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def say(process: subprocess.Popen[str], text: str) -> None:
    assert process.stdin is not None
    process.stdin.write(text)
    process.stdin.flush()


def read_until(process: subprocess.Popen[str], text: str, *, timeout_s: float = 60.0) -> str:
    """What the process printed, line by line, until `text` (or the time runs out)."""
    assert process.stdout is not None
    deadline = time.monotonic() + timeout_s
    seen = ""
    while text not in seen and time.monotonic() < deadline:
        seen += process.stdout.readline()
    return seen
