"""What the robot says about the table: the wording of describe and locate."""

from __future__ import annotations

from scenechat.dialogue import table_talk
from scenechat.grounding import demo_frame, ground, parse_frame


def test_an_object_is_located_by_every_relation_it_is_in_strongest_first() -> None:
    world = ground(demo_frame("S2"))  # right(C, D) = .9, right(B, C) = .5; Cup(C) = .6
    assert (
        table_talk.location(world, "C", degree=0.6, phrase="the cup")
        == "C (a cup, 0.60) is left of D (0.90) and right of B (0.50)."
    )


def test_a_landmark_that_lowers_the_fit_is_said() -> None:
    world = ground(demo_frame("S2"))  # the book left of the cup: min(.7, .6, .5) = .5
    assert table_talk.location(world, "B", degree=0.5, phrase="the book left of the cup?") == (
        "B (a book, 0.70; 'the book left of the cup' to 0.50) is left of C (0.50) and left of D"
        " (0.30)."
    )


def test_a_plural_landmark_names_each_object_with_its_own() -> None:
    world = ground(demo_frame("S2"))  # right of the books: C by B .5, D by B min(.7, .3)
    assert table_talk.related(world, "right_of", [("D", 1.0), ("B", 0.7)], said="the books") == (
        "Right of the books (D and B): C at 0.50 (a cup, 0.60; right of B) and D at 0.30"
        " (a book, 1.00; right of B)."
    )
    assert table_talk.related(world, "left of", [("B", 0.7)], said="B") == "Nothing is left of B."


def test_a_crowded_table_is_described_in_a_sentence_not_a_page() -> None:
    frame = parse_frame(
        {
            "objects": [
                {"id": f"o{i}", "types": {"Cup": 1.0}, "position": [0.2 * i, 0.0, 0.0]}
                for i in range(30)
            ]
        },
        source="t",
    )
    said = table_talk.description(ground(frame))
    assert said.startswith("I see 30 objects: o0 (a cup, 1.00), o1 (a cup, 1.00), ")
    assert "o10 (a cup, 1.00) and 19 more." in said
    assert "o11 (" not in said
    assert said.count(" is ") == table_talk.DESCRIBE_RELATIONS
    # 20 cm apart along x: each is straight right of every one before it, to degree 1
    assert "o1 is right of o0 (1.00)." in said
    assert " is left of " not in said  # the converse of what was said is not said again
