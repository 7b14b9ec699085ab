"""Fuzzy subsumption between classes, in closed form (no sampling, no solver).

    deg(A ⊑ B) = inf over x in [0, inf)^F of  min(1, 1 - A(x) + B(x))     (Lukasiewicz)

Under min-conjunction this is 0 when B needs a feature A does not mention (that feature can be
absent while A holds fully), and otherwise

    clip01(1 + min over f in F(B) of  gap(A_f, B_f)),  gap(sub, sup) = inf_x sup(x) - sub(x)

Both shoulders rise from 0 to 1, so sup - sub is lowest either where sup is still 0 (its "zero
region", up to a_sup, or just below b_sup for a step) with sub as high as it gets there, or where
sub has reached 1 (from b_sub on) with sup as low as it is there:

    gap = min(0, -sub(end of sup's zero region), sup(start of sub's one region) - 1)

with one-sided limits at steps (a == b), which makes the result exact for every shoulder,
including fuzzyDL's degenerate ones. The tests check it against an enumeration of every
breakpoint of the definition.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from reasoner.class_table import ClassTable
from reasoner.scene_class import SceneClass
from reasoner.shoulder import shoulder_left_limits, shoulder_right_limits, shoulder_values

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


def shoulder_gap(
    sub_lower: npt.ArrayLike,
    sub_upper: npt.ArrayLike,
    sup_lower: npt.ArrayLike,
    sup_upper: npt.ArrayLike,
) -> FloatArray:
    """inf over x >= 0 of sup(x) - sub(x), elementwise over broadcast shoulder arrays."""
    a_sup, b_sup = np.asarray(sup_lower, float), np.asarray(sup_upper, float)
    highest_sub_while_sup_is_zero = np.where(
        a_sup < b_sup,
        shoulder_values(sub_lower, sub_upper, a_sup),
        shoulder_left_limits(sub_lower, sub_upper, b_sup),
    )
    lowest_sup_once_sub_is_one = shoulder_right_limits(a_sup, b_sup, sub_upper)
    gap: FloatArray = np.minimum(
        np.minimum(-highest_sub_while_sup_is_zero, lowest_sup_once_sub_is_one - 1.0), 0.0
    )
    return gap


def subsumption_degree(sub: SceneClass, sup: SceneClass) -> float:
    """deg(sub ⊑ sup) for two classes given as values."""
    if any(f not in sub for f in sup):
        return 0.0
    if not sup:
        return 1.0
    features = list(sup)
    gaps = shoulder_gap(
        [sub[f].lower for f in features],
        [sub[f].upper for f in features],
        [sup[f].lower for f in features],
        [sup[f].upper for f in features],
    )
    return float(np.clip(1.0 + gaps.min(), 0.0, 1.0))


def subsumptions_of(
    table: ClassTable, row: int
) -> tuple[IntArray, FloatArray, IntArray, FloatArray]:
    """One class against all others, both ways, pruned by feature containment.

    Returns (rows j, deg(row ⊑ j)) and (rows j, deg(j ⊑ row)), each for every live j != row
    whose degree is > 0.
    """
    mask = table.mask()
    columns = np.flatnonzero(mask[row])
    words = table.bits()[row]
    others = np.ones(table.rows, dtype=bool)
    others[row] = False
    lower, upper = table.lower(), table.upper()

    above = np.flatnonzero(table.within(words) & others)  # F(j) ⊆ F(row): row ⊑ j possible
    grid = np.ix_(above, columns)
    gaps_up = shoulder_gap(lower[row, columns], upper[row, columns], lower[grid], upper[grid])
    up = _degrees(np.where(mask[grid], gaps_up, 0.0))

    below = np.flatnonzero(table.covering(words) & others)  # F(row) ⊆ F(j): j ⊑ row possible
    grid = np.ix_(below, columns)
    down = _degrees(
        shoulder_gap(lower[grid], upper[grid], lower[row, columns], upper[row, columns])
    )
    return above[up > 0.0], up[up > 0.0], below[down > 0.0], down[down > 0.0]


def _degrees(gaps: FloatArray) -> FloatArray:
    result: FloatArray = np.clip(1.0 + gaps.min(axis=1, initial=0.0), 0.0, 1.0)
    return result
