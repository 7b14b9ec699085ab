"""Where the hierarchy graph's nodes and degree labels go, so that no two labels overlap.

The viewer's own force layout put degree labels on top of scene names. Here the scenes are laid
out in rows by generality (a scene sits below every scene it is definitely a kind of, i.e. to
at least theta, and not the other way round), in teaching order, with room for their names;
then each edge's degree label takes the first spot along its edge where its box overlaps no
name and no label placed before it (strongest edges first). A label that finds none is left
out: the edge stays, and its degree is in the full graph's data and in `scenechat review`.

Units are the graph view's: at zoom 1 about a pixel, and text scales with the view's zoom, so a
layout free of overlaps stays free of them at any zoom.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

CHAR_W, LABEL_H, PAD_W = 8.0, 26.0, 22.0
"""About a label character's width, a label box's height and its side padding, in view units."""
GAP_X, ROW_Y, STAGGER_Y = 130.0, 160.0, 40.0
"""Room between names in a row, between rows, and the up-down stagger of neighbours in a row
(so that an edge between two scenes of one row does not run through the scene between them)."""
ROW_MAX = 6
"""Scenes per line: a wider row wraps onto the next line."""
ALONG = (0.5, 0.38, 0.62, 0.28, 0.72, 0.18, 0.82)
"""Fractions along an edge, sub to sup, tried in turn for its degree label."""
ACROSS = (0.0, -30.0, 30.0)
"""Offsets across an edge tried at each of those."""
MAX_LABELLED_EDGES = 120
"""Beyond this many edges the weakest are drawn without a label (the search is quadratic)."""

Point = tuple[float, float]


@dataclass(frozen=True)
class Box:
    x: float
    y: float
    w: float
    h: float

    def overlaps(self, other: Box) -> bool:
        return abs(self.x - other.x) * 2 < self.w + other.w and abs(self.y - other.y) * 2 < (
            self.h + other.h
        )


class Placed:
    """Boxes already placed, bucketed on a grid so that a new box is checked only against its
    neighbours (a graph of a thousand scenes would otherwise cost seconds per change)."""

    CELL = 200.0

    def __init__(self) -> None:
        self._cells: dict[tuple[int, int], list[Box]] = {}

    def _keys(self, box: Box) -> list[tuple[int, int]]:
        low_x, high_x = int((box.x - box.w / 2) // self.CELL), int((box.x + box.w / 2) // self.CELL)
        low_y, high_y = int((box.y - box.h / 2) // self.CELL), int((box.y + box.h / 2) // self.CELL)
        return [(i, j) for i in range(low_x, high_x + 1) for j in range(low_y, high_y + 1)]

    def add(self, box: Box) -> None:
        for key in self._keys(box):
            self._cells.setdefault(key, []).append(box)

    def free(self, box: Box) -> bool:
        return not any(
            box.overlaps(other) for key in self._keys(box) for other in self._cells.get(key, ())
        )


def label_box(text: str, at: Point) -> Box:
    return Box(at[0], at[1], len(text) * CHAR_W + PAD_W, LABEL_H)


def generality_depths(
    names: Sequence[str], pairs: Mapping[tuple[str, str], float], *, theta: float
) -> dict[str, int]:
    """For each scene, how many scenes are strictly more general: it is definitely a kind of
    them (degree >= theta) and they are not definitely a kind of it."""
    depth = dict.fromkeys(names, 0)
    for (sub, sup), degree in pairs.items():
        if sub in depth and degree >= theta and pairs.get((sup, sub), 0.0) < theta:
            depth[sub] += 1
    return depth


def node_positions(
    names: Sequence[str], pairs: Mapping[tuple[str, str], float], *, theta: float
) -> dict[str, Point]:
    """Rows by generality (the most general on top), each in teaching order and centred."""
    depth = generality_depths(names, pairs, theta=theta)
    rows: dict[int, list[str]] = {}
    for name in names:
        rows.setdefault(depth[name], []).append(name)
    lines = [
        row[i : i + ROW_MAX] for _, row in sorted(rows.items()) for i in range(0, len(row), ROW_MAX)
    ]
    positions: dict[str, Point] = {}
    for line_number, line in enumerate(lines):
        widths = [label_box(name, (0, 0)).w for name in line]
        total = sum(widths) + GAP_X * (len(line) - 1)
        x = -total / 2
        for k, (name, width) in enumerate(zip(line, widths, strict=True)):
            stagger = STAGGER_Y if k % 2 else 0.0
            positions[name] = (x + width / 2, line_number * ROW_Y + stagger)
            x += width + GAP_X
    return positions


def degree_spots(
    positions: Mapping[str, Point],
    edges: Sequence[tuple[str, str, str]],
) -> list[Point | None]:
    """For each (sub, sup, label text) edge, strongest first, where its label goes, or None."""
    taken = Placed()
    for name, at in positions.items():
        taken.add(label_box(name, at))
    spots: list[Point | None] = []
    for n, (sub, sup, text) in enumerate(edges):
        spot = None
        if n < MAX_LABELLED_EDGES:
            spot = _free_spot(positions[sub], positions[sup], text, taken)
        if spot is not None:
            taken.add(label_box(text, spot))
        spots.append(spot)
    return spots


def _free_spot(a: Point, b: Point, text: str, taken: Placed) -> Point | None:
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = max((dx * dx + dy * dy) ** 0.5, 1e-9)
    across = (-dy / length, dx / length)
    for along in ALONG:
        for offset in ACROSS:
            spot = (a[0] + along * dx + offset * across[0], a[1] + along * dy + offset * across[1])
            if taken.free(label_box(text, spot)):
                return spot
    return None
