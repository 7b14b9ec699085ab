"""The reasoner's view of the stored scenes: names, the class table and the hierarchy.

`SceneMemory` changes the file first and this view second, one scene at a time, so the view
is always what the file holds, without reading the file again: a change costs one class
against all others, never the whole hierarchy. The stored hierarchy is read on first use.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from scenechat.memory.pair_buffer import PairBuffer
from scenechat.memory.records import Triples
from scenechat.reasoner import ClassTable, Hierarchy

Pair = tuple[str, str]


class KnowledgeView:
    """Live scene names with their ids and table rows, the class table, and the pairs."""

    def __init__(self, load_pairs: Callable[[], PairBuffer]) -> None:
        """`load_pairs` reads the stored hierarchy; it is called when first needed."""
        self._load_pairs = load_pairs
        self.ids: dict[str, int] = {}
        """Live name -> scene id, in id (teaching) order."""
        self.rows: dict[str, int] = {}
        """Live name -> row of the class table."""
        self.spelling: dict[str, str] = {}
        """Casefolded name -> the name as stored."""
        self.table = ClassTable.empty()
        self._pairs: PairBuffer | None = None
        self._snapshot: Hierarchy | None = None
        self.version = 0

    def reset(self, scenes: list[tuple[int, str, Triples]]) -> None:
        """Everything anew from (scene id, name, class) rows, as the file holds them now."""
        self.table = ClassTable.from_rows([n for _, n, _ in scenes], [c for _, _, c in scenes])
        self.ids, self.rows, self.spelling = {}, {}, {}
        for row, (scene_id, name, _) in enumerate(scenes):
            self.ids[name], self.rows[name], self.spelling[name.casefold()] = scene_id, row, name
        self._pairs = None
        self.changed()

    @property
    def hierarchy(self) -> Hierarchy:
        if self._snapshot is None:
            if self._pairs is None:
                self._pairs = self._load_pairs()
            labels = {scene_id: name for name, scene_id in self.ids.items()}
            self._snapshot = Hierarchy(*self._pairs.view(), labels)
        return self._snapshot

    def admit_all(self, scenes: Iterable[tuple[str, int, int]], table: ClassTable) -> None:
        """New scenes (name, id, row) of `table`, their pairs added separately."""
        for name, scene_id, row in scenes:
            self.ids[name], self.rows[name], self.spelling[name.casefold()] = scene_id, row, name
        self.table = table

    def admit(
        self, name: str, scene_id: int, table: ClassTable, row: int, pairs: dict[Pair, float]
    ) -> None:
        self.admit_all([(name, scene_id, row)], table)
        self.add_pairs(pairs)

    def replace(self, name: str, table: ClassTable, row: int, pairs: dict[Pair, float]) -> None:
        """`name` with a new class (at `row` of `table`) and its new pairs."""
        self._drop_pairs(self.ids[name])
        self.rows[name], self.table = row, table
        self.add_pairs(pairs)
        self._compact_if_sparse()

    def evict(self, name: str) -> None:
        self.table = self.table.without_row(self.rows.pop(name))
        self._drop_pairs(self.ids.pop(name))
        del self.spelling[name.casefold()]
        self._compact_if_sparse()

    def relabel(self, old: str, new: str) -> None:
        scene_id, row = self.ids.pop(old), self.rows.pop(old)
        del self.spelling[old.casefold()]
        table, new_row = self.table.without_row(row).with_class(new, self.table.scene_class(row))
        self.ids[new], self.rows[new], self.spelling[new.casefold()] = scene_id, new_row, new
        self.table = table
        self.ids = dict(sorted(self.ids.items(), key=lambda item: item[1]))
        self.changed()  # pairs are kept by scene id: only the labels change

    def add_pairs(self, pairs: dict[Pair, float]) -> None:
        if self._pairs is not None and pairs:
            self._pairs.append(
                [self.ids[a] for a, _ in pairs],
                [self.ids[b] for _, b in pairs],
                list(pairs.values()),
            )
        self.changed()

    def changed(self) -> None:
        self._snapshot = None
        self.version += 1

    def name_of(self, scene_id: int) -> str:
        return next(name for name, i in self.ids.items() if i == scene_id)

    def _drop_pairs(self, scene_id: int) -> None:
        if self._pairs is not None:
            self._pairs.drop_involving(scene_id)
        self.changed()

    def _compact_if_sparse(self) -> None:
        """Drop dead rows once they outnumber the live ones (row indices are rebuilt)."""
        if self.table.rows > 64 and len(self.table) * 2 < self.table.rows:
            self.table = self.table.compacted()
            self.rows = {name: row for row, name in enumerate(self.table.names)}
