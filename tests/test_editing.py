"""Changing the demo table in words, checked on positions worked out by hand."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenechat.dialogue import DialogueManager
from scenechat.grounding import Frame, demo_frame
from scenechat.grounding.editing import (
    MOVES,
    STEP_M,
    moved,
    with_moved,
    with_object,
    with_placed,
    without,
)
from scenechat.grounding.errors import EditRefusedError
from scenechat.memory import IN_MEMORY, SceneMemory


def test_a_new_object_goes_a_step_beyond_its_landmark_and_gets_a_fresh_id() -> None:
    frame, new = with_object(demo_frame("S1"), "Cup", relation="right_of", landmark="D")
    cup = next(o for o in frame.objects if o.id == new)
    assert new == "C"
    # D at x = .15, 15 cm wide books' half .11 (the longer side), cup half .04, plus the step
    assert cup.position_in_table_m == pytest.approx((0.15 + STEP_M + 0.11 + 0.04, 0.42, 0.05))
    assert frame.relations is None  # an edited table is grounded from its geometry
    _, second = with_object(frame, "Cup", relation=None, landmark=None)
    assert second == "C2"


def test_moving_and_removing() -> None:
    frame = with_moved(demo_frame("S1"), "B", "left", distance_m=0.3)
    assert next(o for o in frame.objects if o.id == "B").position_in_table_m == pytest.approx(
        (-0.45, 0.40, 0.02)
    )
    assert [o.id for o in without(frame, "B").objects] == ["D"]


def test_only_the_demo_table_can_be_edited() -> None:
    from scenechat.grounding import parse_frame  # noqa: PLC0415

    frame = parse_frame(
        {"objects": [{"id": "A", "types": {"Cup": 1}, "position": [0, 0, 0]}]}, source="camera.json"
    )
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=frame)
    turn = manager.handle("remove the cup")
    assert "I can only change the demo table" in turn.reply
    assert [o.id for o in manager.world.frame.objects] == ["A"]


def test_an_object_on_the_table_moves_beside_or_onto_another() -> None:
    frame = with_placed(demo_frame("S1"), "D", relation="left_of", landmark="B")
    d = next(o for o in frame.objects if o.id == "D")
    # B at x = -.15: D's centre a step plus both books' half long sides (.11 each) to its left,
    # resting on the table (half its 4 cm height)
    assert d.position_in_table_m == pytest.approx((-0.15 - STEP_M - 0.11 - 0.11, 0.40, 0.02))
    stacked = with_placed(demo_frame("S1"), "D", relation="above", landmark="B")
    on_b = next(o for o in stacked.objects if o.id == "D")
    assert on_b.position_in_table_m == pytest.approx((-0.15, 0.40, 0.02 + 0.02 + 0.02))


@pytest.mark.parametrize(
    ("utterance", "reply"),
    [
        ("move D to the left of B", "I moved D left of B."),
        ("put the book on top of D", "I moved B above D."),
        ("move B next to D", "I moved B near D."),
        ("move D onto D", "I cannot put D onto itself."),
        ("put a cup on D", "I put a cup (C) above D."),  # "a": a new object, not a move
    ],
)
def test_moving_to_a_place_is_said_as_it_is_done(utterance: str, reply: str) -> None:
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))
    assert manager.handle(utterance).reply.startswith(reply)


def boxes_overlap(frame: Frame) -> list[tuple[str, str]]:
    """Pairs of objects whose boxes are inside each other, worked out here from centres and
    sizes: on every axis the centres closer than half the two sizes (1 micrometre of slack, so
    that boxes touching face to face do not count)."""
    placed = [o for o in frame.objects if o.position_in_table_m is not None]
    return [
        (a.id, b.id)
        for i, a in enumerate(placed)
        for b in placed[i + 1 :]
        if all(
            abs(p - q) < (s + t) / 2 - 1e-6
            for p, q, s, t in zip(
                a.position_in_table_m or (),
                b.position_in_table_m or (),
                a.size_m,
                b.size_m,
                strict=True,
            )
        )
    ]


def test_a_cup_put_right_of_the_book_goes_into_free_space_beyond_d() -> None:
    """The issue's case: on scene 1, a step right of book B is where D lies. The cup goes on
    along +x to the first free spot of the 1 cm grid: D's right
    face at .15 + .075 = .225, plus the cup's half .04, is .265, so x = .27."""
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))
    reply = manager.handle("put a cup to the right of book B").reply
    assert reply.startswith("I put a cup (C) right of B.")
    cup = next(o for o in manager.world.frame.objects if o.id == "C")
    assert cup.position_in_table_m == pytest.approx((0.27, 0.40, 0.05))
    assert boxes_overlap(manager.world.frame) == []
    where = manager.handle("where is the cup?").reply
    assert "above D" not in where
    assert "right of B" in where


def test_a_move_into_another_box_stops_short_and_says_so() -> None:
    """B (x -.15, 15 cm wide) moved 30 cm right would land inside D (from x .075): it stops
    where their faces touch, B's centre at .075 - .075 = 0, i.e. after 15 cm."""
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))
    reply = manager.handle("move B right by 30 cm").reply
    assert reply.startswith("I moved B right by 15 cm (not 30: D is in the way).")
    b = next(o for o in manager.world.frame.objects if o.id == "B")
    assert b.position_in_table_m == pytest.approx((0.0, 0.40, 0.02))
    assert boxes_overlap(manager.world.frame) == []


def test_a_move_that_cannot_be_made_is_refused_and_changes_nothing() -> None:
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))
    before = manager.world.frame
    reply = manager.handle("move B down").reply
    assert reply == "I cannot move B down: the table is in the way."
    assert manager.world.frame is before


def test_a_cup_on_a_stack_goes_on_top_of_it() -> None:
    frame, book = with_object(demo_frame("S1"), "Book", relation="above", landmark="B")
    frame, cup = with_object(frame, "Cup", relation="above", landmark="B")
    on_top = next(o for o in frame.objects if o.id == cup)
    # B's top at .04, the second book's at .08, the cup's centre half its 10 cm above that
    assert on_top.position_in_table_m == pytest.approx((-0.15, 0.40, 0.08 + 0.05))
    assert boxes_overlap(frame) == []
    assert book == "B2"


TYPES = ("Book", "Cup", "Plate", "Pen")
RELATIONS = ("right_of", "left_of", "in_front_of", "behind", "near", "above")
DISTANCES = ("5", "15", "40", "80")


@st.composite
def edits(draw: st.DrawFn) -> list[tuple[str, ...]]:
    steps = draw(st.integers(min_value=1, max_value=8))
    sequence: list[tuple[str, ...]] = [
        draw(
            st.one_of(
                st.tuples(st.just("put"), st.sampled_from(TYPES), st.sampled_from(RELATIONS)),
                st.tuples(
                    st.just("move"), st.sampled_from(sorted(MOVES)), st.sampled_from(DISTANCES)
                ),
                st.tuples(st.just("place"), st.sampled_from(RELATIONS)),
                st.tuples(st.just("remove")),
            )
        )
        for _ in range(steps)
    ]
    return [*sequence, (draw(st.sampled_from(("S1", "S2", "S3"))), str(draw(st.integers(0, 1000))))]


@settings(max_examples=150, deadline=None)
@given(edits())
def test_no_edit_sequence_leaves_two_boxes_overlapping(sequence: list[tuple[str, ...]]) -> None:
    """Any sequence of puts, moves, placements and removals on any demo scene: after each step
    no two boxes are inside each other and every box rests on or above the table."""
    *steps, (scene, seed) = sequence
    frame = demo_frame(scene)
    pick = int(seed)
    for n, step in enumerate(steps):
        ids = [o.id for o in frame.objects]
        if not ids:
            break
        one, other = ids[(pick + n) % len(ids)], ids[(pick + 2 * n + 1) % len(ids)]
        try:
            if step[0] == "put":
                frame, _ = with_object(frame, step[1], relation=step[2], landmark=one)
            elif step[0] == "move":
                frame = moved(frame, one, step[1], distance_m=int(step[2]) / 100).frame
            elif step[0] == "place" and one != other:
                frame = with_placed(frame, one, relation=step[1], landmark=other)
            elif step[0] == "remove":
                frame = without(frame, one)
        except EditRefusedError:
            pass  # refused: the table stays as it was
        assert boxes_overlap(frame) == [], step
        for o in frame.objects:
            assert o.position_in_table_m is not None
            assert o.position_in_table_m[2] - o.size_m[2] / 2 >= -1e-6, (o.id, step)


def test_undo_after_an_edit_puts_the_table_back_and_keeps_what_was_learned() -> None:
    """ "remove B", "oops, undo that" used to forget the scene taught before the edit."""
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S1"))
    robot.handle("this is a reading corner")
    table = robot.world.frame
    robot.handle("remove B")
    robot.handle("move D left by 10 cm")
    assert [o.id for o in robot.world.frame.objects] == ["D"]
    assert robot.handle("undo").intent == "undo"  # the move back first ...
    assert [o.id for o in robot.world.frame.objects] == ["D"]
    robot.handle("undo")  # ... then the removal
    assert robot.world.frame == table
    assert robot.memory.names() == ("reading corner",)
    robot.handle("undo")  # no edit left: the change to memory
    assert robot.memory.names() == ()


def test_undo_takes_back_a_change_to_memory_made_after_an_edit_first() -> None:
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S1"))
    robot.handle("put a cup right of D")
    robot.handle("this is a tea shelf")
    edited = robot.world.frame
    assert [o.id for o in edited.objects] == ["B", "D", "C"]
    assert robot.memory.names() == ("tea shelf",)
    robot.handle("undo")
    assert robot.memory.names() == ()
    assert robot.world.frame == edited  # the edit stays until undone on its own
    robot.handle("undo")
    assert [o.id for o in robot.world.frame.objects] == ["B", "D"]
