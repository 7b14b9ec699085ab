"""Detection3DArray -> percept frame: the pure mapping, on messages encoded by rosbags.

Expected positions come from the axis conventions written out by hand (REP 103 body: table
(x, y, z) = (-y, x, z); optical: table = (x, z, -y)), not from the code under test.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenechat.grounding import DEFAULT_SYNONYMS, FrameError, ground
from scenechat.grounding import ros_messages as rm
from scenechat.grounding.detections import MappedFrame, frame_from_detections
from scenechat.grounding.ros_messages import Detected
from tests.ros_support import DETECTIONS, DETECTIONS_HASH, STRING_HASH


def mapped(detected: list[Detected], *, frame_id: str = "base_link") -> MappedFrame:
    raw = rm.encode(rm.detections_message(detected, frame_id=frame_id), DETECTIONS)
    message = rm.decode(raw, DETECTIONS, source="test")
    return frame_from_detections(message, source="test", synonyms=DEFAULT_SYNONYMS)


def test_type_hashes_match_the_published_ros2_values() -> None:
    assert rm.type_hash(DETECTIONS) == DETECTIONS_HASH
    assert rm.type_hash(rm.STRING_TYPE) == STRING_HASH
    assert rm.dds_type_name(DETECTIONS) == "vision_msgs::msg::dds_::Detection3DArray_"


def test_body_frame_message_gives_the_interfaces_example_table() -> None:
    result = mapped(
        [
            Detected("B", (("book", 1.0),), (0.40, 0.0, 0.02), (0.22, 0.15, 0.04)),
            Detected("", (("mug", 0.7), ("cup", 0.8)), (0.42, -0.30, 0.02)),
        ]
    )
    book, cup = result.frame.objects
    assert book.id == "B"
    assert book.types == (("Book", 1.0),)
    assert book.position_in_table_m == pytest.approx((0.0, 0.40, 0.02))
    assert book.size_m == pytest.approx((0.15, 0.22, 0.04))
    assert cup.id == "d1"  # no id: d<index>
    assert cup.types == (("Cup", 0.8),)  # mug and cup are one type: the higher score
    assert cup.position_in_table_m == pytest.approx((0.30, 0.42, 0.02))
    assert result.notes == ()


def test_optical_frame_axes() -> None:
    # a camera looking along the table: optical (x right, y down, z forward)
    result = mapped(
        [Detected("B", (("book", 1.0),), (0.10, -0.02, 0.40), (0.15, 0.04, 0.22))],
        frame_id="camera_color_optical_frame",
    )
    (book,) = result.frame.objects
    assert book.position_in_table_m == pytest.approx((0.10, 0.40, 0.02))
    assert book.size_m == pytest.approx((0.15, 0.22, 0.04))


def test_a_rotated_box_becomes_the_axis_aligned_box_that_holds_it() -> None:
    half = math.sqrt(0.5)  # 90 degrees about body z: the box's x extent lies along body y
    result = mapped(
        [Detected("B", (("book", 1.0),), (0.4, 0.0, 0.0), (0.2, 0.1, 0.05), (0, 0, half, half))]
    )
    # body extents (0.1, 0.2, 0.05) -> table (dy, dx, dz) = (0.2, 0.1, 0.05)
    assert result.frame.objects[0].size_m == pytest.approx((0.2, 0.1, 0.05))


def test_class_ids_become_type_names() -> None:
    result = mapped(
        [
            Detected("a", (("coffee_mug", 0.5),), (0.4, 0.0, 0.0)),
            Detected("b", (("42", 0.6),), (0.4, 0.3, 0.0)),
            Detected("c", (), (0.4, -0.3, 0.0)),
        ]
    )
    assert [o.types for o in result.frame.objects] == [
        (("CoffeeMug", 0.5),),
        (("Class42", 0.6),),
        (("Object", 1.0),),  # no hypothesis at all
    ]


def test_an_empty_array_is_an_empty_table() -> None:
    assert mapped([]).frame.objects == ()


def test_an_unknown_frame_id_is_read_as_a_body_frame_with_a_note() -> None:
    result = mapped([Detected("B", (("book", 1.0),), (0.4, 0.1, 0.0))], frame_id="tray")
    assert result.frame.objects[0].position_in_table_m == pytest.approx((-0.1, 0.4, 0.0))
    (note,) = result.notes
    assert "'tray'" in note
    assert "body axes" in note


def test_a_zero_size_box_gets_the_default_size_with_a_note() -> None:
    result = mapped([Detected("p", (("cup", 0.9),), (0.4, 0.0, 0.0), (0.0, 0.0, 0.0))])
    assert result.frame.objects[0].size_m == (0.1, 0.1, 0.1)
    assert "p" in result.notes[0]
    assert "default" in result.notes[0]


def test_nan_in_a_pose_is_refused_naming_the_field() -> None:
    # body x is the table's y: the NaN is at position[1] of the frame
    expected = r"NaN is not a number a frame may hold \(at objects\[0\]\.position\[1\]\)"
    with pytest.raises(FrameError, match=expected):
        mapped([Detected("B", (("book", 1.0),), (math.nan, 0.0, 0.0))])


def test_duplicate_ids_are_refused() -> None:
    with pytest.raises(FrameError, match=r"objects\[1\]\.id.*not used by another"):
        mapped([Detected("X", (("book", 1.0),), (0.4, 0, 0)), Detected("X", (), (0.5, 0, 0))])


def test_bytes_that_are_not_a_detection_array_are_one_frame_error() -> None:
    string = rm.encode(rm.string_message("hello"), rm.STRING_TYPE)
    with pytest.raises(FrameError, match="do not decode as vision_msgs/msg/Detection3DArray"):
        rm.decode(string, DETECTIONS, source="t")
    with pytest.raises(FrameError, match="not CDR"):
        rm.decode(b"\xff\xff", DETECTIONS, source="t")


# -- properties: relations do not depend on where the robot is, nor on the sensor's axes ---------
coordinate = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
extent = st.floats(min_value=0.02, max_value=0.3, allow_nan=False)
tables = st.lists(
    st.tuples(
        st.sampled_from(["book", "cup", "bowl"]),
        st.tuples(coordinate, coordinate, st.floats(min_value=0.0, max_value=0.3)),
        st.tuples(extent, extent, extent),
    ),
    min_size=2,
    max_size=5,
)


Relations = tuple[tuple[str, ...], tuple[Any, ...], Mapping[str, float]]


def _relations(result: MappedFrame) -> Relations:
    grounded = ground(result.frame)
    return grounded.relation_words, grounded.relation_degrees, grounded.individual


def _same(first: Relations, second: Relations) -> None:
    words_a, degrees_a, individual_a = first
    words_b, degrees_b, individual_b = second
    assert words_a == words_b
    for a, b in zip(degrees_a, degrees_b, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-9)
    assert individual_a.keys() == individual_b.keys()
    for feature in individual_a:
        assert individual_a[feature] == pytest.approx(individual_b[feature], abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(table=tables, shift=st.tuples(coordinate, coordinate, coordinate))
def test_a_translation_of_the_robot_changes_no_relation(table, shift) -> None:  # type: ignore[no-untyped-def]
    here = [Detected(f"o{i}", ((c, 0.9),), p, s) for i, (c, p, s) in enumerate(table)]
    moved = [
        Detected(
            d.id,
            d.hypotheses,
            (d.centre_m[0] + shift[0], d.centre_m[1] + shift[1], d.centre_m[2] + shift[2]),
            d.size_m,
        )
        for d in here
    ]
    _same(_relations(mapped(here)), _relations(mapped(moved)))


@settings(max_examples=40, deadline=None)
@given(table=tables)
def test_optical_and_body_messages_of_one_table_give_the_same_relations(table) -> None:  # type: ignore[no-untyped-def]
    # the same objects in table axes (x right, y away, z up), written in each sensor's axes
    body = [
        Detected(f"o{i}", ((c, 0.9),), (y, -x, z), (sy, sx, sz))
        for i, (c, (x, y, z), (sx, sy, sz)) in enumerate(table)
    ]
    optical = [
        Detected(f"o{i}", ((c, 0.9),), (x, -z, y), (sx, sz, sy))
        for i, (c, (x, y, z), (sx, sy, sz)) in enumerate(table)
    ]
    from_body = mapped(body, frame_id="base_link")
    from_optical = mapped(optical, frame_id="head_camera_optical_frame")
    _same(_relations(from_body), _relations(from_optical))
