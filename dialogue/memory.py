"""Learned scenes, kept in SQLite so that nothing the robot says it learned is ever lost.

Every change (learning a scene, widening it with another example, forgetting, renaming, undoing)
is one transaction, committed with `synchronous=FULL` in WAL mode before the method returns, so
the robot may only say "I learned" once it is on disk. Opening never writes to an existing file:
a file that is not a scenechat memory is refused and left byte-for-byte as it was.

The reasoner's view (a `ClassTable` and the sparse hierarchy) is kept in step with the file and
updated incrementally: one class against all others per change, never the whole hierarchy.

Schema (version 2):
    meta(key, value)                         application, schema_version, fuzziness, threshold
    scenes(id, name, taught_at, fuzziness, forgotten)   live names unique in any case
    class_features(scene_id, feature, lower, upper)     the class as it stands
    examples(id, scene_id, taught_at)                   every example taught for a scene
    example_features(example_id, feature, count)
    pair_blocks(id, scene_id, sub, sup, degrees)        the hierarchy, one block per scene
    acts(id, kind, scene_id, payload, at)    the undo log: learn, widen, forget, rename
Forgetting only marks a scene (so undo can bring it back); its pairs leave the hierarchy.

The hierarchy is stored as one block of packed arrays per scene (dialogue/pair_blocks.py),
written whenever a scene becomes live or its class changes (learn, widen, undoing a widen or a
forgetting). Schema 1 kept one row per pair; its migration puts each pair in the block of the
later-learned of its two scenes.
"""

from __future__ import annotations

import datetime as dt
import json
import sqlite3
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from dialogue.errors import (
    MemoryFileError,
    MemoryInUseError,
    SceneNameError,
    UnknownSceneError,
)
from dialogue.pair_blocks import write_block
from dialogue.pair_buffer import PairBuffer
from reasoner import (
    DEFAULT_FUZZINESS,
    DEFAULT_THRESHOLD,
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

SCHEMA_VERSION = 2
Step = str | Callable[[sqlite3.Connection], None]
APPLICATION_ID = 0x53434854  # "SCHT": marks the SQLite file as scenechat's
IN_MEMORY = ":memory:"
BUSY_TIMEOUT_MS = 5_000

_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE scenes (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL,
    taught_at TEXT NOT NULL,
    fuzziness REAL NOT NULL,
    forgotten INTEGER NOT NULL DEFAULT 0
);
CREATE UNIQUE INDEX scenes_live_name ON scenes (name COLLATE NOCASE) WHERE forgotten = 0;
CREATE TABLE class_features (
    scene_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    feature TEXT NOT NULL,
    lower REAL NOT NULL,
    upper REAL NOT NULL,
    PRIMARY KEY (scene_id, feature)
) WITHOUT ROWID;
CREATE TABLE examples (
    id INTEGER PRIMARY KEY,
    scene_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    taught_at TEXT NOT NULL
);
CREATE INDEX examples_scene ON examples (scene_id);
CREATE TABLE example_features (
    example_id INTEGER NOT NULL REFERENCES examples(id) ON DELETE CASCADE,
    feature TEXT NOT NULL,
    count REAL NOT NULL,
    PRIMARY KEY (example_id, feature)
) WITHOUT ROWID;
CREATE TABLE pair_blocks (
    id INTEGER PRIMARY KEY,
    scene_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    sub BLOB NOT NULL,
    sup BLOB NOT NULL,
    degrees BLOB NOT NULL
);
CREATE INDEX pair_blocks_scene ON pair_blocks (scene_id);
CREATE TABLE acts (
    id INTEGER PRIMARY KEY,
    kind TEXT NOT NULL,
    scene_id INTEGER NOT NULL,
    payload TEXT NOT NULL,
    at TEXT NOT NULL
);
"""

Pair = tuple[str, str]


@dataclass(frozen=True, slots=True)
class MemorySettings:
    """phi used to learn new classes and theta used to call a scene recognised."""

    fuzziness: float = DEFAULT_FUZZINESS
    threshold: float = DEFAULT_THRESHOLD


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
        self.stored_settings = _read_settings(connection)
        self.settings = self.stored_settings
        self._ids: dict[str, int] = {}  # live name -> scene id, in id order
        self._rows: dict[str, int] = {}  # live name -> table row
        self._spelling: dict[str, str] = {}  # casefolded name -> stored name
        self._table = ClassTable.empty()
        self._pairs: PairBuffer | None = None  # read from the file on first use
        self._snapshot: Hierarchy | None = None
        self.version = 0
        """Counts the changes made through this object, so observers can tell what changed."""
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
        connection = _connect(location)
        try:
            defaults = MemorySettings()
            _prepare(
                connection,
                location,
                MemorySettings(
                    defaults.fuzziness if fuzziness is None else fuzziness,
                    defaults.threshold if threshold is None else threshold,
                ),
            )
            memory = cls(connection, location=location)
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

    def last_act(self) -> tuple[str, str] | None:
        """(kind, scene name) of the act `undo` would revert, or None."""
        row = self._db.execute(
            "SELECT a.kind, s.name FROM acts a JOIN scenes s ON s.id = a.scene_id "
            "ORDER BY a.id DESC LIMIT 1"
        ).fetchone()
        return (row[0], row[1]) if row else None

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
            self._db.execute("DELETE FROM pair_blocks WHERE scene_id = ?", (scene_id,))
            self._log("forget", scene_id, {})
        self._evict(stored)
        return stored

    def rename(self, name: str, new_name: str) -> tuple[str, str]:
        """Rename a scene; returns (old, new) once committed. Degrees do not change."""
        with self._transaction():
            old = self.resolve(name)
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


def _connect(location: str) -> sqlite3.Connection:
    if location != IN_MEMORY:
        path = Path(location)
        if path.is_dir():
            raise MemoryFileError(f"memory {location}: is a directory; give a file path")
        if not path.parent.is_dir():
            raise MemoryFileError(
                f"memory {location}: folder {path.parent} does not exist; create it or choose "
                "another --memory path"
            )
        _check_header(path)
        if path.is_file() and path.stat().st_size > 0:
            _inspect_read_only(path, location)
    try:
        connection = sqlite3.connect(location, timeout=BUSY_TIMEOUT_MS / 1000, isolation_level=None)
    except sqlite3.Error as error:
        raise MemoryFileError(f"memory {location}: cannot be opened ({error})") from None
    connection.execute("PRAGMA foreign_keys = ON")
    return connection


def _check_header(path: Path) -> None:
    """Refuse a file that is not SQLite before SQLite itself could touch it."""
    try:
        with path.open("rb") as file:
            header = file.read(16)
    except FileNotFoundError:
        return
    except OSError as error:
        raise MemoryFileError(f"memory {path}: cannot be read ({error.strerror})") from None
    if header and header != b"SQLite format 3\x00":
        raise MemoryFileError(
            f"memory {path}: is not a scenechat memory (not an SQLite file); it was left "
            "untouched; choose another --memory path"
        )


def _inspect_read_only(path: Path, location: str) -> None:
    """Check an existing file through a read-only connection, which can never write to it.

    (Even an SQLite connection that only reads may fold a pending write-ahead log into the
    main file when it closes; a file we refuse must stay exactly as it was.)
    """
    try:
        inspector = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True)
    except sqlite3.Error as error:
        raise MemoryFileError(f"memory {location}: cannot be opened ({error})") from None
    try:
        _check_identity(inspector, location)
    finally:
        inspector.close()


def _identity(connection: sqlite3.Connection, location: str) -> tuple[int, int, int]:
    """(application id, schema version, number of tables) of an SQLite file."""
    try:
        application_id = connection.execute("PRAGMA application_id").fetchone()[0]
        version = connection.execute("PRAGMA user_version").fetchone()[0]
        tables = connection.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]
    except sqlite3.DatabaseError as error:
        raise MemoryFileError(
            f"memory {location}: is damaged or not a scenechat memory ({error}); it was left "
            "untouched"
        ) from None
    return int(application_id), int(version), int(tables)


def _prepare(connection: sqlite3.Connection, location: str, settings: MemorySettings) -> None:
    """Create the schema in a new memory, or check an existing one without writing to it."""
    application_id, _, tables = _identity(connection, location)
    if tables == 0 and application_id == 0:
        _create(connection, settings)
        return
    _check_identity(connection, location)
    connection.execute("PRAGMA synchronous = FULL")
    _migrate(connection, location)


def _migrate(connection: sqlite3.Connection, location: str) -> None:
    """Upgrade an older memory to SCHEMA_VERSION, keeping a copy of it as it was."""
    _, version, _ = _identity(connection, location)
    if version >= SCHEMA_VERSION:
        return
    backup = Path(f"{location}.schema{version}.bak")
    with sqlite3.connect(backup) as copy:
        connection.backup(copy)
    with connection:
        connection.execute("BEGIN IMMEDIATE")
        for step in range(version, SCHEMA_VERSION):
            for statement in MIGRATIONS[step]:
                if isinstance(statement, str):
                    connection.execute(statement)
                else:
                    statement(connection)
        connection.execute(
            "UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION),)
        )
        connection.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")


def _check_identity(connection: sqlite3.Connection, location: str) -> None:
    application_id, version, tables = _identity(connection, location)
    if tables == 0 and application_id == 0:
        return  # an empty SQLite file: it becomes a new memory
    if application_id != APPLICATION_ID:
        raise MemoryFileError(
            f"memory {location}: is an SQLite file of another program; it was left untouched; "
            "choose another --memory path"
        )
    if version > SCHEMA_VERSION:
        raise MemoryFileError(
            f"memory {location}: was written by a newer scenechat (schema {version}, this one "
            f"reads up to {SCHEMA_VERSION}); upgrade scenechat to open it"
        )
    missing = [v for v in range(version, SCHEMA_VERSION) if v not in MIGRATIONS]
    if missing:
        raise MemoryFileError(
            f"memory {location}: schema {version} is older than this scenechat can upgrade "
            f"(no migration from schema {missing[0]}); it was left untouched"
        )


def _create(connection: sqlite3.Connection, settings: MemorySettings) -> None:
    connection.execute("PRAGMA journal_mode = WAL")
    connection.execute("PRAGMA synchronous = FULL")
    with connection:
        connection.execute("BEGIN IMMEDIATE")
        for statement in _SCHEMA.split(";"):
            if statement.strip():
                connection.execute(statement)
        connection.executemany(
            "INSERT INTO meta VALUES (?, ?)",
            [
                ("application", "scenechat"),
                ("schema_version", str(SCHEMA_VERSION)),
                ("fuzziness", repr(settings.fuzziness)),
                ("threshold", repr(settings.threshold)),
            ],
        )
        connection.execute(f"PRAGMA application_id = {APPLICATION_ID}")
        connection.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")


def _read_settings(connection: sqlite3.Connection) -> MemorySettings:
    meta = dict(connection.execute("SELECT key, value FROM meta").fetchall())
    try:
        return MemorySettings(float(meta["fuzziness"]), float(meta["threshold"]))
    except (KeyError, ValueError):
        return MemorySettings()


def _blocks_from_rows(connection: sqlite3.Connection) -> None:
    """Schema 1 -> 2: each stored pair into the block of the later-learned of its scenes.

    Blocks are written in the order the scenes were learned, so that scene's block is the newer
    one, as the rule for reading them (see the module's docstring) requires.
    """
    live = [i for (i,) in connection.execute("SELECT id FROM scenes WHERE forgotten = 0")]
    blocks: dict[int, tuple[list[int], list[int], list[float]]] = {i: ([], [], []) for i in live}
    for sub, sup, degree in connection.execute("SELECT sub_id, sup_id, degree FROM subsumptions"):
        block = blocks.get(max(sub, sup))
        if block is not None:
            block[0].append(sub)
            block[1].append(sup)
            block[2].append(degree)
    for scene_id in sorted(blocks):
        write_block(connection, scene_id, *blocks[scene_id])


MIGRATIONS: dict[int, tuple[Step, ...]] = {
    1: (
        """CREATE TABLE pair_blocks (
            id INTEGER PRIMARY KEY,
            scene_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
            sub BLOB NOT NULL,
            sup BLOB NOT NULL,
            degrees BLOB NOT NULL
        )""",
        "CREATE INDEX pair_blocks_scene ON pair_blocks (scene_id)",
        _blocks_from_rows,
        "DROP TABLE subsumptions",
    ),
}
"""What takes a memory from schema version k to k + 1 (SQL, or a function of the connection),
for every k below SCHEMA_VERSION; `open` upgrades an older memory in one transaction, after
copying it aside."""
