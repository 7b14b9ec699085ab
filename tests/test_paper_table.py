"""The paper's Table 1 and hierarchy, checked against docs/semantics.md's hand-derived numbers."""

from __future__ import annotations

import numpy as np
import pytest

from scenechat.reasoner import (
    ClassTable,
    SceneIndividual,
    hierarchy_of,
    learn_class,
    recognition_degrees,
    scene_individual,
)

B, D, C = 0, 1, 2


def individual(
    books: tuple[float, float], cup: float, rights: dict[tuple[int, int], float]
) -> SceneIndividual:
    relations = np.zeros((1, 3, 3))
    for (reference, target), degree in rights.items():
        relations[0, reference, target] = degree
    return scene_individual(
        type_names=["Book", "Cup"],
        type_degrees=[[books[0], 0.0], [books[1], 0.0], [0.0, cup]],
        relation_labels=["Right"],
        relation_degrees=relations,
    )


S1 = scene_individual(
    type_names=["Book"],
    type_degrees=[[1.0], [0.8]],
    relation_labels=["Right"],
    relation_degrees=[[[0.0, 0.9], [0.0, 0.0]]],
)
S2 = individual((0.7, 1.0), 0.6, {(B, C): 0.5, (C, D): 0.9, (B, D): 0.3})
S3 = individual((0.8, 1.0), 0.7, {(B, D): 1.0, (B, C): 0.2, (D, C): 0.5})
S3_PRINTED = SceneIndividual.of({"hasBookRight": 0.8, "hasCupRight": 0.7})


def test_s1_individual_is_hasbookright_point_eight() -> None:
    assert dict(S1) == {"hasBookRight": 0.8}


def test_s2_individual_sums_point_nine_and_point_three_exactly() -> None:
    assert dict(S2) == {"hasBookRight": 1.2, "hasCupRight": 0.5}


def test_s3_book_count_is_one_by_equation_two_and_the_papers_point_eight_is_a_misprint() -> None:
    """Table 1 prints hasBookRight(.8) for S3; eq. (2) gives min(Book(D)=1, right(B,D)=1) = 1."""
    assert S3["hasBookRight"] == 1.0
    assert S3["hasBookRight"] != 0.8  # the paper's printed value
    assert S3["hasCupRight"] == pytest.approx(0.7, abs=1e-12)


def test_s1_learns_a_shoulder_from_point_four_to_point_eight() -> None:
    shoulder = learn_class(S1, fuzziness=0.5)["hasBookRight"]
    assert (shoulder.lower, shoulder.upper) == pytest.approx((0.4, 0.8))


def classes(s3: SceneIndividual) -> ClassTable:
    return ClassTable.from_classes(
        {"Scene1": learn_class(S1), "Scene2": learn_class(S2), "Scene3": learn_class(s3)}
    )


@pytest.mark.parametrize(
    ("scene", "expected"),
    [(S1, [1.0, 0.0, 0.0]), (S2, [1.0, 1.0, 3 / 7]), (S3, [1.0, 2 / 3, 1.0])],
    ids=["S1", "S2", "S3"],
)
def test_recognition_of_each_scene_against_the_three_classes(
    scene: SceneIndividual, expected: list[float]
) -> None:
    assert recognition_degrees(classes(S3), scene) == pytest.approx(expected, abs=1e-12)


def test_hierarchy_from_equation_two_individuals() -> None:
    assert dict(hierarchy_of(classes(S3))) == pytest.approx(
        {
            ("Scene2", "Scene1"): 1.0,
            ("Scene3", "Scene1"): 1.0,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 2 / 3,
        },
        abs=1e-12,
    )


def test_hierarchy_from_the_printed_individuals() -> None:
    assert dict(hierarchy_of(classes(S3_PRINTED))) == pytest.approx(
        {
            ("Scene2", "Scene1"): 1.0,
            ("Scene3", "Scene1"): 1.0,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 1 / 3,
        },
        abs=1e-12,
    )


@pytest.mark.parametrize("phi", [0.34, 0.4, 0.5, 0.7, 0.9, 1.0])
def test_printed_hierarchy_follows_the_closed_forms_in_phi(phi: float) -> None:
    """For phi > 1/3: 0 < Scene3 ⊑ Scene2 = 1 - 1/(3 phi) < Scene2 ⊑ Scene3 = 1 - 2/(7 phi) < 1."""
    table = ClassTable.from_classes(
        {
            "Scene1": learn_class(S1, fuzziness=phi),
            "Scene2": learn_class(S2, fuzziness=phi),
            "Scene3": learn_class(S3_PRINTED, fuzziness=phi),
        }
    )
    h = hierarchy_of(table)
    assert h.degree("Scene3", "Scene2") == pytest.approx(1 - 1 / (3 * phi), abs=1e-12)
    assert h.degree("Scene2", "Scene3") == pytest.approx(1 - 2 / (7 * phi), abs=1e-12)
    assert 0 < h.degree("Scene3", "Scene2") < h.degree("Scene2", "Scene3") < 1
    assert h.degree("Scene2", "Scene1") == 1.0
    assert h.degree("Scene3", "Scene1") == 1.0
    assert h.degree("Scene1", "Scene2") == 0.0
    assert h.degree("Scene1", "Scene3") == 0.0


def test_below_two_sevenths_neither_scene2_nor_scene3_subsumes_the_other() -> None:
    table = ClassTable.from_classes(
        {
            "Scene2": learn_class(S2, fuzziness=0.25),
            "Scene3": learn_class(S3_PRINTED, fuzziness=0.25),
        }
    )
    assert dict(hierarchy_of(table)) == {}
