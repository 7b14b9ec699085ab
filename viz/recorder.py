"""The recording observer: streams every finished turn to a Rerun recording (.rrd).

rerun takes about a second to import, so the recorder starts it on a background thread while the
person reads the first prompt; each turn then waits only for its own data to be logged and
flushed, so a killed session leaves every finished turn readable. Any failure (an unwritable
path, a full disk, a rerun error) is reported once on stderr and the recorder turns itself off:
the conversation goes on without it.
"""

from __future__ import annotations

import os
import queue
import sys
import threading
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

from scenechat.dialogue import TurnEvent
from scenechat.viz import paths
from scenechat.viz.blueprint import default_blueprint
from scenechat.viz.extent import Extent
from scenechat.viz.turn_logging import LoggingOptions, RecordingState, log_turn
from scenechat.viz.world_logging import extent_of

TURN_TIMEOUT_S = 30.0
"""How long a turn waits for its data to reach the file before the recorder gives up."""


class Recorder:
    """Observer of turns that writes them to `path` (or streams to a viewer at `connect_url`)."""

    def __init__(
        self,
        path: Path | None,
        *,
        connect_url: str | None = None,
        strict: bool = False,
        options: LoggingOptions | None = None,
    ) -> None:
        self.path = path
        self.connect_url = connect_url
        self.strict = strict
        self.options = options or LoggingOptions()
        self.failed: str | None = None
        self.frames_dropped: Callable[[], int] | None = None
        """Set for a live percept source: its dropped-frame count is logged with each turn."""
        self._state = RecordingState()
        self._opened = False
        self._framed: Extent | None = None
        """What the blueprint last sent frames in the Table view."""
        self._events: queue.Queue[tuple[TurnEvent | None, threading.Event]] = queue.Queue()
        self._begun = threading.Event()
        self._worker = threading.Thread(target=self._run, name="scenechat-recorder", daemon=True)
        self._worker.start()

    def begin(self) -> None:
        """Start loading rerun (about a second of work on a background thread). A chat on a
        terminal calls this once its prompt shows, so the import never slows the prompt."""
        self._begun.set()

    def __call__(self, event: TurnEvent) -> None:
        """Log one turn and return once it is flushed (or the recorder has failed)."""
        if self.failed is not None:
            return
        self.begin()  # at the latest with the first turn
        done = threading.Event()
        self._events.put((event, done))
        done.wait(TURN_TIMEOUT_S)

    def close(self) -> None:
        """Finish the file (its footer) and stop the worker."""
        done = threading.Event()
        self._events.put((None, done))
        self.begin()
        self._worker.join(TURN_TIMEOUT_S)

    # -- worker --------------------------------------------------------------------------
    def _run(self) -> None:
        self._begun.wait()
        rr, rec = self._start()
        while True:
            event, done = self._events.get()
            try:
                if event is None:
                    self._finish(rec)
                    return
                if rec is not None and self.failed is None:
                    self._guarded(lambda e=event: self._log(rr, rec, e))
            finally:
                done.set()

    def _start(self) -> tuple[Any, Any]:
        result: list[Any] = [None, None]

        def start() -> None:
            import rerun as rr  # noqa: PLC0415 - the slow import, off the start-up path

            rr.set_strict_mode(self.strict)
            rec = rr.RecordingStream(paths.APPLICATION_ID, recording_id=uuid.uuid4())
            result[:] = [rr, rec]

        self._guarded(start)
        return result[0], result[1]

    def _open(self, rec: Any, framed: Extent | None) -> None:
        """The file (or viewer) opens at the first turn, so that the blueprint can frame the
        table that turn shows."""
        self._framed = framed
        if self.connect_url is not None:
            rec.connect_grpc(self.connect_url, default_blueprint=default_blueprint(framed))
        elif self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            rec.save(self.path, default_blueprint=default_blueprint(framed))
        self._opened = True

    def _log(self, rr: Any, rec: Any, event: TurnEvent) -> None:
        if not self._opened:
            first = extent_of(event.world) if event.world is not None else None
            self._open(rec, first.widened() if first is not None else None)
        log_turn(rr, rec, event, self._state, self.options)
        if self.frames_dropped is not None:
            rec.log(paths.FRAMES_DROPPED, rr.Scalars(float(self.frames_dropped())))
        framed = self._state.framed
        if framed is not None and (self._framed is None or not self._framed.contains(framed)):
            # a table that reaches beyond what the view frames: the blueprint frames it all (the
            # viewer shows the last one sent; the margin keeps that to a few per session)
            self._framed = framed.widened()
            rec.send_blueprint(default_blueprint(self._framed), make_active=True, make_default=True)
        rec.flush(timeout_sec=TURN_TIMEOUT_S)

    def _finish(self, rec: Any) -> None:
        if rec is not None and self.failed is None:

            def finish() -> None:
                if not self._opened:
                    self._open(rec, None)
                rec.flush(timeout_sec=TURN_TIMEOUT_S)
                rec.disconnect()

            self._guarded(finish)

    def _guarded(self, action: Any) -> None:
        try:
            action()
        except Exception as error:  # noqa: BLE001 - a recording failure must not end the chat
            self._fail(error)

    def _fail(self, error: BaseException) -> None:
        if self.failed is None:
            self.failed = str(error) or type(error).__name__
            where = self.connect_url or str(self.path)
            print(
                f"scenechat: recording to {where} stopped ({self.failed}); "
                "the conversation goes on without it",
                file=sys.stderr,
            )


def open_recorder(
    path: Path | None,
    *,
    connect_url: str | None = None,
    strict: bool = False,
    arrows_above: float = LoggingOptions.arrows_above,
    degree_plots: int = LoggingOptions.degree_plots,
    deferred: bool = False,
) -> Recorder:
    """The recorder the session opens (`deferred`: rerun loads only once `begin()` is called).

    `SCENECHAT_RERUN_STRICT=1` in the environment turns rerun's strict mode on (the tests do),
    so malformed logging raises inside the recorder and is reported, instead of only warning.
    """
    strict = strict or os.environ.get("SCENECHAT_RERUN_STRICT") == "1"
    options = LoggingOptions(arrows_above=arrows_above, degree_plots=degree_plots)
    recorder = Recorder(path, connect_url=connect_url, strict=strict, options=options)
    if not deferred:  # else rerun loads on `begin()`, or with the first turn
        recorder.begin()
    return recorder
