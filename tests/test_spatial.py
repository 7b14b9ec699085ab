"""The first geometric model of left and right, and grounding a frame without relations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from grounding import directional_degrees, ground, parse_frame

coordinates = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False)
positions = st.integers(min_value=1, max_value=6).flatmap(
    lambda n: arrays(np.float64, (n, 3), elements=coordinates)
)


@given(positions)
def test_right_of_is_left_of_reversed(xyz: np.ndarray) -> None:
    right = directional_degrees(xyz, "right_of")
    left = directional_degrees(xyz, "left_of")
    assert np.array_equal(right, left.T)


@given(positions)
def test_directional_degrees_stay_in_the_unit_interval(xyz: np.ndarray) -> None:
    degrees = directional_degrees(xyz, "right_of")
    assert np.all((degrees >= 0.0) & (degrees <= 1.0))
    assert np.all(np.diag(degrees) == 0.0)


@given(positions, coordinates, coordinates, coordinates)
def test_translating_the_whole_scene_changes_nothing(
    xyz: np.ndarray, dx: float, dy: float, dz: float
) -> None:
    moved = xyz + np.array([dx, dy, dz])
    np.testing.assert_allclose(
        directional_degrees(moved, "right_of"), directional_degrees(xyz, "right_of"), atol=1e-6
    )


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
    assert dict(ground(frame).individual) == {"hasBookLeft": 1.0, "hasBookRight": 0.9}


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
