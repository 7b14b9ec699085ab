"""The table as the recording draws it: boxes, relation arrows, a few readable labels.

Every relation above `--arrows-above` is an arrow (coloured by kind, from box surface to box
surface, parallel arrows of one pair stacked a little apart so none hides another); the labels
of all of them are kept in the data, but the viewer shows only the strongest few. The labels
the view shows, objects' first, then relations', are placed by `label_spots` where no label
already is as the eye sees them (the viewer would put each at its box's centre or arrow's
middle, on top of each other). A person reads six labels; forty on top of each other they do
not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from scenechat.grounding import GroundedScene, laid_out
from scenechat.viz import palette, paths
from scenechat.viz.blueprint import ELEVATION_DEG, metres_per_px
from scenechat.viz.extent import Extent

MAX_ARROWS = 2_000
"""Relations drawn per frame, strongest first, each once (no converse arrow back): a table of
200 objects has 70,000 above 0.1, which no one reads and which cost 200 ms a frame."""
MAX_RELATION_LABELS = 6
"""Labels shown in the view: the strongest relations; the rest are unlabelled arrows."""
MAX_OBJECT_LABELS = 40
"""Objects labelled in the view (the first in the frame); the rest keep their label in the data
(and the viewer's hover): placing labels apart costs a comparison per pair."""
STACK_M = 0.012
"""How far apart parallel arrows between the same two objects are drawn, upwards."""
LABEL_LIFT_M = 0.03
LABEL_LINES = 6
"""How many lines above its boxes a label may be raised to find a free spot."""
"""A relation label floats this far above the taller of its two boxes."""
CHAR_PX, LINE_PX = 7.5, 22.0
"""About how wide a label character is and how tall a label line, in the viewer, in pixels."""


def display_positions(world: GroundedScene) -> Any:
    """Frame positions, or a row along +x for a frame that gives relations only."""
    return np.array(
        [item.position_in_table_m for item in laid_out(world.frame)], dtype=float
    ).reshape(-1, 3)


def half_sizes(world: GroundedScene) -> Any:
    return np.array([[s / 2 for s in o.size_m] for o in world.frame.objects], dtype=float).reshape(
        -1, 3
    )


def extent_of(world: GroundedScene) -> Extent | None:
    """The boxes' extent, or None for an empty table."""
    if not world.frame.objects:
        return None
    centres, halves = display_positions(world), half_sizes(world)
    low, high = (centres - halves).min(axis=0), (centres + halves).max(axis=0)
    return Extent(tuple(map(float, low)), tuple(map(float, high)))  # type: ignore[arg-type]


def log_world(
    rr: Any,
    rec: Any,
    world: GroundedScene,
    *,
    type_colours: dict[str, palette.RGB],
    arrows_above: float,
    framed: Extent | None,
) -> None:
    objects = world.frame.objects
    centres, halves = display_positions(world), half_sizes(world)
    labels, colours = [], []
    for item in objects:
        name, degree = item.likeliest_type()
        labels.append(f"{item.id}: {name} {short(degree)}")
        if name not in type_colours:
            type_colours[name] = palette.type_colour(len(type_colours))
        colours.append(type_colours[name])
    rec.log(
        paths.OBJECTS,
        rr.Boxes3D(
            centers=centres, half_sizes=halves, labels=labels, colors=colours, show_labels=False
        ),
    )
    index = {item.id: i for i, item in enumerate(objects)}
    shown = [r for r in world.statements(limit=MAX_ARROWS) if r.degree > arrows_above]
    pairs = [(index[r.reference], index[r.target]) for r in shown]
    origins, vectors = _arrows(centres, halves, pairs)
    rec.log(
        paths.RELATIONS,
        rr.Arrows3D(
            origins=origins,
            vectors=vectors,
            labels=[f"{r.relation} {r.degree:.2f}" for r in shown],
            colors=[palette.relation_colour(r.relation) for r in shown],
            show_labels=False,
        ),
    )
    strongest = shown[:MAX_RELATION_LABELS]
    texts = [f"{r.target} {r.relation} {r.reference} {r.degree:.2f}" for r in strongest]
    named = min(len(objects), MAX_OBJECT_LABELS)
    anchors = [
        (float(c[0]), float(c[1]), float(c[2] + h[2]) + 0.005)
        for c, h in zip(centres[:named], halves[:named], strict=True)
    ]
    for r, t in pairs[: len(strongest)]:
        middle = (centres[r] + centres[t]) / 2
        top = max(centres[r][2] + halves[r][2], centres[t][2] + halves[t][2]) + LABEL_LIFT_M
        anchors.append((float(middle[0]), float(middle[1]), float(top)))
    spots = label_spots(anchors, labels[:named] + texts, metres_per_px=metres_per_px(framed))
    _log_labels(
        rr,
        rec,
        paths.OBJECT_LABELS,
        spots=spots[:named],
        texts=labels[:named],
        colours=colours[:named],
    )
    kinds = [palette.relation_colour(r.relation) for r in strongest]
    _log_labels(rr, rec, paths.RELATION_LABELS, spots=spots[named:], texts=texts, colours=kinds)
    features = "\n".join(f"- {f}: {c:.4g}" for f, c in world.individual.items())
    if len(shown) == MAX_ARROWS:
        features += f"\n\n(arrows: the {MAX_ARROWS} strongest relations)"
    rec.log(paths.SCENE, rr.TextDocument(features or "(no features)", media_type="text/markdown"))


def _log_labels(
    rr: Any,
    rec: Any,
    entity: str,
    *,
    spots: Sequence[tuple[float, float, float] | None],
    texts: Sequence[str],
    colours: Sequence[palette.RGB],
) -> None:
    """Labels as tiny points at their spots (those that found none are left out)."""
    kept = [(s, t, c) for s, t, c in zip(spots, texts, colours, strict=True) if s is not None]
    rec.log(
        entity,
        rr.Points3D(
            [s for s, _, _ in kept] or np.zeros((0, 3)),
            labels=[t for _, t, _ in kept],
            colors=[c for _, _, c in kept],
            radii=0.002,
        ),
    )


def short(degree: float) -> str:
    """`.80` and `1.00`: the label form of a degree."""
    text = f"{degree:.2f}"
    return text[1:] if text.startswith("0.") else text


def _surface_reach(halves: Any, directions: Any) -> Any:
    """From boxes' centres along unit `directions` (one row each), the distance to the surface."""
    with np.errstate(divide="ignore"):
        reach = np.where(np.abs(directions) > 1e-9, halves / np.abs(directions), np.inf)
    return reach.min(axis=1)


def _arrows(centres: Any, halves: Any, pairs: Sequence[tuple[int, int]]) -> tuple[Any, Any]:
    """Arrows from surface to surface (centre to centre for boxes too close for a gap); the
    k-th arrow of one pair raised k stacking steps."""
    if not pairs:
        return np.zeros((0, 3)), np.zeros((0, 3))
    index = np.array(pairs, dtype=int).reshape(-1, 2)
    starts, ends = centres[index[:, 0]], centres[index[:, 1]]
    spans = ends - starts
    lengths = np.linalg.norm(spans, axis=1)
    directions = np.divide(
        spans, lengths[:, None], out=np.zeros_like(spans), where=lengths[:, None] > 1e-9
    )
    near_end = _surface_reach(halves[index[:, 0]], directions)
    far_end = _surface_reach(halves[index[:, 1]], directions)
    apart = (lengths > 1e-9) & (near_end + far_end < lengths * 0.9)  # only the gap is drawn
    starts = np.where(apart[:, None], starts + directions * near_end[:, None], starts)
    ends = np.where(apart[:, None], ends - directions * far_end[:, None], ends)
    seen: dict[frozenset[int], int] = {}
    lifts = np.zeros(len(pairs))
    for n, (r, t) in enumerate(pairs):
        key = frozenset((r, t))
        lifts[n] = seen.get(key, 0)
        seen[key] = int(lifts[n]) + 1
    starts = starts + np.outer(lifts * STACK_M, (0.0, 0.0, 1.0))
    return starts, ends - starts + np.outer(lifts * STACK_M, (0.0, 0.0, 1.0))


def label_spots(
    anchors: Sequence[tuple[float, float, float]],
    texts: Sequence[str],
    *,
    metres_per_px: float,
    lines: int = LABEL_LINES,
) -> list[tuple[float, float, float] | None]:
    """Where each label goes, in order: at its anchor, or raised a line at a time until it
    overlaps no label placed before it as the eye sees them (across is x; up on the screen is
    z, foreshortened by the eye's elevation, plus y, the far side of the table higher up);
    None for one that finds no free spot within `lines`."""
    elevation = math.radians(ELEVATION_DEG)
    line_m = LINE_PX * metres_per_px
    taken: list[tuple[float, float, float]] = []  # (across, up, width) of each placed label
    spots: list[tuple[float, float, float] | None] = []
    for (x, y, base), text in zip(anchors, texts, strict=True):
        width = len(text) * CHAR_PX * metres_per_px
        spot = None
        for step in range(lines):
            z = base + step * line_m / math.cos(elevation)
            height = z * math.cos(elevation) + y * math.sin(elevation)
            if all(abs(a - x) >= (w + width) / 2 or abs(h - height) >= line_m for a, h, w in taken):
                spot = (float(x), float(y), float(z))
                taken.append((spot[0], height, width))
                break
        spots.append(spot)
    return spots
