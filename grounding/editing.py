"""Changing the demo table in words: put an object somewhere, move it, take it away.

The simulator the paper used, as pure functions from frame to frame. An edited table is
grounded from its geometry (its explicit relations, if it had any, no longer describe it).
"""

from __future__ import annotations

from dataclasses import replace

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
        position = _beside(base, size, relation)
    else:
        position = (0.0, 0.25, size[2] / 2)
    object_id = new_id(frame, type_name)
    added = PerceivedObject(
        id=object_id, types=((type_name, 1.0),), position_in_table_m=position, size_m=size
    )
    return _edited(frame, (*objects, added)), object_id


def with_placed(frame: Frame, object_id: str, *, relation: str, landmark: str) -> Frame:
    """The table with `object_id` moved to stand `relation` of `landmark` (on it, for above)."""
    objects = laid_out(frame)
    base = next(o for o in objects if o.id == landmark)
    return _edited(
        frame,
        tuple(
            replace(o, position_in_table_m=_beside(base, o.size_m, relation))
            if o.id == object_id
            else o
            for o in objects
        ),
    )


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
    dx, dy, dz = MOVES[direction]
    objects = []
    for item in laid_out(frame):
        if item.id == object_id and item.position_in_table_m is not None:
            x, y, z = item.position_in_table_m
            moved = (x + dx * distance_m, y + dy * distance_m, z + dz * distance_m)
            objects.append(replace(item, position_in_table_m=moved))
        else:
            objects.append(item)
    return _edited(frame, tuple(objects))


def without(frame: Frame, object_id: str) -> Frame:
    return _edited(frame, tuple(o for o in laid_out(frame) if o.id != object_id))
