"""The reasoner's view of the stored scenes: names, the class table and the hierarchy.

`SceneMemory` changes the store first and this view second, one scene at a time, so the view
is always what the store holds, without reading it all again: a change costs one class
against all others, never the whole hierarchy. The stored hierarchy is read on first use.
Changes other robots made arrive as `apply`: each scene's stored state and newest pair block.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

import numpy as np

from scenechat.memory.pair_buffer import FloatArray, IntArray, PairBuffer
from scenechat.memory.records import SceneState, Triples
from scenechat.reasoner import ClassTable, Hierarchy

Pair = tuple[str, str]
Block = tuple[int, IntArray, IntArray, FloatArray]
"""A scene's newest block of pairs: (block id, sub ids, sup ids, degrees)."""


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
        self.by_id: dict[int, str] = {}
        """Scene id -> live name."""
        self._names: tuple[str, ...] | None = None
        self.table = ClassTable.empty()
        self._pairs: PairBuffer | None = None
        self._snapshot: Hierarchy | None = None
        self.version = 0

    def reset(self, scenes: list[tuple[int, str, Triples]]) -> None:
        """Everything anew from (scene id, name, class) rows, as the store holds them now."""
        table = ClassTable.from_rows([n for _, n, _ in scenes], [c for _, _, c in scenes])
        self.reset_to([i for i, _, _ in scenes], table)

    def reset_to(self, ids: list[int], table: ClassTable) -> None:
        """Everything anew: the live scenes' ids, in the order of `table`'s rows."""
        self.table = table
        self.ids, self.rows, self.spelling, self.by_id = {}, {}, {}, {}
        for row, (scene_id, name) in enumerate(zip(ids, table.names, strict=True)):
            self._enter(name, scene_id, row)
        self._names = None
        self._pairs = None
        self.changed()

    def names(self) -> tuple[str, ...]:
        """Live names in id (teaching) order, kept between changes (the reader compares them
        every turn)."""
        if self._names is None:
            self._names = tuple(sorted(self.ids, key=self.ids.__getitem__))
        return self._names

    def _enter(self, name: str, scene_id: int, row: int) -> None:
        self.ids[name], self.rows[name], self.spelling[name.casefold()] = scene_id, row, name
        self.by_id[scene_id] = name

    @property
    def hierarchy(self) -> Hierarchy:
        if self._snapshot is None:
            if self._pairs is None:
                self._pairs = self._load_pairs()
                self._pairs.keep_only(np.fromiter(self.by_id, dtype=np.int64))
            labels = {scene_id: name for name, scene_id in self.ids.items()}
            self._snapshot = Hierarchy(*self._pairs.view(), labels)
        return self._snapshot

    def admit_all(self, scenes: Iterable[tuple[str, int, int]], table: ClassTable) -> None:
        """New scenes (name, id, row) of `table`, their pairs added separately."""
        for name, scene_id, row in scenes:
            self._enter(name, scene_id, row)
        self.table = table
        self._names = None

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
        scene_id = self.ids.pop(name)
        del self.by_id[scene_id]
        self._drop_pairs(scene_id)
        del self.spelling[name.casefold()]
        self._names = None
        self._compact_if_sparse()

    def relabel(self, old: str, new: str) -> None:
        scene_id, row = self.ids.pop(old), self.rows.pop(old)
        del self.spelling[old.casefold()]
        table, new_row = self.table.without_row(row).with_class(new, self.table.scene_class(row))
        self._enter(new, scene_id, new_row)
        self.table = table
        self._names = None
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
        return self.by_id[scene_id]

    def apply(
        self,
        effects: Mapping[int, set[str]],
        states: Mapping[int, SceneState],
        block_of: Callable[[int], Block],
    ) -> bool:
        """What other robots changed: `effects` per scene id ("class", "name", "gone"), the
        scenes' stored `states` now (absent: deleted) and a reader of a scene's newest block.

        Scenes gone leave first; scenes with a new class come back in the order of their
        newest blocks, each taking its block's pairs against the scenes in the view (the
        newer of two blocks decides a pair, memory/pair_blocks.py); renamed scenes take their
        new names. False, with the view unusable, when the names cannot be followed in one
        pass (a name taken over by another scene): the caller then reads everything anew.
        """
        gone = [i for i in effects if (state := states.get(i)) is None or not state.live]
        for scene_id in gone:
            if scene_id in self.by_id:
                self.evict(self.by_id[scene_id])
        reclassed = [i for i in effects if "class" in effects[i] and i not in gone]
        blocks = {i: block_of(i) for i in reclassed}
        for scene_id in sorted(reclassed, key=lambda i: blocks[i][0]):
            if not self._readmit(scene_id, states[scene_id], blocks[scene_id]):
                return False
        for scene_id in effects:
            if scene_id in gone or scene_id in reclassed:
                continue
            state = states[scene_id]
            current = self.by_id.get(scene_id)
            if current is None:
                if not self._readmit(scene_id, state, block_of(scene_id)):
                    return False
            elif current != state.name:
                if self.spelling.get(state.name.casefold(), current) != current:
                    return False
                self.relabel(current, state.name)
        return True

    def _readmit(self, scene_id: int, state: SceneState, block: Block) -> bool:
        if scene_id in self.by_id:
            self.evict(self.by_id[scene_id])
        if state.name.casefold() in self.spelling:
            return False
        table, row = self.table.with_class(state.name, state.scene_class)
        self.admit_all([(state.name, scene_id, row)], table)
        _, sub, sup, degrees = block
        live = np.fromiter(self.by_id, dtype=np.int64, count=len(self.by_id))
        known = np.isin(sub, live) & np.isin(sup, live)
        if self._pairs is not None and known.any():
            self._pairs.append(sub[known].tolist(), sup[known].tolist(), degrees[known].tolist())
        self.changed()
        return True

    def _drop_pairs(self, scene_id: int) -> None:
        if self._pairs is not None:
            self._pairs.drop_involving(scene_id)
        self.changed()

    def _compact_if_sparse(self) -> None:
        """Drop dead rows once they outnumber the live ones (row indices are rebuilt)."""
        if self.table.rows > 64 and len(self.table) * 2 < self.table.rows:
            self.table = self.table.compacted()
            self.rows = {name: row for row, name in enumerate(self.table.names)}
