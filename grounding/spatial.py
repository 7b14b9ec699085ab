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
  horizontal place (closer than COINCIDENT_M). In floating point the right angle is widened by
  DEAD_ZONE_RAD (1e-12 rad): R = max(0, (pi/2 - eps - theta) / (pi/2 - eps)), so that rounding
  next to 90 degrees gives exactly 0, not a 1e-17 "relation"; no degree moves by more than 1e-12.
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

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

COINCIDENT_M = 1e-9
"""Offsets shorter than this count as none: horizontally no direction, vertically level."""
DEAD_ZONE_RAD = 1e-12
"""Directions this close to a right angle count as the right angle: turning the offsets by the
observer's yaw leaves ~1e-16 rad of rounding there, which must not become a relation."""
NEAR_TOUCH_M = 0.05
"""Boxes at most this far apart are near to degree 1."""
NEAR_FAR_M = 0.30
"""Boxes at least this far apart are not near at all."""
HALF_PI = np.pi / 2

# relation -> (angle of its direction from the observer's right, counter-clockwise, in radians)
_DIRECTIONS = {"right_of": 0.0, "behind": np.pi / 2, "left_of": np.pi, "in_front_of": -np.pi / 2}


def directional_degrees(
    positions_in_table_m: npt.ArrayLike, relation: str, *, yaw_rad: float = 0.0
) -> FloatArray:
    """degrees[r, t] of "t is `relation` of r" (right_of, left_of, behind, in_front_of).

    The reference reading of the formula, one relation at a time: theta is the angle between
    the offset and the relation's direction, taken as atan2(|cross|, dot), which stays exact
    near 0 where arccos of the cosine would lose half the digits.
    """
    xy = np.asarray(positions_in_table_m, dtype=float)[:, :2]
    dx = xy[None, :, 0] - xy[:, None, 0]  # [r, t] = t - r
    dy = xy[None, :, 1] - xy[:, None, 1]
    heading = yaw_rad + _DIRECTIONS[relation]
    along = dx * np.cos(heading) + dy * np.sin(heading)
    across = np.abs(dy * np.cos(heading) - dx * np.sin(heading))
    theta = np.arctan2(across, along)
    degrees: FloatArray = np.clip(
        (HALF_PI - DEAD_ZONE_RAD - theta) / (HALF_PI - DEAD_ZONE_RAD), 0.0, 1.0
    )
    degrees[np.sqrt(dx * dx + dy * dy) <= COINCIDENT_M] = 0.0  # no direction: no relation
    return degrees


def above_degrees(positions_in_table_m: npt.ArrayLike, half_sizes_m: npt.ArrayLike) -> FloatArray:
    """degrees[r, t] of "t is above r"; below is its transpose."""
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    overlap = _footprint_overlap(centres[:, :2], halves[:, :2])
    degrees = np.zeros_like(overlap)
    r, t = np.nonzero(overlap)  # footprints rarely overlap: work on those pairs only
    dz = centres[t, 2] - centres[r, 2]
    dz = np.where(np.abs(dz) < COINCIDENT_M, 0.0, dz)  # below a nanometre: level, not above
    rise = dz / (halves[r, 2] + halves[t, 2])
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
    """All seven relations for every pair; each converse is computed once and transposed.

    The matrices are indexed [reference, target]; all but left_of and in_front_of are stored
    target-major (the transpose of a buffer indexed [target, reference]), which costs nothing
    here and spares M1 a copy, as it reads a type's targets as rows of such a buffer.
    """
    centres = np.asarray(positions_in_table_m, dtype=float)
    halves = np.asarray(half_sizes_m, dtype=float)
    close = _close_pairs(centres, halves)
    by_target = _headings_by_target(centres, yaw_rad=yaw_rad)
    right = _within_quarter_turn(np.abs(by_target), close=close)  # [t, r]: t right of r
    by_target -= HALF_PI  # from the forward direction: |heading - pi/2| <= 3 pi/2, and any
    np.abs(by_target, out=by_target)  # value past pi/2 (the long way round too) gives 0
    behind = _within_quarter_turn(by_target, close=close)
    return {
        "right_of": right.T,
        "left_of": right,
        "in_front_of": behind,
        "behind": behind.T,
        "above": close.above_by_target.T,
        "below": close.above.T,
        "near": close.near.T,  # symmetric: the transpose is the same matrix, read target-major
    }


def _headings_by_target(centres: FloatArray, *, yaw_rad: float) -> FloatArray:
    """[t, r]: the direction of t seen from r, in radians counter-clockwise from the observer's
    right, in [-pi, pi]."""
    dx = centres[:, None, 0] - centres[None, :, 0]
    dy = centres[:, None, 1] - centres[None, :, 1]
    if yaw_rad != 0.0:
        cos_yaw, sin_yaw = np.cos(yaw_rad), np.sin(yaw_rad)
        dx, dy = dx * cos_yaw + dy * sin_yaw, dy * cos_yaw - dx * sin_yaw
    headings: FloatArray = np.arctan2(dy, dx, out=dy)
    return headings


def _within_quarter_turn(angles: FloatArray, *, close: _ClosePairs) -> FloatArray:
    """1 - 2 theta / pi from angles theta >= 0 (used up; 0 past a quarter turn), with no relation
    where the objects coincide and none for rounding noise next to a right angle."""
    degrees = np.subtract(HALF_PI - DEAD_ZONE_RAD, angles, out=angles)
    np.maximum(degrees, 0.0, out=degrees)
    degrees /= HALF_PI - DEAD_ZONE_RAD
    np.fill_diagonal(degrees, 0.0)
    degrees[close.coincident_a, close.coincident_b] = 0.0
    degrees[close.coincident_b, close.coincident_a] = 0.0
    return degrees


@dataclass(frozen=True, slots=True)
class _ClosePairs:
    """What only nearby pairs can have: near, above, and the pairs without a direction."""

    near: FloatArray
    above: FloatArray
    """[r, t]: t above r."""
    above_by_target: FloatArray
    """The same degrees stored [t, r]."""
    coincident_a: npt.NDArray[np.intp]
    coincident_b: npt.NDArray[np.intp]


def _close_pairs(centres: FloatArray, halves: FloatArray) -> _ClosePairs:
    """near and above, evaluated only for the pairs whose centres are close enough.

    Both vanish beyond a reach that one cheap test per pair rules out (the gap along an axis is
    at least the centres' distance less twice the largest half extent), so the exact formulas of
    near_degrees and above_degrees run on the few pairs left. Coordinates are gathered per axis
    (rows of the transposed arrays), which numpy does far faster than rows of three.
    """
    n = len(centres)
    reach = NEAR_FAR_M + 2.0 * halves[:, :2].max(axis=0, initial=0.0)
    a, b = _pairs_within(centres[:, 0], centres[:, 1], reach_x_m=reach[0], reach_y_m=reach[1])
    by_axis, halves_by_axis = np.ascontiguousarray(centres.T), np.ascontiguousarray(halves.T)
    signed = np.take(by_axis, b, axis=1) - np.take(by_axis, a, axis=1)
    offsets = np.abs(signed)
    halves_a, halves_b = np.take(halves_by_axis, a, axis=1), np.take(halves_by_axis, b, axis=1)
    extents = halves_a + halves_b
    gaps = np.maximum(offsets - extents, 0.0)
    distance = np.sqrt(gaps[0] ** 2 + gaps[1] ** 2 + gaps[2] ** 2)
    near_pairs = np.clip((NEAR_FAR_M - distance) / (NEAR_FAR_M - NEAR_TOUCH_M), 0.0, 1.0)
    sides = np.clip(extents[:2] - offsets[:2], 0.0, None)  # footprint overlap per axis
    sides = np.minimum(sides, 2 * np.minimum(halves_a[:2], halves_b[:2]))
    smaller = 4.0 * np.minimum(halves_a[0] * halves_a[1], halves_b[0] * halves_b[1])
    overlap = np.clip(sides[0] * sides[1] / smaller, 0.0, 1.0)
    level = np.abs(signed[2]) < COINCIDENT_M  # below a nanometre: level, not above
    rise = np.where(level, 0.0, signed[2]) / extents[2]
    near = np.zeros((n, n))
    near[a, b] = near_pairs
    near[b, a] = near_pairs
    stacked = np.flatnonzero(overlap)  # footprints seldom overlap: write those pairs only
    a, b, overlap, rise = a[stacked], b[stacked], overlap[stacked], rise[stacked]
    b_above_a = overlap * np.clip(rise, 0.0, 1.0)
    a_above_b = overlap * np.clip(-rise, 0.0, 1.0)
    above, above_by_target = np.zeros((n, n)), np.zeros((n, n))
    above[a, b] = above_by_target[b, a] = b_above_a
    above[b, a] = above_by_target[a, b] = a_above_b
    coincident = offsets[0, stacked] ** 2 + offsets[1, stacked] ** 2 <= COINCIDENT_M**2
    return _ClosePairs(near, above, above_by_target, a[coincident], b[coincident])


def _pairs_within(
    x_m: FloatArray, y_m: FloatArray, *, reach_x_m: float, reach_y_m: float
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Each unordered pair closer than the reaches along both axes, once.

    Sorting by x makes every object's partners along x one contiguous run after it, so the
    candidates cost n log n plus their number instead of a full n x n test.
    """
    order = np.argsort(x_m, kind="stable")
    sorted_x, sorted_y = x_m[order], y_m[order]
    ends = np.searchsorted(sorted_x, sorted_x + reach_x_m, side="left")
    # where x + reach rounds back to x (coordinates past ~1e15 m), equal x still pair up
    np.maximum(ends, np.searchsorted(sorted_x, sorted_x, side="right"), out=ends)
    counts = ends - np.arange(1, len(order) + 1)  # partners after each object, in sorted order
    first = np.repeat(np.arange(len(order)), counts)
    run_starts = np.cumsum(counts) - counts
    second = np.arange(first.size) + np.repeat(np.arange(1, len(order) + 1) - run_starts, counts)
    keep = np.abs(sorted_y[second] - sorted_y[first]) < reach_y_m
    return order[first[keep]], order[second[keep]]
