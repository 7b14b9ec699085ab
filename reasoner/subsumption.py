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

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from scenechat.reasoner.class_table import ClassTable
from scenechat.reasoner.scene_class import SceneClass
from scenechat.reasoner.shoulder import shoulder_left_limits, shoulder_right_limits, shoulder_values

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


COLUMNS_PER_PASS = 8
"""Features evaluated per pass before candidates already at degree 0 are dropped."""


def subsumptions_of(
    table: ClassTable, row: int
) -> tuple[IntArray, FloatArray, IntArray, FloatArray]:
    """One class against all others, both ways, pruned by feature containment.

    Returns (rows j, deg(row ⊑ j)) and (rows j, deg(j ⊑ row)), each for every live j != row
    whose degree is > 0. Candidates are first those whose features nest (F(j) ⊆ F(row) for
    row ⊑ j, F(row) ⊆ F(j) for j ⊑ row) and whose breakpoints do not already force a 0;
    their gaps are then taken a few features at a time,
    dropping each candidate as soon as one feature's gap reaches -1 (degree 0 whatever the
    rest), so classes over the same features cost little more than their first few columns.
    """
    columns = np.flatnonzero(table.mask()[row])
    words = table.bits()[row]
    others = np.ones(table.rows, dtype=bool)
    others[row] = False
    lower, upper, mask = table.lower(), table.upper(), table.mask()
    row_lower, row_upper = lower[row], upper[row]

    def up_gaps(rows: IntArray, cols: IntArray) -> FloatArray:  # row as sub, rows as sup
        grid = np.ix_(rows, cols)
        gaps = shoulder_gap(row_lower[cols], row_upper[cols], lower[grid], upper[grid])
        return np.where(mask[grid], gaps, 0.0)

    def down_gaps(rows: IntArray, cols: IntArray) -> FloatArray:  # rows as sub, row as sup
        grid = np.ix_(rows, cols)
        return shoulder_gap(lower[grid], upper[grid], row_lower[cols], row_upper[cols])

    # A sup whose zero region reaches past the sub's apex (a_sup > b_sub) on any feature
    # leaves a gap of -1 there: one comparison per feature rules most candidates out.
    # (Outside a class's features its lower breakpoint is 0, which never rules anything out.)
    above = np.flatnonzero(table.within(words) & others)
    above = above[np.all(lower[np.ix_(above, columns)] <= row_upper[columns], axis=1)]
    below = np.flatnonzero(table.covering(words) & others)
    below = below[np.all(upper[np.ix_(below, columns)] >= row_lower[columns], axis=1)]
    above, up = _surviving(above, columns, up_gaps)
    below, down = _surviving(below, columns, down_gaps)
    return above, up, below, down


def _surviving(
    candidates: IntArray,
    columns: IntArray,
    gaps_of: Callable[[IntArray, IntArray], FloatArray],
) -> tuple[IntArray, FloatArray]:
    """Candidates with degree > 0 and their degrees, evaluating columns a few at a time."""
    lowest = np.zeros(len(candidates))
    for start in range(0, len(columns), COLUMNS_PER_PASS):
        if candidates.size == 0:
            break
        chunk = columns[start : start + COLUMNS_PER_PASS]
        lowest = np.minimum(lowest, gaps_of(candidates, chunk).min(axis=1))
        alive = lowest > -1.0
        candidates, lowest = candidates[alive], lowest[alive]
    degrees: FloatArray = np.clip(1.0 + lowest, 0.0, 1.0)
    positive = degrees > 0.0
    return candidates[positive], degrees[positive]
