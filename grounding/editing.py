"""Changing the demo table in words: put an object somewhere, move it, take it away.

The simulator the paper used, as pure functions from frame to frame. An edited table is
grounded from its geometry (its explicit relations, if it had any, no longer describe it).

The table stays physically plausible: no edit leaves two boxes inside each other. A new or
placed object goes to the free spot nearest to where it was asked for, on the side asked for,
resting on the table (or, for "on", on top of what is already there); a move stops where the
box would land in another, short of it (`Move.blocked_by` says which), or is refused when it
cannot move at all (`EditRefusedError`).

Composed places build on the same rules: between two landmarks, closer to or away from one,
and swapping two objects (`placed` and `added` take them with the relation words alike; the
rules are in docs/semantics.md, "Composed places").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from scenechat.grounding.errors import EditRefusedError
from scenechat.grounding.frame import DEFAULT_SIZE_M, Frame, PerceivedObject, Vector3, laid_out
from scenechat.grounding.vocabulary import RELATION_LABELS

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


def _blockers(position: Vector3, size: Vector3, others: tuple[PerceivedObject, ...]) -> list[str]:
    probe = PerceivedObject(id="?", types=(), position_in_table_m=position, size_m=size)
    return [o.id for o in others if overlapping(probe, o)]


def _edited(frame: Frame, objects: tuple[PerceivedObject, ...]) -> Frame:
    return replace(frame, objects=objects, relations=None, source="the demo table (edited)")


def new_id(frame: Frame, type_name: str) -> str:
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
    return _edited(frame, (*objects, added)), object_id


def with_placed(frame: Frame, object_id: str, *, relation: str, landmark: str) -> Frame:
    """The table with `object_id` moved to stand `relation` of `landmark` (on it, for above)."""
    objects = laid_out(frame)
    base = next(o for o in objects if o.id == landmark)
    moving = next(o for o in objects if o.id == object_id)
    others = tuple(o for o in objects if o.id != object_id)
    spot = _free_spot(base, moving.size_m, relation, others)
    return _edited(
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
        while blockers := [o for o in others if o.id in _blockers((x, y, z), size_m, others)]:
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
    bottom = _at(item)[2] - item.size_m[2] / 2
    if way[2] < 0 and bottom >= -TOUCH_M and bottom < reach:  # it rests on the table at the lowest
        reach, blocked_by = bottom, "the table"
    gone, in_the_way = _slid(item, others, way, reach)
    blocked_by = blocked_by or in_the_way
    if gone <= TOUCH_M < distance_m:
        raise EditRefusedError(
            f"I cannot move {object_id} {direction}: {blocked_by} is in the way."
        )
    return _move_done(
        frame, objects, item, way=way, gone_m=gone, asked_m=distance_m, blocked_by=blocked_by
    )


def _slid(
    item: PerceivedObject, others: tuple[PerceivedObject, ...], way: Vector3, distance_m: float
) -> tuple[float, str | None]:
    """How far `item` gets along the unit vector `way`, up to `distance_m`, and the box that
    cut it short. It is lifted over whatever lies between, as a hand would, so only where it
    lands must be free; from a box in the way it is cut back half a grid step at a time.
    Boxes it is already inside (a frame that came so) do not count: it may move out of them."""
    x, y, z = _at(item)
    already = set(_blockers((x, y, z), item.size_m, others))
    gone, blocked_by = distance_m, None
    while gone > TOUCH_M:
        at = (x + way[0] * gone, y + way[1] * gone, z + way[2] * gone)
        in_the_way = [b for b in _blockers(at, item.size_m, others) if b not in already]
        if not in_the_way:
            break
        blocked_by = in_the_way[0]
        gone = max(gone - SEARCH_STEP_M / 2, 0.0)
    return gone, blocked_by


def _move_done(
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
    x, y, z = _at(item)
    position = (x + way[0] * gone_m, y + way[1] * gone_m, z + way[2] * gone_m)
    placed = tuple(
        replace(o, position_in_table_m=position) if o.id == item.id else o for o in objects
    )
    return Move(_edited(frame, placed), gone_m, blocked_by if gone_m < asked_m - TOUCH_M else None)


def _at(item: PerceivedObject) -> Vector3:
    """Where `item` stands; every object of a laid-out frame has a place, this only types it."""
    return item.position_in_table_m or (0.0, 0.0, 0.0)


def without(frame: Frame, object_id: str) -> Frame:
    return _edited(frame, tuple(o for o in laid_out(frame) if o.id != object_id))


# -- composed places: between two landmarks, closer to or away from one, swapped ------------
TABLE_EXTENT_M: tuple[tuple[float, float], tuple[float, float]] = ((-0.45, 0.45), (0.1, 0.7))
"""The demo table's top in the table plane, (low, high) along x then along y: the reach the
Table view frames (`viz.blueprint.DEFAULT_TABLE`). "Away from" stops with the box on it."""
COMPOSED_PLACES: dict[str, int] = {"between": 2, "closer_to": 1, "away_from": 1}
"""The places made from landmarks rather than one direction, and how many landmarks each takes."""
PLACES: dict[str, int] = {**dict.fromkeys(RELATION_LABELS, 1), **COMPOSED_PLACES}
"""Every place `placed` takes, with its number of landmarks: the relation words one each."""
_EDGE = "the edge of the table"


def landmarks_needed(relation: str) -> int:
    """How many landmark ids `relation` takes, so a caller can check what it heard first."""
    if relation not in PLACES:
        raise EditRefusedError(
            f"I do not know the place {relation!r}; expected one of {', '.join(PLACES)}."
        )
    return PLACES[relation]


def placed(frame: Frame, object_id: str, *, relation: str, landmark_ids: Sequence[str]) -> Frame:
    """The table with `object_id` moved `relation` of its landmarks: one dispatch for the
    relation words (`with_placed`) and the composed places, so a caller need not tell them apart."""
    ids = _landmarks(relation, landmark_ids)
    if relation == "between":
        return moved_between(frame, object_id, landmark_ids=(ids[0], ids[1]))
    if relation == "closer_to":
        return moved_closer_to(frame, object_id, landmark_id=ids[0]).frame
    if relation == "away_from":
        return moved_away_from(frame, object_id, landmark_id=ids[0]).frame
    objects = laid_out(frame)
    _apart(objects, object_id, ids[0], doing=relation.replace("_", " "))
    return with_placed(frame, object_id, relation=relation, landmark=ids[0])


def added(
    frame: Frame, type_name: str, *, relation: str, landmark_ids: Sequence[str]
) -> tuple[Frame, str]:
    """The table with a new `type_name` put `relation` of its landmarks, and the new id: the
    same dispatch as `placed`, for "put a cup ..."; a new object has no place to come closer
    from or go away from, so those two are refused."""
    ids = _landmarks(relation, landmark_ids)
    if relation == "between":
        return with_object_between(frame, type_name, landmark_ids=(ids[0], ids[1]))
    if relation in COMPOSED_PLACES:
        raise EditRefusedError(
            f"A new {type_name.lower()} cannot go {relation.replace('_', ' ')} {ids[0]}: "
            f"it is not on the table yet. Put it near {ids[0]} instead."
        )
    _the(laid_out(frame), ids[0])
    return with_object(frame, type_name, relation=relation, landmark=ids[0])


def _landmarks(relation: str, landmark_ids: Sequence[str]) -> tuple[str, ...]:
    """The landmark ids as a tuple, refused unless there are as many as `relation` takes."""
    needed, ids = landmarks_needed(relation), tuple(landmark_ids)
    if len(ids) != needed:
        place = relation.replace("_", " ")
        spelled, example = (
            ("one landmark", f"{place} D") if needed == 1 else ("two landmarks", "between B and D")
        )
        raise EditRefusedError(
            f"{place!r} takes {spelled}, got {len(ids)} ({', '.join(ids) or 'none'}). "
            f"Name {spelled}, as in {example!r}."
        )
    return ids


def moved_between(frame: Frame, object_id: str, *, landmark_ids: tuple[str, str]) -> Frame:
    """The table with `object_id` resting on it midway between the landmarks' centres, or at
    the free spot nearest the middle on the line between them (see `_between`)."""
    objects = laid_out(frame)
    first, second = _two(objects, landmark_ids, doing="between")
    if object_id in landmark_ids:
        raise EditRefusedError(
            f"I cannot move {object_id} between {first.id} and {second.id}: it is one of them. "
            "Name another object to move, or two other landmarks."
        )
    item = _the(objects, object_id)
    others = tuple(o for o in objects if o.id != object_id)
    spot = _between(first, second, item.size_m, others, what=object_id)
    return _edited(
        frame,
        tuple(replace(o, position_in_table_m=spot) if o.id == object_id else o for o in objects),
    )


def with_object_between(
    frame: Frame, type_name: str, *, landmark_ids: tuple[str, str]
) -> tuple[Frame, str]:
    """The table with a new `type_name` between the landmarks, as `moved_between` places one,
    and its new id."""
    objects = laid_out(frame)
    first, second = _two(objects, landmark_ids, doing="between")
    size = SIZES_M.get(type_name, DEFAULT_SIZE_M)
    spot = _between(first, second, size, objects, what=f"a {type_name.lower()}")
    object_id = new_id(frame, type_name)
    new = PerceivedObject(
        id=object_id, types=((type_name, 1.0),), position_in_table_m=spot, size_m=size
    )
    return _edited(frame, (*objects, new)), object_id


def _between(
    first: PerceivedObject,
    second: PerceivedObject,
    size_m: Vector3,
    others: tuple[PerceivedObject, ...],
    *,
    what: str,
) -> Vector3:
    """The free spot for a box of `size_m`, resting on the table, nearest the middle of the
    landmarks' centres on the segment between them, on the 1 cm grid out from the middle.
    The same whichever landmark comes first: the segment's two directions are exact mirrors,
    and of two spots equally near the middle the one of lower x (then y) wins."""
    (ax, ay, _), (bx, by, _) = _at(first), _at(second)
    middle_x, middle_y = (ax + bx) / 2, (ay + by) / 2
    length = math.hypot(bx - ax, by - ay)
    way = ((bx - ax) / length, (by - ay) / length) if length > TOUCH_M else (0.0, 0.0)
    for k in range(math.floor(length / 2 / SEARCH_STEP_M + 1e-9) + 1):  # to both centres
        out = k * SEARCH_STEP_M
        spots = {
            (round(middle_x + sign * (out * way[0]), 6), round(middle_y + sign * (out * way[1]), 6))
            for sign in (-1.0, 1.0)
        }
        free = [s for s in sorted(spots) if not _blockers((*s, size_m[2] / 2), size_m, others)]
        if free:
            return (free[0][0], free[0][1], size_m[2] / 2)
    raise EditRefusedError(
        f"I cannot put {what} between {first.id} and {second.id}: there is no room on the "
        "line between them, every spot on it is taken. Move them further apart first, "
        "or choose another place."
    )


def moved_closer_to(frame: Frame, object_id: str, *, landmark_id: str) -> Move:
    """`object_id` moved toward `landmark_id` along the line between their centres by half the
    gap its box has left to go before touching (all of it once half is under the 1 cm grid),
    so that saying it again keeps closing in and never pushes into the landmark. A box in the
    way cuts it short as in `moved`; no gap at all is refused."""
    objects = laid_out(frame)
    item, landmark = _apart(objects, object_id, landmark_id, doing="closer to")
    way = _toward(item, landmark, doing="closer to")
    gap = _gap_along(item, landmark, way)
    if gap <= TOUCH_M:
        raise EditRefusedError(
            f"I cannot move {object_id} closer to {landmark_id}: it already touches it, with no"
            f" gap left between them. Move it away from {landmark_id} or elsewhere instead."
        )
    step = gap / 2 if gap / 2 >= SEARCH_STEP_M else gap
    return _slid_move(frame, objects, item, way, step, doing=f"closer to {landmark_id}")


def moved_away_from(
    frame: Frame, object_id: str, *, landmark_id: str, distance_m: float = STEP_M
) -> Move:
    """`object_id` moved `distance_m` (the step of a plain "move left") straight away from
    `landmark_id`, along the line from its centre through the object's; cut short at the edge
    of the table (`TABLE_EXTENT_M`) or by a box in the way, as in `moved`."""
    if not distance_m > TOUCH_M:
        raise EditRefusedError(
            f"I cannot move {object_id} away from {landmark_id} by {distance_m} m: expected a"
            " distance above 0 m. Say how far, as in 'by 10 cm', or leave it to the usual step."
        )
    objects = laid_out(frame)
    item, landmark = _apart(objects, object_id, landmark_id, doing="away from")
    toward = _toward(item, landmark, doing="away from")
    way = (-toward[0], -toward[1], 0.0)
    room = _room_on_table(item, way)
    if room <= TOUCH_M < distance_m:
        raise EditRefusedError(
            f"I cannot move {object_id} away from {landmark_id}: it is at the edge of the table"
            f" that way ({_extent_text()}). Move {landmark_id} instead, or {object_id} another way."
        )
    move = _slid_move(
        frame, objects, item, way, min(distance_m, room), doing=f"away from {landmark_id}"
    )
    edge = move.blocked_by is None and room < distance_m - TOUCH_M
    return replace(move, blocked_by=_EDGE) if edge else move


def _slid_move(
    frame: Frame,
    objects: tuple[PerceivedObject, ...],
    item: PerceivedObject,
    way: Vector3,
    distance_m: float,
    *,
    doing: str,
) -> Move:
    """`item` moved `distance_m` along `way` as `moved` moves it, or refused when a box in the
    way leaves it no room at all."""
    others = tuple(o for o in objects if o.id != item.id)
    gone, blocked_by = _slid(item, others, way, distance_m)
    if gone <= TOUCH_M:
        raise EditRefusedError(
            f"I cannot move {item.id} {doing}: {blocked_by} is in the way. "
            f"Move {blocked_by} first, or {item.id} another way."
        )
    return _move_done(
        frame, objects, item, way=way, gone_m=gone, asked_m=distance_m, blocked_by=blocked_by
    )


def _toward(item: PerceivedObject, landmark: PerceivedObject, *, doing: str) -> Vector3:
    """The unit vector in the table plane from `item`'s centre to `landmark`'s; refused when
    one stands right over the other, where no line runs between them."""
    (x, y, _), (lx, ly, _) = _at(item), _at(landmark)
    length = math.hypot(lx - x, ly - y)
    if length <= TOUCH_M:
        raise EditRefusedError(
            f"I cannot move {item.id} {doing} {landmark.id}: it stands right over or under it, so"
            f" no line runs between them. Say a direction instead, as in 'move {item.id} left'."
        )
    return ((lx - x) / length, (ly - y) / length, 0.0)


def _gap_along(item: PerceivedObject, landmark: PerceivedObject, way: Vector3) -> float:
    """How far `item` can go along `way` (toward `landmark`) before the boxes touch: their
    footprints part once the centres are closer than this on one axis of the table plane."""
    (x, y, _), (lx, ly, _) = _at(item), _at(landmark)
    distance = math.hypot(lx - x, ly - y)
    touching = min(
        (item.size_m[i] + landmark.size_m[i]) / 2 / abs(way[i]) for i in (0, 1) if way[i] != 0.0
    )
    return distance - touching


def _room_on_table(item: PerceivedObject, way: Vector3) -> float:
    """How far `item` can go along `way` with its footprint still on the table (0 if past it)."""
    centre = _at(item)
    room = math.inf
    for axis, (low, high) in enumerate(TABLE_EXTENT_M):
        half = item.size_m[axis] / 2
        if way[axis] > TOUCH_M:
            room = min(room, (high - half - centre[axis]) / way[axis])
        elif way[axis] < -TOUCH_M:
            room = min(room, (centre[axis] - half - low) / -way[axis])
    return max(room, 0.0)


def _extent_text() -> str:
    (x_low, x_high), (y_low, y_high) = TABLE_EXTENT_M
    return f"x from {x_low:.2f} to {x_high:.2f} m, y from {y_low:.2f} to {y_high:.2f} m"


def swapped(frame: Frame, *, object_ids: tuple[str, str]) -> Frame:
    """The table with two objects' places in the table plane exchanged, each resting on the
    table at its own height (half its own box's), so swapping twice gives the table back.
    Refused when one would land inside a third box (or, stacked, in the other)."""
    objects = laid_out(frame)
    first, second = _two(objects, object_ids, doing="swap")
    (ax, ay, _), (bx, by, _) = _at(first), _at(second)
    places = {first.id: (bx, by, first.size_m[2] / 2), second.id: (ax, ay, second.size_m[2] / 2)}
    swapped_objects = tuple(
        replace(o, position_in_table_m=places[o.id]) if o.id in places else o for o in objects
    )
    for mover, spot_of in ((first, second.id), (second, first.id)):
        now = next(o for o in swapped_objects if o.id == mover.id)
        inside = [o.id for o in swapped_objects if o.id != mover.id and overlapping(now, o)]
        if inside:
            raise EditRefusedError(
                f"I cannot swap {first.id} and {second.id}: at {spot_of}'s place {mover.id} "
                f"would be inside {inside[0]}. Move {inside[0]} out of the way first."
            )
    return _edited(frame, swapped_objects)


def _the(objects: tuple[PerceivedObject, ...], object_id: str) -> PerceivedObject:
    """The object of `object_id`; refused, naming the ids there are, when none has it."""
    for o in objects:
        if o.id == object_id:
            return o
    raise EditRefusedError(
        f"There is no object {object_id!r} on the table; expected one of "
        f"{', '.join(o.id for o in objects) or '(none: the table is empty)'}."
    )


def _two(
    objects: tuple[PerceivedObject, ...], object_ids: tuple[str, str], *, doing: str
) -> tuple[PerceivedObject, PerceivedObject]:
    """The two objects of `object_ids`, refused unless they are two different ones."""
    if len(object_ids) != 2:
        raise EditRefusedError(
            f"{doing!r} takes two objects, got {len(object_ids)}. Name two, as in "
            f"'{'swap B and D' if doing == 'swap' else 'between B and D'}'."
        )
    first, second = object_ids
    if first == second:
        raise EditRefusedError(
            f"{doing!r} takes two different objects, got {first} twice. Name two, as in "
            f"'{'swap B and D' if doing == 'swap' else 'between B and D'}'."
        )
    return _the(objects, first), _the(objects, second)


def _apart(
    objects: tuple[PerceivedObject, ...], object_id: str, landmark_id: str, *, doing: str
) -> tuple[PerceivedObject, PerceivedObject]:
    """The object and its landmark, refused when they are the same one."""
    if object_id == landmark_id:
        raise EditRefusedError(
            f"I cannot move {object_id} {doing} itself. Name another object as the landmark."
        )
    return _the(objects, object_id), _the(objects, landmark_id)
