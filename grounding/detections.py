"""ROS 2 3D detections -> a percept frame: pure functions, no transport, no clock.

A `vision_msgs/msg/Detection3DArray` becomes a percept frame, built straight from the typed
values and checked once on the way (the checks a JSON frame gets: finite numbers, degrees in
[0, 1], unique ids, at most MAX_OBJECTS), with the same field names in its refusals. The message
is anything with the message's fields: rosbags' decoded dataclass (Zenoh, bags) or an rclpy
message, so both transports map through this one function. What the mapping does:

- types: each hypothesis' `class_id` through the synonyms (`mug` -> Cup), else the class_id as a
  capitalised type name (`cup` -> Cup, `coffee_mug` -> CoffeeMug, `42` -> Class42); the degree is
  its `score`, the highest when two map to one type. No hypothesis at all: `Object` with 1.0.
- id: the detection's `id`, or `d<index>` when it is empty.
- geometry: `bbox.center.position` and `bbox.size`; a rotated box is replaced by the
  axis-aligned box that holds it. Axes go into the table frame (+x right, +y away, +z up) from
  the header's `frame_id`: REP 103 body frames (x forward, y left, z up) give
  table = (-y, x, z); camera optical frames (`*_optical_frame`, x right, y down, z forward)
  give table = (x, z, -y). A frame_id that is neither is taken as a body frame, with a note.
- origin: positions stay relative to the sensor frame's origin. Every relation is invariant
  under translation, so where the table's origin lies does not matter.
- a box with an extent <= 0 (a point detection) gets the frame's default size, with a note.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from scenechat.grounding.errors import FrameError
from scenechat.grounding.frame import (
    DEFAULT_SIZE_M,
    MAX_OBJECTS,
    Frame,
    PerceivedObject,
    Vector3,
)

OPTICAL_SUFFIXES = ("_optical_frame", "_optical")
BODY_FRAMES = frozenset({"base_link", "base_footprint", "map", "odom", "world", "earth"})
BODY_SUFFIXES = ("_link", "_frame", "_footprint")
NO_CLASS_TYPE = "Object"
"""The type of a detection without any hypothesis (a class-agnostic detector)."""

_WORD = re.compile(r"[A-Za-z0-9]+")


@dataclass(frozen=True, slots=True)
class MappedFrame:
    """The validated frame and what a person should know about how it was read."""

    frame: Frame
    notes: tuple[str, ...]


def axes_convention(frame_id: str) -> str:
    """'optical', 'body', or 'unknown' (which is read as body)."""
    name = frame_id.strip().lstrip("/")
    if name.endswith(OPTICAL_SUFFIXES):
        return "optical"
    if name in BODY_FRAMES or name.endswith(BODY_SUFFIXES):
        return "body"
    return "unknown"


def table_from_body(vector: Vector3) -> Vector3:
    """REP 103 body axes (x forward, y left, z up) -> table axes (x right, y away, z up)."""
    x, y, z = vector
    return (0.0 - y, x, z)


def table_from_optical(vector: Vector3) -> Vector3:
    """Optical axes (x right, y down, z forward) -> table axes (x right, y away, z up)."""
    x, y, z = vector
    return (x, z, 0.0 - y)


def extents_from_body(size: Vector3) -> Vector3:
    return (size[1], size[0], size[2])


def extents_from_optical(size: Vector3) -> Vector3:
    return (size[0], size[2], size[1])


def type_name(class_id: str, synonyms: Mapping[str, str]) -> str:
    """The type a class_id stands for: a synonym, else the class_id capitalised word by word."""
    key = class_id.strip().casefold()
    if key in synonyms:
        return synonyms[key]
    return _capitalised(class_id)


@functools.lru_cache(maxsize=4096)
def _capitalised(class_id: str) -> str:
    """A detector has a few class ids and says them 30 times a second: each is spelled once."""
    words = _WORD.findall(class_id)
    name = "".join(w[:1].upper() + w[1:] for w in words)
    if not name:
        return NO_CLASS_TYPE
    return name if name[0].isalpha() else f"Class{name}"


def type_degrees(
    hypotheses: Sequence[tuple[str, float]], synonyms: Mapping[str, str]
) -> dict[str, float]:
    """Type -> degree from (class_id, score) pairs; the highest score when two share a type."""
    degrees: dict[str, float] = {}
    for class_id, score in hypotheses:
        name = type_name(class_id, synonyms)
        degrees[name] = max(score, degrees.get(name, score))
    return degrees or {NO_CLASS_TYPE: 1.0}


def aligned_extents(size: Vector3, orientation_xyzw: tuple[float, float, float, float]) -> Vector3:
    """Full extents of the axis-aligned box holding a box of `size` turned by the quaternion.

    An all-zero quaternion (a publisher that never set it) is read as no rotation.
    """
    qx, qy, qz, qw = orientation_xyzw
    if qx == qy == qz == 0.0:  # no rotation (or none set): most detectors' boxes
        return size
    norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if not math.isfinite(norm) or norm < 1e-9:
        return size
    qx, qy, qz, qw = qx / norm, qy / norm, qz / norm, qw / norm
    rotation = (
        (1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)),
        (2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)),
        (2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)),
    )
    x, y, z = (sum(abs(row[i]) * size[i] for i in range(3)) for row in rotation)
    return (x, y, z)


def frame_from_detections(
    message: Any,  # a vision_msgs/msg/Detection3DArray: rosbags' dataclass or rclpy's message
    *,
    source: str,
    synonyms: Mapping[str, str],
) -> MappedFrame:
    """The frame a Detection3DArray shows, validated; a bad one is one FrameError."""
    frame_id = str(message.header.frame_id)
    convention = axes_convention(frame_id)
    notes: list[str] = []
    if convention == "unknown":
        notes.append(
            f"frame_id {frame_id!r} is neither a REP 103 body frame (base_link, *_link, ...) nor"
            " a camera optical frame (*_optical_frame); read with body axes (x forward, y left,"
            " z up)"
        )
    detections = message.detections
    if len(detections) > MAX_OBJECTS:
        raise FrameError(
            f"frame {source}: objects: expected at most {MAX_OBJECTS} objects, got"
            f" {len(detections)} detections"
        )
    optical = convention == "optical"
    objects: list[PerceivedObject] = []
    seen: set[str] = set()
    for index, detection in enumerate(detections):
        perceived = _object(
            detection, index, optical=optical, synonyms=synonyms, notes=notes, source=source
        )
        if perceived.id in seen:
            raise FrameError(
                f"frame {source}: objects[{index}].id: expected an id not used by another"
                f" object, got {perceived.id!r}"
            )
        seen.add(perceived.id)
        objects.append(perceived)
    frame = Frame(objects=tuple(objects), relations=None, source=source)
    return MappedFrame(frame=frame, notes=tuple(notes))


def _object(
    detection: Any,  # a vision_msgs/msg/Detection3D
    index: int,
    *,
    optical: bool,
    synonyms: Mapping[str, str],
    notes: list[str],
    source: str,
) -> PerceivedObject:
    field = f"objects[{index}]"
    object_id = str(detection.id).strip() or f"d{index}"
    hypotheses = [
        (str(r.hypothesis.class_id), float(r.hypothesis.score)) for r in detection.results
    ]
    degrees = type_degrees(hypotheses, synonyms)
    for name, degree in degrees.items():
        if not 0.0 <= degree <= 1.0:  # NaN too
            raise FrameError(
                f"frame {source}: {field}.types.{name}: expected a degree in [0, 1] (the"
                f" hypothesis' score), got {degree}"
            )
    centre = detection.bbox.center
    position = (float(centre.position.x), float(centre.position.y), float(centre.position.z))
    turn = centre.orientation
    size = (
        float(detection.bbox.size.x),
        float(detection.bbox.size.y),
        float(detection.bbox.size.z),
    )
    size = aligned_extents(size, (float(turn.x), float(turn.y), float(turn.z), float(turn.w)))
    axes = table_from_optical if optical else table_from_body
    extents = extents_from_optical if optical else extents_from_body
    in_table = _finite(axes(position), source=source, field=f"{field}.position")
    size_m = _finite(extents(size), source=source, field=f"{field}.size")
    if min(size_m) <= 0.0:
        notes.append(
            f"detection {index} ({object_id}) has a box of size {list(size)}; taken as the"
            f" default {list(DEFAULT_SIZE_M)} m"
        )
        size_m = DEFAULT_SIZE_M
    return PerceivedObject(
        id=object_id,
        types=tuple(sorted(degrees.items())),
        position_in_table_m=in_table,
        size_m=size_m,
    )


def _finite(vector: Vector3, *, source: str, field: str) -> Vector3:
    """The vector, when every number in it is finite; else the FrameError a JSON frame gets."""
    for axis, number in enumerate(vector):
        if not math.isfinite(number):
            spelled = "NaN" if math.isnan(number) else "Infinity" if number > 0 else "-Infinity"
            raise FrameError(
                f"frame {source}: {spelled} is not a number a frame may hold (at"
                f" {field}[{axis}]); use a finite number"
            )
    return vector
