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

from pathlib import Path

import pytest

from bench.devtools import find_chromium
from bench.screenshot import error_panels, record, screenshot
from tests.helpers import DATA, EXAMPLES


def test_the_error_panel_detector_finds_the_classes_error_and_nothing_in_a_good_view() -> None:
    panel = (DATA / "viewer-error-panel.png").read_bytes()  # "Can only show one text document"
    assert len(error_panels(panel)) == 1
    healthy = (DATA / "viewer-no-error.png").read_bytes()  # the degree plot and its legend
    assert error_panels(healthy) == []


@pytest.mark.skipif(
    find_chromium() is None,
    reason="Chromium is not installed (Debian's `chromium` package; CI installs it): "
    "the screenshot test drives the real web viewer in it",
)
def test_the_recorded_tour_shows_every_view_without_an_error(tmp_path: Path) -> None:
    recording = tmp_path / "tour.rrd"
    record(EXAMPLES / "tour.txt", recording)
    shot = screenshot(recording, tmp_path / "tour.png")
    assert shot.turn == 36
    assert {view.name for view in shot.views} == {
        "Table",
        "Scene hierarchy",
        "Every subsumption",
        "Recognition degrees",
        "Dialogue",
        "Classes",
    }
    assert shot.errors == []
    assert shot.png.stat().st_size > 50_000  # a painted viewer, not a blank page
