"""The default layout a recording opens with: table, hierarchy, degrees, dialogue and classes.

Every view is set up to read well on its own: the table framed from the robot's side, the
degree plot on a fixed 0-1 axis with its legend, the Classes view on the one document that
lists every class (a text view shows exactly one document: matching several is an error).
"""

from __future__ import annotations

import math
from typing import Any

from scenechat.viz import paths
from scenechat.viz.extent import Extent

DEFAULT_TABLE = Extent((-0.45, 0.1, 0.0), (0.45, 0.7, 0.1))
"""What the Table view frames before any object is drawn: the demo table's reach."""
ELEVATION_DEG = 55.0
"""How far above the table plane the eye looks down, from the robot's side (-y)."""
VIEW_M_PER_PX = 0.72 / 560
"""Metres of table per pixel of the Table view, per metre of eye distance: measured on a
screenshot of the default layout at 1600 x 1000 (0.6 m across took 291 pixels at 1.63 m)."""
HALF_WIDTH_TAN, HALF_HEIGHT_TAN = 0.36, 0.58
"""Tangents of half the Table view's field of view across and up (its 580 x 930 pixels in the
default layout, from the measurement above), less a tenth as a margin for the labels."""


def eye_distance_m(framed: Extent | None) -> float:
    """The least distance from which every corner of `framed` lies inside the Table view, as
    the eye looks at its middle from the robot's side: the near, front corners seen from close
    up need more room than the middle does."""
    extent = framed or DEFAULT_TABLE
    target = [(a + b) / 2 for a, b in zip(extent.low, extent.high, strict=True)]
    elevation = math.radians(ELEVATION_DEG)
    forward = (0.0, math.cos(elevation), -math.sin(elevation))  # from the eye to the target
    up = (0.0, math.sin(elevation), math.cos(elevation))
    corners = [
        (x - target[0], y - target[1], z - target[2])
        for x in (extent.low[0], extent.high[0])
        for y in (extent.low[1], extent.high[1])
        for z in (extent.low[2], extent.high[2])
    ]
    distance = 0.5
    while distance < 50:
        if all(_inside(c, distance, forward, up) for c in corners):
            return distance
        distance *= 1.05
    return distance


def _inside(
    corner: tuple[float, float, float],
    distance: float,
    forward: tuple[float, float, float],
    up: tuple[float, float, float],
) -> bool:
    depth = distance + sum(c * f for c, f in zip(corner, forward, strict=True))
    if depth <= 0.05:
        return False
    rise = sum(c * u for c, u in zip(corner, up, strict=True))
    return abs(corner[0]) / depth <= HALF_WIDTH_TAN * 0.9 and abs(rise) / depth <= (
        HALF_HEIGHT_TAN * 0.9
    )


def metres_per_px(framed: Extent | None) -> float:
    """About how many metres of the table one pixel of the Table view shows, at its middle."""
    return eye_distance_m(framed) * VIEW_M_PER_PX


def table_eye(
    framed: Extent | None,
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(eye position, look target) that frame `framed` as seen from the robot's side."""
    extent = framed or DEFAULT_TABLE
    target = tuple((a + b) / 2 for a, b in zip(extent.low, extent.high, strict=True))
    distance = eye_distance_m(extent)
    elevation = math.radians(ELEVATION_DEG)
    eye = (
        target[0],
        target[1] - distance * math.cos(elevation),
        target[2] + distance * math.sin(elevation),
    )
    return eye, (target[0], target[1], target[2])


def default_blueprint(framed: Extent | None = None) -> Any:
    import rerun.blueprint as rrb  # noqa: PLC0415 - rerun is imported only once recording starts

    eye, target = table_eye(framed)
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(
                name="Table",
                origin=paths.WORLD,
                eye_controls=rrb.EyeControls3D(
                    kind=rrb.Eye3DKind.Orbital, position=eye, look_target=target, eye_up=(0, 0, 1)
                ),
            ),
            rrb.Vertical(
                rrb.Tabs(
                    rrb.GraphView(name="Scene hierarchy", origin=paths.REDUCED_HIERARCHY),
                    rrb.GraphView(name="Every subsumption", origin=paths.FULL_HIERARCHY),
                ),
                rrb.TimeSeriesView(
                    name="Recognition degrees",
                    origin=paths.RECOGNITION,
                    axis_y=rrb.ScalarAxis(range=(0.0, 1.05), zoom_lock=True),
                    plot_legend=rrb.PlotLegend(corner=rrb.Corner2D.LeftBottom, visible=True),
                ),
            ),
            rrb.Vertical(
                rrb.TextLogView(name="Dialogue", origin=paths.DIALOGUE),
                rrb.TextDocumentView(name="Classes", origin=paths.CLASSES, contents="$origin"),
                row_shares=[3, 2],
            ),
            column_shares=[2, 2, 1.5],
        ),
        collapse_panels=True,
    )
