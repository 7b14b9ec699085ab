"""The relation words of the percept interface and the labels their features carry.

`right_of` with reference r and target t reads "t is right of r" (the paper's right(r, t)).
Each word has a converse: right_of(r, t) is left_of(t, r).
"""

from __future__ import annotations

RELATION_LABELS: dict[str, str] = {
    "right_of": "Right",
    "left_of": "Left",
    "in_front_of": "Front",
    "behind": "Behind",
    "above": "Above",
    "below": "Below",
    "near": "Near",
}
"""Relation word -> the label in feature names (`hasBookRight`), in a fixed order."""

CONVERSES: dict[str, str] = {
    "right_of": "left_of",
    "left_of": "right_of",
    "in_front_of": "behind",
    "behind": "in_front_of",
    "above": "below",
    "below": "above",
    "near": "near",
}

GEOMETRIC_RELATIONS: tuple[str, ...] = tuple(RELATION_LABELS)
"""What a frame without explicit relations is grounded with (see spatial.py)."""
