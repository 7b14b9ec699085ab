"""M1, the paper's equation (2): sigma counts of typed targets per relation.

    e(T, R) = sum over references r of  max over targets t != r of  min(T(t), R(r, t))

Pure array code: the caller (grounding) has already validated the percepts and laid them out as
matrices, so nothing here checks shapes beyond what numpy does. Sums are correctly rounded
(`math.fsum`) so that the paper's .9 + .3 is exactly 1.2, not 1.2000000000000002.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from reasoner.individual import SceneIndividual, feature_name

FloatArray = npt.NDArray[np.float64]


def sigma_counts(
    type_degrees: npt.ArrayLike, relation_degrees: npt.ArrayLike | Sequence[FloatArray]
) -> FloatArray:
    """Counts e[type, relation] from memberships and relation degrees.

    `type_degrees` is (objects, types); `relation_degrees` is (relations, references, targets),
    or a sequence of (references, targets) matrices (views such as a converse's transpose are
    read in place, not copied), so `relation_degrees[k][r, t]` is "t stands in relation k to r".
    Returns (types, relations). Only targets of a type (degree > 0) can contribute to its
    counts, so each type looks at its own targets alone: the work is (relations x objects x
    targets of the type).
    """
    types = np.asarray(type_degrees, dtype=float)
    matrices = (
        list(relation_degrees)
        if isinstance(relation_degrees, list | tuple)
        else list(np.asarray(relation_degrees, dtype=float))
    )
    n_objects = types.shape[0]
    n_types = types.shape[1] if types.ndim == 2 else 0
    counts = np.zeros((n_types, len(matrices)))
    if n_objects < 2 or n_types == 0 or not matrices:
        return counts
    for j in range(n_types):
        targets = np.flatnonzero(types[:, j] > 0.0)
        if targets.size == 0:
            continue
        for k, matrix in enumerate(matrices):
            pairs = np.asarray(matrix, dtype=float)[:, targets]  # a copy: safe to change
            np.minimum(pairs, types[targets, j], out=pairs)
            pairs[targets, np.arange(targets.size)] = 0.0  # t != r
            counts[j, k] = math.fsum(pairs.max(axis=1))
    return counts


def scene_individual(
    *,
    type_names: Sequence[str],
    type_degrees: npt.ArrayLike,
    relation_labels: Sequence[str],
    relation_degrees: npt.ArrayLike,
) -> SceneIndividual:
    """M1 with the feature names attached: the individual `S` of the paper's equation (1)."""
    counts = sigma_counts(type_degrees, relation_degrees)
    return SceneIndividual.of(
        {
            feature_name(type_name, label): float(counts[j, k])
            for j, type_name in enumerate(type_names)
            for k, label in enumerate(relation_labels)
        }
    )
