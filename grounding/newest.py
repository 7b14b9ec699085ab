"""The one "newest frame wins" slot every live percept source feeds (stream, Zenoh, bag).

A producer thread puts validated frames; the dialogue takes the newest before a turn. A frame
replaced before anyone took it is counted as dropped: a slow turn never queues old frames, and
the count tells whether the percepts come faster than the dialogue looks at them.
"""

from __future__ import annotations

import threading
import time

from scenechat.grounding.frame import Frame
from scenechat.grounding.skip_log import SkipLog


class NewestFrame:
    """A one-frame mailbox with counts; safe to use from any thread."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._newest: Frame | None = None
        self._arrived = threading.Event()
        self.delivered = 0
        """Frames put."""
        self.dropped = 0
        """Frames replaced by a newer one before they were taken."""
        self.last_put_monotonic: float | None = None

    def put(self, frame: Frame) -> None:
        with self._lock:
            if self._newest is not None:
                self.dropped += 1
            self._newest = frame
            self.delivered += 1
            self.last_put_monotonic = time.monotonic()
        self._arrived.set()

    def take(self) -> Frame | None:
        """The newest frame since the last take, or None when none came."""
        with self._lock:
            frame, self._newest = self._newest, None
        return frame

    def wait(self, timeout_s: float) -> bool:
        """True once any frame has been put (now or within `timeout_s`)."""
        return self._arrived.wait(timeout_s)

    def age_s(self) -> float | None:
        """Seconds since the last frame was put, or None before the first."""
        last = self.last_put_monotonic
        return None if last is None else time.monotonic() - last


class MessageFrames:
    """What the dialogue sees of a source of robot messages (a live topic, a bag): the newest
    frame its thread put, and how many bad messages it skipped."""

    slot: NewestFrame
    log: SkipLog

    @property
    def skipped(self) -> int:
        return self.log.skipped

    def latest(self) -> Frame | None:
        return self.slot.take()

    def wait_for_first(self, timeout_s: float) -> bool:
        return self.slot.wait(timeout_s)
