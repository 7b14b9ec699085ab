"""Learned scenes, kept in a database so that nothing the robot says it learned is ever lost.

Every change (learning a scene, widening it with another example, forgetting, renaming, undoing)
is one transaction, committed before the method returns, so the robot may only say "I learned"
once it is stored: in an SQLite file (`synchronous=FULL`, WAL) on this machine, or on a
PostgreSQL server that several robots share (memory/store.py chooses by the location). Opening
never writes to an existing SQLite file that is not a scenechat memory.

The reasoner's view (a `ClassTable` and the sparse hierarchy) is kept in step with the store and
updated incrementally: one class against all others per change, never the whole hierarchy. What
other robots (or other processes) changed is read from the store's `changes` rows after the last
one this view saw, before every turn (`refresh`) and under the write lock before every change,
and applied scene by scene: a scene with a new class takes its newest block of pairs, which was
computed against every scene live at that moment.

Forgetting only marks a scene, so undo can bring it back, and its pairs leave the hierarchy.
Undo takes back this robot's own newest act, and refuses when another robot changed that scene
after it.
"""

from __future__ import annotations

import socket
from collections import ChainMap
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from scenechat.memory import records
from scenechat.memory.errors import MemoryUnavailableError, SceneNameError, UnknownSceneError
from scenechat.memory.knowledge_view import KnowledgeView
from scenechat.memory.memory_file import MemorySettings, read_settings
from scenechat.memory.pair_blocks import drop_blocks, newest_block, write_block
from scenechat.memory.pair_buffer import PairBuffer
from scenechat.memory.scene_names import checked_name
from scenechat.memory.store import Store, open_store
from scenechat.memory.undo_acts import UndoActs
from scenechat.reasoner import (
    ClassTable,
    Hierarchy,
    ScenechatError,
    SceneClass,
    SceneIndividual,
    check_fuzziness,
    check_threshold,
    generalised_class,
    learn_class,
    pairs_with,
)

Pair = tuple[str, str]


MAX_CHANGES_APPLIED = 500
"""More scenes changed than this since the view was last brought up to date (a robot that
was away a long time): reading everything anew is then quicker than applying each."""


def default_robot() -> str:
    """Who speaks to the memory when `--robot` is not given: this machine's host name."""
    return socket.gethostname() or "robot"


class SceneMemory(UndoActs):
    """The durable store of learned scenes, with the reasoner's view of them kept in step."""

    def __init__(self, store: Store, *, robot: str) -> None:
        self._db = store
        self.location = store.location
        """Where the memory is, fit to show a person (a server's password masked)."""
        self.robot = robot
        """Who this memory's changes are recorded as made by."""
        self.stored_settings = read_settings(store)
        self.settings = self.stored_settings
        self._view = KnowledgeView(self._stored_pairs)
        self.upgrade_backup: Path | None = store.upgrade_backup
        """Where the file was copied before this open upgraded it to the current schema."""
        self.changes_here = 0
        """How many changes (and undos) were made through this object."""
        self._seen_change = 0
        self._stale = False
        self._load()

    @classmethod
    def open(
        cls,
        path: str | Path,
        *,
        fuzziness: float | None = None,
        threshold: float | None = None,
        robot: str | None = None,
    ) -> SceneMemory:
        """Open (or create) the memory at `path`: an SQLite file, `:memory:` (keeps nothing
        after the session) or a `postgresql://` URI of a server several robots share.

        A new memory stores the fuzziness and threshold it is created with (defaults when not
        given). An existing memory keeps its stored values; values given here apply to this
        session only (new classes are learned with the session's fuzziness, recognition uses
        its threshold) and `overridden()` says so, for the person to be told. `robot` names
        who teaches through this memory (default: the host name).
        """
        if fuzziness is not None:
            check_fuzziness(fuzziness)
        if threshold is not None:
            check_threshold(threshold)
        defaults = MemorySettings()
        store = open_store(
            str(path),
            MemorySettings(
                defaults.fuzziness if fuzziness is None else fuzziness,
                defaults.threshold if threshold is None else threshold,
            ),
        )
        try:
            memory = cls(store, robot=robot if robot is not None else default_robot())
        except BaseException:
            store.close()
            raise
        stored = memory.stored_settings
        memory.settings = MemorySettings(
            stored.fuzziness if fuzziness is None else fuzziness,
            stored.threshold if threshold is None else threshold,
        )
        return memory

    def overridden(self) -> list[str]:
        """What this session uses differently from what the memory stores."""
        notes = []
        for name in ("fuzziness", "threshold"):
            stored, used = getattr(self.stored_settings, name), getattr(self.settings, name)
            if stored != used:
                notes.append(f"{name} {used:g} for this session (the memory stores {stored:g})")
        return notes

    def close(self) -> None:
        self._db.close()

    # -- reading -------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._view.ids)

    def names(self) -> tuple[str, ...]:
        """Learned scene names, in the order they were first taught."""
        return self._view.names()

    def resolve(self, name: str) -> str:
        """The stored spelling of `name` (names match regardless of case)."""
        try:
            return self._view.spelling[name.casefold()]
        except KeyError:
            raise UnknownSceneError(f"I don't know a scene called {name!r}") from None

    def scene_class(self, name: str) -> SceneClass:
        return self._view.table.scene_class(self._view.rows[self.resolve(name)])

    def examples(self, name: str) -> list[SceneIndividual]:
        """Every example taught for `name`, oldest first (read from the store on demand)."""
        scene_id = self._view.ids[self.resolve(name)]
        rows = self._db.execute(
            "SELECT e.id, f.feature, f.count FROM examples e JOIN example_features f "
            "ON f.example_id = e.id WHERE e.scene_id = ? ORDER BY e.id",
            (scene_id,),
        ).fetchall()
        grouped: dict[int, dict[str, float]] = {}
        for example_id, feature, count in rows:
            grouped.setdefault(example_id, {})[feature] = count
        return [SceneIndividual.of(counts) for counts in grouped.values()]

    def taught_by(self, name: str) -> tuple[str, str]:
        """(robot, when in ISO 8601 UTC) that first taught the scene `name`."""
        robot, at = self._db.execute(
            "SELECT robot, taught_at FROM scenes WHERE id = ?",
            (self._view.ids[self.resolve(name)],),
        ).fetchone()
        return str(robot), str(at)

    @property
    def store(self) -> Store:
        """The database under this memory (for tools that read its rows, like the copy)."""
        return self._db

    @property
    def table(self) -> ClassTable:
        return self._view.table

    @property
    def hierarchy(self) -> Hierarchy:
        """A snapshot of the hierarchy; the stored pairs are read on the first call."""
        return self._view.hierarchy

    @property
    def version(self) -> int:
        """Counts the changes seen through this object, so observers can tell what changed."""
        return self._view.version

    # -- changing ------------------------------------------------------------------------
    def learn(self, name: str, example: SceneIndividual) -> SceneClass:
        """Learn a new scene `name` from `example`; returns once the transaction committed."""
        return self.learn_many([(name, example)])[0]

    def learn_many(self, scenes: Iterable[tuple[str, SceneIndividual]]) -> list[SceneClass]:
        """Learn several new scenes in one transaction (an import): as if learned one by one.

        All or nothing: if any name is taken or any example cannot define a class, nothing is
        learned. Each scene is its own act, so undo takes them back one at a time.
        """
        todo = list(scenes)
        with self._transaction():
            table, new_pairs, learned = self._view.table, {}, []
            spelling = ChainMap({}, self._view.spelling)  # the batch's names over the view's
            for name, example in todo:
                checked_name(name)
                if name.casefold() in spelling:
                    raise SceneNameError(f"a scene called {spelling[name.casefold()]!r} exists")
                spelling[name.casefold()] = name
                scene_class = learn_class(example, fuzziness=self.settings.fuzziness)
                table, row = table.with_class(name, scene_class)
                pairs = pairs_with(table, row)  # against every scene live, the batch's so far too
                new_pairs.update(pairs)
                learned.append((name, example, scene_class, row, pairs))
            ids = ChainMap({}, self._view.ids)  # not a copy: at 100,000 scenes that costs
            for name, example, scene_class, _, pairs in learned:
                ids[name] = records.insert_scene(
                    self._db, name, fuzziness=self.settings.fuzziness, robot=self.robot
                )
                records.write_class(self._db, ids[name], scene_class)
                records.insert_example(self._db, ids[name], example)
                self._write_block(ids[name], pairs, ids)
                self._log("learn", ids[name], {})
        self._view.admit_all([(name, ids[name], row) for name, _, _, row, _ in learned], table)
        self._view.add_pairs(new_pairs)
        self.changes_here += len(learned)
        return [scene_class for _, _, scene_class, _, _ in learned]

    def widened(self, name: str, example: SceneIndividual) -> SceneClass:
        """The class `name` would become if `example` were taught for it too (nothing changes)."""
        return generalised_class([*self.examples(name), example], fuzziness=self.settings.fuzziness)

    def widen(self, name: str, example: SceneIndividual) -> SceneClass:
        """Teach one more example for `name`: its class becomes the one that covers them all."""
        with self._transaction():
            stored = self.resolve(name)
            scene_class = self.widened(stored, example)
            previous = self.scene_class(stored)
            scene_id = self._view.ids[stored]
            table, row = self._view.table.without_row(self._view.rows[stored]).with_class(
                stored, scene_class
            )
            pairs = pairs_with(table, row)
            records.write_class(self._db, scene_id, scene_class, replace=True)
            example_id = records.insert_example(self._db, scene_id, example)
            self._write_block(scene_id, pairs, self._view.ids)
            self._log(
                "widen", scene_id, {"previous": records.triples(previous), "example": example_id}
            )
        self._view.replace(stored, table, row, pairs)
        self.changes_here += 1
        return scene_class

    def forget(self, name: str) -> str:
        """Forget the scene `name` (any case); returns the stored spelling once committed."""
        with self._transaction():
            stored = self.resolve(name)
            scene_id = self._view.ids[stored]
            self._db.execute("UPDATE scenes SET forgotten = 1 WHERE id = ?", (scene_id,))
            drop_blocks(self._db, scene_id)
            self._log("forget", scene_id, {})
        self._view.evict(stored)
        self.changes_here += 1
        return stored

    def rename(self, name: str, new_name: str) -> tuple[str, str]:
        """Rename a scene; returns (old, new) once committed. Degrees do not change."""
        with self._transaction():
            old = self.resolve(name)
            checked_name(new_name)
            taken = self._view.spelling.get(new_name.casefold())
            if taken is not None and taken != old:
                raise SceneNameError(f"a scene called {taken!r} exists already")
            scene_id = self._view.ids[old]
            self._db.execute("UPDATE scenes SET name = ? WHERE id = ?", (new_name, scene_id))
            self._log("rename", scene_id, {"from": old, "to": new_name})
        self._view.relabel(old, new_name)
        self.changes_here += 1
        return old, new_name

    # -- what the others changed -----------------------------------------------------------
    def refresh(self) -> bool:
        """Bring the view up to date with what other robots (or processes) changed since it
        was last; True if anything did. A lost connection (a server restarted) is made again
        first. Cheap when nothing changed: one small query, or for SQLite a pragma."""
        try:
            return self._refresh_once()
        except MemoryUnavailableError:
            if not self._db.reconnect_if_lost():
                raise
            return self._refresh_once()  # the server restarted between two turns

    def _refresh_once(self) -> bool:
        if not self._db.may_have_changed(self._seen_change) and not self._stale:
            return False
        with self._db.snapshot():
            return self._catch_up()

    def _catch_up(self) -> bool:
        """Apply the changes after the last one seen (inside a transaction of the caller's)."""
        if self._stale:
            self._load()
            return True
        news = records.changes_since(self._db, self._seen_change)
        if not news.effects:
            return False
        if len(news.effects) > MAX_CHANGES_APPLIED:
            self._load()
            return True
        self._seen_change = news.newest
        states = records.scene_states(self._db, news.effects)
        if not self._view.apply(news.effects, states, lambda i: newest_block(self._db, i)):
            self._load()  # names moved in a way one pass cannot follow: read everything
        return True

    # -- writing -------------------------------------------------------------------------
    @contextmanager
    def _transaction(self) -> Iterator[None]:
        """One write transaction, excluding every other writer, on an up-to-date view.

        Another robot may have changed the memory since we last read it: under the lock the
        view is brought up to date first, so what is computed here (names taken, hierarchy
        pairs against every live scene) is computed against what is really stored. Nested
        uses join the outer transaction.
        """
        if self._db.in_transaction:
            yield
            return
        self._db.reconnect_if_lost()
        try:
            with self._db.write():
                self._catch_up()
                yield
                seen = records.last_change(self._db)
        except ScenechatError:
            raise  # refused before anything changed, or not committed: nothing was stored
        except BaseException:
            self._stale = True  # anything else: read the memory again before trusting it
            raise
        self._seen_change = max(self._seen_change, seen)  # after the commit: ids are final

    def _log(self, kind: str, scene_id: int, payload: dict[str, Any]) -> None:
        records.log_act(self._db, kind, scene_id, payload, robot=self.robot)

    def _write_block(self, scene_id: int, pairs: dict[Pair, float], ids: Mapping[str, int]) -> None:
        """The scene's pairs against every live scene, superseding its older block."""
        sub = [ids[a] for a, _ in pairs]
        sup = [ids[b] for _, b in pairs]
        write_block(self._db, scene_id, sub, sup, list(pairs.values()))

    # -- reading the store ---------------------------------------------------------------
    def _stored_pairs(self) -> PairBuffer:
        with self._db.snapshot():
            return PairBuffer.load(self._db)

    def _load(self) -> None:
        with self._db.snapshot():
            self._seen_change = records.last_change(self._db)
            self._view.reset_to(*self._db.live_table())
        self._stale = False
