"""Changing the demo table in words, checked on positions worked out by hand."""

from __future__ import annotations

import pytest

from dialogue import IN_MEMORY, DialogueManager, SceneMemory
from grounding import demo_frame
from grounding.editing import STEP_M, with_moved, with_object, without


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
    from grounding import parse_frame  # noqa: PLC0415

    frame = parse_frame(
        {"objects": [{"id": "A", "types": {"Cup": 1}, "position": [0, 0, 0]}]}, source="camera.json"
    )
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=frame)
    turn = manager.handle("remove the cup")
    assert "I can only change the demo table" in turn.reply
    assert [o.id for o in manager.world.frame.objects] == ["A"]
