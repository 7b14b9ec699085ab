"""The scene individual: what M1 makes of the percepts, one sigma count per feature.

A feature is the reification of an object type on a relation (`hasBookRight`). A count of 0
carries no information and is never stored, so "absent" and "0" mean the same everywhere.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from scenechat.reasoner.errors import IndividualError


def feature_name(type_name: str, relation_label: str) -> str:
    """`hasBookRight` from `Book` and `Right`: the naming of the paper's Delta_jk."""
    return f"has{type_name}{relation_label}"


@dataclass(frozen=True, eq=False)  # equality is Mapping's: equal to any equal mapping
class SceneIndividual(Mapping[str, float]):
    """An immutable mapping feature -> positive sigma count."""

    _counts: tuple[tuple[str, float], ...] = field(default=())

    @classmethod
    def of(cls, counts: Mapping[str, float]) -> SceneIndividual:
        """Validated, sorted by feature name, with zero counts dropped."""
        kept: list[tuple[str, float]] = []
        for name, count in sorted(counts.items()):
            value = float(count)
            if not math.isfinite(value) or value < 0.0:
                raise IndividualError(
                    f"feature {name}: a sigma count must be a finite number >= 0, got {count!r}"
                )
            if value > 0.0:
                kept.append((name, value))
        return cls(tuple(kept))

    def __getitem__(self, key: str) -> float:
        for name, value in self._counts:
            if name == key:
                return value
        raise KeyError(key)

    def __iter__(self) -> Iterator[str]:
        return (name for name, _ in self._counts)

    def __len__(self) -> int:
        return len(self._counts)

    def value(self, feature: str) -> float:
        """The count of `feature`, 0 when the scene lacks it."""
        return self.get(feature, 0.0)
