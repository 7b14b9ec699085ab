"""Changing the demo table in words: put an object somewhere, move it, take it away.

The simulator the paper used, as pure functions from frame to frame. An edited table is
grounded from its geometry (its explicit relations, if it had any, no longer describe it).

The table stays physically plausible: no edit leaves two boxes inside each other. A new or
placed object goes to the free spot nearest to where it was asked for, on the side asked for,
resting on the table (or, for "on", on top of what is already there); a move stops where the
box would land in another, short of it (`Move.blocked_by` says which), or is refused when it
cannot move at all (`EditRefusedError`).

The places made from landmarks (between two, closer to or away from one, swapping two) are
their own module, `composed_places`, built on the public helpers here: `overlapped_ids`,
`edited`, `new_id`, `slid`, `move_done` and `position_of`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from scenechat.grounding.errors import EditRefusedError
from scenechat.grounding.frame import DEFAULT_SIZE_M, Frame, PerceivedObject, Vector3, laid_out

STEP_M = 0.15
"""How far "move the book left" moves it, and how far from its landmark a new object goes."""

SIZES_M: dict[str, Vector3] = {
    "Book": (0.15, 0.22, 0.04),
    "Cup": (0.08, 0.08, 0.10),
    "Plate": (0.24, 0.24, 0.02),
}
"""Sizes of objects put on the table by name; other types get the default 10 cm cube."""

DIRECTIONS: dict[str, Vector3] = {
    "right_of": (1.0, 0.0, 0.0),
    "left_of": (-1.0, 0.0, 0.0),
    "behind": (0.0, 1.0, 0.0),
    "in_front_of": (0.0, -1.0, 0.0),
    "near": (0.7, 0.7, 0.0),
}
MOVES: dict[str, Vector3] = {
    "right": (1.0, 0.0, 0.0),
    "left": (-1.0, 0.0, 0.0),
    "back": (0.0, 1.0, 0.0),
    "away": (0.0, 1.0, 0.0),
    "forward": (0.0, -1.0, 0.0),
    "closer": (0.0, -1.0, 0.0),
    "up": (0.0, 0.0, 1.0),
    "down": (0.0, 0.0, -1.0),
}
SEARCH_STEP_M = 0.01
"""The grid a free spot is looked for on, and the step a blocked move is cut back by."""
SEARCH_REACH_M = 0.6
"""How far from the asked-for spot a free one is looked for."""
TOUCH_M = 1e-6
"""Boxes closer than this inside each other count as touching, not overlapping."""


@dataclass(frozen=True)
class Move:
    """A move as done: the table after it, how far the object went, and what stopped it short."""

    frame: Frame
    distance_m: float
    blocked_by: str | None = None


def overlapping(a: PerceivedObject, b: PerceivedObject) -> bool:
    """Whether two objects' boxes are inside each other (touching faces are not)."""
    if a.position_in_table_m is None or b.position_in_table_m is None:
        return False
    return all(
        abs(p - q) < (s + t) / 2 - TOUCH_M
        for p, q, s, t in zip(
            a.position_in_table_m, b.position_in_table_m, a.size_m, b.size_m, strict=True
        )
    )


def overlapped_ids(
    position: Vector3, size: Vector3, others: tuple[PerceivedObject, ...]
) -> list[str]:
    """The ids of `others` that a box of `size` centred at `position` would be inside."""
    probe = PerceivedObject(id="?", types=(), position_in_table_m=position, size_m=size)
    return [o.id for o in others if overlapping(probe, o)]


def edited(frame: Frame, objects: tuple[PerceivedObject, ...]) -> Frame:
    """`frame` with `objects` as its table, marked edited: its explicit relations are dropped,
    so it is grounded from its geometry."""
    return replace(frame, objects=objects, relations=None, source="the demo table (edited)")


def new_id(frame: Frame, type_name: str) -> str:
    """A fresh id for a new `type_name`: its initial, then its initial and 2, 3, ... if taken."""
    taken = {o.id for o in frame.objects}
    base = type_name[:1].upper()
    if base not in taken:
        return base
    k = 2
    while f"{base}{k}" in taken:
        k += 1
    return f"{base}{k}"


def with_object(
    frame: Frame, type_name: str, *, relation: str | None, landmark: str | None
) -> tuple[Frame, str]:
    """The table with one more object of `type_name`, `relation` of `landmark` (or in front)."""
    objects = laid_out(frame)
    size = SIZES_M.get(type_name, DEFAULT_SIZE_M)
    if landmark is not None and relation is not None:
        base = next(o for o in objects if o.id == landmark)
        position = _free_spot(base, size, relation, objects)
    else:
        position = _free_near((0.0, 0.25, size[2] / 2), size, objects, relation="near")
    object_id = new_id(frame, type_name)
    added = PerceivedObject(
        id=object_id, types=((type_name, 1.0),), position_in_table_m=position, size_m=size
    )
    return edited(frame, (*objects, added)), object_id


def with_placed(frame: Frame, object_id: str, *, relation: str, landmark: str) -> Frame:
    """The table with `object_id` moved to stand `relation` of `landmark` (on it, for above)."""
    objects = laid_out(frame)
    base = next(o for o in objects if o.id == landmark)
    moving = next(o for o in objects if o.id == object_id)
    others = tuple(o for o in objects if o.id != object_id)
    spot = _free_spot(base, moving.size_m, relation, others)
    return edited(
        frame,
        tuple(replace(o, position_in_table_m=spot) if o.id == object_id else o for o in objects),
    )


def _free_spot(
    base: PerceivedObject, size_m: Vector3, relation: str, others: tuple[PerceivedObject, ...]
) -> Vector3:
    """Where an object of `size_m` goes `relation` of `base`: the free spot nearest to the one
    `_beside` gives, further out on the same side (or across it); on top of whatever is
    already on `base` for above."""
    wanted = _beside(base, size_m, relation)
    if relation == "above":
        x, y, z = wanted
        while blockers := [o for o in others if o.id in overlapped_ids((x, y, z), size_m, others)]:
            z = max(o.position_in_table_m[2] + o.size_m[2] / 2 for o in blockers)  # type: ignore[index]
            z += size_m[2] / 2
        return (x, y, z)
    return _free_near(wanted, size_m, others, relation=relation)


def _free_near(
    wanted: Vector3, size_m: Vector3, others: tuple[PerceivedObject, ...], *, relation: str
) -> Vector3:
    """The grid spot nearest to `wanted` where a box of `size_m` overlaps none of `others`,
    only further out along the relation's direction (either way across it), at `wanted`'s
    height; for near, any way round."""
    steps = np.arange(-SEARCH_REACH_M, SEARCH_REACH_M + SEARCH_STEP_M / 2, SEARCH_STEP_M)
    along, across = np.meshgrid(steps, steps, indexing="ij")
    dx, dy, _ = DIRECTIONS.get(relation, DIRECTIONS["near"])
    if relation in DIRECTIONS and relation != "near":
        keep = along >= -TOUCH_M
        along, across = along[keep], across[keep]
        xs, ys = wanted[0] + along * dx - across * dy, wanted[1] + along * dy + across * dx
    else:
        xs, ys = wanted[0] + along.ravel(), wanted[1] + across.ravel()
    free = np.ones(xs.shape, dtype=bool)
    for other in others:
        if other.position_in_table_m is None:
            continue
        ox, oy, oz = other.position_in_table_m
        reach = [(s + t) / 2 - TOUCH_M for s, t in zip(size_m, other.size_m, strict=True)]
        if abs(wanted[2] - oz) < reach[2]:
            free &= ~((np.abs(xs - ox) < reach[0]) & (np.abs(ys - oy) < reach[1]))
    if not free.any():
        raise EditRefusedError(f"there is no free place {relation.replace('_', ' ')} there")
    cost = np.hypot(xs - wanted[0], ys - wanted[1])
    best = int(np.argmin(np.where(free, cost, np.inf)))
    return (round(float(xs[best]), 6), round(float(ys[best]), 6), wanted[2])


def _beside(base: PerceivedObject, size_m: Vector3, relation: str) -> Vector3:
    """Where an object of `size_m` stands `relation` of `base`: resting on it for above, else a
    step away in that direction (diagonally behind-right for near), on the table."""
    x, y, z = base.position_in_table_m or (0.0, 0.4, 0.0)
    if relation == "above":
        return (x, y, z + base.size_m[2] / 2 + size_m[2] / 2)
    dx, dy, _ = DIRECTIONS.get(relation, DIRECTIONS["near"])
    reach = STEP_M + max(base.size_m[:2]) / 2 + max(size_m[:2]) / 2
    return (x + dx * reach, y + dy * reach, size_m[2] / 2)


def with_moved(
    frame: Frame, object_id: str, direction: str, *, distance_m: float = STEP_M
) -> Frame:
    return moved(frame, object_id, direction, distance_m=distance_m).frame


def moved(frame: Frame, object_id: str, direction: str, *, distance_m: float = STEP_M) -> Move:
    """`object_id` moved `distance_m` in `direction` (lifted over what lies between, as a hand
    would), or cut back to the farthest spot short of that where its box enters no other's and
    does not sink into the table; `EditRefusedError` when no such spot is left. Boxes it is
    already inside (a frame that came so) do not count: it may move out of them."""
    way = MOVES[direction]
    objects = laid_out(frame)
    item = next(o for o in objects if o.id == object_id)
    others = tuple(o for o in objects if o.id != object_id)
    reach, blocked_by = distance_m, None
    bottom = position_of(item)[2] - item.size_m[2] / 2
    if way[2] < 0 and bottom >= -TOUCH_M and bottom < reach:  # it rests on the table at the lowest
        reach, blocked_by = bottom, "the table"
    gone, in_the_way = slid(item, others, way, reach)
    blocked_by = blocked_by or in_the_way
    if gone <= TOUCH_M < distance_m:
        raise EditRefusedError(
            f"I cannot move {object_id} {direction}: {blocked_by} is in the way."
        )
    return move_done(
        frame, objects, item, way=way, gone_m=gone, asked_m=distance_m, blocked_by=blocked_by
    )


def slid(
    item: PerceivedObject, others: tuple[PerceivedObject, ...], way: Vector3, distance_m: float
) -> tuple[float, str | None]:
    """How far `item` gets along the unit vector `way`, up to `distance_m`, and the box that
    cut it short. It is lifted over whatever lies between, as a hand would, so only where it
    lands must be free; from a box in the way it is cut back half a grid step at a time.
    Boxes it is already inside (a frame that came so) do not count: it may move out of them."""
    x, y, z = position_of(item)
    already = set(overlapped_ids((x, y, z), item.size_m, others))
    gone, blocked_by = distance_m, None
    while gone > TOUCH_M:
        at = (x + way[0] * gone, y + way[1] * gone, z + way[2] * gone)
        in_the_way = [b for b in overlapped_ids(at, item.size_m, others) if b not in already]
        if not in_the_way:
            break
        blocked_by = in_the_way[0]
        gone = max(gone - SEARCH_STEP_M / 2, 0.0)
    return gone, blocked_by


def move_done(
    frame: Frame,
    objects: tuple[PerceivedObject, ...],
    item: PerceivedObject,
    *,
    way: Vector3,
    gone_m: float,
    asked_m: float,
    blocked_by: str | None,
) -> Move:
    """The `Move` of `item` by `gone_m` along `way`; `blocked_by` only if it fell short."""
    x, y, z = position_of(item)
    position = (x + way[0] * gone_m, y + way[1] * gone_m, z + way[2] * gone_m)
    placed = tuple(
        replace(o, position_in_table_m=position) if o.id == item.id else o for o in objects
    )
    return Move(edited(frame, placed), gone_m, blocked_by if gone_m < asked_m - TOUCH_M else None)


def position_of(item: PerceivedObject) -> Vector3:
    """Where `item` stands; every object of a laid-out frame has a place, this only types it."""
    return item.position_in_table_m or (0.0, 0.0, 0.0)


def without(frame: Frame, object_id: str) -> Frame:
    return edited(frame, tuple(o for o in laid_out(frame) if o.id != object_id))
