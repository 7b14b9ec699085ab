"""The recording's colours, fixed so a person learns them once: series by order of teaching,
objects by their likeliest type, relation arrows by kind.

Every colour is logged with its data, so the viewer never derives one from an entity path (it
would, and two scenes' series came out the same green). None is near the viewer's error-panel
pink, which the screenshot check looks for.
"""

from __future__ import annotations

RGB = tuple[int, int, int]

SERIES: tuple[RGB, ...] = (
    (31, 119, 180),  # blue
    (255, 127, 14),  # orange
    (44, 160, 44),  # green
    (148, 103, 189),  # purple
    (214, 39, 40),  # red
    (23, 190, 207),  # cyan
    (140, 86, 75),  # brown
    (188, 189, 34),  # olive
    (0, 0, 120),  # navy
    (127, 127, 127),  # grey
)
"""One per learned scene, in the order the recording first plots them; the 11th repeats."""

THRESHOLD: RGB = (40, 40, 40)
"""The line of theta, the recognition threshold, across the degree plot."""

TYPES: tuple[RGB, ...] = (
    (66, 133, 244),
    (219, 68, 55),
    (244, 180, 0),
    (15, 157, 88),
    (171, 71, 188),
    (0, 172, 193),
    (255, 112, 67),
    (158, 157, 36),
)
"""Object boxes, by likeliest type, in the order the types first appear."""

RELATIONS: dict[str, RGB] = {
    "right_of": (230, 110, 0),
    "left_of": (190, 80, 0),
    "in_front_of": (0, 150, 170),
    "behind": (0, 105, 125),
    "above": (140, 70, 200),
    "below": (105, 50, 155),
    "near": (110, 110, 110),
}
"""Arrows by relation kind: left-right orange, front-behind teal, above-below violet."""


def series_colour(index: int) -> RGB:
    return SERIES[index % len(SERIES)]


def type_colour(index: int) -> RGB:
    return TYPES[index % len(TYPES)]


def relation_colour(relation: str) -> RGB:
    return RELATIONS.get(relation, RELATIONS["near"])
