"""Learned scenes, kept in SQLite so that nothing the robot says it learned is ever lost.

Every change (learning a scene, widening it with another example, forgetting, renaming, undoing)
is one transaction, committed with `synchronous=FULL` in WAL mode before the method returns, so
the robot may only say "I learned" once it is on disk. Opening never writes to an existing file:
a file that is not a scenechat memory is refused and left byte-for-byte as it was.

The reasoner's view (a `ClassTable` and the sparse hierarchy) is kept in step with the file and
updated incrementally: one class against all others per change, never the whole hierarchy.

The file itself (schema, checks before opening, upgrades) is memory/memory_file.py;
forgetting only marks a scene, so undo can bring it back, and its pairs leave the hierarchy.
"""

from __future__ import annotations

import datetime as dt
import json
import sqlite3
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from scenechat.memory.errors import (
    MemoryFileError,
    MemoryInUseError,
    SceneNameError,
    UnknownSceneError,
)
from scenechat.memory.memory_file import (
    MemorySettings,
    connect,
    prepare,
    read_settings,
)
from scenechat.memory.pair_blocks import drop_blocks, write_block
from scenechat.memory.pair_buffer import PairBuffer
from scenechat.memory.scene_names import checked_name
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


@dataclass(frozen=True, slots=True)
class Undone:
    """What `undo` reverted: the kind of act and the scene name(s) involved."""

    kind: str
    name: str
    other_name: str | None = None


class SceneMemory:
    """The durable store of learned scenes, with the reasoner's view of them kept in step."""

    def __init__(self, connection: sqlite3.Connection, *, location: str) -> None:
        self._db = connection
        self.location = location
        self.stored_settings = read_settings(connection)
        self.settings = self.stored_settings
        self._ids: dict[str, int] = {}  # live name -> scene id, in id order
        self._rows: dict[str, int] = {}  # live name -> table row
        self._spelling: dict[str, str] = {}  # casefolded name -> stored name
        self._table = ClassTable.empty()
        self._pairs: PairBuffer | None = None  # read from the file on first use
        self._snapshot: Hierarchy | None = None
        self.version = 0
        """Counts the changes made through this object, so observers can tell what changed."""
        self.upgrade_backup: Path | None = None
        """Where the file was copied before this open upgraded it to the current schema."""
        self._load()

    @classmethod
    def open(
        cls, path: str | Path, *, fuzziness: float | None = None, threshold: float | None = None
    ) -> SceneMemory:
        """Open (or create) the memory at `path`; `:memory:` keeps nothing after the session.

        A new memory stores the fuzziness and threshold it is created with (defaults when not
        given). An existing memory keeps its stored values; values given here apply to this
        session only (new classes are learned with the session's fuzziness, recognition uses
        its threshold) and `overridden()` says so, for the person to be told.
        """
        if fuzziness is not None:
            check_fuzziness(fuzziness)
        if threshold is not None:
            check_threshold(threshold)
        location = str(path)
        connection = connect(location)
        try:
            defaults = MemorySettings()
            backup = prepare(
                connection,
                location,
                MemorySettings(
                    defaults.fuzziness if fuzziness is None else fuzziness,
                    defaults.threshold if threshold is None else threshold,
                ),
            )
            memory = cls(connection, location=location)
            memory.upgrade_backup = backup
        except BaseException:
            connection.close()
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
        return len(self._ids)

    def names(self) -> tuple[str, ...]:
        """Learned scene names, in the order they were first taught."""
        return tuple(sorted(self._ids, key=self._ids.__getitem__))

    def resolve(self, name: str) -> str:
        """The stored spelling of `name` (names match regardless of case)."""
        try:
            return self._spelling[name.casefold()]
        except KeyError:
            raise UnknownSceneError(f"I don't know a scene called {name!r}") from None

    def scene_class(self, name: str) -> SceneClass:
        return self._table.scene_class(self._rows[self.resolve(name)])

    def examples(self, name: str) -> list[SceneIndividual]:
        """Every example taught for `name`, oldest first (read from the file on demand)."""
        scene_id = self._ids[self.resolve(name)]
        rows = self._db.execute(
            "SELECT e.id, f.feature, f.count FROM examples e JOIN example_features f "
            "ON f.example_id = e.id WHERE e.scene_id = ? ORDER BY e.id",
            (scene_id,),
        ).fetchall()
        grouped: dict[int, dict[str, float]] = {}
        for example_id, feature, count in rows:
            grouped.setdefault(example_id, {})[feature] = count
        return [SceneIndividual.of(counts) for counts in grouped.values()]

    @property
    def table(self) -> ClassTable:
        return self._table

    @property
    def hierarchy(self) -> Hierarchy:
        """A snapshot of the hierarchy; the stored pairs are read on the first call."""
        if self._snapshot is None:
            if self._pairs is None:
                self._pairs = PairBuffer.load(self._db)
            labels = {scene_id: name for name, scene_id in self._ids.items()}
            self._snapshot = Hierarchy(*self._pairs.view(), labels)
        return self._snapshot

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
            table, new_pairs, learned = self._table, {}, []
            spelling = dict(self._spelling)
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
            ids = dict(self._ids)
            for name, example, scene_class, _, pairs in learned:
                ids[name] = self._insert_scene(name)
                self._write_class(ids[name], scene_class)
                self._insert_example(ids[name], example)
                self._write_block(ids[name], pairs, ids)
                self._log("learn", ids[name], {})
        for name, _, _, row, _ in learned:
            self._ids[name], self._rows[name], self._spelling[name.casefold()] = (
                ids[name],
                row,
                name,
            )
        self._table = table
        self._add_pairs(new_pairs)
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
            scene_id = self._ids[stored]
            table, row = self._table.without_row(self._rows[stored]).with_class(stored, scene_class)
            pairs = pairs_with(table, row)
            self._write_class(scene_id, scene_class, replace=True)
            example_id = self._insert_example(scene_id, example)
            self._write_block(scene_id, pairs, self._ids)
            self._log("widen", scene_id, {"previous": _triples(previous), "example": example_id})
        self._replace(stored, table, row, pairs)
        return scene_class

    def forget(self, name: str) -> str:
        """Forget the scene `name` (any case); returns the stored spelling once committed."""
        with self._transaction():
            stored = self.resolve(name)
            scene_id = self._ids[stored]
            self._db.execute("UPDATE scenes SET forgotten = 1 WHERE id = ?", (scene_id,))
            drop_blocks(self._db, scene_id)
            self._log("forget", scene_id, {})
        self._evict(stored)
        return stored

    def rename(self, name: str, new_name: str) -> tuple[str, str]:
        """Rename a scene; returns (old, new) once committed. Degrees do not change."""
        with self._transaction():
            old = self.resolve(name)
            checked_name(new_name)
            taken = self._spelling.get(new_name.casefold())
            if taken is not None and taken != old:
                raise SceneNameError(f"a scene called {taken!r} exists already")
            scene_id = self._ids[old]
            self._db.execute("UPDATE scenes SET name = ? WHERE id = ?", (new_name, scene_id))
            self._log("rename", scene_id, {"from": old, "to": new_name})
        self._relabel(old, new_name)
        return old, new_name

    def undo(self) -> Undone | None:
        """Revert the last change (learn, widen, forget or rename); None when there is none."""
        with self._transaction():
            row = self._db.execute(
                "SELECT id, kind, scene_id, payload FROM acts ORDER BY id DESC LIMIT 1"
            ).fetchone()
            if row is None:
                return None
            act_id, kind, scene_id, payload = row
            undo = getattr(self, f"_undo_{kind}")
            done: Undone = undo(act_id, scene_id, json.loads(payload))
        return done

    # -- undo, one act at a time -----------------------------------------------------------
    def _undo_learn(self, act_id: int, scene_id: int, _: dict[str, object]) -> Undone:
        name = self._name_of(scene_id)
        with self._transaction():
            self._db.execute("DELETE FROM scenes WHERE id = ?", (scene_id,))
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._evict(name)
        return Undone("learn", name)

    def _undo_widen(self, act_id: int, scene_id: int, payload: dict[str, object]) -> Undone:
        name = self._name_of(scene_id)
        previous = SceneClass.of({f: (a, b) for f, a, b in payload["previous"]})  # type: ignore[attr-defined]
        table, row = self._table.without_row(self._rows[name]).with_class(name, previous)
        pairs = pairs_with(table, row)
        with self._transaction():
            self._write_class(scene_id, previous, replace=True)
            self._db.execute("DELETE FROM examples WHERE id = ?", (payload["example"],))
            self._write_block(scene_id, pairs, self._ids)
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._replace(name, table, row, pairs)
        return Undone("widen", name)

    def _undo_forget(self, act_id: int, scene_id: int, _: dict[str, object]) -> Undone:
        (name,) = self._db.execute("SELECT name FROM scenes WHERE id = ?", (scene_id,)).fetchone()
        rows = self._db.execute(
            "SELECT feature, lower, upper FROM class_features WHERE scene_id = ?", (scene_id,)
        ).fetchall()
        scene_class = SceneClass.of({f: (a, b) for f, a, b in rows})
        table, row = self._table.with_class(name, scene_class)
        pairs = pairs_with(table, row)
        with self._transaction():
            self._db.execute("UPDATE scenes SET forgotten = 0 WHERE id = ?", (scene_id,))
            self._write_block(scene_id, pairs, self._ids | {name: scene_id})
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._admit(name, scene_id, table, row, pairs)
        return Undone("forget", name)

    def _undo_rename(self, act_id: int, scene_id: int, payload: dict[str, object]) -> Undone:
        current, previous = self._name_of(scene_id), str(payload["from"])
        with self._transaction():
            self._db.execute("UPDATE scenes SET name = ? WHERE id = ?", (previous, scene_id))
            self._db.execute("DELETE FROM acts WHERE id = ?", (act_id,))
        self._relabel(current, previous)
        return Undone("rename", previous, current)

    def refresh(self) -> bool:
        """Bring the view up to date if another process changed the file; True if it did."""
        return self._refresh_if_stale()

    def _refresh_if_stale(self) -> bool:
        if self._db.execute("PRAGMA data_version").fetchone()[0] == self._data_version:
            return False
        if self._db.in_transaction:
            self._reload()
        else:  # one read transaction, so every table is read at the same moment
            self._db.execute("BEGIN")
            try:
                self._reload()
            finally:
                self._db.execute("COMMIT")
        return True

    def _reload(self) -> None:
        self._ids, self._rows, self._spelling = {}, {}, {}
        self._pairs = None
        self._load()
        self._changed()

    # -- the in-memory view ----------------------------------------------------------------
    def _admit(
        self, name: str, scene_id: int, table: ClassTable, row: int, pairs: dict[Pair, float]
    ) -> None:
        self._ids[name], self._rows[name], self._spelling[name.casefold()] = scene_id, row, name
        self._table = table
        self._add_pairs(pairs)

    def _replace(self, name: str, table: ClassTable, row: int, pairs: dict[Pair, float]) -> None:
        self._drop_pairs(self._ids[name])
        self._rows[name], self._table = row, table
        self._add_pairs(pairs)
        self._compact_if_sparse()

    def _evict(self, name: str) -> None:
        self._table = self._table.without_row(self._rows.pop(name))
        self._drop_pairs(self._ids.pop(name))
        del self._spelling[name.casefold()]
        self._compact_if_sparse()

    def _relabel(self, old: str, new: str) -> None:
        scene_id, row = self._ids.pop(old), self._rows.pop(old)
        del self._spelling[old.casefold()]
        table, new_row = self._table.without_row(row).with_class(new, self._table.scene_class(row))
        self._ids[new], self._rows[new], self._spelling[new.casefold()] = scene_id, new_row, new
        self._table = table
        self._ids = dict(sorted(self._ids.items(), key=lambda item: item[1]))
        self._changed()  # pairs are kept by scene id: only the labels change

    def _add_pairs(self, pairs: dict[Pair, float]) -> None:
        if self._pairs is not None and pairs:
            self._pairs.append(
                [self._ids[a] for a, _ in pairs],
                [self._ids[b] for _, b in pairs],
                list(pairs.values()),
            )
        self._changed()

    def _changed(self) -> None:
        self._snapshot = None
        self.version += 1

    def _drop_pairs(self, scene_id: int) -> None:
        if self._pairs is not None:
            self._pairs.drop_involving(scene_id)
        self._changed()

    def _compact_if_sparse(self) -> None:
        """Drop dead rows once they outnumber the live ones (row indices are rebuilt)."""
        if self._table.rows > 64 and len(self._table) * 2 < self._table.rows:
            self._table = self._table.compacted()
            self._rows = {name: row for row, name in enumerate(self._table.names)}

    def _name_of(self, scene_id: int) -> str:
        return next(name for name, i in self._ids.items() if i == scene_id)

    # -- writing -------------------------------------------------------------------------
    @contextmanager
    def _transaction(self) -> Iterator[None]:
        """One write transaction, holding the file's write lock, on an up-to-date view.

        Another process may have changed the file since we last read it: under the lock, the
        view is brought up to date first (SQLite's data_version tells), so what is computed
        here (names taken, hierarchy pairs) is computed against what is really stored.
        Nested uses join the outer transaction.
        """
        if self._db.in_transaction:
            yield
            return
        with self._translated_errors(), self._locked():
            yield

    @contextmanager
    def _locked(self) -> Iterator[None]:
        try:
            with self._db:
                self._db.execute("BEGIN IMMEDIATE")
                self._refresh_if_stale()
                yield
        except ScenechatError:
            raise  # refused before anything changed: the view is still the file's
        except BaseException:
            self._data_version = -1  # anything else: read the file again before trusting it
            raise

    @contextmanager
    def _translated_errors(self) -> Iterator[None]:
        try:
            yield
        except sqlite3.OperationalError as error:
            if "locked" in str(error) or "busy" in str(error):
                raise MemoryInUseError(
                    f"memory {self.location} is in use by another scenechat; try again"
                ) from None
            raise MemoryFileError(f"memory {self.location}: cannot be written ({error})") from None

    def _insert_scene(self, name: str) -> int:
        cursor = self._db.execute(
            "INSERT INTO scenes (name, taught_at, fuzziness) VALUES (?, ?, ?)",
            (name, _now(), self.settings.fuzziness),
        )
        return int(cursor.lastrowid or 0)

    def _write_class(
        self, scene_id: int, scene_class: SceneClass, *, replace: bool = False
    ) -> None:
        if replace:
            self._db.execute("DELETE FROM class_features WHERE scene_id = ?", (scene_id,))
        self._db.executemany(
            "INSERT INTO class_features VALUES (?, ?, ?, ?)",
            [(scene_id, f, s.lower, s.upper) for f, s in scene_class.items()],
        )

    def _insert_example(self, scene_id: int, example: SceneIndividual) -> int:
        cursor = self._db.execute(
            "INSERT INTO examples (scene_id, taught_at) VALUES (?, ?)", (scene_id, _now())
        )
        example_id = int(cursor.lastrowid or 0)
        self._db.executemany(
            "INSERT INTO example_features VALUES (?, ?, ?)",
            [(example_id, f, c) for f, c in example.items()],
        )
        return example_id

    def _write_block(self, scene_id: int, pairs: dict[Pair, float], ids: dict[str, int]) -> None:
        """The scene's pairs against every live scene, superseding its older block."""
        sub = [ids[a] for a, _ in pairs]
        sup = [ids[b] for _, b in pairs]
        write_block(self._db, scene_id, sub, sup, list(pairs.values()))

    def _log(self, kind: str, scene_id: int, payload: dict[str, object]) -> None:
        self._db.execute(
            "INSERT INTO acts (kind, scene_id, payload, at) VALUES (?, ?, ?, ?)",
            (kind, scene_id, json.dumps(payload), _now()),
        )

    # -- reading the file ----------------------------------------------------------------
    def _load(self) -> None:
        self._data_version = self._db.execute("PRAGMA data_version").fetchone()[0]
        scenes = self._db.execute(
            "SELECT id, name FROM scenes WHERE forgotten = 0 ORDER BY id"
        ).fetchall()
        triples: dict[int, list[tuple[str, float, float]]] = {i: [] for i, _ in scenes}
        for scene_id, feature, lower, upper in self._db.execute(
            "SELECT c.scene_id, c.feature, c.lower, c.upper FROM class_features c "
            "JOIN scenes s ON s.id = c.scene_id WHERE s.forgotten = 0"
        ):
            triples[scene_id].append((feature, lower, upper))
        names = [name for _, name in scenes]
        self._table = ClassTable.from_rows(names, [triples[i] for i, _ in scenes])
        for row, (scene_id, name) in enumerate(scenes):
            self._ids[name], self._rows[name] = scene_id, row
            self._spelling[name.casefold()] = name


def _triples(scene_class: SceneClass) -> list[tuple[str, float, float]]:
    return [(f, s.lower, s.upper) for f, s in scene_class.items()]


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
