"""Grounding a frame: relation degrees for every pair, then the scene individual (M1).

Explicit relations are used exactly as given (the paper's simulated perception); a frame without
them is grounded from its geometry. The result keeps the relation matrices so that referring,
explaining and drawing can all read the same degrees the individual was computed from.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.grounding.frame import Frame, GivenRelation
from scenechat.grounding.spatial import spatial_relations
from scenechat.grounding.vocabulary import CONVERSES, GEOMETRIC_RELATIONS, RELATION_LABELS
from scenechat.reasoner import SceneIndividual, scene_individual

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


@dataclass(frozen=True, slots=True)
class RelationDegree:
    """ "`target` is `relation` of `reference`" holds to `degree` (> 0)."""

    relation: str
    reference: str
    target: str
    degree: float


@dataclass(frozen=True, eq=False)
class GroundedScene:
    """A frame with its relations and its individual: everything a turn needs of the percepts."""

    frame: Frame
    type_names: tuple[str, ...]
    relation_words: tuple[str, ...]
    relation_degrees: tuple[FloatArray, ...]
    """One (reference, target) matrix per relation word (a converse may be a transposed view)."""
    individual: SceneIndividual

    def statements(self, *, limit: int) -> list[RelationDegree]:
        """The `limit` strongest relations, strongest first, each said once: a converse with the
        same degree (B left of C after C right of B) says nothing new.

        Only the strongest 2 * limit + 1 degrees of each matrix can be among them (each said
        statement hides at most one converse), so a table of a thousand objects is described
        without listing its million relations.
        """
        ids = self.frame.object_ids()
        found: list[tuple[float, int, int, int]] = []
        for k, matrix in enumerate(self.relation_degrees):
            references, targets = _strongest(matrix, 2 * limit + 1)
            degrees = matrix[references, targets].tolist()
            found += [
                (d, k, r, t)
                for d, r, t in zip(degrees, references.tolist(), targets.tolist(), strict=True)
            ]
        said: dict[tuple[str, int, int], float] = {}
        statements: list[RelationDegree] = []
        for degree, k, r, t in sorted(found, key=lambda f: (-f[0], f[1], f[2], f[3])):
            word = self.relation_words[k]
            if said.get((word, r, t)) == degree:
                continue  # the converse of one already said
            said[(CONVERSES[word], t, r)] = degree
            statements.append(RelationDegree(word, ids[r], ids[t], degree))
            if len(statements) == limit:
                break
        return statements

    def relations(self) -> list[RelationDegree]:
        """Every relation with degree > 0, in relation-word then object order."""
        ids = self.frame.object_ids()
        return [
            RelationDegree(word, ids[r], ids[t], float(self.relation_degrees[k][r, t]))
            for k, word in enumerate(self.relation_words)
            for r, t in zip(*np.nonzero(self.relation_degrees[k]), strict=True)
        ]


def _strongest(matrix: FloatArray, count: int) -> tuple[IntArray, IntArray]:
    """(rows, columns) of the `count` largest positive entries, ties to the lowest (row, column).

    They lie in the `count` rows with the largest maxima (ties to the lowest row): every row
    ranked before an entry's own row holds an entry ranked before it. So only those rows are
    searched, and the choice is the one a full sort would make.
    """
    rows = np.sort(_largest(matrix.max(axis=1, initial=0.0), count))
    flat = _largest(matrix[rows].ravel(), count)
    return rows[flat // matrix.shape[1]], flat % matrix.shape[1]


def _largest(values: FloatArray, count: int) -> IntArray:
    """Indices of the (at most) `count` largest positive values, ties to the lowest index."""
    picked = np.argsort(-values, kind="stable")[:count]
    return picked[values[picked] > 0.0]


def ground(frame: Frame) -> GroundedScene:
    """The frame's relations and individual."""
    type_names, type_degrees = type_table(frame)
    if frame.relations is not None:
        words, degrees = _given_relations(frame.object_ids(), frame.relations)
    else:
        words, degrees = _geometric_relations(frame)
    individual = scene_individual(
        type_names=type_names,
        type_degrees=type_degrees,
        relation_labels=[RELATION_LABELS[w] for w in words],
        relation_degrees=degrees,
    )
    return GroundedScene(frame, type_names, words, degrees, individual)


def type_table(frame: Frame) -> tuple[tuple[str, ...], FloatArray]:
    """The frame's type names (sorted) and each object's degree of each, (objects, types)."""
    type_names = tuple(sorted({name for o in frame.objects for name, _ in o.types}))
    type_degrees = np.array(
        [[o.type_degree(name) for name in type_names] for o in frame.objects], dtype=float
    ).reshape(len(frame.objects), len(type_names))
    return type_names, type_degrees


def boxes(frame: Frame) -> tuple[FloatArray, FloatArray]:
    """Centres and half extents of the objects' boxes, in metres in the table frame."""
    positions = np.array([o.position_in_table_m for o in frame.objects], dtype=float)
    halves = np.array([o.size_m for o in frame.objects], dtype=float) / 2.0
    return positions.reshape(-1, 3), halves.reshape(-1, 3)


def _given_relations(
    ids: tuple[str, ...], relations: tuple[GivenRelation, ...]
) -> tuple[tuple[str, ...], tuple[FloatArray, ...]]:
    words = tuple(w for w in RELATION_LABELS if any(r.relation == w for r in relations))
    index = {object_id: i for i, object_id in enumerate(ids)}
    degrees = np.zeros((len(words), len(index), len(index)))
    for relation in relations:
        k = words.index(relation.relation)
        degrees[k, index[relation.reference], index[relation.target]] = relation.degree
    return words, tuple(degrees)


def _geometric_relations(frame: Frame) -> tuple[tuple[str, ...], tuple[FloatArray, ...]]:
    n = len(frame.objects)
    if n == 0:
        return GEOMETRIC_RELATIONS, tuple(np.zeros((0, 0)) for _ in GEOMETRIC_RELATIONS)
    positions, halves = boxes(frame)
    relations = spatial_relations(positions, halves, yaw_rad=frame.observer_yaw_rad)
    return GEOMETRIC_RELATIONS, tuple(relations[word] for word in GEOMETRIC_RELATIONS)
