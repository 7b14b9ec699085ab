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
    dx = xy[None, :, 0] - xy[:, None, 0]  # [r, t] = t - r
    dy = xy[None, :, 1] - xy[:, None, 1]
    return _directional(dx, dy, np.sqrt(dx * dx + dy * dy), yaw_rad + _DIRECTIONS[relation])


def _directional(dx: FloatArray, dy: FloatArray, lengths: FloatArray, heading: float) -> FloatArray:
    """1 - 2 theta / pi where the offset lies within 90 degrees of `heading`, else 0."""
    along = dx * np.cos(heading) + dy * np.sin(heading)
    cosines = along / np.where(lengths > COINCIDENT_M, lengths, np.inf)  # 0 where coincident
    degrees: FloatArray = 1.0 - (2.0 / np.pi) * np.arccos(np.clip(cosines, 0.0, 1.0))
    degrees[degrees < ROUNDING_FLOOR] = 0.0  # cos(pi/2) is not exactly 0: no 1e-17 "relations"
    return degrees


def above_degrees(positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike) -> FloatArray:
    """degrees[r, t] of "t is above r"; below is its transpose."""
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    overlap = _footprint_overlap(centres[:, :2], halves[:, :2])
    degrees = np.zeros_like(overlap)
    r, t = np.nonzero(overlap)  # footprints rarely overlap: work on those pairs only
    rise = (centres[t, 2] - centres[r, 2]) / (halves[r, 2] + halves[t, 2])
    degrees[r, t] = overlap[r, t] * np.clip(rise, 0.0, 1.0)
    np.fill_diagonal(degrees, 0.0)
    return degrees


def near_degrees(positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike) -> FloatArray:
    """degrees[r, t] of "t is near r" (symmetric)."""
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    squared = np.zeros((len(centres), len(centres)))
    for axis in range(3):
        gap = np.abs(centres[None, :, axis] - centres[:, None, axis])
        gap -= halves[None, :, axis] + halves[:, None, axis]
        np.maximum(gap, 0.0, out=gap)
        squared += gap * gap
    degrees = np.zeros_like(squared)
    close = squared < NEAR_FAR_M**2
    degrees[close] = np.clip(
        (NEAR_FAR_M - np.sqrt(squared[close])) / (NEAR_FAR_M - NEAR_TOUCH_M), 0.0, 1.0
    )
    np.fill_diagonal(degrees, 0.0)
    return degrees


def _footprint_overlap(centres_xy: FloatArray, halves_xy: FloatArray) -> FloatArray:
    """Intersection area of the footprints over the smaller one, for every pair."""
    low = centres_xy - halves_xy
    high = centres_xy + halves_xy
    area = np.ones((len(centres_xy), len(centres_xy)))
    for axis in range(2):
        side = np.minimum(high[None, :, axis], high[:, None, axis])
        side -= np.maximum(low[None, :, axis], low[:, None, axis])
        np.maximum(side, 0.0, out=side)
        area *= side
    footprints = np.prod(2 * halves_xy, axis=1)
    area /= np.minimum(footprints[None, :], footprints[:, None])
    overlap: FloatArray = np.clip(area, 0.0, 1.0)
    return overlap


def spatial_relations(
    positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike, *, yaw_rad: float = 0.0
) -> dict[str, FloatArray]:
    """All seven relations for every pair; each converse is computed once and transposed."""
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    dx = centres[None, :, 0] - centres[:, None, 0]
    dy = centres[None, :, 1] - centres[:, None, 1]
    inverse = np.sqrt(dx * dx + dy * dy)
    inverse[inverse <= COINCIDENT_M] = np.inf  # no direction where objects coincide
    np.divide(1.0, inverse, out=inverse)
    ux, uy = dx * inverse, dy * inverse
    if yaw_rad != 0.0:
        cos_yaw, sin_yaw = np.cos(yaw_rad), np.sin(yaw_rad)
        ux, uy = ux * cos_yaw + uy * sin_yaw, uy * cos_yaw - ux * sin_yaw
    right = _from_cosines(ux)
    behind = _from_cosines(uy)
    near, above = _close_pairs(centres, halves, dx, dy)
    return {
        "right_of": right,
        "left_of": right.T,
        "in_front_of": behind.T,
        "behind": behind,
        "above": above,
        "below": above.T,
        "near": near,
    }


def _from_cosines(cosines: FloatArray) -> FloatArray:
    """1 - 2 theta / pi from cos(theta), in place (the argument is used up)."""
    degrees = np.clip(cosines, 0.0, 1.0, out=cosines)
    np.arccos(degrees, out=degrees)
    degrees *= -2.0 / np.pi
    degrees += 1.0
    np.putmask(degrees, degrees < ROUNDING_FLOOR, 0.0)
    return degrees


def _close_pairs(
    centres: FloatArray, halves: FloatArray, dx: FloatArray, dy: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """near and above, evaluated only for the pairs whose centres are close enough.

    Both vanish beyond a reach that one cheap test per pair rules out (the gap along an axis is
    at least the centres' distance less twice the largest half extent), so the exact formulas of
    near_degrees and above_degrees run on the few pairs left.
    """
    n = len(centres)
    reach = NEAR_FAR_M + 2.0 * halves[:, :2].max(axis=0)
    close = np.abs(dx) < reach[0]
    close &= np.abs(dy) < reach[1]
    r, t = np.nonzero(np.triu(close, k=1))  # each unordered pair once: both are symmetric
    offsets = np.abs(centres[t] - centres[r])
    extents = halves[t] + halves[r]
    gaps = np.maximum(offsets - extents, 0.0)
    distance = np.sqrt(np.einsum("pk,pk->p", gaps, gaps))
    near_pairs = np.clip((NEAR_FAR_M - distance) / (NEAR_FAR_M - NEAR_TOUCH_M), 0.0, 1.0)
    sides = np.clip(extents[:, :2] - offsets[:, :2], 0.0, None)  # footprint overlap per axis
    sides = np.minimum(sides, 2 * np.minimum(halves[t, :2], halves[r, :2]))
    smaller = np.minimum(np.prod(2 * halves[t, :2], axis=1), np.prod(2 * halves[r, :2], axis=1))
    overlap = np.clip(np.prod(sides, axis=1) / smaller, 0.0, 1.0)
    rise = (centres[t, 2] - centres[r, 2]) / (halves[r, 2] + halves[t, 2])
    near = np.zeros((n, n))
    near[r, t] = near_pairs
    near[t, r] = near_pairs
    above = np.zeros((n, n))
    above[r, t] = overlap * np.clip(rise, 0.0, 1.0)  # t above r
    above[t, r] = overlap * np.clip(-rise, 0.0, 1.0)  # r above t
    return near, above
