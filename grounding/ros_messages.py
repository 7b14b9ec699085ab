"""ROS 2 message types without a ROS installation: rosbags' type store plus vision_msgs 4.x
and hri_msgs 2.3.x.

Neither is in rosbags' bundled stores, so their definitions are kept as `.msg` data files
beside this module (grounding/msg) and registered from their text. The RIHS01 type hash
that rmw_zenoh puts in its key expressions is computed from those definitions by rosbags, so
it matches a robot's only when the field definitions match the released ones exactly (the tests
check them against the hashes rosidl generates from the same files).

rosbags is imported only here and in bag_source.py, and only when ROS percepts are asked for:
the core install does not need it.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from typing import TYPE_CHECKING, Any

import numpy

from scenechat.grounding.errors import FrameError, RosExtraMissingError

if TYPE_CHECKING:
    from rosbags.typesys.store import Typestore

DETECTIONS_TYPE = "vision_msgs/msg/Detection3DArray"
STRING_TYPE = "std_msgs/msg/String"
IDS_LIST_TYPE = "hri_msgs/msg/IdsList"
LIVE_SPEECH_TYPE = "hri_msgs/msg/LiveSpeech"
VISION_MSGS = (
    "ObjectHypothesis",
    "ObjectHypothesisWithPose",
    "BoundingBox3D",
    "Detection3D",
    "Detection3DArray",
)
"""In dependency order; each is `grounding/msg/<name>.msg`."""
HRI_MSGS = ("IdsList", "LiveSpeech")
"""ROS4HRI's (hri_msgs 2.3.x, the release for Jazzy) that `serve --hri` hears."""

INSTALL_HINT = "install it with: pip install 'scenechat[ros]'"


def require_ros() -> None:
    """Fail with one message saying how to install the extra, when it is missing."""
    try:
        import rosbags.typesys  # noqa: F401, PLC0415 - the optional extra
        import zenoh  # noqa: F401, PLC0415
    except ImportError:
        raise RosExtraMissingError(
            "ROS 2 percepts and serve mode need the optional 'ros' extra (eclipse-zenoh and "
            f"rosbags), which is not installed; {INSTALL_HINT}"
        ) from None


@functools.cache
def typestore() -> Typestore:
    """rosbags' newest ROS 2 store with vision_msgs 4.x and hri_msgs 2.3.x registered (once)."""
    require_ros()
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: PLC0415

    store = get_typestore(Stores.LATEST)
    folder = resources.files("scenechat.grounding") / "msg"
    for package, names in (("vision_msgs", VISION_MSGS), ("hri_msgs", HRI_MSGS)):
        for name in names:
            text = (folder / f"{name}.msg").read_text(encoding="utf-8")
            store.register(get_types_from_msg(text, f"{package}/msg/{name}"))
    return store


def dds_type_name(typename: str) -> str:
    """rmw_zenoh's (DDS-mangled) type name: `vision_msgs/msg/X` -> `vision_msgs::msg::dds_::X_`."""
    package, kind, name = typename.split("/")
    return f"{package}::{kind}::dds_::{name}_"


def type_hash(typename: str) -> str:
    """The RIHS01 hash of a type, as rmw_zenoh writes it into key expressions."""
    return str(typestore().hash_rihs01(typename))


def encode(message: object, typename: str) -> bytes:
    """CDR with its 4-byte encapsulation header, as ROS 2 puts it on the wire."""
    return bytes(typestore().serialize_cdr(message, typename))


def decode(raw: bytes, typename: str, *, source: str) -> Any:  # rosbags' dataclass
    """A message from CDR; anything that does not decode as `typename` is one FrameError."""
    if len(raw) < 4 or raw[0] != 0 or raw[1] not in (0, 1):
        raise FrameError(
            f"frame {source}: not CDR (expected a 4-byte encapsulation header, got "
            f"{raw[:4].hex() or 'nothing'}); is a {typename} published on this topic?"
        )
    try:
        return typestore().deserialize_cdr(raw, typename)
    except Exception as error:  # noqa: BLE001 - rosbags raises many kinds on bad bytes
        raise FrameError(
            f"frame {source}: {len(raw)} bytes that do not decode as {typename} "
            f"({type(error).__name__}); is that the type published on this topic?"
        ) from None


def string_message(text: str) -> object:
    """A std_msgs/msg/String."""
    return typestore().types[STRING_TYPE](data=text)


def detections_message(
    detected: Sequence[Detected], *, frame_id: str = "base_link", stamp_ns: int = 0
) -> Any:  # a vision_msgs/msg/Detection3DArray
    """A Detection3DArray as a detector would publish it (for stand-ins, bags and benchmarks)."""
    types = typestore().types
    header = types["std_msgs/msg/Header"](
        stamp=types["builtin_interfaces/msg/Time"](
            sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000
        ),
        frame_id=frame_id,
    )
    return types[DETECTIONS_TYPE](
        header=header, detections=[_detection(d, header, types) for d in detected]
    )


@dataclass(frozen=True, slots=True)
class Detected:
    """One detection: centre and full extents in metres, in the message's frame_id axes."""

    id: str
    hypotheses: tuple[tuple[str, float], ...]
    centre_m: tuple[float, float, float]
    size_m: tuple[float, float, float] = (0.1, 0.1, 0.1)
    orientation_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)


def _detection(detected: Detected, header: object, types: Mapping[str, Any]) -> Any:
    point = types["geometry_msgs/msg/Point"]
    quaternion = types["geometry_msgs/msg/Quaternion"]
    pose = types["geometry_msgs/msg/Pose"]
    identity = pose(position=point(x=0.0, y=0.0, z=0.0), orientation=quaternion(0.0, 0.0, 0.0, 1.0))
    results = [
        types["vision_msgs/msg/ObjectHypothesisWithPose"](
            hypothesis=types["vision_msgs/msg/ObjectHypothesis"](class_id=class_id, score=score),
            pose=types["geometry_msgs/msg/PoseWithCovariance"](
                pose=identity, covariance=numpy.zeros(36, dtype=numpy.float64)
            ),
        )
        for class_id, score in detected.hypotheses
    ]
    centre = pose(
        position=point(*detected.centre_m), orientation=quaternion(*detected.orientation_xyzw)
    )
    bbox = types["vision_msgs/msg/BoundingBox3D"](
        center=centre, size=types["geometry_msgs/msg/Vector3"](*detected.size_m)
    )
    return types["vision_msgs/msg/Detection3D"](
        header=header, results=results, bbox=bbox, id=detected.id
    )
