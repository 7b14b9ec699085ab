"""Object phrases as said, read into their structure (no table: `parse_object_phrase` is pure)."""

from __future__ import annotations

from dataclasses import fields
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scenechat.grounding.object_phrase import ObjectPhrase, parse_object_phrase


def said_fields(phrase: ObjectPhrase) -> dict[str, Any]:
    """The fields a phrase sets (all but `said` and the defaults), landmarks by their own."""
    default = ObjectPhrase(said=phrase.said)
    found: dict[str, Any] = {}
    for field in fields(phrase):
        value = getattr(phrase, field.name)
        if field.name == "said" or value == getattr(default, field.name):
            continue
        if isinstance(value, ObjectPhrase):
            value = said_fields(value)
        elif field.name == "landmarks":
            value = tuple(said_fields(v) for v in value)
        found[field.name] = value
    return found


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the book D", {"head": "book", "object_id": "D"}),
        ("book B", {"head": "book", "object_id": "B"}),
        ("D", {"object_id": "D"}),
        ("the D", {"object_id": "D"}),
        ("b", {"object_id": "b"}),
        ("c2", {"object_id": "c2"}),
        ("the cup C2", {"head": "cup", "object_id": "C2"}),
        ("cup 2", {"head": "cup", "object_id": "2"}),
        ("mug_3", {"object_id": "mug_3"}),
        ("the book a", {"head": "book", "object_id": "a"}),
        ("the cup", {"head": "cup"}),
        ("a mug", {"head": "mug"}),
        ("the bok", {"head": "bok"}),  # a typo stays as said: resolution suggests "book"
        ("the red cup", {"head": "red cup"}),
        ("my book", {"head": "my book"}),  # "my" is a word, never an id
    ],
)
def test_ids_and_heads(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the left book", {"head": "book", "side": "left"}),
        ("left book", {"head": "book", "side": "left"}),
        ("the book on the left", {"head": "book", "side": "left"}),
        ("the book to the left", {"head": "book", "side": "left"}),
        ("the book on the right", {"head": "book", "side": "right"}),
        ("the right-hand book", {"head": "book", "side": "right"}),
        ("the book on the left-hand side", {"head": "book", "side": "left"}),
        ("the front cup", {"head": "cup", "side": "front"}),
        ("the cup at the front", {"head": "cup", "side": "front"}),
        ("the cup in front", {"head": "cup", "side": "front"}),
        ("the near cup", {"head": "cup", "side": "front"}),
        ("the cup at the back", {"head": "cup", "side": "back"}),
        ("the rear cup", {"head": "cup", "side": "back"}),
        ("the cup behind", {"head": "cup", "side": "back"}),
        ("the far cup", {"head": "cup", "side": "back"}),
        ("the middle one", {"side": "middle"}),
        ("the one in the middle", {"side": "middle"}),
        ("the centre cup", {"head": "cup", "side": "middle"}),
        ("the central book", {"head": "book", "side": "middle"}),
    ],
)
def test_sides(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the leftmost thing", {"side": "left", "extreme": True}),
        ("the left-most book", {"head": "book", "side": "left", "extreme": True}),
        ("the rightmost one", {"side": "right", "extreme": True}),
        ("the book furthest left", {"head": "book", "side": "left", "extreme": True}),
        ("the one furthest to the left", {"side": "left", "extreme": True}),
        ("the book on the far left", {"head": "book", "side": "left", "extreme": True}),
        ("the far right cup", {"head": "cup", "side": "right", "extreme": True}),
        ("the cup on the very right", {"head": "cup", "side": "right", "extreme": True}),
        ("the nearest cup", {"head": "cup", "side": "front", "extreme": True}),
        ("the cup closest to me", {"head": "cup", "side": "front", "extreme": True}),
        ("the farthest book", {"head": "book", "side": "back", "extreme": True}),
        ("the frontmost cup", {"head": "cup", "side": "front", "extreme": True}),
    ],
)
def test_superlatives(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("the second book from the left", {"head": "book", "ordinal": 2, "ordinal_from": "left"}),
        ("the 2nd cup from the right", {"head": "cup", "ordinal": 2, "ordinal_from": "right"}),
        ("the first book", {"head": "book", "ordinal": 1, "ordinal_from": "left"}),
        ("the third one", {"ordinal": 3, "ordinal_from": "left"}),
        ("the 3rd book", {"head": "book", "ordinal": 3, "ordinal_from": "left"}),
        ("the second one on the right", {"ordinal": 2, "ordinal_from": "right"}),
        ("the second cup from the front", {"head": "cup", "ordinal": 2, "ordinal_from": "front"}),
        ("the last book", {"head": "book", "ordinal": -1, "ordinal_from": "left"}),
        # the side names the end the last one is at: counted from the left, it is last
        ("the last one on the right", {"ordinal": -1, "ordinal_from": "left"}),
        ("the last one on the left", {"ordinal": -1, "ordinal_from": "right"}),
        ("the last one from the right", {"ordinal": -1, "ordinal_from": "right"}),
        ("the second to last book", {"head": "book", "ordinal": -2, "ordinal_from": "left"}),
        ("the next-to-last cup", {"head": "cup", "ordinal": -2, "ordinal_from": "left"}),
        ("the penultimate one", {"ordinal": -2, "ordinal_from": "left"}),
    ],
)
def test_ordinals(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "the book next to the cup",
            {"head": "book", "relation": "near", "landmark": {"head": "cup"}},
        ),
        (
            "the book left of the cup",
            {"head": "book", "relation": "left_of", "landmark": {"head": "cup"}},
        ),
        (
            "the cup to the right of D",
            {"head": "cup", "relation": "right_of", "landmark": {"object_id": "D"}},
        ),
        (
            "the cup on the left of the book",
            {"head": "cup", "relation": "left_of", "landmark": {"head": "book"}},
        ),
        (
            "the cup on top of the book",
            {"head": "cup", "relation": "above", "landmark": {"head": "book"}},
        ),
        (
            "the cup in front of the left book",
            {
                "head": "cup",
                "relation": "in_front_of",
                "landmark": {"head": "book", "side": "left"},
            },
        ),
        (
            "the cup at the back of B",
            {"head": "cup", "relation": "behind", "landmark": {"object_id": "B"}},
        ),
        (
            "the book on the left next to the cup",
            {"head": "book", "side": "left", "relation": "near", "landmark": {"head": "cup"}},
        ),
        (
            "the cup nearest the book",
            {"head": "cup", "relation": "near", "extreme": True, "landmark": {"head": "book"}},
        ),
        (
            "the one by the left book",
            {"relation": "near", "landmark": {"head": "book", "side": "left"}},
        ),
        (
            "the cup next to it",
            {"head": "cup", "relation": "near", "landmark": {"pronoun": "it"}},
        ),
        (
            "that one near the cup",  # followed by a place, "that one" is "the one"
            {"relation": "near", "landmark": {"head": "cup"}},
        ),
        (
            "the book under the cup near D",
            {
                "head": "book",
                "relation": "below",
                "landmark": {"head": "cup", "relation": "near", "landmark": {"object_id": "D"}},
            },
        ),
    ],
)
def test_relations_to_a_landmark(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "the cup between the books",
            {
                "head": "cup",
                "relation": "between",
                "landmarks": ({"head": "books", "plural": True},),
            },
        ),
        (
            "the cup between B and D",
            {
                "head": "cup",
                "relation": "between",
                "landmarks": ({"object_id": "B"}, {"object_id": "D"}),
            },
        ),
        (
            "the one in between the book and the cup",
            {"relation": "between", "landmarks": ({"head": "book"}, {"head": "cup"})},
        ),
        (
            "the thing between them",
            {"relation": "between", "landmarks": ({"pronoun": "them", "plural": True},)},
        ),
    ],
)
def test_between_has_its_landmarks(text: str, expected: dict[str, Any]) -> None:
    found = parse_object_phrase(text)
    assert said_fields(found) == expected
    assert found.landmark is None


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("both books", {"head": "books", "count": 2, "plural": True}),
        ("the two cups", {"head": "cups", "count": 2, "plural": True}),
        ("the 3 books", {"head": "books", "count": 3, "plural": True}),
        ("all the cups", {"head": "cups", "every": True, "plural": True}),
        ("all of the cups", {"head": "cups", "every": True, "plural": True}),
        ("every cup", {"head": "cup", "every": True, "plural": True}),
        ("the books", {"head": "books", "plural": True}),
        ("books", {"head": "books", "plural": True}),
        ("the glasses", {"head": "glasses", "plural": True}),
        ("a glass", {"head": "glass"}),
        ("the ones on the left", {"side": "left", "plural": True}),
        ("those books", {"head": "books", "plural": True}),
        ("one of the cups", {"head": "cups"}),  # one of them: singular
        ("the first of the books", {"head": "books", "ordinal": 1, "ordinal_from": "left"}),
    ],
)
def test_plurals_and_counts(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("it", {"pronoun": "it"}),
        ("that", {"pronoun": "it"}),
        ("this", {"pronoun": "it"}),
        ("that one", {"pronoun": "it"}),
        ("this one", {"pronoun": "it"}),
        ("them", {"pronoun": "them", "plural": True}),
        ("they", {"pronoun": "them", "plural": True}),
        ("those", {"pronoun": "them", "plural": True}),
        ("these ones", {"pronoun": "them", "plural": True}),
        ("both", {"pronoun": "them", "count": 2, "plural": True}),
        ("both of them", {"pronoun": "them", "count": 2, "plural": True}),
        ("all of them", {"pronoun": "them", "every": True, "plural": True}),
        ("one of them", {"pronoun": "them"}),
        ("the other book", {"pronoun": "other", "head": "book"}),
        ("the other one", {"pronoun": "other"}),
        ("the others", {"pronoun": "other", "plural": True}),
        ("the other cups", {"pronoun": "other", "head": "cups", "plural": True}),
        ("that book", {"head": "book"}),  # a demonstrative before a noun is an article
    ],
)
def test_pronouns(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("um, the left book please", {"head": "book", "side": "left"}),
        ("uh the like second one from the right", {"ordinal": 2, "ordinal_from": "right"}),
        ("the book that is on the left", {"head": "book", "side": "left"}),
        (
            "the cup which is next to D?",
            {"head": "cup", "relation": "near", "landmark": {"object_id": "D"}},
        ),
        ("the cup over there", {"head": "cup"}),
        ("THE LEFT BOOK", {"head": "BOOK", "side": "left"}),
        ("The Book D.", {"head": "Book", "object_id": "D"}),
    ],
)
def test_fillers_punctuation_and_case(text: str, expected: dict[str, Any]) -> None:
    assert said_fields(parse_object_phrase(text)) == expected


@pytest.mark.parametrize("text", ["", "the", "the one", "  um  "])
def test_nothing_said_is_empty(text: str) -> None:
    found = parse_object_phrase(text)
    assert found.is_empty
    assert found.said == text.strip()


def test_a_landmark_keeps_its_own_words_and_the_phrase_all_of_them() -> None:
    found = parse_object_phrase("  the book left of the cup  ")
    assert found.said == "the book left of the cup"
    assert found.landmark is not None
    assert found.landmark.said == "the cup"


@given(st.text(max_size=60))
def test_any_text_parses_to_a_phrase(text: str) -> None:
    found = parse_object_phrase(text)
    assert found.said == text.strip()
    assert found.ordinal is None or found.ordinal != 0
    assert found.count is None or found.count >= 0
    assert found.ordinal_from is None or found.ordinal is not None
