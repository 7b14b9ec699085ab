"""Undo: this robot's newest act taken back, one kind of act at a time.

A mixin of `SceneMemory` (memory/scene_memory.py), which provides the store, the view and the
write transaction. Each robot undoes only its own acts (those recorded before memories knew
robots are everyone's); another robot's later change to the same scene is never taken back
with it: then nothing changes and `MemoryConflictError` says who.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager
from dataclasses import dataclass
from typing import Any

from scenechat.memory import records
from scenechat.memory.errors import MemoryConflictError, SceneNameError
from scenechat.memory.knowledge_view import KnowledgeView
from scenechat.memory.store import Store
from scenechat.reasoner import pairs_with

Pair = tuple[str, str]


@dataclass(frozen=True, slots=True)
class Undone:
    """What `undo` reverted: the kind of act and the scene name(s) involved."""

    kind: str
    name: str
    other_name: str | None = None


class UndoActs:
    """What undo needs of the memory it is mixed into, and undo itself."""

    _db: Store
    _view: KnowledgeView
    robot: str
    changes_here: int

    _transaction: Callable[[], AbstractContextManager[None]]
    """One write transaction of the memory (SceneMemory's), under its writers' lock."""
    _write_block: Callable[[int, dict[Pair, float], Mapping[str, int]], None]
    """Store one scene's hierarchy block (SceneMemory's)."""

    def undo(self) -> Undone | None:
        """Revert this robot's last change (learn, widen, forget or rename); None when there is
        none. Another robot's later change to the same scene is not taken back with it: then
        nothing changes and `MemoryConflictError` says who."""
        with self._transaction():
            act = records.last_act(self._db, robot=self.robot)
            if act is None:
                return None
            act_id, kind, scene_id, payload = act
            others = records.later_robots(self._db, act_id, scene_id, robot=self.robot)
            if others:
                raise MemoryConflictError(
                    f"{', '.join(others)} changed that scene after my last change to it, so I "
                    "cannot take my change back alone"
                )
            undo = {
                "learn": self._undo_learn,
                "widen": self._undo_widen,
                "forget": self._undo_forget,
                "rename": self._undo_rename,
            }[kind]
            records.log_change(self._db, scene_id, effect=records.UNDONE[kind], robot=self.robot)
            done = undo(act_id, scene_id, payload)
        self.changes_here += 1
        return done

    # -- undo, one act at a time -----------------------------------------------------------
    def _undo_learn(self, act_id: int, scene_id: int, _: dict[str, Any]) -> Undone:
        name = self._view.name_of(scene_id)
        with self._transaction():
            self._db.execute("DELETE FROM scenes WHERE id = ?", (scene_id,))
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._view.evict(name)
        return Undone("learn", name)

    def _undo_widen(self, act_id: int, scene_id: int, payload: dict[str, Any]) -> Undone:
        name = self._view.name_of(scene_id)
        previous = records.class_of(payload["previous"])
        table, row = self._view.table.without_row(self._view.rows[name]).with_class(name, previous)
        pairs = pairs_with(table, row)
        with self._transaction():
            records.write_class(self._db, scene_id, previous, replace=True)
            self._db.execute("DELETE FROM examples WHERE id = ?", (payload["example"],))
            self._write_block(scene_id, pairs, self._view.ids)
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._view.replace(name, table, row, pairs)
        return Undone("widen", name)

    def _undo_forget(self, act_id: int, scene_id: int, _: dict[str, Any]) -> Undone:
        (name,) = self._db.execute("SELECT name FROM scenes WHERE id = ?", (scene_id,)).fetchone()
        if name.casefold() in self._view.spelling:
            raise SceneNameError(
                f"a scene called {self._view.spelling[name.casefold()]!r} exists now, so "
                f"{name!r} cannot come back; rename that one first"
            )
        scene_class = records.read_class(self._db, scene_id)
        table, row = self._view.table.with_class(name, scene_class)
        pairs = pairs_with(table, row)
        with self._transaction():
            self._db.execute("UPDATE scenes SET forgotten = 0 WHERE id = ?", (scene_id,))
            self._write_block(scene_id, pairs, self._view.ids | {name: scene_id})
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._view.admit(name, scene_id, table, row, pairs)
        return Undone("forget", name)

    def _undo_rename(self, act_id: int, scene_id: int, payload: dict[str, Any]) -> Undone:
        current, previous = self._view.name_of(scene_id), str(payload["from"])
        taken = self._view.spelling.get(previous.casefold())
        if taken is not None and taken != current:
            raise SceneNameError(f"a scene called {taken!r} exists now; rename that one first")
        with self._transaction():
            self._db.execute("UPDATE scenes SET name = ? WHERE id = ?", (previous, scene_id))
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._view.relabel(current, previous)
        return Undone("rename", previous, current)
