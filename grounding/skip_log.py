"""What a live percept source says about messages it cannot use: each problem once, then counted.

A detector that publishes a bad message usually publishes it 30 times a second; a log that
repeats it hides everything else. Every source (Zenoh, rclpy, a bag's replay) reports through
one of these: the first time a message is said it goes to the person, every later time it is
only counted, and `skipped` is the total of messages dropped, for the summary at the end.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

Reporter = Callable[[str], None]
SKIPPED = "skipped, the percepts stay as they were"


class SkipLog:
    """Says each distinct message once and counts skipped messages; safe from any thread."""

    def __init__(self, report: Reporter) -> None:
        self.skipped = 0
        self._report = report
        self._said: set[str] = set()
        self._lock = threading.Lock()

    def skip(self, problem: str) -> None:
        """A message that was not used: counted, and `problem` said once."""
        with self._lock:
            self.skipped += 1
        self.say(f"{problem}; {SKIPPED}")

    def say(self, message: str) -> None:
        """`message` to the person, unless it was said before."""
        with self._lock:
            if message in self._said:
                return
            self._said.add(message)
        self._report(message)
