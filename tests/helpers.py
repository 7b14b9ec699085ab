"""Helpers the tests share: run scenechat as a person would, talk to it, read what it says.

Waiting is always bounded: reads go through `select` with a deadline, so a scenechat that
stops answering fails the test with what it had said, instead of hanging the suite.
"""

from __future__ import annotations

import os
import select
import subprocess
import sys
import time
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
DATA = Path(__file__).resolve().parent / "data"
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


_UNREAD: dict[int, str] = {}
"""What a process printed beyond the text last waited for, by process id."""


def read_until(process: subprocess.Popen[str], text: str, *, timeout_s: float = 60.0) -> str:
    """What the process printed up to and including `text`; what follows stays for the next
    read. Returns what it had, without `text`, when the time runs out or the output ends."""
    assert process.stdout is not None
    descriptor = process.stdout.fileno()
    seen = _UNREAD.pop(process.pid, "")
    deadline = time.monotonic() + timeout_s
    while text not in seen and (remaining := deadline - time.monotonic()) > 0:
        ready, _, _ = select.select([descriptor], [], [], remaining)
        if not ready:
            break
        chunk = os.read(descriptor, 65536)
        if not chunk:
            break
        seen += chunk.decode("utf-8", "replace")
    if text not in seen:
        return seen
    end = seen.index(text) + len(text)
    if seen[end:]:
        _UNREAD[process.pid] = seen[end:]
    return seen[:end]


def recorded(script: Path, folder: Path) -> Path:
    """The recording of `script` played on a memory that keeps nothing, in `folder`."""
    path = folder / f"{script.stem}.rrd"
    result = scenechat("run", str(script), "--memory", ":memory:", "--record", str(path))
    assert result.returncode == 0, result.stderr
    return path
