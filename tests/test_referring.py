"""Referring expressions resolved with degrees, on frames built by hand."""

from __future__ import annotations

import pytest

from grounding import demo_frame, ground, parse_frame, resolve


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
