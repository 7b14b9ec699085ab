"""M1, the paper's equation (2): sigma counts of typed targets per relation.

    e(T, R) = sum over references r of  max over targets t != r of  min(T(t), R(r, t))

Pure array code: the caller (grounding) has already validated the percepts and laid them out as
matrices, so nothing here checks shapes beyond what numpy does. Sums are correctly rounded
(`math.fsum`) so that the paper's .9 + .3 is exactly 1.2, not 1.2000000000000002.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.reasoner.individual import SceneIndividual, feature_name

FloatArray = npt.NDArray[np.float64]


SCRATCH_ELEMENTS = 1 << 17
"""How many degrees (1 MiB) one batch of types gathers at a time: small tables share one numpy
pass across all their types, large ones stay in cache one type at a time."""

IntArray = npt.NDArray[np.intp]


def sigma_counts(
    type_degrees: npt.ArrayLike, relation_degrees: npt.ArrayLike | Sequence[FloatArray]
) -> FloatArray:
    """Counts e[type, relation] from memberships and relation degrees.

    `type_degrees` is (objects, types); `relation_degrees` is (relations, references, targets),
    or a sequence of (references, targets) matrices (views such as a converse's transpose are
    read in place, not copied), so `relation_degrees[k][r, t]` is "t stands in relation k to r".
    Returns (types, relations). Only targets of a type (degree > 0) can contribute to its
    counts, so each type looks at its own targets alone: the work is (relations x objects x
    targets of the type). A matrix stored target-major (the transpose of a contiguous
    [target, reference] array, as grounding hands them over) is read without a copy.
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
    batches = _batches(types, max_rows=max(1, SCRATCH_ELEMENTS // n_objects))
    if not batches:
        return counts  # no object has any type
    scratch = np.empty((max(b.targets.size for b in batches), n_objects))  # reused, no faults
    for k, matrix in enumerate(matrices):
        by_target = _target_major(matrix)
        for batch in batches:
            counts[batch.types, k] = _batch_counts(by_target, batch, scratch)
    return counts


def _batch_counts(by_target: FloatArray, batch: _Batch, scratch: FloatArray) -> list[float]:
    """Equation (2) for each type of the batch, against one relation given [target, reference]."""
    pairs = scratch[: batch.targets.size]  # [(type, target), reference]
    np.take(by_target, batch.targets, axis=0, out=pairs, mode="clip")  # indices valid: no check
    np.minimum(pairs, batch.degrees, out=pairs)
    pairs[batch.own_reference] = 0.0  # t != r
    maxima = (
        pairs.max(axis=0, keepdims=True)  # reduceat is far slower on one large block
        if len(batch.types) == 1
        else np.maximum.reduceat(pairs, batch.starts, axis=0)
    )
    return [math.fsum(row) for row in maxima.tolist()]


@dataclass(frozen=True, slots=True)
class _Batch:
    """Consecutive types whose targets are gathered together, one row per (type, target)."""

    types: list[int]
    targets: IntArray
    degrees: FloatArray
    """The target's degree of its type, as a column."""
    starts: IntArray
    """Where each type's rows begin."""
    own_reference: tuple[IntArray, IntArray]
    """(row, column) of each target's own reference column: t != r."""


def _batches(types: FloatArray, *, max_rows: int) -> list[_Batch]:
    """Types in order, grouped while their targets fit in `max_rows` (a type alone may not)."""
    type_of_row, targets = np.nonzero(types.T > 0.0)  # grouped by type
    present, starts = np.unique(type_of_row, return_index=True)
    ends = [*starts[1:].tolist(), targets.size]
    batches: list[_Batch] = []
    first = 0
    for i in range(len(present)):
        next_overflows = i + 1 == len(present) or ends[i + 1] - int(starts[first]) > max_rows
        if next_overflows:
            rows = slice(int(starts[first]), ends[i])
            batch_targets = targets[rows]
            batches.append(
                _Batch(
                    types=present[first : i + 1].tolist(),
                    targets=batch_targets,
                    degrees=types[batch_targets, type_of_row[rows], None],
                    starts=starts[first : i + 1] - starts[first],
                    own_reference=(np.arange(batch_targets.size), batch_targets),
                )
            )
            first = i + 1
    return batches


def _target_major(matrix: npt.ArrayLike) -> FloatArray:
    """The [target, reference] transpose, contiguous: a type's targets are then whole rows, which
    numpy gathers several times faster than scattered columns (one copy here if need be)."""
    transposed = np.asarray(matrix, dtype=float).T
    return transposed if transposed.flags.c_contiguous else np.ascontiguousarray(transposed)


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
