"""Changing the demo table in words, checked on positions worked out by hand."""

from __future__ import annotations

import pytest

from scenechat.dialogue import DialogueManager
from scenechat.grounding import demo_frame
from scenechat.grounding.editing import STEP_M, with_moved, with_object, with_placed, without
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
