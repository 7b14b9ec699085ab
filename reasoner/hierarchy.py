"""The scene hierarchy: every ordered pair of distinct classes with a subsumption degree > 0.

Stored sparsely (most pairs are 0 once scenes differ in their features) and grown one class at a
time: adding a class costs one pruned, vectorised pass of it against all others, both ways.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from reasoner.class_table import ClassTable
from reasoner.subsumption import subsumptions_of

Pair = tuple[str, str]


@dataclass(frozen=True, eq=False)  # equality is Mapping's: equal to any equal mapping
class Hierarchy(Mapping[Pair, float]):
    """An immutable mapping (sub, sup) -> deg(sub ⊑ sup) > 0, sub != sup."""

    _degrees: Mapping[Pair, float] = field(default_factory=dict)

    def __getitem__(self, pair: Pair) -> float:
        return self._degrees[pair]

    def __iter__(self) -> Iterator[Pair]:
        return iter(self._degrees)

    def __len__(self) -> int:
        return len(self._degrees)

    def degree(self, sub: str, sup: str) -> float:
        """deg(sub ⊑ sup); 1 for a class and itself, 0 for a pair not stored."""
        return 1.0 if sub == sup else self._degrees.get((sub, sup), 0.0)

    def without(self, name: str) -> Hierarchy:
        return Hierarchy({p: d for p, d in self._degrees.items() if name not in p})


def pairs_with(table: ClassTable, row: int) -> dict[Pair, float]:
    """The hierarchy entries that involve `row`, against every other live row."""
    name = table.name(row)
    above, up, below, down = subsumptions_of(table, row)
    pairs = {(name, table.name(int(j))): float(d) for j, d in zip(above, up, strict=True)}
    pairs.update({(table.name(int(j)), name): float(d) for j, d in zip(below, down, strict=True)})
    return pairs


def extended(hierarchy: Hierarchy, table: ClassTable, row: int) -> Hierarchy:
    """The hierarchy after `row` of `table` was added (or its class changed)."""
    name = table.name(row)
    kept = {p: d for p, d in hierarchy.items() if name not in p}
    return Hierarchy({**kept, **pairs_with(table, row)})


def hierarchy_of(table: ClassTable) -> Hierarchy:
    """The whole hierarchy from scratch: the reference the incremental one must equal."""
    pairs: dict[Pair, float] = {}
    for row in table.live_rows():
        pairs.update(pairs_with(table, int(row)))
    return Hierarchy(pairs)
