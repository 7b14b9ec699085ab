"""The percept frame of docs/interfaces.md, validated once at the boundary.

Everything below this module trusts a `Frame`: ids are unique, degrees lie in [0, 1], numbers are
finite, relation words are known. Every refusal is a single `FrameError` whose message names the
frame, the field and what was expected, so a person (or a perception pipeline's log) can fix it.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

from scenechat.grounding.errors import FrameError
from scenechat.grounding.text_file import read_text_file
from scenechat.grounding.vocabulary import RELATION_LABELS

DEFAULT_SIZE_M: tuple[float, float, float] = (0.1, 0.1, 0.1)
"""Extents assumed for an object whose frame gives no `size`: a 10 cm cube."""

FACING_MIN_M = 0.01
"""An observer this close to the objects' centre (horizontally) faces no particular way."""
MAX_OBJECTS = 3_000
"""A frame larger than this is refused rather than ground for seconds: no tabletop has it.
Grounding holds about eight n x n arrays of degrees: 0.5 GB and about a second at 3,000 objects
on the CI machine, 1.4 GB and 5 s at 5,000, 5.6 GB and 20 s at 10,000."""

_TYPE_NAME = re.compile(r"[A-Z][A-Za-z0-9]*\Z")
_OBJECT_KEYS = frozenset({"id", "types", "position", "size"})
_RELATION_KEYS = frozenset({"relation", "reference", "target", "degree"})
_FRAME_KEYS = frozenset({"objects", "relations", "observer"})
_OBSERVER_KEYS = frozenset({"yaw_deg", "position"})

Vector3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class PerceivedObject:
    """One object on the table, in the table frame (+x robot's right, +y away, +z up)."""

    id: str
    types: tuple[tuple[str, float], ...]
    position_in_table_m: Vector3 | None
    size_m: Vector3

    def type_degree(self, type_name: str) -> float:
        return dict(self.types).get(type_name, 0.0)

    def likeliest_type(self) -> tuple[str, float]:
        """The type of highest degree (first in name order on a tie)."""
        return max(self.types, key=lambda item: item[1])


@dataclass(frozen=True, slots=True)
class GivenRelation:
    """`target` stands in `relation` to `reference` with `degree`, as perception stated it."""

    relation: str
    reference: str
    target: str
    degree: float


@dataclass(frozen=True, slots=True)
class Frame:
    """A complete snapshot of the percepts. `relations` is None when geometry must supply them."""

    objects: tuple[PerceivedObject, ...]
    relations: tuple[GivenRelation, ...] | None
    source: str
    observer_yaw_rad: float = 0.0
    """Whose left and right: 0 is the robot's view; pi is someone facing it across the table.
    From `observer.yaw_deg`, or from `observer.position` (facing the objects' centre)."""
    editable: bool = False
    """Whether the dialogue may change these percepts (the demo table): a property of where
    they came from, never of what the source is called."""

    def object_ids(self) -> tuple[str, ...]:
        return tuple(o.id for o in self.objects)


ROW_SPACING_M = 0.25


def laid_out(frame: Frame) -> tuple[PerceivedObject, ...]:
    """The objects with positions: those a relations-only frame gives none are laid out in a
    row along +x, 25 cm apart, 40 cm in front of the robot (for drawing and editing only; the
    given relations stay what the frame says)."""
    return tuple(
        o
        if o.position_in_table_m is not None
        else replace(o, position_in_table_m=(ROW_SPACING_M * i, 0.4, 0.05))
        for i, o in enumerate(frame.objects)
    )


def load_frame(path: Path) -> Frame:
    """A frame from a JSON file; a missing, unreadable or malformed file is one FrameError."""
    source = str(path)
    text = read_text_file(path, what="frame", expected="a JSON frame", error=FrameError)
    return parse_frame_text(text, source=source)


def parse_frame_text(text: str, *, source: str) -> Frame:
    """A frame from JSON text; NaN and Infinity are refused like any other bad number."""
    if not text.strip():
        raise FrameError(f"frame {source}: is empty; expected a JSON object with 'objects'")
    try:
        data = json.loads(text)  # NaN and Infinity decode to floats, which parse_frame refuses
    except json.JSONDecodeError as error:
        raise FrameError(
            f"frame {source}: not valid JSON ({error.msg} at line {error.lineno}, "
            f"column {error.colno}); expected an object with 'objects'"
        ) from None
    return parse_frame(data, source=source)


def parse_frame(data: object, *, source: str) -> Frame:
    """A frame from decoded JSON, checked field by field."""
    where = _Where(source)
    _refuse_non_finite(data, where)
    if not isinstance(data, Mapping):
        raise where.error("", "a JSON object with 'objects'", data)
    _check_keys(data, _FRAME_KEYS, where, "")
    if "objects" not in data:
        raise FrameError(f"frame {source}: missing 'objects'; expected a list of objects")
    objects = _objects(data["objects"], where, geometry_needed="relations" not in data)
    relations = None
    if "relations" in data:
        relations = _relations(data["relations"], where, {o.id for o in objects})
    yaw = _observer_yaw(data["observer"], where, objects) if "observer" in data else 0.0
    return Frame(objects=objects, relations=relations, source=source, observer_yaw_rad=yaw)


def _observer_yaw(value: object, where: _Where, objects: tuple[PerceivedObject, ...]) -> float:
    """The observer's turn about +z (counter-clockwise, 0 facing +y as the robot does): given
    as `yaw_deg`, or found from where they stand (`position`), facing the objects' centre.

    One facing for the whole table, not one line of sight per object, keeps the converses
    exact (left_of(t, r) is right_of(r, t) only if both are read along the same axes).
    """
    if not isinstance(value, Mapping):
        raise where.error("observer", 'an object such as {"yaw_deg": 180}', value)
    _check_keys(value, _OBSERVER_KEYS, where, "observer")
    standing = _observer_position(value["position"], where) if "position" in value else None
    if "yaw_deg" in value:
        yaw = _number(value["yaw_deg"])
        if yaw is None:
            raise where.error("observer.yaw_deg", "a number of degrees", value["yaw_deg"])
        return math.radians(yaw)
    if standing is None:
        raise where.error(
            "observer",
            '"yaw_deg" (where the observer faces) or "position" (where they stand)',
            value,
        )
    return _facing(standing, objects, where)


def _observer_position(value: object, where: _Where) -> Vector3:
    numbers = _three_numbers(value)
    if numbers is None:
        raise where.error("observer.position", "three numbers [x, y, z] in metres", value)
    return numbers


def _facing(standing: Vector3, objects: tuple[PerceivedObject, ...], where: _Where) -> float:
    """The yaw of the horizontal direction from `standing` to the objects' centre."""
    placed = [o.position_in_table_m for o in objects if o.position_in_table_m is not None]
    if not placed:
        return 0.0  # relations given outright: no geometry to take a viewpoint on
    centre_x = math.fsum(p[0] for p in placed) / len(placed)
    centre_y = math.fsum(p[1] for p in placed) / len(placed)
    forward_x, forward_y = centre_x - standing[0], centre_y - standing[1]
    if math.hypot(forward_x, forward_y) < FACING_MIN_M:
        raise where.error(
            "observer.position",
            "a place away from the middle of the objects (there the observer has no left and"
            " right)",
            list(standing),
        )
    return math.atan2(0.0 - forward_x, forward_y)  # 0.0 - x: no -0.0, so facing -y is pi


def _refuse_non_finite(data: object, where: _Where) -> None:
    """NaN or an infinity anywhere is refused first, naming its place, whether the frame came
    as text or decoded: both give the same verdict. The C encoder checks the common case; only
    a frame it refuses is walked (a loop, not recursion, so any depth and any cycle is safe)."""
    try:
        json.dumps(data, allow_nan=False)
    except (TypeError, ValueError, RecursionError):
        pass  # a non-finite number, or something the field checks will name: look closer
    else:
        return
    seen: set[int] = set()
    stack: list[tuple[object, str]] = [(data, "")]
    while stack:
        value, field = stack.pop()
        if isinstance(value, Mapping | list | tuple):
            if id(value) in seen:
                continue
            seen.add(id(value))
        if isinstance(value, float) and not math.isfinite(value):
            spelled = "NaN" if math.isnan(value) else "Infinity" if value > 0 else "-Infinity"
            place = f" (at {field})" if field else ""
            raise FrameError(
                f"frame {where.source}: {spelled} is not a number a frame may hold{place}; "
                "use a finite number"
            )
        if isinstance(value, Mapping):
            stack.extend((v, f"{field}.{k}" if field else str(k)) for k, v in value.items())
        elif isinstance(value, list | tuple):
            stack.extend((v, f"{field}[{i}]") for i, v in enumerate(value))


class _Where:
    """Builds the one message of a refusal: frame, field, what was expected, what came."""

    def __init__(self, source: str) -> None:
        self.source = source

    def error(self, field: str, expected: str, got: object) -> FrameError:
        place = f"frame {self.source}: {field}: " if field else f"frame {self.source}: "
        return FrameError(f"{place}expected {expected}, got {_shown(got)}")


def _shown(value: object) -> str:
    text = json.dumps(value) if _is_json(value) else repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _is_json(value: object) -> bool:
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        return False
    return True


def _check_keys(
    data: Mapping[str, object], allowed: frozenset[str], where: _Where, field: str
) -> None:
    unknown = sorted(str(k) for k in data if k not in allowed)
    if unknown:
        prefix = f"{field}." if field else ""
        raise where.error(
            f"{prefix}{unknown[0]}", f"only the keys {', '.join(sorted(allowed))}", data[unknown[0]]
        )


def _objects(value: object, where: _Where, *, geometry_needed: bool) -> tuple[PerceivedObject, ...]:
    if not isinstance(value, list):
        raise where.error("objects", "a list of objects", value)
    if len(value) > MAX_OBJECTS:
        raise where.error("objects", f"at most {MAX_OBJECTS} objects", f"{len(value)} objects")
    objects: list[PerceivedObject] = []
    seen: set[str] = set()
    for index, item in enumerate(value):
        perceived = _object(item, where, f"objects[{index}]", geometry_needed=geometry_needed)
        if perceived.id in seen:
            raise where.error(
                f"objects[{index}].id", "an id not used by another object", perceived.id
            )
        seen.add(perceived.id)
        objects.append(perceived)
    return tuple(objects)


def _object(item: object, where: _Where, field: str, *, geometry_needed: bool) -> PerceivedObject:
    if not isinstance(item, Mapping):
        raise where.error(field, "an object with 'id' and 'types'", item)
    _check_keys(item, _OBJECT_KEYS, where, field)
    object_id = item.get("id")
    if not isinstance(object_id, str) or not object_id.strip():
        raise where.error(f"{field}.id", "a non-empty string", object_id)
    types = _types(item.get("types"), where, f"{field}.types")
    position = None
    if "position" in item or geometry_needed:
        position = _vector(item.get("position"), where, f"{field}.position", positive=False)
    size = DEFAULT_SIZE_M
    if "size" in item:
        size = _vector(item["size"], where, f"{field}.size", positive=True)
    return PerceivedObject(id=object_id, types=types, position_in_table_m=position, size_m=size)


def _types(value: object, where: _Where, field: str) -> tuple[tuple[str, float], ...]:
    if not isinstance(value, Mapping) or not value:
        raise where.error(field, "an object of type names to degrees, with at least one", value)
    types: list[tuple[str, float]] = []
    for name, degree in value.items():
        if not _TYPE_NAME.match(name):
            raise where.error(f"{field}.{name}", "a capitalised type name such as Book", name)
        types.append((name, _degree(degree, where, f"{field}.{name}")))
    return tuple(sorted(types))


def _degree(value: object, where: _Where, field: str) -> float:
    number = _number(value)
    if number is None or not 0.0 <= number <= 1.0:
        raise where.error(field, "a degree in [0, 1]", value)
    return number


def _three_numbers(value: object) -> Vector3 | None:
    """[x, y, z] as floats, or None for anything else."""
    if isinstance(value, list | tuple) and len(value) == 3:
        numbers = [_number(v) for v in value]
        if None not in numbers:
            x, y, z = (float(n or 0.0) for n in numbers)
            return (x, y, z)
    return None


def _vector(value: object, where: _Where, field: str, *, positive: bool) -> Vector3:
    numbers = _three_numbers(value)
    if numbers is not None and (not positive or min(numbers) > 0.0):
        return numbers
    what = (
        "three positive numbers [dx, dy, dz] in metres"
        if positive
        else "three numbers [x, y, z] in metres (needed when the frame has no 'relations')"
    )
    raise where.error(field, what, value)


def _relations(value: object, where: _Where, ids: set[str]) -> tuple[GivenRelation, ...]:
    if not isinstance(value, list):
        raise where.error("relations", "a list of relations", value)
    relations: list[GivenRelation] = []
    seen: set[tuple[str, str, str]] = set()
    for index, item in enumerate(value):
        relation = _relation(item, where, f"relations[{index}]", ids)
        key = (relation.relation, relation.reference, relation.target)
        if key in seen:
            raise where.error(f"relations[{index}]", "each relation stated once", item)
        seen.add(key)
        relations.append(relation)
    return tuple(relations)


def _relation(item: object, where: _Where, field: str, ids: set[str]) -> GivenRelation:
    if not isinstance(item, Mapping):
        raise where.error(field, "an object with relation, reference, target, degree", item)
    _check_keys(item, _RELATION_KEYS, where, field)
    word = item.get("relation")
    if word not in RELATION_LABELS:
        raise where.error(f"{field}.relation", f"one of {', '.join(RELATION_LABELS)}", word)
    ends = []
    for end in ("reference", "target"):
        object_id = item.get(end)
        if object_id not in ids:
            raise where.error(f"{field}.{end}", "the id of an object in this frame", object_id)
        ends.append(str(object_id))
    if ends[0] == ends[1]:
        raise where.error(f"{field}.target", "an object other than the reference", ends[1])
    degree = _degree(item.get("degree"), where, f"{field}.degree")
    return GivenRelation(relation=str(word), reference=ends[0], target=ends[1], degree=degree)


def _number(value: object) -> float | None:
    """The value as a finite float, or None for anything else (bools and huge integers too)."""
    if not isinstance(value, int | float) or isinstance(value, bool):
        return None
    try:
        number = float(value)
    except OverflowError:  # an integer too large for a float
        return None
    return number if math.isfinite(number) else None
