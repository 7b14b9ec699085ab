"""Fuzzy spatial relations from 3D boxes: the laws, and values worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from scenechat.grounding import ground, parse_frame
from scenechat.grounding.spatial import (
    above_degrees,
    directional_degrees,
    near_degrees,
    spatial_relations,
)

coordinates = st.floats(min_value=-2.0, max_value=2.0, allow_nan=False)
extents = st.floats(min_value=0.01, max_value=0.5, allow_nan=False)
boxes = st.integers(min_value=1, max_value=6).flatmap(
    lambda n: st.tuples(
        arrays(np.float64, (n, 3), elements=coordinates),
        arrays(np.float64, (n, 3), elements=extents),
    )
)
yaws = st.floats(min_value=-math.pi, max_value=math.pi)


@given(boxes, yaws)
def test_every_relation_stays_in_the_unit_interval_and_is_zero_on_the_diagonal(
    data: tuple[np.ndarray, np.ndarray], yaw: float
) -> None:
    centres, halves = data
    for degrees in spatial_relations(centres, halves, yaw_rad=yaw).values():
        assert np.all((degrees >= 0.0) & (degrees <= 1.0))
        assert np.all(np.diag(degrees) == 0.0)


@given(boxes, yaws)
def test_each_direction_computed_on_its_own_is_its_converse_reversed(
    data: tuple[np.ndarray, np.ndarray], yaw: float
) -> None:
    centres, _ = data
    right = directional_degrees(centres, "right_of", yaw_rad=yaw)
    left = directional_degrees(centres, "left_of", yaw_rad=yaw)
    behind = directional_degrees(centres, "behind", yaw_rad=yaw)
    front = directional_degrees(centres, "in_front_of", yaw_rad=yaw)
    np.testing.assert_allclose(left, right.T, atol=1e-9)
    np.testing.assert_allclose(front, behind.T, atol=1e-9)


@given(boxes)
def test_near_is_symmetric_and_below_is_above_reversed(data: tuple[np.ndarray, np.ndarray]) -> None:
    centres, halves = data
    near = near_degrees(centres, halves)
    assert np.array_equal(near, near.T)
    relations = spatial_relations(centres, halves)
    assert np.array_equal(relations["below"], relations["above"].T)
    assert np.array_equal(relations["left_of"], relations["right_of"].T)


@given(boxes, coordinates, coordinates, coordinates)
def test_translating_the_whole_scene_changes_nothing(
    data: tuple[np.ndarray, np.ndarray], dx: float, dy: float, dz: float
) -> None:
    centres, halves = data
    before = spatial_relations(centres, halves)
    after = spatial_relations(centres + np.array([dx, dy, dz]), halves)
    for word, degrees in before.items():
        np.testing.assert_allclose(after[word], degrees, atol=1e-6, err_msg=word)


@given(boxes, st.floats(min_value=-1e-6, max_value=1e-6))
def test_a_tiny_move_changes_degrees_a_little(
    data: tuple[np.ndarray, np.ndarray], nudge: float
) -> None:
    centres, halves = data
    offsets = centres[:, None, :2] - centres[None, :, :2]
    apart = np.hypot(offsets[..., 0], offsets[..., 1]) + np.eye(len(centres))
    if np.any(apart < 1e-3):
        return  # directions are undefined where objects (almost) coincide
    moved = centres.copy()
    moved[0] += nudge
    before, after = spatial_relations(centres, halves), spatial_relations(moved, halves)
    for word in before:
        assert np.max(np.abs(after[word] - before[word])) < 1e-3, word


@pytest.mark.parametrize(
    ("angle_deg", "expected"),
    [(0, 1.0), (30, 2 / 3), (45, 0.5), (60, 1 / 3), (90, 0.0), (135, 0.0)],
)
def test_right_of_falls_linearly_as_the_direction_turns_away(
    angle_deg: float, expected: float
) -> None:
    angle = math.radians(angle_deg)
    xyz = np.array([[0.0, 0.0, 0.0], [math.cos(angle), math.sin(angle), 0.0]])
    assert directional_degrees(xyz, "right_of")[0, 1] == pytest.approx(expected, abs=1e-12)


def test_seen_from_across_the_table_right_and_left_swap() -> None:
    xyz = np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0]])  # the second is to the robot's right
    assert directional_degrees(xyz, "right_of")[0, 1] == 1.0
    assert directional_degrees(xyz, "left_of", yaw_rad=math.pi)[0, 1] == pytest.approx(1.0)
    assert directional_degrees(xyz, "right_of", yaw_rad=math.pi)[0, 1] == 0.0


def test_a_cup_resting_on_a_book_is_above_it_and_half_off_is_half() -> None:
    book = ([0.0, 0.0, 0.02], [0.1, 0.1, 0.02])  # 20 x 20 cm, 4 cm high
    cup = ([0.0, 0.0, 0.09], [0.04, 0.04, 0.05])  # resting on it: 0.04 + 0.05 above the centre
    centres = np.array([book[0], cup[0]])
    halves = np.array([book[1], cup[1]])
    assert above_degrees(centres, halves)[0, 1] == pytest.approx(1.0)
    centres[1, 0] = 0.1  # the cup's centre on the book's edge: half its footprint over it
    assert above_degrees(centres, halves)[0, 1] == pytest.approx(0.5)
    assert above_degrees(centres, halves)[1, 0] == 0.0  # the book is not above the cup


def test_near_uses_the_gap_between_boxes_not_their_centres() -> None:
    halves = np.array([[0.1, 0.1, 0.1], [0.1, 0.1, 0.1]])
    touching = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]])
    assert near_degrees(touching, halves)[0, 1] == 1.0
    gap = np.array([[0.0, 0.0, 0.0], [0.2 + 0.175, 0.0, 0.0]])  # (0.30 - 0.175) / 0.25
    assert near_degrees(gap, halves)[0, 1] == pytest.approx(0.5)
    far = np.array([[0.0, 0.0, 0.0], [0.6, 0.0, 0.0]])
    assert near_degrees(far, halves)[0, 1] == 0.0


def test_two_books_side_by_side_give_book_right_and_book_left() -> None:
    frame = parse_frame(
        {
            "objects": [
                {"id": "A", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.0]},
                {"id": "B", "types": {"Book": 0.9}, "position": [0.3, 0.4, 0.0]},
            ]
        },
        source="t",
    )
    features = dict(ground(frame).individual)
    assert features["hasBookRight"] == 0.9
    assert features["hasBookLeft"] == 1.0
    assert "hasBookAbove" not in features
    assert "hasBookFront" not in features
    # 10 cm cubes 30 cm apart: a gap of 20 cm, near to (0.30 - 0.20) / 0.25 = 0.4 each way
    assert features["hasBookNear"] == pytest.approx(0.4 + 0.4)


def test_an_observer_across_the_table_sees_left_and_right_swapped() -> None:
    objects = [
        {"id": "A", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.0]},
        {"id": "C", "types": {"Cup": 1.0}, "position": [0.3, 0.4, 0.0]},
    ]
    robot = dict(ground(parse_frame({"objects": objects}, source="t")).individual)
    person = dict(
        ground(
            parse_frame({"objects": objects, "observer": {"yaw_deg": 180}}, source="t")
        ).individual
    )
    assert robot["hasCupRight"] == 1.0
    assert "hasCupLeft" not in robot
    assert person["hasCupLeft"] == pytest.approx(1.0)
    assert "hasCupRight" not in person


def test_explicit_relations_are_used_exactly_as_given() -> None:
    frame = parse_frame(
        {
            "objects": [
                {"id": "A", "types": {"Book": 1.0}, "position": [5.0, 0.0, 0.0]},
                {"id": "B", "types": {"Book": 0.8}, "position": [0.0, 0.0, 0.0]},
            ],
            "relations": [{"relation": "right_of", "reference": "A", "target": "B", "degree": 0.9}],
        },
        source="t",
    )
    assert dict(ground(frame).individual) == {"hasBookRight": 0.8}


@given(boxes, yaws)
def test_the_fast_all_pairs_path_equals_each_relation_computed_alone(
    data: tuple[np.ndarray, np.ndarray], yaw: float
) -> None:
    centres, halves = data
    together = spatial_relations(centres, halves, yaw_rad=yaw)
    np.testing.assert_allclose(together["near"], near_degrees(centres, halves), atol=1e-12)
    np.testing.assert_allclose(together["above"], above_degrees(centres, halves), atol=1e-12)
    for word in ("right_of", "left_of", "behind", "in_front_of"):
        alone = directional_degrees(centres, word, yaw_rad=yaw)
        np.testing.assert_allclose(together[word], alone, atol=1e-9, err_msg=word)


def test_a_large_frame_finds_exactly_the_close_pairs_a_full_scan_finds() -> None:
    rng = np.random.default_rng(3)
    centres = rng.uniform(-1.0, 1.0, size=(400, 3))
    halves = rng.uniform(0.01, 0.15, size=(400, 3))
    together = spatial_relations(centres, halves)  # the pruned path, on many pairs
    np.testing.assert_allclose(together["near"], near_degrees(centres, halves), atol=1e-12)
    np.testing.assert_allclose(together["above"], above_degrees(centres, halves), atol=1e-12)
    assert np.count_nonzero(together["near"]) > 100


@pytest.mark.parametrize("x_m", [1e17, -1e300])
def test_objects_far_from_the_origin_still_stack_and_touch(x_m: float) -> None:
    # there x + 0.4 m rounds back to x: the close-pair search must still pair equal x
    centres = np.array([[x_m, 0.0, 0.0], [x_m, 0.0, 0.1], [0.0, 0.0, 0.0]])
    halves = np.full((3, 3), 0.05)
    relations = spatial_relations(centres, halves)
    assert relations["above"][0, 1] == 1.0
    assert relations["near"][0, 1] == 1.0
    assert relations["near"][0, 2] == 0.0


@given(
    st.floats(min_value=0.0, max_value=math.pi),
    st.floats(min_value=0.0, max_value=math.pi),
    st.floats(min_value=0.05, max_value=2.0),
    yaws,
)
def test_every_direction_falls_as_the_offset_turns_away_from_it(
    first: float, second: float, distance_m: float, yaw: float
) -> None:
    """For each directional relation: the further the target's bearing from the relation's
    direction (as the observer sees it), the lower the degree; the fast path agrees."""
    nearer, further = sorted((first, second))
    for word, heading in (("right_of", 0.0), ("behind", math.pi / 2), ("left_of", math.pi)):
        degrees = []
        for turn in (nearer, further):
            bearing = yaw + heading + turn  # table frame: the observer's directions turned by yaw
            xyz = np.array(
                [
                    [0.0, 0.0, 0.0],
                    [distance_m * math.cos(bearing), distance_m * math.sin(bearing), 0.0],
                ]
            )
            alone = directional_degrees(xyz, word, yaw_rad=yaw)[0, 1]
            together = spatial_relations(xyz, np.full((2, 3), 0.05), yaw_rad=yaw)[word][0, 1]
            assert together == pytest.approx(alone, abs=1e-9)
            degrees.append(alone)
        assert degrees[0] >= degrees[1] - 1e-9, word


def test_an_observer_standing_across_the_table_sees_what_one_turned_round_sees() -> None:
    objects = [
        {"id": "A", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.0]},
        {"id": "C", "types": {"Cup": 1.0}, "position": [0.3, 0.4, 0.0]},
    ]
    standing = parse_frame(
        {"objects": objects, "observer": {"position": [0.15, 1.2, 1.5]}}, source="t"
    )
    turned = parse_frame({"objects": objects, "observer": {"yaw_deg": 180}}, source="t")
    assert standing.observer_yaw_rad == pytest.approx(math.pi)  # facing -y, towards the robot
    assert dict(ground(standing).individual) == pytest.approx(dict(ground(turned).individual))


def test_an_observer_at_the_robots_right_has_the_far_side_on_their_right() -> None:
    """Standing at +x and facing -x (the objects), their right hand points to +y (away from
    the robot): of two objects one behind the other, the farther is right of the nearer."""
    frame = parse_frame(
        {
            "objects": [
                {"id": "N", "types": {"Cup": 1.0}, "position": [0.0, 0.4, 0.0]},
                {"id": "F", "types": {"Book": 1.0}, "position": [0.0, 0.7, 0.0]},
            ],
            "observer": {"position": [1.0, 0.55, 1.2]},
        },
        source="t",
    )
    assert frame.observer_yaw_rad == pytest.approx(math.pi / 2)
    features = dict(ground(frame).individual)
    assert features["hasBookRight"] == pytest.approx(1.0)  # F right of N
    assert features["hasCupLeft"] == pytest.approx(1.0)  # N left of F
    assert "hasBookBehind" not in features  # across their line of sight, not along it


def test_a_given_facing_wins_over_where_the_observer_stands() -> None:
    objects = [{"id": "A", "types": {"Cup": 1.0}, "position": [0.0, 0.4, 0.0]}]
    frame = parse_frame(
        {"objects": objects, "observer": {"position": [0.0, 1.0, 1.0], "yaw_deg": 90}},
        source="t",
    )
    assert frame.observer_yaw_rad == pytest.approx(math.pi / 2)
