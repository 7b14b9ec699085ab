"""Composed places on the demo table: between two landmarks, closer to or away from one, and
swapping two objects; `placed` and `added` take these and the relation words alike.

Its own concept, apart from the basic edits in `editing`: a basic edit puts an object on one
side of a single landmark or moves it one fixed way, while a composed place is worked out from
where its landmarks stand (the line between two centres, the gap left to one, the table's edge
`TABLE_EXTENT_M`, which only these places need, or the other object's place in a swap), and it
checks the landmark ids a caller heard (as many as the place takes, on the table, none of them
the object itself). The table stays as plausible as `editing` keeps it, through the same
public helpers there: no composed place leaves two boxes inside each other. The rules are in
docs/semantics.md, "Composed places".
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

from scenechat.grounding.editing import (
    SEARCH_STEP_M,
    SIZES_M,
    STEP_M,
    TOUCH_M,
    Move,
    edited,
    move_done,
    new_id,
    overlapped_ids,
    overlapping,
    position_of,
    slid,
    with_object,
    with_placed,
)
from scenechat.grounding.errors import EditRefusedError
from scenechat.grounding.frame import DEFAULT_SIZE_M, Frame, PerceivedObject, Vector3, laid_out
from scenechat.grounding.vocabulary import RELATION_LABELS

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
    return edited(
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
    return edited(frame, (*objects, new)), object_id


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
    (ax, ay, _), (bx, by, _) = position_of(first), position_of(second)
    middle_x, middle_y = (ax + bx) / 2, (ay + by) / 2
    length = math.hypot(bx - ax, by - ay)
    way = ((bx - ax) / length, (by - ay) / length) if length > TOUCH_M else (0.0, 0.0)
    for k in range(math.floor(length / 2 / SEARCH_STEP_M + 1e-9) + 1):  # to both centres
        out = k * SEARCH_STEP_M
        spots = {
            (round(middle_x + sign * (out * way[0]), 6), round(middle_y + sign * (out * way[1]), 6))
            for sign in (-1.0, 1.0)
        }
        free = [s for s in sorted(spots) if not overlapped_ids((*s, size_m[2] / 2), size_m, others)]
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
    gone, blocked_by = slid(item, others, way, distance_m)
    if gone <= TOUCH_M:
        raise EditRefusedError(
            f"I cannot move {item.id} {doing}: {blocked_by} is in the way. "
            f"Move {blocked_by} first, or {item.id} another way."
        )
    return move_done(
        frame, objects, item, way=way, gone_m=gone, asked_m=distance_m, blocked_by=blocked_by
    )


def _toward(item: PerceivedObject, landmark: PerceivedObject, *, doing: str) -> Vector3:
    """The unit vector in the table plane from `item`'s centre to `landmark`'s; refused when
    one stands right over the other, where no line runs between them."""
    (x, y, _), (lx, ly, _) = position_of(item), position_of(landmark)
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
    (x, y, _), (lx, ly, _) = position_of(item), position_of(landmark)
    distance = math.hypot(lx - x, ly - y)
    touching = min(
        (item.size_m[i] + landmark.size_m[i]) / 2 / abs(way[i]) for i in (0, 1) if way[i] != 0.0
    )
    return distance - touching


def _room_on_table(item: PerceivedObject, way: Vector3) -> float:
    """How far `item` can go along `way` with its footprint still on the table (0 if past it)."""
    centre = position_of(item)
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
    (ax, ay, _), (bx, by, _) = position_of(first), position_of(second)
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
    return edited(frame, swapped_objects)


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
