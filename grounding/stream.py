"""A JSON Lines stream of percept frames, read while the person chats.

Each line is one complete frame and replaces the percepts; the newest valid frame wins. A bad
line is reported (with its line number and what was wrong) and skipped: the previous percepts
stay. A file stream is followed as it grows, like `tail -f`, so a perception pipeline can
append to it; standard input is read until it ends.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from scenechat.grounding.errors import FrameError
from scenechat.grounding.frame import Frame, parse_frame_text
from scenechat.grounding.newest import NewestFrame

MAX_LINE_CHARS = 10_000_000
POLL_S = 0.05
"""How often a followed file is checked for new lines."""

Reporter = Callable[[str], None]


class FrameStream:
    """Reads frames on a background thread; `latest()` hands over the newest one."""

    def __init__(self, lines: TextIO, *, name: str, follow: bool, report: Reporter) -> None:
        self.name = name
        self._lines = lines
        self._follow = follow
        self._report = report
        self.slot = NewestFrame()
        self._read_any = threading.Event()
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._run, name="scenechat-percepts", daemon=True)
        self._thread.start()

    @classmethod
    def from_path(cls, path: Path, *, report: Reporter) -> FrameStream:
        if path.is_dir():
            raise FrameError(f"stream {path}: is a directory; expected a JSON Lines file")
        try:
            lines = path.open(encoding="utf-8", errors="surrogateescape")
        except FileNotFoundError:
            raise FrameError(f"stream {path}: no such file; give a JSON Lines file") from None
        except OSError as error:
            raise FrameError(f"stream {path}: cannot be read ({error.strerror})") from None
        return cls(lines, name=str(path), follow=True, report=report)

    def latest(self) -> Frame | None:
        """The newest frame since the last call, or None when none came."""
        return self.slot.take()

    def wait_for_first(self, timeout_s: float) -> None:
        """Give the stream a moment to deliver its first frame (or its first bad line)."""
        self._read_any.wait(timeout_s)

    def close(self) -> None:
        self._stopped.set()
        self._thread.join(1.0)

    # -- the reading thread --------------------------------------------------------------
    def _run(self) -> None:
        number, pending = 0, ""
        while not self._stopped.is_set():
            chunk = self._lines.readline()
            if not chunk:
                if not self._follow:
                    break
                self._read_any.set()  # all there is for now
                time.sleep(POLL_S)
                continue
            pending += chunk
            if self._follow and not pending.endswith("\n"):
                continue  # a line still being written: wait for its end
            number += 1
            self._take(pending, number)
            pending = ""
            self._read_any.set()
        if pending:
            self._take(pending, number + 1)
        self._read_any.set()

    def _take(self, line: str, number: int) -> None:
        where = f"{self.name} line {number}"
        if not line.strip():
            return
        if len(line) > MAX_LINE_CHARS:
            self._report(f"stream {where}: longer than {MAX_LINE_CHARS} characters; skipped")
            return
        if any("\udc80" <= ch <= "\udcff" for ch in line):
            self._report(f"stream {where}: not UTF-8 text; skipped")
            return
        try:
            frame = parse_frame_text(line, source=where)
        except FrameError as error:
            self._report(f"{error}; line skipped, the percepts stay as they were")
            return
        self.slot.put(frame)
