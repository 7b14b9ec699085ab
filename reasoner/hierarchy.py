"""The scene hierarchy: every ordered pair of distinct classes with a subsumption degree > 0.

Stored sparsely as three parallel arrays (sub id, sup id, degree) with a label per id, so a
hierarchy of a million pairs costs about 24 MB rather than a dict's 200; the mapping interface
(`(sub, sup) -> degree`) is built on demand. It grows one class at a time: adding a class costs
one pruned, vectorised pass of it against all others, both ways (`pairs_with`).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

from scenechat.reasoner.class_table import ClassTable
from scenechat.reasoner.subsumption import subsumptions_of

Pair = tuple[str, str]
IntArray = npt.NDArray[np.int64]
FloatArray = npt.NDArray[np.float64]


def _no_ids() -> IntArray:
    return np.zeros(0, dtype=np.int64)


@dataclass(frozen=True, eq=False)  # equality is Mapping's: equal to any equal mapping
class Hierarchy(Mapping[Pair, float]):
    """An immutable mapping (sub, sup) -> deg(sub ⊑ sup) > 0 over labelled ids."""

    sub: IntArray = field(default_factory=_no_ids)
    sup: IntArray = field(default_factory=_no_ids)
    degrees: FloatArray = field(default_factory=lambda: np.zeros(0))
    labels: Mapping[int, str] = field(default_factory=dict)

    @classmethod
    def from_pairs(cls, pairs: Mapping[Pair, float]) -> Hierarchy:
        names = sorted({name for pair in pairs for name in pair})
        ids = {name: i for i, name in enumerate(names)}
        return cls(
            np.array([ids[a] for a, _ in pairs], dtype=np.int64),
            np.array([ids[b] for _, b in pairs], dtype=np.int64),
            np.array(list(pairs.values()), dtype=float),
            dict(enumerate(names)),
        )

    def __len__(self) -> int:
        return len(self.degrees)

    def __iter__(self) -> Iterator[Pair]:
        labels = self.labels
        return (
            (labels[a], labels[b])
            for a, b in zip(self.sub.tolist(), self.sup.tolist(), strict=True)
        )

    def __getitem__(self, pair: Pair) -> float:
        return self._index[pair]

    def edges(self) -> Iterator[tuple[str, str, float]]:
        """(sub, sup, degree) for every pair, without building the mapping's index."""
        labels = self.labels
        for a, b, d in zip(
            self.sub.tolist(), self.sup.tolist(), self.degrees.tolist(), strict=True
        ):
            yield labels[a], labels[b], d

    def strongest_first(self, limit: int | None = None) -> list[tuple[str, str, float]]:
        """(sub, sup, degree), highest degree first, ties in the order the classes were added
        (by id); with `limit`, only that many, found without sorting the rest."""
        picked = np.arange(len(self.degrees))
        if limit is not None and limit < len(picked):
            cutoff = np.partition(self.degrees, len(picked) - limit)[len(picked) - limit]
            picked = np.flatnonzero(self.degrees >= cutoff)
        order = picked[np.lexsort((self.sup[picked], self.sub[picked], -self.degrees[picked]))]
        order = order[:limit]
        labels = self.labels
        return [
            (labels[a], labels[b], d)
            for a, b, d in zip(
                self.sub[order].tolist(),
                self.sup[order].tolist(),
                self.degrees[order].tolist(),
                strict=True,
            )
        ]

    def degree(self, sub: str, sup: str) -> float:
        """deg(sub ⊑ sup); 1 for a class and itself, 0 for a pair not stored.

        Found by one vectorised pass rather than a dict of every pair: after each change a new
        snapshot is asked about one pair or two, and a million-pair dict would take a second.
        """
        if sub == sup:
            return 1.0
        if "_index" in self.__dict__:  # the mapping interface already built it
            return self._index.get((sub, sup), 0.0)
        ids = self._ids
        if sub not in ids or sup not in ids:
            return 0.0
        found = np.flatnonzero((self.sub == ids[sub]) & (self.sup == ids[sup]))
        return float(self.degrees[found[0]]) if found.size else 0.0

    @cached_property
    def _ids(self) -> dict[str, int]:
        return {label: i for i, label in self.labels.items()}

    @cached_property
    def _index(self) -> dict[Pair, float]:
        return {(a, b): d for a, b, d in self.edges()}


def pairs_with(table: ClassTable, row: int) -> dict[Pair, float]:
    """The hierarchy entries that involve `row`, against every other live row."""
    name = table.name(row)
    above, up, below, down = subsumptions_of(table, row)
    pairs = {(name, table.name(int(j))): float(d) for j, d in zip(above, up, strict=True)}
    pairs.update({(table.name(int(j)), name): float(d) for j, d in zip(below, down, strict=True)})
    return pairs


def extended(hierarchy: Mapping[Pair, float], table: ClassTable, row: int) -> Hierarchy:
    """The hierarchy after `row` of `table` was added (or its class changed)."""
    name = table.name(row)
    kept = {p: d for p, d in hierarchy.items() if name not in p}
    return Hierarchy.from_pairs({**kept, **pairs_with(table, row)})


def hierarchy_of(table: ClassTable) -> Hierarchy:
    """The whole hierarchy from scratch: the reference the incremental one must equal."""
    pairs: dict[Pair, float] = {}
    for row in table.live_rows():
        pairs.update(pairs_with(table, int(row)))
    return Hierarchy.from_pairs(pairs)


def chain_degree(first: float, second: float) -> float:
    """What A ⊑ B and B ⊑ C guarantee for A ⊑ C: the Lukasiewicz t-norm, max(0, a + b - 1).

    It is sound for Lukasiewicz subsumption (deg(A ⊑ C) is never below it), so a chain that
    reaches the direct degree explains the direct edge completely.
    """
    return max(0.0, first + second - 1.0)


def reduced(hierarchy: Mapping[Pair, float]) -> dict[Pair, float]:
    """The readable hierarchy: every pair but those a two-step chain explains.

    A -> C is hidden when some B has A -> B and B -> C, both still shown, with
    chain_degree(A ⊑ B, B ⊑ C) at least deg(A ⊑ C): the chain already says everything the direct
    edge says. Edges are considered in name order and a chain may only use edges still shown, so
    classes that subsume each other fully (a cycle) keep enough edges to stay connected: every
    hidden edge can be recovered by following shown arrows.
    """
    kept = dict(hierarchy)
    above: dict[str, dict[str, float]] = {}
    for (sub, sup), degree in kept.items():
        above.setdefault(sub, {})[sup] = degree
    for sub, sup in sorted(kept):
        degree = kept[(sub, sup)]
        for middle, first in above[sub].items():
            second = above.get(middle, {}).get(sup)
            if middle != sup and second is not None and chain_degree(first, second) >= degree:
                del kept[(sub, sup)], above[sub][sup]
                break
    return kept
