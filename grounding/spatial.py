"""Fuzzy spatial relations from 3D boxes, for every ordered pair at once.

Frames: positions are box centres in metres in the table frame (+x to the robot's right, +y
away from the robot, +z up); `half_sizes_m` are half the boxes' extents. Directions can be taken
from another viewpoint: `yaw_rad` turns the observer about +z (0 is the robot's own view, pi is
someone facing it across the table), so "left of" is left as that observer sees it.

For reference r and target t ("t is R of r"):

- right_of, left_of, behind, in_front_of (directional, after Miyajima and Ralescu and Bloch's
  survey of fuzzy relative position): with theta the angle between the horizontal offset t - r and
  the relation's direction (the observer's right, left, forward = away, backward = towards),

      R(r, t) = max(0, 1 - 2 theta / pi)

  1 straight in that direction, 1/2 at 45 degrees, 0 at and beyond 90; 0 for objects at the same
  horizontal place.
- above, below (footprint overlap): with overlap(r, t) the area of the intersection of the two
  footprints over the smaller footprint, and h_r, h_t the half heights,

      above(r, t) = overlap(r, t) * clip((z_t - z_r) / (h_r + h_t), 0, 1)

  1 for a box resting fully on the other, falling as it slides off or sinks in.
- near (gap between the boxes, not their centres): with g the Euclidean length of the per-axis
  gaps max(0, |c_t - c_r| - (h_r + h_t)),

      near(r, t) = clip((NEAR_FAR_M - g) / (NEAR_FAR_M - NEAR_TOUCH_M), 0, 1)

  1 up to NEAR_TOUCH_M apart, 0 from NEAR_FAR_M on.

Converses hold exactly by construction: left_of(t, r) = right_of(r, t), in_front_of(t, r) =
behind(r, t), below(t, r) = above(r, t), and near is symmetric; every degree lies in [0, 1] and
is unchanged by translating the whole scene.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

COINCIDENT_M = 1e-9
"""Horizontal offsets shorter than this have no direction."""
ROUNDING_FLOOR = 1e-12
"""Directional degrees below this are rounding noise of the angle, not a relation."""
NEAR_TOUCH_M = 0.05
"""Boxes at most this far apart are near to degree 1."""
NEAR_FAR_M = 0.30
"""Boxes at least this far apart are not near at all."""

# relation -> (angle of its direction from the observer's right, counter-clockwise, in radians)
_DIRECTIONS = {"right_of": 0.0, "behind": np.pi / 2, "left_of": np.pi, "in_front_of": -np.pi / 2}


def directional_degrees(
    positions_in_table_m: npt.ArrayLike, relation: str, *, yaw_rad: float = 0.0
) -> FloatArray:
    """degrees[r, t] of "t is `relation` of r" (right_of, left_of, behind, in_front_of)."""
    xy = np.asarray(positions_in_table_m, dtype=float)[:, :2]
    offsets = xy[None, :, :] - xy[:, None, :]  # [r, t] = t - r
    lengths = np.hypot(offsets[..., 0], offsets[..., 1])
    heading = yaw_rad + _DIRECTIONS[relation]
    direction = np.array([np.cos(heading), np.sin(heading)])
    cosines = (offsets @ direction) / np.where(lengths > COINCIDENT_M, lengths, 1.0)
    angles = np.arccos(np.clip(cosines, -1.0, 1.0))
    degrees = np.clip(1.0 - 2.0 * angles / np.pi, 0.0, 1.0)
    degrees[degrees < ROUNDING_FLOOR] = 0.0  # cos(pi) is not exactly -1: no 1e-17 "relations"
    result: FloatArray = np.where(lengths > COINCIDENT_M, degrees, 0.0)
    return result


def above_degrees(positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike) -> FloatArray:
    """degrees[r, t] of "t is above r"; below is its transpose."""
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    overlap = _footprint_overlap(centres[:, :2], halves[:, :2])
    rise = centres[None, :, 2] - centres[:, None, 2]
    heights = halves[:, None, 2] + halves[None, :, 2]
    degrees: FloatArray = overlap * np.clip(rise / heights, 0.0, 1.0)
    np.fill_diagonal(degrees, 0.0)
    return degrees


def near_degrees(positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike) -> FloatArray:
    """degrees[r, t] of "t is near r" (symmetric)."""
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    gaps = np.maximum(
        np.abs(centres[None, :, :] - centres[:, None, :])
        - (halves[None, :, :] + halves[:, None, :]),
        0.0,
    )
    distance = np.sqrt(np.einsum("rtk,rtk->rt", gaps, gaps))
    degrees: FloatArray = np.clip((NEAR_FAR_M - distance) / (NEAR_FAR_M - NEAR_TOUCH_M), 0.0, 1.0)
    np.fill_diagonal(degrees, 0.0)
    return degrees


def _footprint_overlap(centres_xy: FloatArray, halves_xy: FloatArray) -> FloatArray:
    """Intersection area of the footprints over the smaller one, for every pair."""
    low = centres_xy - halves_xy
    high = centres_xy + halves_xy
    sides = np.clip(
        np.minimum(high[None, :, :], high[:, None, :])
        - np.maximum(low[None, :, :], low[:, None, :]),
        0.0,
        None,
    )
    area = np.prod(2 * halves_xy, axis=1)
    smaller = np.minimum(area[None, :], area[:, None])
    overlap: FloatArray = np.prod(sides, axis=2) / smaller
    return np.clip(overlap, 0.0, 1.0)


def spatial_relations(
    positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike, *, yaw_rad: float = 0.0
) -> dict[str, FloatArray]:
    """All seven relations for every pair; each converse is computed once and transposed."""
    right = directional_degrees(positions_in_table_m, "right_of", yaw_rad=yaw_rad)
    behind = directional_degrees(positions_in_table_m, "behind", yaw_rad=yaw_rad)
    above = above_degrees(positions_in_table_m, half_sizes_m)
    return {
        "right_of": right,
        "left_of": right.T,
        "in_front_of": behind.T,
        "behind": behind,
        "above": above,
        "below": above.T,
        "near": near_degrees(positions_in_table_m, half_sizes_m),
    }
