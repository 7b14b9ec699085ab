"""Object phrases resolved with degrees: on the paper's S2 (relations given) and on small
frames grounded from their boxes. Every expected degree is worked by hand from the laws in
docs/semantics.md ("Object phrases"); the arithmetic is in the comments.

Notation: Left(y, x) is "x is left of y" (the relation matrix [reference, target]), and
P(y, x) = (1 + Side(y, x) - Side(x, y)) / 2 is "x is more on that side than y".
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenechat.grounding import GroundedScene, demo_frame, ground, parse_frame
from scenechat.grounding.object_phrase import parse_object_phrase
from scenechat.grounding.referring import (
    PLURAL_CUT,
    Mention,
    Resolution,
    relation_holds,
    resolve,
    resolve_phrase,
    resolve_region,
)

EXACT = 1e-9  # directions at 45 degrees are .5 less ~1e-13 (spatial.DEAD_ZONE_RAD)


def s2() -> GroundedScene:
    """B Book .7 at x -.30, C Cup .6 at x 0, D Book 1 at x .30 (y .40, .38, .42); given:
    right(B, C) = .5, right(C, D) = .9, right(B, D) = .3 and nothing else."""
    return ground(demo_frame("S2"))


def table(*objects: dict[str, Any], yaw_deg: float | None = None) -> GroundedScene:
    """A frame grounded from its boxes (no "relations" key)."""
    data: dict[str, Any] = {"objects": list(objects)}
    if yaw_deg is not None:
        data["observer"] = {"yaw_deg": yaw_deg}
    return ground(parse_frame(data, source="test"))


def book(object_id: str, x: float, y: float, degree: float = 1.0) -> dict[str, Any]:
    """A 15 x 22 x 4 cm book (half width .075 m along x)."""
    size = [0.15, 0.22, 0.04]
    return {"id": object_id, "types": {"Book": degree}, "position": [x, y, 0.02], "size": size}


def cup(object_id: str, x: float, y: float, degree: float = 1.0) -> dict[str, Any]:
    """An 8 x 8 x 10 cm cup (half width .04 m)."""
    size = [0.08, 0.08, 0.10]
    return {"id": object_id, "types": {"Cup": degree}, "position": [x, y, 0.05], "size": size}


def three_books(*, yaw_deg: float | None = None) -> GroundedScene:
    """The three-book table of docs/semantics.md: A Book 1 at (-.30, .40), B Book .9 at
    (0, .50), C Book .8 at (.10, .40). Its directions (1 - 2 theta / pi):

    right(A, B): B - A = (.30, .10), theta = atan(1/3) = .321751 rad, so .795167; behind(A, B)
    the rest, .204833. right(A, C) = 1 (straight along x). right(B, C) and in_front_of(B, C):
    C - B = (.10, -.10), 45 degrees, .5 each."""
    return table(book("A", -0.30, 0.40), book("B", 0.0, 0.50, 0.9), book("C", 0.10, 0.40, 0.8),
                 yaw_deg=yaw_deg)  # fmt: skip


def four_cups() -> GroundedScene:
    """Cups c1..c4 in a row at x = -.3, -.1, .1, .3 (y .4): each straight left or right of
    every other, to degree 1."""
    return table(*(cup(f"c{i + 1}", -0.3 + 0.2 * i, 0.4) for i in range(4)))


def ids(found: Resolution) -> list[str]:
    return [object_id for object_id, _ in found.candidates]


def degrees(found: Resolution) -> list[float]:
    return [degree for _, degree in found.candidates]


# -- ids, types, and the problem this solves ---------------------------------------------------
def test_the_left_book_is_understood_now() -> None:
    found = resolve(s2(), "left book")
    assert found.unknown_word is None
    assert ids(found)[0] == "B"


@pytest.mark.parametrize(
    ("phrase", "expected"),
    [
        ("the book D", [("D", 1.0)]),  # D, at Book(D) = 1
        ("book B", [("B", 0.7)]),  # B, at Book(B) = .7
        ("the book d", [("D", 1.0)]),  # ids match whatever their case
        ("b", [("B", 1.0)]),
        ("D", [("D", 1.0)]),
        ("the cup D", []),  # D is no cup: Cup(D) = 0
    ],
)
def test_an_id_names_its_object_at_the_degree_of_the_head(
    phrase: str, expected: list[tuple[str, float]]
) -> None:
    assert list(resolve(s2(), phrase).candidates) == expected


def test_a_short_word_that_is_no_id_is_an_unknown_word() -> None:
    found = resolve(s2(), "the book Z")
    assert (found.candidates, found.unknown_word) == ((), "Z")
    assert resolve(s2(), "C3").unknown_word == "C3"


# -- sides on S2 (relations given) ------------------------------------------------------------
def test_the_left_and_the_right_book_on_s2() -> None:
    """Left: P(D, B) = (1 + Left(D, B) - Left(B, D)) / 2 = (1 + right(B, D) .3 - 0) / 2 = .65,
    so B = min(Book .7, .65) = .65; D = min(1, (1 + 0 - .3) / 2) = .35. Right mirrors it."""
    world = s2()
    left = resolve(world, "the left book")
    assert ids(left) == ["B", "D"]
    assert degrees(left) == pytest.approx([0.65, 0.35])
    assert not left.ambiguous  # .3 apart
    right = resolve(world, "the book on the right")
    assert ids(right) == ["D", "B"]
    assert degrees(right) == pytest.approx([0.65, 0.35])


def test_the_leftmost_thing_on_s2_is_min_over_all_others() -> None:
    """B: min(P(C, B) = (1 + .5) / 2 = .75, P(D, B) = .65) = .65; C: min(P(B, C) = (1 - .5) / 2
    = .25, P(D, C) = (1 + .9) / 2 = .95) = .25; D: min(P(B, D) = .35, P(C, D) = .05) = .05."""
    found = resolve(s2(), "the leftmost thing")
    assert ids(found) == ["B", "C", "D"]
    assert degrees(found) == pytest.approx([0.65, 0.25, 0.05])
    assert resolve(s2(), "the one on the far left").candidates == found.candidates


def test_with_nothing_known_front_to_back_both_books_are_the_front_one() -> None:
    """S2 gives no in_front_of: P = (1 + 0 - 0) / 2 = .5 for both books, so the robot asks;
    the one cup is the front cup of one (vacuously 1): min(Cup .6, 1) = .6."""
    front = resolve(s2(), "the front book")
    assert front.candidates == (("B", 0.5), ("D", 0.5))
    assert front.ambiguous
    assert resolve(s2(), "the front cup").candidates == (("C", 0.6),)


def test_the_middle_one_on_s2_lies_between_the_other_two() -> None:
    """C: between B and D = min(right(B, C) .5, Left(D, C) = right(C, D) .9) = .5. B and D
    have nothing on one of their sides: 0. Two books have no middle one."""
    assert resolve(s2(), "the middle one").candidates == (("C", 0.5),)
    assert resolve(s2(), "the middle book").candidates == ()


# -- sides on geometric tables ---------------------------------------------------------------
def test_the_left_right_and_middle_book_of_three() -> None:
    """Left(B, A) = right(A, B) = .795167, Left(C, A) = 1, Left(C, B) = right(B, C) = .5.
    A: min(P(B, A) = (1 + .795167) / 2 = .897584, P(C, A) = 1) = .897584;
    B: min(P(A, B) = (1 - .795167) / 2 = .102416, P(C, B) = .75) = .102416; C: P(A, C) = 0.
    Right: C = min(Book .8, P(A, C) = 1, P(B, C) = .75) = .75; B = min(.897584, .25) = .25.
    Middle: B = min(right(A, B) .795167, Left(C, B) .5) = .5 (A and C have no such pair)."""
    world = three_books()
    left = resolve(world, "the left book")
    assert ids(left) == ["A", "B"]
    assert degrees(left) == pytest.approx([0.897584, 0.102416], abs=1e-6)
    right = resolve(world, "the rightmost book")
    assert ids(right) == ["C", "B"]
    assert degrees(right) == pytest.approx([0.75, 0.25], abs=EXACT)
    middle = resolve(world, "the middle book")
    assert ids(middle) == ["B"]
    assert degrees(middle) == pytest.approx([0.5], abs=EXACT)


def test_the_one_between_the_others_of_its_kind_is_the_middle_one() -> None:
    """No landmark of its own: "the book between the other two" is B between A and C, at
    min(Book .9, right(A, B) .795167, Left(C, B) .5) = .5, as "the middle book"."""
    for said in ("the book between the other two", "the book in between the others"):
        found = resolve(three_books(), said)
        assert ids(found) == ["B"]
        assert degrees(found) == pytest.approx([0.5], abs=EXACT)


def test_two_candidates_level_on_the_side_make_the_phrase_ambiguous() -> None:
    """K1 (-.3, .3) and K2 (-.3, .6): neither is left of the other, P = .5 both ways; K3 at
    (.3, .45) is right of both (K1 - K3 = (-.6, -.15), 14.04 degrees off: Left(K3, K1) =
    .844042, P(K3, K1) = .922021). So K1 = K2 = min(.5, .922021) = .5: the robot asks."""
    world = table(cup("K1", -0.3, 0.3), cup("K2", -0.3, 0.6), cup("K3", 0.3, 0.45))
    found = resolve(world, "the left cup")
    assert ids(found)[:2] == ["K1", "K2"]
    assert degrees(found)[:2] == pytest.approx([0.5, 0.5])
    assert found.ambiguous
    # in front: K1 is straight in front of K2 (P = 1) and .155958 in front of K3's depth:
    # K1 = min(1, (1 + .155958) / 2 = .577979); K3 = min((1 - .155958) / 2, ...) = .422021
    front = resolve(world, "the nearest cup")
    assert ids(front)[:2] == ["K1", "K3"]
    assert degrees(front)[:2] == pytest.approx([0.577979, 0.422021], abs=1e-6)
    assert not front.ambiguous


def test_from_across_the_table_left_and_right_swap() -> None:
    """An observer facing the robot (yaw 180): right_of and left_of trade places, so the left
    book is the robot's right book (C .75, B .25)."""
    found = resolve(three_books(yaw_deg=180), "the left book")
    assert ids(found) == ["C", "B"]
    assert degrees(found) == pytest.approx([0.75, 0.25], abs=EXACT)


# -- plurals ---------------------------------------------------------------------------------
def test_a_plural_side_keeps_those_on_that_side_of_most_of_the_others() -> None:
    """Four cups in a row, P is 1 or 0: c1 mean(1, 1, 1) = 1, c2 mean(0, 1, 1) = 2/3,
    c3 1/3, c4 0; the cut .5 keeps c1 and c2."""
    found = resolve(four_cups(), "the cups on the left")
    assert found.plural
    assert ids(found) == ["c1", "c2"]
    assert degrees(found) == pytest.approx([1.0, 2 / 3])
    assert PLURAL_CUT == 0.5


def test_the_plural_cut_on_three_books() -> None:
    """On the left: A mean(.897584, 1) = .948792; B mean(.102416, .75) = .426208 (cut); C
    mean(0, .25) = .125. On the right: C min(.8, mean(1, .75)) = .8; B mean(.897584, .25) =
    .573792 (kept)."""
    world = three_books()
    left = resolve(world, "the books on the left")
    assert ids(left) == ["A"]
    assert degrees(left) == pytest.approx([0.948792], abs=1e-6)
    right = resolve(world, "the books on the right")
    assert ids(right) == ["C", "B"]
    assert degrees(right) == pytest.approx([0.8, 0.573792], abs=1e-6)


def test_a_count_must_match() -> None:
    """ "both books" on S2: D 1 and B .7, two. "both cups" on four equal cups: four at 1 with
    no gap, so the count does not fit; "the two cups on the left" is c1 and c2 (1, 2/3)."""
    both = resolve(s2(), "both books")
    assert (ids(both), both.plural, both.count, both.count_mismatch) == (["D", "B"], True, 2, False)
    assert resolve(four_cups(), "both cups").count_mismatch
    two = resolve(four_cups(), "the two cups on the left")
    assert ids(two) == ["c1", "c2"]
    assert not two.count_mismatch


def test_a_count_takes_the_best_when_they_stand_clear() -> None:
    """Books at 1, .9 and .6: all three above the cut, but .9 - .6 >= .1: "the two books" is
    the first two."""
    world = table(book("X", -0.3, 0.4), book("Y", 0.0, 0.4, 0.9), book("Z", 0.3, 0.4, 0.6))
    assert ids(resolve(world, "the two books")) == ["X", "Y"]
    assert ids(resolve(world, "all the books")) == ["X", "Y", "Z"]


def test_a_plural_below_the_cut_means_none() -> None:
    """Cup .6 passes the cut .5; a cup at .4 does not."""
    assert resolve(s2(), "all the cups").candidates == (("C", 0.6),)
    world = table(cup("Q", 0.0, 0.4, 0.4), cup("R", 0.3, 0.4, 0.9))
    assert resolve(world, "the cups").candidates == (("R", 0.9),)


# -- between ---------------------------------------------------------------------------------
def test_the_cup_between_the_books_on_s2() -> None:
    """C: min(Book(B) .7, Book(D) 1, right(B, C) .5 & Left(D, C) = right(C, D) .9) = .5, and
    min(Cup .6, .5) = .5. The same with the books named."""
    assert resolve(s2(), "the cup between the books").candidates == (("C", 0.5),)
    assert resolve(s2(), "the thing between B and D").candidates == (("C", 0.5),)


def test_between_on_a_geometric_table() -> None:
    """Books L (-.3, .4) and R (.3, .4). Cup M at (0, .4): right(L, M) = Left(R, M) = 1.
    Cup N at (0, .7): 45 degrees from each, .5 and .5 (behind both, in front of neither)."""
    world = table(book("L", -0.3, 0.4), book("R", 0.3, 0.4), cup("M", 0.0, 0.4), cup("N", 0, 0.7))
    found = resolve(world, "the cup between the books")
    assert ids(found) == ["M", "N"]
    assert degrees(found) == pytest.approx([1.0, 0.5], abs=EXACT)
    assert resolve(world, "the cup between L and R").candidates == found.candidates
    # of the three books A, B, C: B between A and C = min(.795167, .5)
    (only,) = resolve(three_books(), "the book between A and C").candidates
    assert only[0] == "B"
    assert only[1] == pytest.approx(0.5, abs=EXACT)


# -- ordinals --------------------------------------------------------------------------------
def test_ordinals_on_s2_sort_the_boxes_along_the_axis() -> None:
    """Books B at x -.30 and D at .30, half widths .075: b(B, D) = clip(1/2 + .60 / .30) = 1.
    So D is second from the left (before(D) = 1), B first (min(Book .7, 1) = .7); of all
    three (C half width .04, gaps .30 > .115), D is last on the right."""
    world = s2()
    assert resolve(world, "the second book from the left").candidates == (("D", 1.0),)
    assert resolve(world, "the first book").candidates == (("B", 0.7),)
    assert resolve(world, "the last one on the right").candidates == (("D", 1.0),)
    assert resolve(world, "the second one from the right").candidates == (("C", 1.0),)


def test_an_ordinal_drops_where_boxes_overlap_on_the_axis() -> None:
    """Three books: A at -.30, B at 0, C at .10, half widths .075 (reach 2 (.075 + .075) = .30).
    b(B, C) = 1/2 + .10 / .30 = .833333; A is before both (1). before(B) = 1 + (1 - .833333) =
    1.166667, before(C) = 1.833333. Second: B 1 - .166667 = .833333, C 1 - .833333 = .166667.
    Last (t = 2): C min(.8, 1 - .166667) = .8, B .166667."""
    world = three_books()
    second = resolve(world, "the second book from the left")
    assert ids(second) == ["B", "C"]
    assert degrees(second) == pytest.approx([5 / 6, 1 / 6])
    last = resolve(world, "the last book")
    assert ids(last) == ["C", "B"]
    assert degrees(last) == pytest.approx([0.8, 1 / 6])
    assert resolve(world, "the first book").candidates == (("A", 1.0),)


def test_a_near_tie_on_the_axis_is_ambiguous() -> None:
    """Cups 5 mm apart along x (one behind the other): b = 1/2 + .005 / (2 (.04 + .04)) =
    .53125, so first from the left is .53125 against .46875: closer than .1, ask. At 5 cm
    apart b = .8125: .8125 against .1875, no question."""
    tied = resolve(table(cup("N1", 0.0, 0.3), cup("N2", 0.005, 0.6)), "the first cup")
    assert ids(tied) == ["N1", "N2"]
    assert degrees(tied) == pytest.approx([0.53125, 0.46875])
    assert tied.ambiguous
    clear = resolve(table(cup("N1", 0.0, 0.3), cup("N2", 0.05, 0.6)), "the first cup")
    assert degrees(clear) == pytest.approx([0.8125, 0.1875])
    assert not clear.ambiguous


def test_ordinals_on_four_cups() -> None:
    world = four_cups()  # gaps of .2 > reach .16: every b is 0 or 1
    assert resolve(world, "the third cup from the left").candidates == (("c3", 1.0),)
    assert resolve(world, "the 2nd cup from the right").candidates == (("c3", 1.0),)
    assert resolve(world, "the last cup").candidates == (("c4", 1.0),)
    assert resolve(world, "the second to last cup").candidates == (("c3", 1.0),)
    assert resolve(world, "the fifth cup").candidates == ()
    middle = resolve(world, "the middle cup")  # c2 and c3 both lie between two others
    assert middle.ambiguous
    assert ids(middle) == ["c2", "c3"]


# -- pronouns and what was mentioned ---------------------------------------------------------
def along(phrase: str, mentioned: Sequence[Mention]) -> Resolution:
    return resolve_phrase(s2(), parse_object_phrase(phrase), mentioned=mentioned)


def test_it_is_the_most_recent_mention() -> None:
    assert along("it", ["C", "D"]).candidates == (("C", 1.0),)
    assert along("that one", ["d"]).candidates == (("D", 1.0),)  # ids match whatever the case
    nothing = along("it", [])
    assert (nothing.candidates, nothing.pronoun) == ((), "it")
    assert along("it", ["X", "C"]).candidates == ()  # X has gone: "it" is not C instead


def test_the_other_book_is_the_one_not_mentioned_last() -> None:
    assert along("the other book", ["D"]).candidates == (("B", 0.7),)
    assert along("the other book", ["B"]).candidates == (("D", 1.0),)
    assert along("the other book", ["D", "C", "B"]).candidates == (("B", 0.7),)
    none = along("the other book", ["C"])  # no book was mentioned: other than what?
    assert (none.candidates, none.pronoun) == ((), "other")
    assert along("the other one", ["C", "B"]).candidates == (("B", 1.0),)


def test_them_is_the_last_plural_mention_or_the_last_two() -> None:
    assert ids(along("them", ["C", "D", "B"])) == ["C", "D"]
    assert ids(along("them", ["C", ("B", "D")])) == ["B", "D"]
    both = along("both of them", ["D", "B", "C"])
    assert (ids(both), both.plural, both.count_mismatch) == (["B", "D"], True, False)


def test_a_pronoun_can_be_a_landmark() -> None:
    """C left of D: Left(D, C) = right(C, D) = .9, min(Cup .6, min(1, .9)) = .6. B left of C
    or D (them): max(right(B, C) .5, right(B, D) .3) = .5, min(Book .7, .5) = .5."""
    assert along("the cup left of it", ["D"]).candidates == (("C", 0.6),)
    assert along("the book left of them", [("C", "D")]).candidates == (("B", 0.5),)


# -- regions and yes/no checks ---------------------------------------------------------------
def test_regions_of_s2() -> None:
    """Centres across -.30, 0, .30 (centre 0, half-width .30); along .40, .38, .42 (centre
    .40, half-width .02); scale .30, so a side's edge is .30 / 4 = .075 wide. Left: B (0 +
    .30) / .075 -> 1. Front: C (.40 - .38) / .075 = .2667. Middle: C 1 - max(0, .02) / .30 =
    .9333; B and D 1 - .30 / .30 = 0."""
    world = s2()
    assert resolve_region(world, "left") == (("B", 1.0),)
    assert resolve_region(world, "right") == (("D", 1.0),)
    ((front, degree),) = resolve_region(world, "front")
    assert front == "C"
    assert degree == pytest.approx(0.02 / 0.075)
    ((middle, degree),) = resolve_region(world, "middle")
    assert middle == "C"
    assert degree == pytest.approx(1 - 0.02 / 0.3)
    with pytest.raises(ValueError, match="no region"):
        resolve_region(world, "top")


def test_regions_of_three_books() -> None:
    """Across -.30, 0, .10: centre -.10, half-width .20; along .40, .50, .40: centre .45,
    half-width .05; scale .20, edge .05. Right: C (.10 + .10) / .05 and B .10 / .05, both
    past the edge: 1. Front: A and C (.45 - .40) / .05 = 1. Middle: B 1 - max(.10, .05) /
    .20 = .5."""
    world = three_books()
    right = resolve_region(world, "right")
    assert {i for i, _ in right} == {"C", "B"}
    assert [d for _, d in right] == pytest.approx([1.0, 1.0])
    assert [d for _, d in resolve_region(world, "front")] == pytest.approx([1.0, 1.0])
    assert [(i, round(d, 9)) for i, d in resolve_region(world, "middle")] == [("B", 0.5)]


def test_a_side_is_a_half_of_the_table_not_a_gradient_to_its_end() -> None:
    """Cups across -.3, -.1, .1, .3: centre 0, half-width .30, edge .075. The second cup
    from the left (-.1) is on the left side fully (.10 / .075 > 1), as the first is, though
    only the first is the leftmost."""
    left = dict(resolve_region(four_cups(), "left"))
    assert left == pytest.approx({"c1": 1.0, "c2": 1.0})


def test_relation_holds_for_yes_no_questions() -> None:
    world = s2()
    assert relation_holds(world, "C", "between", ["B", "D"]) == pytest.approx(0.5)
    assert relation_holds(world, "C", "between", ["B"]) == 0.0  # one landmark is no pair
    assert relation_holds(world, "C", "right_of", ["B"]) == pytest.approx(0.5)
    assert relation_holds(world, "C", "left of", ["D"]) == pytest.approx(0.9)
    assert relation_holds(world, "D", "right_of", ["B", "C"]) == pytest.approx(0.9)  # best one
    assert relation_holds(world, "c", "near", ["B"]) == 0.0  # S2 gives no near
    with pytest.raises(ValueError, match="no relation"):
        relation_holds(world, "C", "inside", ["B"])


# -- laws ------------------------------------------------------------------------------------
coordinates = st.integers(min_value=-10, max_value=10).map(lambda i: i * 0.05)
depths = st.integers(min_value=4, max_value=16).map(lambda i: i * 0.05)
kinds = st.sampled_from(["Book", "Cup"])
type_degrees = st.sampled_from([0.3, 0.6, 0.8, 1.0])


@st.composite
def tables(draw: st.DrawFn) -> list[dict[str, Any]]:
    """2 to 5 objects, books and cups, on a 5 cm grid (no two at one place)."""
    places = draw(st.lists(st.tuples(coordinates, depths), min_size=2, max_size=5, unique=True))
    return [
        {
            "id": f"o{i}",
            "types": {draw(kinds): draw(type_degrees)},
            "position": [x, y, 0.05],
            "size": [0.1, 0.1, 0.1],
        }
        for i, (x, y) in enumerate(places)
    ]


PHRASES = (
    "the left book",
    "the right cup",
    "the front one",
    "the books on the left",
    "the middle one",
    "the second book from the left",
    "the last cup",
    "the cup between the books",
    "the book next to the cup",
    "both books",
)


def mirrored(objects: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{**o, "position": [-o["position"][0], *o["position"][1:]]} for o in objects]


def close(found: Resolution) -> dict[str, float]:
    return {i: round(d, 9) for i, d in found.candidates if d > EXACT}


@settings(max_examples=60, deadline=None)
@given(tables(), st.sampled_from(PHRASES))
def test_every_degree_lies_in_the_unit_interval_best_first(
    objects: list[dict[str, Any]], phrase: str
) -> None:
    world = table(*objects)
    found = degrees(resolve(world, phrase))
    assert all(0.0 < d <= 1.0 for d in found)
    assert found == sorted(found, reverse=True)
    for region in ("left", "right", "front", "back", "middle"):
        assert all(0.0 < d <= 1.0 for _, d in resolve_region(world, region))


SWAPPED = (
    ("the left book", "the right book"),
    ("the leftmost cup", "the rightmost cup"),
    ("the books on the left", "the books on the right"),
    ("the second book from the left", "the second book from the right"),
    ("the last cup on the left", "the last cup on the right"),
)


@settings(max_examples=60, deadline=None)
@given(tables(), st.sampled_from(SWAPPED))
def test_mirroring_the_table_swaps_left_and_right(
    objects: list[dict[str, Any]], phrases: tuple[str, str]
) -> None:
    left, right = phrases
    world, mirror = table(*objects), table(*mirrored(objects))
    assert close(resolve(mirror, left)) == close(resolve(world, right))
    assert close(resolve(mirror, right)) == close(resolve(world, left))
    as_left = {i: round(d, 9) for i, d in resolve_region(mirror, "left")}
    assert as_left == {i: round(d, 9) for i, d in resolve_region(world, "right")}


@settings(max_examples=60, deadline=None)
@given(tables(), st.sampled_from(["the left book", "the second book from the left",
                                  "the middle book", "the books on the left"]))  # fmt: skip
def test_a_far_object_of_another_type_changes_no_book_answer(
    objects: list[dict[str, Any]], phrase: str
) -> None:
    plate = {"id": "far", "types": {"Plate": 1.0}, "position": [4.0, 6.0, 0.0]}
    before = resolve(table(*objects), phrase)
    after = resolve(table(*objects, plate), phrase)
    assert after.candidates == before.candidates
    assert after.ambiguous == before.ambiguous
