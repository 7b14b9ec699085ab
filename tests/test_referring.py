"""Referring expressions resolved with degrees, on frames built by hand."""

from __future__ import annotations

import pytest

from scenechat.grounding import demo_frame, ground, parse_frame, placement, related_to, resolve


def test_a_type_word_finds_every_object_of_that_type_best_first() -> None:
    world = ground(demo_frame("S2"))  # B Book .7, C Cup .6, D Book 1
    assert resolve(world, "the book").candidates == (("D", 1.0), ("B", 0.7))
    assert resolve(world, "books").candidates == (("D", 1.0), ("B", 0.7))
    assert resolve(world, "C").candidates == (("C", 1.0),)


def test_a_synonym_names_its_type() -> None:
    assert resolve(ground(demo_frame("S2")), "a mug").candidates == (("C", 0.6),)


def test_a_landmark_combines_type_and_relation_degrees_with_min_and_max() -> None:
    """The book left of the cup: B is left of C at right_of(B, C) = .5, so min(.7, min(.6, .5))."""
    world = ground(demo_frame("S2"))
    assert resolve(world, "the book left of the cup").candidates == (("B", 0.5),)
    # D is right of the cup at .9 and of the other book at .3: min(1, max(min(.6, .9), min(.7, .3)))
    ((found, degree),) = resolve(world, "the book right of the cup").candidates
    assert found == "D"
    assert degree == pytest.approx(0.6)


def test_close_candidates_make_the_phrase_ambiguous() -> None:
    world = ground(
        parse_frame(
            {
                "objects": [
                    {"id": "C1", "types": {"Cup": 0.9}, "position": [0, 0, 0]},
                    {"id": "C2", "types": {"Cup": 0.85}, "position": [0.3, 0, 0]},
                ]
            },
            source="t",
        )
    )
    found = resolve(world, "the cup")
    assert found.ambiguous
    assert [c for c, _ in found.candidates] == ["C1", "C2"]


def test_an_unknown_word_gets_a_suggestion_from_the_type_names() -> None:
    found = resolve(ground(demo_frame("S2")), "the bok")
    assert found.candidates == ()
    assert found.unknown_word == "bok"
    assert found.suggestion == "Book"


@pytest.mark.parametrize(
    ("word", "suggestion"),
    [("cpu", "Cup"), ("cap", "Cup"), ("boook", "Book"), ("notebok", "Book"), ("zebra", None)],
)
def test_a_word_one_edit_or_a_close_spelling_away_from_a_type_is_suggested(
    word: str, suggestion: str | None
) -> None:
    found = resolve(ground(demo_frame("S2")), f"the {word}")
    assert found.candidates == ()
    assert found.suggestion == suggestion


def test_a_plural_means_every_object_of_the_type() -> None:
    world = ground(demo_frame("S2"))
    assert resolve(world, "the books").plural
    assert not resolve(world, "the book").plural
    assert not resolve(world, "a glass").plural  # a synonym ending in s is still one object


def test_related_to_takes_each_object_with_its_best_landmark() -> None:
    """Right of the books (B .7, D 1) in S2: C by B at min(.7, right(B, C) = .5); D by B at
    min(.7, right(B, D) = .3), D itself not counting as its own landmark."""
    world = ground(demo_frame("S2"))
    found = related_to(world, "right_of", [("D", 1.0), ("B", 0.7)])
    assert [(r.object_id, r.landmark) for r in found] == [("C", "B"), ("D", "B")]
    assert [r.degree for r in found] == pytest.approx([0.5, 0.3])
    # left of the books: B by D at min(1, left(D, B) = right(B, D) = .3), C by D at .9
    left = related_to(world, "left_of", [("D", 1.0), ("B", 0.7)])
    assert [(r.object_id, r.landmark, r.degree) for r in left] == [("C", "D", 0.9), ("B", "D", 0.3)]


def test_placement_says_where_an_object_is_including_relations_given_as_their_converse() -> None:
    """S2 gives right(C, D) = .9 and right(B, C) = .5: so C is left of D and right of B."""
    where = placement(ground(demo_frame("S2")), "C")
    assert [(r.relation, r.reference, r.degree) for r in where] == [
        ("left_of", "D", 0.9),
        ("right_of", "B", 0.5),
    ]
    assert all(r.target == "C" for r in where)


@pytest.mark.parametrize(("second", "asks"), [(0.9, False), (0.91, True), (0.95, True)])
def test_candidates_a_tenth_apart_are_not_close_but_nearer_ones_are(
    second: float, asks: bool
) -> None:
    """1.0 - 0.9 is 0.0999...98 in floating point: a tenth apart must still count as a tenth."""
    world = ground(
        parse_frame(
            {
                "objects": [
                    {"id": "C1", "types": {"Cup": 1.0}, "position": [0, 0, 0]},
                    {"id": "C2", "types": {"Cup": second}, "position": [0.3, 0, 0]},
                ]
            },
            source="t",
        )
    )
    assert resolve(world, "the cup").ambiguous is asks
