"""The recorded tour in the real web viewer (headless Chromium), at its last turn: no view may
show an error.

One browser session (the viewer's wasm takes up to a minute to start under the software
rasteriser). The error check has two halves: what the viewer reports about its views (its
Viewer Control state), and the error panel's colours in the picture, since the state API does
not report a view class's own errors such as the Classes view's "Can only show one text
document at a time". The second half is checked here against a crop of that very panel, taken
from the viewer before the Classes view was fixed.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from tests.helpers import DATA, EXAMPLES

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = next(
    (found for name in (os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser")
     if name and (found := shutil.which(name))),
    None,
)  # fmt: skip


def _screenshot(*arguments: str) -> dict[str, Any]:
    """The maintainer's screenshot program, run as they run it; what it saw, as JSON."""
    done = subprocess.run(
        [sys.executable, "-m", "bench.screenshot", "--json", *arguments],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert done.returncode in (0, 1), done.stderr
    found: dict[str, Any] = json.loads(done.stdout)
    return found


def test_the_error_panel_detector_finds_the_classes_error_and_nothing_in_a_good_view() -> None:
    panel = _screenshot("--panels", str(DATA / "viewer-error-panel.png"))  # "Can only show one
    assert len(panel["error_panels"]) == 1  # text document at a time"
    healthy = _screenshot("--panels", str(DATA / "viewer-no-error.png"))  # a degree plot
    assert healthy["error_panels"] == []


@pytest.mark.skipif(
    CHROMIUM is None,
    reason="Chromium is not installed (Debian's `chromium` package; CI installs it): "
    "the screenshot test drives the real web viewer in it",
)
def test_the_recorded_tour_shows_every_view_without_an_error(tmp_path: Path) -> None:
    shot = _screenshot("--script", str(EXAMPLES / "tour.txt"), "--out", str(tmp_path / "tour.png"))
    assert shot["turn"] == 36
    assert {view["name"] for view in shot["views"]} == {
        "Table",
        "Scene hierarchy",
        "Every subsumption",
        "Recognition degrees",
        "Dialogue",
        "Classes",
    }
    assert shot["errors"] == []
    assert Path(shot["png"]).stat().st_size > 50_000  # a painted viewer, not a blank page
