"""Describing a table: its strongest relations, each said once (no converse repeated)."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from scenechat.grounding import (
    CONVERSES,
    GroundedScene,
    RelationDegree,
    demo_frame,
    ground,
    parse_frame,
)


def said(statements: list[RelationDegree]) -> list[tuple[str, str, str, float]]:
    return [(s.relation, s.reference, s.target, round(s.degree, 6)) for s in statements]


def test_the_paper_scene_is_described_by_its_three_given_relations() -> None:
    world = ground(demo_frame("S2"))  # right(C, D) = .9, right(B, C) = .5, right(B, D) = .3
    assert said(world.statements(limit=8)) == [
        ("right_of", "C", "D", 0.9),
        ("right_of", "B", "C", 0.5),
        ("right_of", "B", "D", 0.3),
    ]
    assert said(world.statements(limit=1)) == [("right_of", "C", "D", 0.9)]


def test_two_books_side_by_side_are_right_of_and_near_each_other_once() -> None:
    frame = parse_frame(
        {
            "objects": [
                {"id": "A", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.0]},
                {"id": "B", "types": {"Book": 1.0}, "position": [0.3, 0.4, 0.0]},
            ]
        },
        source="t",
    )
    # B straight right of A: 1; 10 cm cubes 30 cm apart leave a 20 cm gap: near (0.30 - 0.20) / 0.25
    assert said(ground(frame).statements(limit=8)) == [
        ("right_of", "A", "B", 1.0),
        ("near", "A", "B", 0.4),
    ]


def brute_force(world: GroundedScene, limit: int) -> list[RelationDegree]:
    """Every relation listed, strongest first, each dropped when its converse was said."""
    order = {word: k for k, word in enumerate(world.relation_words)}
    ids = {object_id: i for i, object_id in enumerate(world.frame.object_ids())}
    listed = sorted(
        world.relations(),
        key=lambda r: (-r.degree, order[r.relation], ids[r.reference], ids[r.target]),
    )
    implied: set[tuple[str, str, str, float]] = set()
    kept = []
    for r in listed:
        if (r.relation, r.reference, r.target, r.degree) in implied:
            continue
        implied.add((CONVERSES[r.relation], r.target, r.reference, r.degree))
        kept.append(r)
    return kept[:limit]


positions = st.lists(
    st.tuples(*[st.floats(min_value=-0.6, max_value=0.6) for _ in range(3)]),
    min_size=1,
    max_size=12,
)
# a coarse grid makes many ties (degree 1 straight along an axis), as on a real table
grid = st.lists(
    st.tuples(*[st.sampled_from([-0.4, 0.0, 0.4]) for _ in range(3)]), min_size=1, max_size=40
)


@given(st.one_of(positions, grid), st.integers(min_value=1, max_value=10))
def test_the_statements_are_the_strongest_relations_with_no_converse_repeated(
    where: list[tuple[float, float, float]], limit: int
) -> None:
    frame = parse_frame(
        {
            "objects": [
                {"id": f"o{i}", "types": {"Cup": 1.0}, "position": list(p)}
                for i, p in enumerate(where)
            ]
        },
        source="t",
    )
    world = ground(frame)
    statements = world.statements(limit=limit)
    assert statements == brute_force(world, limit)  # ties too: to the first objects
    keys = {(s.relation, s.reference, s.target, s.degree) for s in statements}
    for s in statements:
        assert (CONVERSES[s.relation], s.target, s.reference, s.degree) not in keys
        k = world.relation_words.index(s.relation)
        ids = world.frame.object_ids()
        assert world.relation_degrees[k][ids.index(s.reference), ids.index(s.target)] == s.degree
    assert np.all(np.diff([s.degree for s in statements]) <= 0.0)
