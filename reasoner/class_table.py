"""Many classes as rows over one feature vocabulary, for vectorised and pruned reasoning.

Row r holds one class: its shoulders (`lower`, `upper`) on the columns of its features and a
feature mask, both as booleans and packed into 64-bit words for fast subset tests. Two facts
of the model prune almost all work: a class can only recognise a scene that has all its
features, and deg(A ⊑ B) > 0 needs F(B) ⊆ F(A). Both are one bitwise pass over the packed masks.

The table is a persistent value: `with_class` and `without_row` return new tables and leave the
old one valid. Rows are append-only in buffers shared between versions (capacity doubles, so an
append is amortised O(features)); a version only writes rows past every row any version can
see, and copies the buffers when it cannot. Dead rows (forgotten, renamed, replaced classes)
stay in the buffers until `compacted` drops them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import numpy.typing as npt

from scenechat.reasoner.individual import SceneIndividual
from scenechat.reasoner.scene_class import SceneClass
from scenechat.reasoner.shoulder import Shoulder, shoulder_values

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.intp]
WordArray = npt.NDArray[np.uint64]

_WORD_BITS = 64


@dataclass(eq=False)
class _Buffers:
    """Storage shared by every version of a table; rows below `used` never change."""

    lower: FloatArray
    upper: FloatArray
    mask: BoolArray
    bits: WordArray
    offset: FloatArray  # lower where the class has the feature, -1 elsewhere
    width: FloatArray  # upper - lower where that is > 0, 1 elsewhere
    irregular: BoolArray  # the row has a step (lower == upper) shoulder
    names: list[str]
    used: int = 0

    @classmethod
    def allocate(cls, rows: int, columns: int) -> _Buffers:
        words = max(1, -(-columns // _WORD_BITS))
        return cls(
            lower=np.zeros((rows, columns)),
            upper=np.zeros((rows, columns)),
            mask=np.zeros((rows, columns), dtype=bool),
            bits=np.zeros((rows, words), dtype=np.uint64),
            offset=np.full((rows, columns), -1.0),
            width=np.ones((rows, columns)),
            irregular=np.zeros(rows, dtype=bool),
            names=[],
        )

    @property
    def capacity(self) -> tuple[int, int]:
        return self.lower.shape

    def grown(self, rows: int, *, min_rows: int, min_columns: int) -> _Buffers:
        """A copy of the first `rows` rows with room for at least the given size."""
        cap_rows, cap_columns = self.capacity
        new = _Buffers.allocate(max(min_rows, 2 * cap_rows, 8), max(min_columns, cap_columns, 8))
        new.lower[:rows, :cap_columns] = self.lower[:rows]
        new.upper[:rows, :cap_columns] = self.upper[:rows]
        new.mask[:rows, :cap_columns] = self.mask[:rows]
        new.bits[:rows] = _pack(new.mask[:rows])
        new.offset[:rows, :cap_columns] = self.offset[:rows]
        new.width[:rows, :cap_columns] = self.width[:rows]
        new.irregular[:rows] = self.irregular[:rows]
        new.names = self.names[:rows]
        new.used = rows
        return new


@dataclass(frozen=True, eq=False)
class ClassTable:
    """An immutable view of named classes; row order is the order they were added."""

    features: tuple[str, ...] = ()
    columns: Mapping[str, int] = field(default_factory=dict)
    rows: int = 0
    alive: BoolArray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    _buffers: _Buffers = field(default_factory=lambda: _Buffers.allocate(0, 0))

    # -- building ------------------------------------------------------------------------
    @classmethod
    def empty(cls) -> ClassTable:
        return cls()

    @classmethod
    def from_classes(cls, classes: Mapping[str, SceneClass]) -> ClassTable:
        """A table of these classes, in mapping order."""
        return cls.from_rows(
            list(classes),
            [
                [(f, s.lower, s.upper) for f, s in scene_class.items()]
                for scene_class in classes.values()
            ],
        )

    @classmethod
    def from_rows(cls, names: list[str], rows: list[list[tuple[str, float, float]]]) -> ClassTable:
        """A table from (feature, lower, upper) triples per class: the bulk path of a store."""
        features = tuple(sorted({f for row in rows for f, _, _ in row}))
        columns = {f: j for j, f in enumerate(features)}
        # room to learn: the first class after opening would otherwise copy the whole table
        rows_room = len(names) + max(8, len(names) // 4)
        buffers = _Buffers.allocate(rows_room, len(features) + max(8, len(features) // 4))
        row_index = np.repeat(np.arange(len(rows)), [len(row) for row in rows])
        flat = [item for row in rows for item in row]
        column_index = np.array([columns[f] for f, _, _ in flat], dtype=np.intp)
        buffers.lower[row_index, column_index] = [lower for _, lower, _ in flat]
        buffers.upper[row_index, column_index] = [upper for _, _, upper in flat]
        buffers.mask[row_index, column_index] = True
        buffers.bits[: len(rows)] = _pack(buffers.mask[: len(rows)])
        _derive(buffers, slice(0, len(rows)))
        buffers.names = list(names)
        buffers.used = len(rows)
        return cls(features, columns, len(rows), np.ones(len(rows), dtype=bool), buffers)

    @classmethod
    def from_columns(
        cls, names: list[str], columns: Mapping[str, tuple[IntArray, FloatArray, FloatArray]]
    ) -> ClassTable:
        """A table from each feature's (rows, lowers, uppers), rows indexing `names`: the bulk
        path of a store that gives arrays (no Python object per breakpoint); the same table as
        `from_rows` of the same classes."""
        features = tuple(sorted(columns))
        index = {f: j for j, f in enumerate(features)}
        rows_room = len(names) + max(8, len(names) // 4)
        buffers = _Buffers.allocate(rows_room, len(features) + max(8, len(features) // 4))
        for feature, (rows, lower, upper) in columns.items():
            buffers.lower[rows, index[feature]] = lower
            buffers.upper[rows, index[feature]] = upper
            buffers.mask[rows, index[feature]] = True
        buffers.bits[: len(names)] = _pack(buffers.mask[: len(names)])
        _derive(buffers, slice(0, len(names)))
        buffers.names = list(names)
        buffers.used = len(names)
        return cls(features, index, len(names), np.ones(len(names), dtype=bool), buffers)

    def with_class(self, name: str, scene_class: SceneClass) -> tuple[ClassTable, int]:
        """This table with one more row; returns the new table and the row's index."""
        features, columns = self._vocabulary_with(scene_class)
        buffers = self._buffers
        cap_rows, cap_columns = buffers.capacity
        if buffers.used != self.rows or self.rows >= cap_rows or len(features) > cap_columns:
            buffers = buffers.grown(
                self.rows, min_rows=self.rows + 1, min_columns=2 * len(features)
            )
        row = self.rows
        for feature, shoulder in scene_class.items():
            j = columns[feature]
            buffers.lower[row, j], buffers.upper[row, j] = shoulder.lower, shoulder.upper
            buffers.mask[row, j] = True
        buffers.bits[row] = _pack(buffers.mask[row : row + 1])[0]
        _derive(buffers, slice(row, row + 1))
        buffers.names.append(name)
        buffers.used = row + 1
        alive = np.append(self.alive, True)
        return ClassTable(features, columns, row + 1, alive, buffers), row

    def without_row(self, row: int) -> ClassTable:
        alive = self.alive.copy()
        alive[row] = False
        return ClassTable(self.features, self.columns, self.rows, alive, self._buffers)

    def compacted(self) -> ClassTable:
        """The same live classes without the dead rows (row indices change)."""
        live = self.live_rows()
        return ClassTable.from_rows(
            [self.name(int(r)) for r in live], [self._row_triples(int(r)) for r in live]
        )

    # -- reading -------------------------------------------------------------------------
    def __len__(self) -> int:
        return int(self.alive.sum())

    def live_rows(self) -> IntArray:
        return np.flatnonzero(self.alive)

    @cached_property
    def names(self) -> tuple[str, ...]:
        """Names of the live rows, in row order."""
        return tuple(self._buffers.names[r] for r in self.live_rows())

    def name(self, row: int) -> str:
        return self._buffers.names[row]

    def scene_class(self, row: int) -> SceneClass:
        return SceneClass.of({f: Shoulder(a, b) for f, a, b in self._row_triples(row)})

    def lower(self) -> FloatArray:
        return self._buffers.lower[: self.rows, : len(self.features)]

    def upper(self) -> FloatArray:
        return self._buffers.upper[: self.rows, : len(self.features)]

    def mask(self) -> BoolArray:
        return self._buffers.mask[: self.rows, : len(self.features)]

    def bits(self) -> WordArray:
        return self._buffers.bits[: self.rows]

    def query(self, features: Iterable[str]) -> tuple[IntArray, WordArray]:
        """Columns of the given features that the table knows, and their packed mask."""
        columns = np.array(
            sorted(self.columns[f] for f in features if f in self.columns), dtype=np.intp
        )
        mask = np.zeros((1, len(self.features)), dtype=bool)
        mask[0, columns] = True
        words = _pack(mask)[0]
        return columns, np.pad(words, (0, self.bits().shape[1] - len(words)))

    def within(self, words: WordArray) -> BoolArray:
        """Live rows whose features are all among `words`: F(row) ⊆ F."""
        rows: BoolArray = self.alive & ~np.any(self.bits() & ~words, axis=1)
        return rows

    def covering(self, words: WordArray) -> BoolArray:
        """Live rows that have every feature in `words`: F ⊆ F(row)."""
        rows: BoolArray = self.alive & np.all((self.bits() & words) == words, axis=1)
        return rows

    def _row_triples(self, row: int) -> list[tuple[str, float, float]]:
        mask = self._buffers.mask[row, : len(self.features)]
        return [
            (
                self.features[j],
                float(self._buffers.lower[row, j]),
                float(self._buffers.upper[row, j]),
            )
            for j in np.flatnonzero(mask)
        ]

    def _vocabulary_with(
        self, scene_class: SceneClass
    ) -> tuple[tuple[str, ...], Mapping[str, int]]:
        new = [f for f in scene_class if f not in self.columns]
        if not new:
            return self.features, self.columns
        features = self.features + tuple(new)
        return features, {**self.columns, **{f: len(self.features) + i for i, f in enumerate(new)}}


def _derive(buffers: _Buffers, rows: slice) -> None:
    """The arrays of the fast recognition path, for freshly written rows."""
    lower, upper, mask = buffers.lower[rows], buffers.upper[rows], buffers.mask[rows]
    ramp = mask & (upper > lower)
    buffers.offset[rows] = np.where(mask, lower, -1.0)
    buffers.width[rows] = np.where(ramp, upper - lower, 1.0)
    buffers.irregular[rows] = np.any(mask & ~ramp, axis=1)


def _pack(mask: BoolArray) -> WordArray:
    """Boolean rows -> rows of little-endian 64-bit words."""
    rows, columns = mask.shape
    words = max(1, -(-columns // _WORD_BITS))
    padded = np.zeros((rows, words * _WORD_BITS), dtype=bool)
    padded[:, :columns] = mask
    packed = np.packbits(padded, axis=1, bitorder="little")
    return packed.view(np.uint64).reshape(rows, words)


DENSE_SHARE = 0.25
"""Above this share of candidate rows, evaluating every row beats gathering the candidates."""


def recognition_degrees(table: ClassTable, individual: SceneIndividual) -> FloatArray:
    """deg(S in C) for every row of the table (0 for dead rows), in row order.

    Min over the class's features of its shoulder at the scene's count; a feature the scene
    lacks gives 0, so only classes whose features the scene all has are candidates. Scene
    features a class does not mention are ignored.

    For ramps, min_f clip((x_f - a_f) / w_f, 0, 1) = clip(min_f (x_f - a_f) / w_f, 0, 1), and a
    feature outside the class contributes (x + 1) / 1 >= 1: one subtraction, one division and
    one min per cell, the division keeping a count at the apex at exactly 1. Rows with a step
    shoulder (only hand-written or fuzzyDL classes have them) take the general path.
    """
    degrees = np.zeros(table.rows)
    if table.rows == 0:
        return degrees
    columns, words = table.query(individual)
    candidates = table.within(words)
    irregular = table._buffers.irregular[: table.rows]
    regular = np.flatnonzero(candidates & ~irregular)
    if regular.size:
        degrees[regular] = _ramp_degrees(table, individual, regular)
    exceptional = np.flatnonzero(candidates & irregular)
    if exceptional.size:
        degrees[exceptional] = _general_degrees(table, individual, exceptional, columns)
    return degrees


def _ramp_degrees(table: ClassTable, individual: SceneIndividual, rows: IntArray) -> FloatArray:
    n, f = table.rows, len(table.features)
    x = np.array([individual.get(feature, 0.0) for feature in table.features])
    offset, width = table._buffers.offset[:n, :f], table._buffers.width[:n, :f]
    if rows.size >= DENSE_SHARE * n:
        lowest = ((x - offset) / width).min(axis=1, initial=1.0)[rows]
    else:
        lowest = ((x - offset[rows]) / width[rows]).min(axis=1, initial=1.0)
    result: FloatArray = np.clip(lowest, 0.0, 1.0)
    return result


def _general_degrees(
    table: ClassTable, individual: SceneIndividual, rows: IntArray, columns: IntArray
) -> FloatArray:
    values = np.array([individual[table.features[j]] for j in columns], dtype=float)
    grid = np.ix_(rows, columns)
    shoulders = shoulder_values(table.lower()[grid], table.upper()[grid], values[None, :])
    result: FloatArray = np.where(table.mask()[grid], shoulders, 1.0).min(axis=1, initial=1.0)
    return result


def lacking_counts(table: ClassTable, individual: SceneIndividual) -> IntArray:
    """How many of each row's class features the scene lacks entirely (-1 for dead rows).

    Any one such feature puts the degree at 0, so among classes the scene matches not at all
    the one lacking fewest is the closest, the one worth explaining.
    """
    columns, _ = table.query(individual)
    mask = table.mask()
    counts: IntArray = mask.sum(axis=1) - mask[:, columns].sum(axis=1)
    counts[~table.alive] = -1
    return counts


def ranked(table: ClassTable, degrees: FloatArray) -> list[tuple[str, float]]:
    """(name, degree) for every row with degree > 0, highest first, ties in row order."""
    rows = np.flatnonzero(degrees > 0.0)
    order = rows[np.argsort(-degrees[rows], kind="stable")]
    return [(table.name(int(r)), float(degrees[r])) for r in order]
