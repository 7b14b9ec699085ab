"""Fuzzy directional relations from object positions: a first, angle-based model.

For reference r and target t, let theta be the angle between the horizontal offset t - r and the
relation's direction in the table frame (+x for right_of, -x for left_of). Then

    right_of(r, t) = max(0, 1 - 2 theta / pi)

the angle-based directional degree of the fuzzy relative-position literature (Miyajima and
Ralescu; Bloch's survey): 1 straight to the right, 1/2 at 45 degrees, 0 at and beyond 90 degrees.
Objects at the same horizontal place stand in no directional relation (degree 0). Because the
direction of left_of is the opposite one, right_of(r, t) == left_of(t, r) holds exactly.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

DIRECTIONS_IN_TABLE: dict[str, tuple[float, float]] = {
    "right_of": (1.0, 0.0),
    "left_of": (-1.0, 0.0),
}
"""Unit horizontal direction of each directional relation in the table frame."""

COINCIDENT_M = 1e-9
"""Horizontal offsets shorter than this have no direction."""


def directional_degrees(positions_in_table_m: npt.ArrayLike, relation: str) -> FloatArray:
    """degrees[r, t] of "t is `relation` of r" for every ordered pair of objects."""
    xy = np.asarray(positions_in_table_m, dtype=float)[:, :2]
    offsets = xy[None, :, :] - xy[:, None, :]  # [r, t] = t - r
    lengths = np.linalg.norm(offsets, axis=2)
    direction = np.asarray(DIRECTIONS_IN_TABLE[relation])
    cosines = (offsets @ direction) / np.where(lengths > COINCIDENT_M, lengths, 1.0)
    angles = np.arccos(np.clip(cosines, -1.0, 1.0))
    degrees = np.clip(1.0 - 2.0 * angles / np.pi, 0.0, 1.0)
    return np.where(lengths > COINCIDENT_M, degrees, 0.0)
