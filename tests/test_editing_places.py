"""Composed places on the demo table: between two landmarks, closer to or away from one, and
swapping two objects, checked on positions worked out by hand and on properties."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenechat.grounding import Frame, PerceivedObject, demo_frame, parse_frame
from scenechat.grounding.composed_places import (
    COMPOSED_PLACES,
    TABLE_EXTENT_M,
    added,
    landmarks_needed,
    moved_away_from,
    moved_between,
    moved_closer_to,
    placed,
    swapped,
    with_object_between,
)
from scenechat.grounding.editing import STEP_M, Move, with_placed
from scenechat.grounding.errors import EditRefusedError

# S1: B at (-.15, .40, .02), D at (.15, .42, .02), both books of 15 x 22 x 4 cm.
# S2: B at (-.30, .40, .02), cup C (8 x 8 x 10 cm) at (0, .38, .05), D at (.30, .42, .02).


def at(frame: Frame, object_id: str) -> tuple[float, float, float]:
    found = next(o for o in frame.objects if o.id == object_id).position_in_table_m
    assert found is not None
    return found


def boxes_overlap(frame: Frame) -> list[tuple[str, str]]:
    """Pairs whose boxes are inside each other: on every axis the centres closer than half the
    two sizes, less a micrometre so that boxes touching face to face do not count."""
    placed_objects = [o for o in frame.objects if o.position_in_table_m is not None]
    return [
        (a.id, b.id)
        for i, a in enumerate(placed_objects)
        for b in placed_objects[i + 1 :]
        if all(
            abs(p - q) < (s + t) / 2 - 1e-6
            for p, q, s, t in zip(at(frame, a.id), at(frame, b.id), a.size_m, b.size_m, strict=True)
        )
    ]


def plane_distance(frame: Frame, a: str, b: str) -> float:
    (ax, ay, _), (bx, by, _) = at(frame, a), at(frame, b)
    return math.hypot(bx - ax, by - ay)


def box_gap(frame: Frame, a: str, b: str) -> float:
    """The gap between two boxes in the table plane, as `near` measures it: the length of the
    per-axis gaps between their faces (0 where they overlap along an axis)."""
    sizes = {o.id: o.size_m for o in frame.objects}
    gaps = [
        max(0.0, abs(p - q) - (s + t) / 2)
        for p, q, s, t in zip(at(frame, a)[:2], at(frame, b)[:2], sizes[a], sizes[b], strict=False)
    ]
    return math.hypot(*gaps)


def editable(objects: list[dict[str, object]]) -> Frame:
    return replace(parse_frame({"objects": objects}, source="test table"), editable=True)


# -- between ---------------------------------------------------------------------------------
def test_a_cup_put_between_the_books_goes_to_the_middle_resting_on_the_table() -> None:
    frame, cup = with_object_between(demo_frame("S1"), "Cup", landmark_ids=("B", "D"))
    # middle of the centres: x (-.15 + .15) / 2 = 0, y (.40 + .42) / 2 = .41; z half the
    # cup's 10 cm. Free: the cup spans x -.04..04, the books' inner faces are at -/+.075.
    assert cup == "C"
    assert at(frame, cup) == pytest.approx((0.0, 0.41, 0.05))
    assert boxes_overlap(frame) == []
    assert frame.relations is None


def test_a_move_between_lands_on_the_table_whatever_height_it_came_from() -> None:
    frame = with_placed(demo_frame("S2"), "C", relation="above", landmark="D")
    assert at(frame, "C")[2] == pytest.approx(0.04 + 0.05)  # on D: its top .04 + half the cup
    frame = moved_between(frame, "C", landmark_ids=("B", "D"))
    # middle of B (-.30, .40) and D (.30, .42): (0, .41); z back to half the cup's height
    assert at(frame, "C") == pytest.approx((0.0, 0.41, 0.05))
    assert boxes_overlap(frame) == []


def test_when_the_middle_is_taken_the_nearest_free_spot_on_the_line_is_used() -> None:
    frame = editable(
        [
            {"id": "A", "types": {"Box": 1}, "position": [-0.3, 0.4, 0.05]},
            {"id": "O", "types": {"Box": 1}, "position": [0.0, 0.4, 0.05]},
            {"id": "Z", "types": {"Box": 1}, "position": [0.3, 0.4, 0.05]},
        ]
    )  # 10 cm cubes; the line A-Z runs along x at y .4, and O sits on its middle
    edited, cup = with_object_between(frame, "Cup", landmark_ids=("A", "Z"))
    # the cup (half .04) clears O (half .05) from |x| = .09 on: the 1 cm grid's 9th step out
    # from the middle. Both x = -.09 and x = +.09 are free (A's face at -.25, Z's at .25); of two
    # equally near the middle the lower x is taken, whichever landmark is named first.
    assert at(edited, cup) == pytest.approx((-0.09, 0.4, 0.05))
    assert boxes_overlap(edited) == []
    again, _ = with_object_between(frame, "Cup", landmark_ids=("Z", "A"))
    assert at(again, "C") == at(edited, cup)


def test_no_room_between_is_refused_with_the_table_unchanged() -> None:
    before = demo_frame("S1")
    # a plate is 24 cm across, the books' inner faces 15 cm apart, and along the line (at y
    # .40-.42) the plate's 24 cm in y covers the books' too: no spot on the line is free
    with pytest.raises(EditRefusedError, match="no room") as refused:
        with_object_between(before, "Plate", landmark_ids=("B", "D"))
    assert isinstance(refused.value, ValueError)
    assert "further apart" in str(refused.value)
    assert before == demo_frame("S1")


@pytest.mark.parametrize(
    ("object_id", "landmark_ids", "message"),
    [
        ("B", ("B", "D"), "it is one of them"),
        ("C", ("D", "D"), "two different objects, got D twice"),
        ("C", ("B", "X"), "no object 'X'.*expected one of B, C, D"),
    ],
)
def test_between_refuses_what_cannot_be_meant(
    object_id: str, landmark_ids: tuple[str, str], message: str
) -> None:
    before = demo_frame("S2")
    with pytest.raises(EditRefusedError, match=message):
        moved_between(before, object_id, landmark_ids=landmark_ids)
    assert before == demo_frame("S2")


# -- closer to, away from -----------------------------------------------------------------------
def test_closer_halves_the_gap_along_the_line_between_the_centres() -> None:
    move = moved_closer_to(demo_frame("S1"), "D", landmark_id="B")
    # D to B: (-.30, -.02). The books' faces are .15 apart in x (B's right face at -.075, D's
    # left at .075), and in y they overlap: touching comes when the x gap closes. Half of it
    # is .075 in x, and along the line y goes .02 * .075 / .30 = .005: D at (.075, .415).
    # On the line that is .075 * sqrt(.30^2 + .02^2) / .30 = .0751665 m.
    assert at(move.frame, "D") == pytest.approx((0.075, 0.415, 0.02))
    assert move.distance_m == pytest.approx(0.075 * math.sqrt(0.0904) / 0.30)
    assert move.blocked_by is None


def test_closer_again_and_again_ends_touching_then_is_refused() -> None:
    frame = demo_frame("S1")
    xs = []
    for _ in range(4):
        frame = moved_closer_to(frame, "D", landmark_id="B").frame
        xs.append(at(frame, "D")[0])
        assert boxes_overlap(frame) == []
    # x gaps .15 -> .075 -> .0375 -> .01875; half of that (.0094) is under the 1 cm grid, so
    # the last move closes it: D's left face on B's right face at -.075, D's centre at x 0,
    # and y .40 + .02 * .15 / .30 = .41 on the line
    assert xs == pytest.approx([0.075, 0.0375, 0.01875, 0.0])
    assert at(frame, "D") == pytest.approx((0.0, 0.41, 0.02))
    with pytest.raises(EditRefusedError, match="already touches") as refused:
        moved_closer_to(frame, "D", landmark_id="B")
    assert "away from B" in str(refused.value)


def test_away_goes_one_step_along_the_line_then_stops_at_the_table_edge() -> None:
    first = moved_away_from(demo_frame("S1"), "D", landmark_id="B")
    # B to D: (.30, .02), length sqrt(.0904) = .300666; one step of .15 along it
    length = math.sqrt(0.30**2 + 0.02**2)
    expected = (0.15 + STEP_M * 0.30 / length, 0.42 + STEP_M * 0.02 / length, 0.02)
    assert at(first.frame, "D") == pytest.approx(expected)  # (.299668, .429978, .02)
    assert first.distance_m == pytest.approx(STEP_M)
    assert first.blocked_by is None
    second = moved_away_from(first.frame, "D", landmark_id="B")
    # the table ends at x .45, so D's centre stops at .45 - .075 = .375: .075332 more in x,
    # .075332 * length / .30 = .075499 on the line, and y .429978 + .075332 * .02 / .30 = .435
    assert at(second.frame, "D") == pytest.approx((0.375, 0.435, 0.02))
    assert second.distance_m == pytest.approx(0.0755, abs=1e-4)
    assert second.blocked_by == "the edge of the table"
    with pytest.raises(EditRefusedError, match="at the edge of the table"):
        moved_away_from(second.frame, "D", landmark_id="B")


def test_a_box_in_the_way_cuts_a_move_away_short() -> None:
    frame = editable(
        [
            {"id": "A", "types": {"Box": 1}, "position": [-0.2, 0.4, 0.05]},
            {"id": "M", "types": {"Box": 1}, "position": [0.0, 0.4, 0.05]},
            {"id": "W", "types": {"Box": 1}, "position": [0.2, 0.4, 0.05]},
        ]
    )  # 10 cm cubes in a row along x: M's right face at .05, W's left face at .15
    move = moved_away_from(frame, "M", landmark_id="A")
    # away from A is +x; 15 cm would put M inside W; cut back half a centimetre at a time
    # to the first free spot, faces touching: M's centre at .15 - .05 = .10
    assert at(move.frame, "M") == pytest.approx((0.10, 0.4, 0.05))
    assert move.blocked_by == "W"
    assert boxes_overlap(move.frame) == []


@pytest.mark.parametrize("move", [moved_closer_to, moved_away_from])
def test_closer_and_away_refuse_with_the_table_unchanged(move: Callable[..., Move]) -> None:
    before = with_placed(demo_frame("S1"), "D", relation="above", landmark="B")
    snapshot = with_placed(demo_frame("S1"), "D", relation="above", landmark="B")
    with pytest.raises(EditRefusedError, match="itself"):
        move(before, "D", landmark_id="D")
    with pytest.raises(EditRefusedError, match="right over or under it"):
        move(before, "D", landmark_id="B")  # D rests on B: no line runs between them
    assert before == snapshot


# -- swap -----------------------------------------------------------------------------------------
def test_swapping_exchanges_places_each_resting_on_the_table() -> None:
    frame = swapped(demo_frame("S2"), object_ids=("B", "C"))
    # B takes C's (0, .38) at its own half height .02; C takes B's (-.30, .40) at .05
    assert at(frame, "B") == pytest.approx((0.0, 0.38, 0.02))
    assert at(frame, "C") == pytest.approx((-0.30, 0.40, 0.05))
    assert at(frame, "D") == pytest.approx((0.30, 0.42, 0.02))
    assert boxes_overlap(frame) == []


def test_a_swap_into_a_third_box_or_with_itself_is_refused() -> None:
    before = editable(
        [
            {
                "id": "B",
                "types": {"Book": 1},
                "position": [-0.15, 0.4, 0.02],
                "size": [0.15, 0.22, 0.04],
            },
            {
                "id": "C",
                "types": {"Cup": 1},
                "position": [0.0, 0.4, 0.05],
                "size": [0.08, 0.08, 0.1],
            },
            {
                "id": "P",
                "types": {"Plate": 1},
                "position": [0.4, 0.4, 0.01],
                "size": [0.24, 0.24, 0.02],
            },
        ]
    )
    # the plate at the cup's x 0 would span -.12..12, past the book's right face at -.075
    with pytest.raises(EditRefusedError, match="at C's place P would be inside B"):
        swapped(before, object_ids=("C", "P"))
    with pytest.raises(EditRefusedError, match="two different objects, got B twice") as same:
        swapped(before, object_ids=("B", "B"))
    assert isinstance(same.value, ValueError)
    assert "swap B and D" in str(same.value)
    assert before == editable(
        [
            {
                "id": "B",
                "types": {"Book": 1},
                "position": [-0.15, 0.4, 0.02],
                "size": [0.15, 0.22, 0.04],
            },
            {
                "id": "C",
                "types": {"Cup": 1},
                "position": [0.0, 0.4, 0.05],
                "size": [0.08, 0.08, 0.1],
            },
            {
                "id": "P",
                "types": {"Plate": 1},
                "position": [0.4, 0.4, 0.01],
                "size": [0.24, 0.24, 0.02],
            },
        ]
    )


# -- one dispatch for every place -------------------------------------------------------------
def test_placed_dispatches_relation_words_and_composed_places_alike() -> None:
    s1, s2 = demo_frame("S1"), demo_frame("S2")
    assert placed(s1, "D", relation="left_of", landmark_ids=["B"]) == with_placed(
        s1, "D", relation="left_of", landmark="B"
    )
    assert placed(s2, "C", relation="between", landmark_ids=["D", "B"]) == moved_between(
        s2, "C", landmark_ids=("D", "B")
    )
    assert placed(s1, "D", relation="closer_to", landmark_ids=("B",)) == (
        moved_closer_to(s1, "D", landmark_id="B").frame
    )
    assert placed(s1, "D", relation="away_from", landmark_ids=("B",)) == (
        moved_away_from(s1, "D", landmark_id="B").frame
    )
    frame, cup = added(s1, "Cup", relation="between", landmark_ids=("B", "D"))
    assert at(frame, cup) == pytest.approx((0.0, 0.41, 0.05))
    frame, cup = added(s1, "Cup", relation="right_of", landmark_ids=("D",))
    assert at(frame, cup)[0] > 0.15
    assert {r: landmarks_needed(r) for r in COMPOSED_PLACES} == {
        "between": 2,
        "closer_to": 1,
        "away_from": 1,
    }
    assert landmarks_needed("near") == 1


@pytest.mark.parametrize(
    ("relation", "landmark_ids", "message"),
    [
        ("between", ["B"], "'between' takes two landmarks, got 1 \\(B\\)"),
        ("closer_to", ["B", "D"], "'closer to' takes one landmark, got 2"),
        ("left_of", [], "takes one landmark, got 0 \\(none\\)"),
        ("on_top", ["B"], "do not know the place 'on_top'; expected one of right_of"),
        ("near", ["D"], "itself"),
        ("near", ["X"], "no object 'X'"),
    ],
)
def test_placed_refuses_the_wrong_number_of_landmarks_or_an_unknown_place(
    relation: str, landmark_ids: list[str], message: str
) -> None:
    before = demo_frame("S1")
    with pytest.raises(EditRefusedError, match=message):
        placed(before, "D", relation=relation, landmark_ids=landmark_ids)
    assert before == demo_frame("S1")


def test_a_new_object_cannot_come_closer_or_go_away() -> None:
    with pytest.raises(EditRefusedError, match=r"not on the table yet\. Put it near B"):
        added(demo_frame("S1"), "Cup", relation="closer_to", landmark_ids=["B"])


# -- properties -------------------------------------------------------------------------------
CELLS = [(x, y) for x in (-0.3, 0.0, 0.3) for y in (0.25, 0.55)]
"""Centres 30 cm apart on the table; boxes at most 25 cm across never overlap there, and stay
on the table (x +-.3 + .125 < .45, y .25 - .125 > .1 and .55 + .125 < .7)."""
extents = st.floats(min_value=0.02, max_value=0.25)


@st.composite
def tables(draw: st.DrawFn, least: int) -> Frame:
    """`least` to six boxes resting on the table at distinct cells, of any size that fits one."""
    cells = draw(st.lists(st.sampled_from(CELLS), min_size=least, max_size=6, unique=True))
    objects = []
    for i, (x, y) in enumerate(cells):
        size = (draw(extents), draw(extents), draw(st.floats(min_value=0.02, max_value=0.2)))
        objects.append(
            PerceivedObject(
                id=f"O{i}",
                types=(("Box", 1.0),),
                position_in_table_m=(x, y, size[2] / 2),
                size_m=size,
            )
        )
    return Frame(objects=tuple(objects), relations=None, source="test table", editable=True)


@st.composite
def tables_and_picks(draw: st.DrawFn, count: int) -> tuple[Frame, list[str]]:
    """A table of at least `count` boxes and `count` different ones of them."""
    frame = draw(tables(count))
    return frame, list(draw(st.permutations(frame.object_ids()))[:count])


@settings(max_examples=80, deadline=None)
@given(tables_and_picks(2))
def test_swapping_twice_gives_the_table_back(case: tuple[Frame, list[str]]) -> None:
    frame, (a, b) = case
    once = swapped(frame, object_ids=(a, b))
    assert boxes_overlap(once) == []
    assert swapped(once, object_ids=(b, a)).objects == frame.objects
    assert swapped(once, object_ids=(a, b)).objects == frame.objects


@settings(max_examples=80, deadline=None)
@given(tables_and_picks(3))
def test_between_is_the_same_whichever_landmark_comes_first(
    case: tuple[Frame, list[str]],
) -> None:
    frame, (mover, a, b) = case
    try:
        forward = moved_between(frame, mover, landmark_ids=(a, b))
    except EditRefusedError:
        with pytest.raises(EditRefusedError, match="no room"):
            moved_between(frame, mover, landmark_ids=(b, a))
        return
    assert moved_between(frame, mover, landmark_ids=(b, a)) == forward
    assert boxes_overlap(forward) == []
    size_z = next(o for o in frame.objects if o.id == mover).size_m[2]
    assert at(forward, mover)[2] == pytest.approx(size_z / 2)  # resting on the table
    # on the segment between the landmarks' centres
    assert plane_distance(forward, a, mover) + plane_distance(forward, mover, b) == pytest.approx(
        plane_distance(forward, a, b), abs=1e-5
    )


def outcome(move: Callable[[], Move]) -> Move | str:
    """The move made, or the message it was refused with."""
    try:
        return move()
    except EditRefusedError as refused:
        return str(refused)


@settings(max_examples=80, deadline=None)
@given(tables_and_picks(2))
def test_closer_reduces_the_gap_and_away_increases_it(case: tuple[Frame, list[str]]) -> None:
    """On these tables a gap is always left and no box stands over another, so a refusal can
    only be a box in the way (or, moving away, the table's edge)."""
    frame, (mover, landmark) = case
    distance, gap = plane_distance(frame, mover, landmark), box_gap(frame, mover, landmark)
    closer = outcome(lambda: moved_closer_to(frame, mover, landmark_id=landmark))
    if isinstance(closer, str):
        assert "in the way" in closer
    else:
        assert plane_distance(closer.frame, mover, landmark) < distance
        assert box_gap(closer.frame, mover, landmark) < gap
        assert boxes_overlap(closer.frame) == []
    away = outcome(lambda: moved_away_from(frame, mover, landmark_id=landmark))
    if isinstance(away, str):
        assert "in the way" in away or "edge of the table" in away
        return
    assert plane_distance(away.frame, mover, landmark) > distance
    assert box_gap(away.frame, mover, landmark) > gap
    assert boxes_overlap(away.frame) == []
    assert on_the_table(away.frame, mover)


def on_the_table(frame: Frame, object_id: str) -> bool:
    """Whether the object's footprint lies within the table's extent (to a nanometre)."""
    centre, size = at(frame, object_id), next(o for o in frame.objects if o.id == object_id).size_m
    return all(
        low - 1e-9 <= centre[axis] - size[axis] / 2 and centre[axis] + size[axis] / 2 <= high + 1e-9
        for axis, (low, high) in enumerate(TABLE_EXTENT_M)
    )
