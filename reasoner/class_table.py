"""Many classes laid out as columns over one feature vocabulary, for vectorised reasoning.

Row i is class `names[i]`; column j is feature `features[j]`; `mask[i, j]` says whether the class
mentions the feature, and `lower`/`upper` hold its shoulder there (0 where it does not).
Recognising a scene against every class is then one shoulder evaluation over the table and a
row-wise min: the whole of the paper's recognition in a handful of numpy calls.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from reasoner.individual import SceneIndividual
from reasoner.scene_class import SceneClass
from reasoner.shoulder import Shoulder, shoulder_values

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class ClassTable:
    """An immutable columnar view of named classes (build it once per change of knowledge)."""

    names: tuple[str, ...]
    features: tuple[str, ...]
    lower: FloatArray
    upper: FloatArray
    mask: BoolArray

    @classmethod
    def empty(cls) -> ClassTable:
        return cls((), (), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0), dtype=bool))

    @classmethod
    def from_classes(cls, classes: Mapping[str, SceneClass]) -> ClassTable:
        names = tuple(classes)
        features = tuple(sorted({f for c in classes.values() for f in c}))
        column = {f: j for j, f in enumerate(features)}
        lower = np.zeros((len(names), len(features)))
        upper = np.zeros((len(names), len(features)))
        mask = np.zeros((len(names), len(features)), dtype=bool)
        for i, scene_class in enumerate(classes.values()):
            for feature, shoulder in scene_class.items():
                j = column[feature]
                lower[i, j], upper[i, j], mask[i, j] = shoulder.lower, shoulder.upper, True
        for array in (lower, upper, mask):
            array.setflags(write=False)
        return cls(names, features, lower, upper, mask)

    def __len__(self) -> int:
        return len(self.names)

    def scene_class(self, index: int) -> SceneClass:
        """Row `index` back as a value."""
        return SceneClass.of(
            {
                self.features[j]: Shoulder(float(self.lower[index, j]), float(self.upper[index, j]))
                for j in np.flatnonzero(self.mask[index])
            }
        )

    def values_of(self, individual: Mapping[str, float]) -> FloatArray:
        """The individual as a vector over this table's features (0 where it lacks one)."""
        return np.array([individual.get(f, 0.0) for f in self.features], dtype=float)


def recognition_degrees(table: ClassTable, individual: SceneIndividual) -> FloatArray:
    """deg(S in C) for every class C of the table, in row order.

    Min over the class's features of its shoulder at the scene's count; a feature the scene
    lacks counts 0 (and so gives 0); scene features the class does not mention are ignored.
    """
    if len(table) == 0:
        return np.zeros(0)
    values = shoulder_values(table.lower, table.upper, table.values_of(individual)[None, :])
    degrees: FloatArray = np.where(table.mask, values, 1.0).min(axis=1, initial=1.0)
    return degrees


def ranked(names: Sequence[str], degrees: FloatArray) -> list[tuple[str, float]]:
    """(name, degree) for every degree > 0, highest first, ties in the table's order."""
    order = sorted(range(len(names)), key=lambda i: -degrees[i])
    return [(names[i], float(degrees[i])) for i in order if degrees[i] > 0.0]
