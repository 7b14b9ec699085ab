"""Look at a recording as a person does: `python -m bench.screenshot [options]`.

Records a dialogue script (default `examples/tour.txt`, on a fresh in-memory memory), serves
the file with `scenechat review --web` on 127.0.0.1, opens it in headless Chromium (driven
through its DevTools protocol, rendering with the software rasteriser), moves the time cursor
to the chosen turn, saves a PNG, and prints every view with what the viewer itself reports
about it. Exit status 0 when no view reports an error, 1 when one does, 2 when the viewer could
not be reached (no Chromium, a viewer that never loaded).
"""

from __future__ import annotations

import argparse
import io
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from bench.devtools import LOOPBACK, Browser, DevToolsError
from bench.viewer_state import STARTED, ViewerState, ViewState, hold_time, read_state

ROOT = Path(__file__).resolve().parent.parent
SETTLE_S = 6.0
"""How long the viewer paints at the chosen turn before the picture is taken: the graph views
lay their nodes out by a force simulation that runs for a few seconds."""


ERROR_PANEL_RGB = (253, 230, 238)
"""The fill of the viewer's error panel (light theme), e.g. behind "Can only show one text
document at a time": measured on a screenshot of it. The viewer's state API does not report
that error (a view class's own failure, not a visualizer's), so the picture is read for it."""
ERROR_ICON_RGB = (236, 0, 79)
"""The red of the "!" icon at the start of every error panel."""
MIN_PANEL_PX = 1500
"""An error panel of one line is about 400 x 40 pixels; thin lines of a near colour are not."""


def error_panels(png: bytes) -> list[tuple[int, int, int, int]]:
    """Bounding boxes (left, top, right, bottom) of the error panels in a screenshot: runs of
    rows holding the panel's fill, each with the red icon in it."""
    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    fill = np.all(pixels == ERROR_PANEL_RGB, axis=2)
    icon = np.all(pixels == ERROR_ICON_RGB, axis=2)
    rows = np.flatnonzero(fill.sum(axis=1) >= 40)
    panels = []
    for run in np.split(rows, np.flatnonzero(np.diff(rows) > 1) + 1) if rows.size else []:
        top, bottom = int(run[0]), int(run[-1]) + 1
        columns = np.flatnonzero(fill[top:bottom].any(axis=0))
        left, right = int(columns[0]), int(columns[-1]) + 1
        if fill[top:bottom].sum() >= MIN_PANEL_PX and icon[top:bottom, left:right].sum() >= 20:
            panels.append((left, top, right, bottom))
    return panels


@dataclass(frozen=True)
class Shot:
    png: Path
    turn: int
    views: tuple[ViewState, ...]
    panels: tuple[tuple[int, int, int, int], ...]
    """Error panels seen in the picture."""

    @property
    def errors(self) -> list[str]:
        """Every error a view reports, and every error panel in the picture."""
        reported = [
            f"{v.name}: {r.summary}" for v in self.views for r in v.reports if r.severity == "error"
        ]
        seen = [f"an error panel at {box} (left, top, right, bottom)" for box in self.panels]
        return reported + seen


def scenechat_command() -> str:
    beside = Path(sys.executable).with_name("scenechat")
    return str(beside) if beside.exists() else "scenechat"


def record(script: Path, recording: Path) -> None:
    """Play `script` on a fresh memory into `recording` (a failed expectation is not fatal)."""
    result = subprocess.run(
        [
            scenechat_command(),
            "run",
            str(script),
            "--memory",
            ":memory:",
            "--record",
            str(recording),
        ],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "CI": "1"},
    )
    if result.returncode not in (0, 1) or not recording.is_file():
        raise DevToolsError(f"recording {script} failed: {result.stderr.strip()[-500:]}")


def last_turn(recording: Path) -> int:
    from scenechat.viz.recording_contents import transcript  # noqa: PLC0415 - imports rerun

    return max(turn for turn, _, _ in transcript(recording))


def free_port_pair() -> int:
    """A port P with P + 1 free too (the viewer's page, then its gRPC proxy)."""
    for _ in range(50):
        with socket.socket() as probe:
            probe.bind((LOOPBACK, 0))
            port: int = probe.getsockname()[1]
        with socket.socket() as second:
            try:
                second.bind((LOOPBACK, port + 1))
            except OSError:
                continue
        return port
    raise DevToolsError("no two adjacent free ports on 127.0.0.1")


@contextmanager
def served(recording: Path) -> Iterator[int]:
    """`scenechat review FILE --web` on a free port, stopped afterwards; yields the port."""
    port = free_port_pair()
    process = subprocess.Popen(
        [scenechat_command(), "review", str(recording), "--web", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "CI": "1"},
    )
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                socket.create_connection((LOOPBACK, port), timeout=1).close()
                socket.create_connection((LOOPBACK, port + 1), timeout=1).close()
                break
            except OSError:
                time.sleep(0.2)
        else:
            raise DevToolsError("scenechat review --web did not start listening within 30 s")
        yield port
    finally:
        process.terminate()  # review stops its rerun server on SIGTERM
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def viewer_url(port: int) -> str:
    proxy = f"rerun+http://{LOOPBACK}:{port + 1}/proxy"
    return f"http://{LOOPBACK}:{port}/?url={urllib.parse.quote(proxy, safe='')}"


def _wait(what: str, ready: object, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if callable(ready) and ready():
            return
        time.sleep(0.5)
    raise DevToolsError(f"the viewer {what} within {timeout_s:.0f} s")


def screenshot(
    recording: Path,
    out: Path,
    *,
    turn: int | None = None,
    width: int = 1600,
    height: int = 1000,
    timeout_s: float = 180.0,
) -> Shot:
    """Open `recording` in the web viewer at `turn` (default the last) and save `out`."""
    final = last_turn(recording)
    turn = final if turn is None else turn
    with served(recording) as port, Browser(width=width, height=height) as page:
        page.navigate(viewer_url(port))
        _wait("did not start", lambda: bool(page.evaluate(STARTED)), timeout_s)

        def loaded() -> bool:
            state = read_state(page)
            return state.loading == 0 and state.timelines.get("turn", (0, 0))[1] >= final

        _wait("did not load the whole recording", loaded, timeout_s)
        if not hold_time(page, "turn", turn):
            raise DevToolsError(f"the viewer's time cursor did not stay at turn {turn}")
        time.sleep(SETTLE_S)
        out.parent.mkdir(parents=True, exist_ok=True)
        png = page.screenshot_png()
        out.write_bytes(png)
        state: ViewerState = read_state(page)
    if state.cursor != turn:
        raise DevToolsError(f"the viewer's time cursor moved from turn {turn} to {state.cursor}")
    return Shot(out, turn, state.views, tuple(error_panels(png)))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.screenshot", description=__doc__)
    parser.add_argument("--script", type=Path, default=ROOT / "examples" / "tour.txt")
    parser.add_argument("--rrd", type=Path, help="an existing recording instead of a script")
    parser.add_argument("--turn", type=int, help="the turn to show (default: the last)")
    parser.add_argument("--out", type=Path, default=Path("viewer.png"), help="the PNG to write")
    parser.add_argument("--width", type=int, default=1600)
    parser.add_argument("--height", type=int, default=1000)
    parser.add_argument("--json", action="store_true", help="print what was seen as JSON")
    parser.add_argument(
        "--panels", type=Path, metavar="PNG", help="only count the error panels in a picture"
    )
    options = parser.parse_args(argv)
    if options.panels is not None:
        print(json.dumps({"error_panels": error_panels(options.panels.read_bytes())}))
        return 0
    try:
        with tempfile.TemporaryDirectory(prefix="scenechat-shot-") as scratch:
            recording = options.rrd
            if recording is None:
                recording = Path(scratch) / "session.rrd"
                record(options.script, recording)
            shot = screenshot(
                recording,
                options.out,
                turn=options.turn,
                width=options.width,
                height=options.height,
            )
    except (DevToolsError, OSError) as error:
        print(f"screenshot: {error}", file=sys.stderr)
        return 2
    if options.json:
        print(json.dumps(_as_json(shot)))
    else:
        _print(shot)
    return 1 if shot.errors else 0


def _as_json(shot: Shot) -> dict[str, object]:
    return {
        "png": str(shot.png),
        "turn": shot.turn,
        "views": [
            {"name": v.name, "reports": [f"{r.severity}: {r.summary}" for r in v.reports]}
            for v in shot.views
        ],
        "errors": [str(problem) for problem in shot.errors],
    }


def _print(shot: Shot) -> None:
    print(f"{shot.png}: turn {shot.turn}")
    for view in shot.views:
        status = "; ".join(f"{r.severity}: {r.summary}" for r in view.reports) or "ok"
        print(f"  {view.name} ({view.view_class}, {view.origin or '/'}): {status}")
    for problem in shot.errors:
        print(f"  error: {problem}")


if __name__ == "__main__":
    sys.exit(main())
