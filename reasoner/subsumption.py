"""Fuzzy subsumption between classes, in closed form (no sampling, no solver).

    deg(A ⊑ B) = inf over x in [0, inf)^F of  min(1, 1 - A(x) + B(x))     (Lukasiewicz)

Under min-conjunction this is 0 when B needs a feature A does not mention (that feature can be
absent while A holds fully), and otherwise

    clip01(1 + min over f in F(B) of  inf over x of (B_f(x) - A_f(x)))

The difference of two shoulders is linear between their breakpoints, so its infimum is reached
at a breakpoint, or approached there from one side when a shoulder is a step (a == b, which
hand-written and fuzzyDL-fixture classes may have). Each breakpoint is therefore evaluated with
the value and both one-sided limits, which makes the result exact for every shoulder.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from reasoner.class_table import ClassTable
from reasoner.scene_class import SceneClass
from reasoner.shoulder import shoulder_left_limits, shoulder_right_limits, shoulder_values

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


def shoulder_gap(
    sub_lower: FloatArray, sub_upper: FloatArray, sup_lower: FloatArray, sup_upper: FloatArray
) -> FloatArray:
    """inf over x >= 0 of sup(x) - sub(x), elementwise over broadcast shoulder arrays."""
    zero = np.zeros(np.broadcast_shapes(sub_lower.shape, sup_lower.shape))
    points = np.stack(np.broadcast_arrays(zero, sub_lower, sub_upper, sup_lower, sup_upper))
    gaps = [
        limit(sup_lower, sup_upper, points) - limit(sub_lower, sub_upper, points)
        for limit in (shoulder_values, shoulder_left_limits, shoulder_right_limits)
    ]
    gap: FloatArray = np.minimum(np.min(np.stack(gaps), axis=(0, 1)), 0.0)
    return gap


def subsumption_degrees(
    sub: tuple[FloatArray, FloatArray, BoolArray],
    sup: tuple[FloatArray, FloatArray, BoolArray],
) -> FloatArray:
    """deg(sub ⊑ sup) over broadcast rows of (lower, upper, mask), one per leading index."""
    sub_lower, sub_upper, sub_mask = sub
    sup_lower, sup_upper, sup_mask = sup
    covered = ~np.any(sup_mask & ~sub_mask, axis=-1)
    gaps = np.where(sup_mask, shoulder_gap(sub_lower, sub_upper, sup_lower, sup_upper), 0.0)
    degrees = np.clip(1.0 + gaps.min(axis=-1, initial=0.0), 0.0, 1.0)
    return np.where(covered, degrees, 0.0)


def subsumptions_of(table: ClassTable, index: int) -> tuple[FloatArray, FloatArray]:
    """(deg(C_index ⊑ C_j), deg(C_j ⊑ C_index)) for every row j: one class against all."""
    row = (table.lower[index], table.upper[index], table.mask[index])
    rows = (table.lower, table.upper, table.mask)
    return subsumption_degrees(row, rows), subsumption_degrees(rows, row)


def subsumption_degree(sub: SceneClass, sup: SceneClass) -> float:
    """deg(sub ⊑ sup) for two classes given as values."""
    table = ClassTable.from_classes({"sub": sub, "sup": sup})
    return float(subsumptions_of(table, 0)[0][1])
