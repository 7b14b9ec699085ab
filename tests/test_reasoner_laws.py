"""Laws of the fuzzy scene model, for any classes and scenes (hypothesis)."""

from __future__ import annotations

import itertools
from unittest.mock import patch

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenechat.reasoner import (
    ClassTable,
    Hierarchy,
    SceneClass,
    SceneIndividual,
    Shoulder,
    extended,
    hierarchy_of,
    lacking_counts,
    learn_class,
    recognition_degrees,
    sigma_count,
    sigma_counts,
    subsumption_degree,
)
from tests import strategies as sst

EPSILON = 1e-9


def degree_of(scene: SceneIndividual, scene_class: SceneClass) -> float:
    return float(recognition_degrees(ClassTable.from_classes({"C": scene_class}), scene)[0])


@given(sst.individuals(), sst.scene_classes())
def test_recognition_degrees_stay_in_the_unit_interval(
    scene: SceneIndividual, scene_class: SceneClass
) -> None:
    assert 0.0 <= degree_of(scene, scene_class) <= 1.0


@given(sst.individuals(min_size=1), sst.fuzziness)
def test_a_scene_is_recognised_by_its_own_class_at_exactly_one(
    scene: SceneIndividual, phi: float
) -> None:
    assert degree_of(scene, learn_class(scene, fuzziness=phi)) == 1.0


@given(sst.individuals(), sst.scene_classes(), st.sampled_from(sst.FEATURES), sst.positive_counts)
def test_more_of_a_feature_never_lowers_a_degree(
    scene: SceneIndividual, scene_class: SceneClass, feature: str, extra: float
) -> None:
    richer = SceneIndividual.of({**scene, feature: scene.value(feature) + extra})
    assert degree_of(richer, scene_class) >= degree_of(scene, scene_class)


@given(sst.individuals(), sst.scene_classes())
def test_features_the_class_does_not_mention_are_ignored(
    scene: SceneIndividual, scene_class: SceneClass
) -> None:
    only_mentioned = SceneIndividual.of({f: c for f, c in scene.items() if f in scene_class})
    assert degree_of(scene, scene_class) == degree_of(only_mentioned, scene_class)


def test_a_missing_feature_gives_zero() -> None:
    scene_class = SceneClass.of({"hasBookRight": (0.4, 0.8), "hasCupRight": (0.1, 0.2)})
    assert degree_of(SceneIndividual.of({"hasBookRight": 5.0}), scene_class) == 0.0


@given(sst.scene_classes(), sst.scene_classes())
def test_subsumption_degrees_stay_in_the_unit_interval(a: SceneClass, b: SceneClass) -> None:
    assert 0.0 <= subsumption_degree(a, b) <= 1.0


@given(sst.scene_classes())
def test_every_class_subsumes_itself_fully(a: SceneClass) -> None:
    assert subsumption_degree(a, a) == 1.0


@given(sst.scene_classes(), sst.scene_classes(), sst.individuals())
def test_subsumption_bounds_recognition_lukasiewicz_modus_ponens(
    a: SceneClass, b: SceneClass, scene: SceneIndividual
) -> None:
    """For every scene x: B(x) >= A(x) + deg(A ⊑ B) - 1."""
    assert degree_of(scene, b) >= degree_of(scene, a) + subsumption_degree(a, b) - 1.0 - 1e-12


def shoulder_by_hand(shoulder: Shoulder, v: float) -> float:
    """fuzzyDL's right shoulder, written out from docs/semantics.md and the fixture's rule 3."""
    a, b = shoulder.lower, shoulder.upper
    if v >= b and v > 0:
        return 1.0
    if v <= a:
        return 0.0
    return (v - a) / (b - a)


def brute_force_subsumption(a: SceneClass, b: SceneClass) -> float:
    """inf of min(1, 1 - A(x) + B(x)) over every combination of candidate values per feature.

    Candidates: 0, every breakpoint, just below each (a step's left limit), and far above all.
    Evaluates the definition directly; shares nothing with the closed form but the shoulders.
    """
    features = sorted(set(a) | set(b))
    breakpoints = {0.0} | {s.lower for s in [*a.values(), *b.values()]}
    breakpoints |= {s.upper for s in [*a.values(), *b.values()]}
    below = {p - EPSILON for p in breakpoints if p > EPSILON}
    candidates = sorted(breakpoints | below | {EPSILON, 1e6})
    best = 1.0
    for values in itertools.product(candidates, repeat=len(features)):
        x = dict(zip(features, values, strict=True))
        a_x = min((shoulder_by_hand(s, x[f]) for f, s in a.items()), default=1.0)
        b_x = min((shoulder_by_hand(s, x[f]) for f, s in b.items()), default=1.0)
        best = min(best, 1.0 - a_x + b_x)
    return max(best, 0.0)


@st.composite
def wide_shoulders(draw: st.DrawFn) -> Shoulder:
    """Ramps at least .01 wide (a left limit is then within 1e-7 of p - 1e-9), steps, zeros."""
    upper = draw(st.floats(min_value=0.02, max_value=5.0))
    kind = draw(st.sampled_from(["ramp", "step", "zero"]))
    if kind == "zero":  # fuzzyDL's b = 0: 1 for any positive count, 0 for none
        return Shoulder(0.0, 0.0)
    if kind == "step":
        return Shoulder(upper, upper)
    return Shoulder(draw(st.floats(min_value=0.0, max_value=upper - 0.01)), upper)


@st.composite
def small_classes(draw: st.DrawFn) -> SceneClass:
    names = draw(st.sets(st.sampled_from(sst.FEATURES[:3]), min_size=1, max_size=3))
    return SceneClass.of({n: draw(wide_shoulders()) for n in sorted(names)})


@settings(max_examples=300)
@given(small_classes(), small_classes())
def test_closed_form_subsumption_equals_breakpoint_enumeration(
    a: SceneClass, b: SceneClass
) -> None:
    assert subsumption_degree(a, b) == pytest.approx(brute_force_subsumption(a, b), abs=1e-6)


def test_a_step_shoulder_against_a_ramp_uses_the_left_limit() -> None:
    """B steps to 1 at .8; A ramps .4 -> .8: just below .8, A is ~1 and B is 0, so A ⊑ B = 0."""
    a = SceneClass.of({"hasBookRight": (0.4, 0.8)})
    b = SceneClass.of({"hasBookRight": (0.8, 0.8)})
    assert subsumption_degree(a, b) == 0.0
    assert subsumption_degree(b, a) == 1.0


@settings(max_examples=50)
@given(st.lists(sst.scene_classes(), min_size=1, max_size=6))
def test_the_incremental_hierarchy_equals_the_one_from_scratch(classes: list[SceneClass]) -> None:
    named = {f"C{i}": c for i, c in enumerate(classes)}
    grown = hierarchy_of(ClassTable.from_classes({}))
    for i in range(len(classes)):
        table = ClassTable.from_classes(dict(list(named.items())[: i + 1]))
        grown = extended(grown, table, i)
    assert dict(grown) == dict(hierarchy_of(ClassTable.from_classes(named)))


@given(
    st.integers(min_value=2, max_value=6).flatmap(
        lambda n: st.tuples(
            st.lists(st.lists(sst.degrees, min_size=2, max_size=2), min_size=n, max_size=n),
            st.lists(st.lists(sst.degrees, min_size=n, max_size=n), min_size=n, max_size=n),
        )
    )
)
def test_sigma_counts_lie_between_zero_and_the_number_of_references(
    data: tuple[list[list[float]], list[list[float]]],
) -> None:
    types, relation = data
    counts = sigma_counts(np.array(types), np.array([relation]))
    assert np.all(counts >= 0.0)
    assert np.all(counts <= len(types))


def test_sigma_counts_ignore_an_object_related_to_itself() -> None:
    counts = sigma_counts([[1.0], [1.0]], [[[0.9, 0.0], [0.0, 0.9]]])
    assert counts[0, 0] == 0.0


def equation_two_by_hand(
    types: list[list[float]], relations: list[list[list[float]]]
) -> list[list[float]]:
    """e(T, R) = sum_r max_{t != r} min(T(t), R(r, t)), written as the loops of the paper."""
    n = len(types)
    return [
        [
            sum(
                max((min(types[t][j], relation[r][t]) for t in range(n) if t != r), default=0.0)
                for r in range(n)
            )
            for relation in relations
        ]
        for j in range(len(types[0]))
    ]


@given(sst.typed_scenes(max_objects=6, types=3, max_relations=3))
def test_sigma_counts_equal_equation_two_written_as_loops(
    data: tuple[list[list[float]], list[list[list[float]]]],
) -> None:
    types, relations = data
    expected = equation_two_by_hand(types, relations)
    np.testing.assert_allclose(sigma_counts(types, relations), expected, atol=1e-12)


@pytest.mark.parametrize("scratch_elements", [1, 5, 1 << 17])
@given(sst.typed_scenes(max_objects=8, types=4, max_relations=2))
def test_sigma_counts_do_not_depend_on_how_types_are_batched_or_matrices_laid_out(
    scratch_elements: int, data: tuple[list[list[float]], list[list[list[float]]]]
) -> None:
    types, relations = data
    expected = equation_two_by_hand(types, relations)
    # the same values stored target-major (as the transpose of a contiguous [target, reference])
    target_major = [np.ascontiguousarray(np.array(r).T).T for r in relations]
    with patch.object(sigma_count, "SCRATCH_ELEMENTS", scratch_elements):
        np.testing.assert_allclose(sigma_counts(types, relations), expected, atol=1e-12)
        np.testing.assert_allclose(sigma_counts(types, target_major), expected, atol=1e-12)


@given(
    st.lists(
        st.tuples(
            st.integers(min_value=0, max_value=6),
            st.integers(min_value=0, max_value=6),
            st.sampled_from([0.25, 0.5, 1.0]),  # few values: many ties
        ),
        max_size=30,
        unique_by=lambda t: (t[0], t[1]),
    ),
    st.integers(min_value=1, max_value=12),
)
def test_the_strongest_pairs_are_the_head_of_the_full_order(
    pairs: list[tuple[int, int, float]], limit: int
) -> None:
    hierarchy = Hierarchy(
        np.array([a for a, _, _ in pairs], dtype=np.int64),
        np.array([b for _, b, _ in pairs], dtype=np.int64),
        np.array([d for _, _, d in pairs]),
        {i: f"s{i}" for i in range(7)},
    )
    by_hand = sorted(pairs, key=lambda p: (-p[2], p[0], p[1]))  # ties: in the order taught
    assert hierarchy.strongest_first() == [(f"s{a}", f"s{b}", d) for a, b, d in by_hand]
    assert hierarchy.strongest_first(limit) == hierarchy.strongest_first()[:limit]


def test_lacking_counts_count_the_class_features_a_scene_has_none_of() -> None:
    table = ClassTable.from_classes(
        {
            "A": learn_class(SceneIndividual.of({"f1": 1.0, "f2": 1.0})),
            "B": learn_class(SceneIndividual.of({"f1": 2.0})),
            "C": learn_class(SceneIndividual.of({"f3": 1.0})),
        }
    )
    scene = SceneIndividual.of({"f1": 0.1, "f4": 1.0})  # f1 present (even if weak), f4 unknown
    assert lacking_counts(table, scene).tolist() == [1, 0, 1]
    assert lacking_counts(table.without_row(1), scene).tolist() == [1, -1, 1]
