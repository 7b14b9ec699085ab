"""Learned scenes, kept in SQLite so that nothing the robot says it learned is ever lost.

Each teaching act is one transaction (the class, its example and its hierarchy pairs), committed
with `synchronous=FULL` in WAL mode before the robot may say "I learned". Opening never writes to
an existing file: a file that is not a scenechat memory is refused and left byte-for-byte as it
was. The hierarchy is stored sparsely (pairs with degree > 0) and updated one class at a time.

Schema (version 1):
    meta(key, value)                       application, schema_version, fuzziness, threshold
    scenes(id, name, taught_at, fuzziness)  one row per learned class; names unique, any case
    class_features(scene_id, feature, lower, upper)
    example_features(scene_id, feature, count)
    subsumptions(sub_id, sup_id, degree)   deg(sub ⊑ sup) > 0
"""

from __future__ import annotations

import datetime as dt
import sqlite3
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from dialogue.errors import MemoryFileError, MemoryInUseError, UnknownSceneError
from reasoner import (
    DEFAULT_FUZZINESS,
    DEFAULT_THRESHOLD,
    ClassTable,
    Hierarchy,
    SceneClass,
    SceneIndividual,
    Shoulder,
    check_fuzziness,
    check_threshold,
    extended,
    learn_class,
)

SCHEMA_VERSION = 1
APPLICATION_ID = 0x53434854  # "SCHT": marks the SQLite file as scenechat's
IN_MEMORY = ":memory:"
BUSY_TIMEOUT_MS = 5_000

_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE scenes (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE COLLATE NOCASE,
    taught_at TEXT NOT NULL,
    fuzziness REAL NOT NULL
);
CREATE TABLE class_features (
    scene_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    feature TEXT NOT NULL,
    lower REAL NOT NULL,
    upper REAL NOT NULL,
    PRIMARY KEY (scene_id, feature)
);
CREATE TABLE example_features (
    scene_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    feature TEXT NOT NULL,
    count REAL NOT NULL,
    PRIMARY KEY (scene_id, feature)
);
CREATE TABLE subsumptions (
    sub_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    sup_id INTEGER NOT NULL REFERENCES scenes(id) ON DELETE CASCADE,
    degree REAL NOT NULL,
    PRIMARY KEY (sub_id, sup_id)
);
"""


@dataclass(frozen=True, slots=True)
class MemorySettings:
    """phi used to learn new classes and theta used to call a scene recognised."""

    fuzziness: float = DEFAULT_FUZZINESS
    threshold: float = DEFAULT_THRESHOLD


@dataclass(frozen=True, slots=True)
class LearnedScene:
    """One learned class, with the example it was learned from."""

    name: str
    scene_class: SceneClass
    example: SceneIndividual


class SceneMemory:
    """The durable store of learned scenes, with the reasoner's view of them kept in step."""

    def __init__(self, connection: sqlite3.Connection, *, location: str) -> None:
        self._db = connection
        self.location = location
        self.stored_settings = _read_settings(connection)
        self.settings = self.stored_settings
        self._ids: dict[str, int] = {}
        self._scenes: dict[str, LearnedScene] = {}
        self._table = ClassTable.empty()
        self._hierarchy = Hierarchy()
        self._load()

    @classmethod
    def open(
        cls, path: str | Path, *, fuzziness: float | None = None, threshold: float | None = None
    ) -> SceneMemory:
        """Open (or create) the memory at `path`; `:memory:` keeps nothing after the session.

        A new memory stores the fuzziness and threshold it is created with (defaults when not
        given). An existing memory keeps its stored values; values given here apply to this
        session only (new classes are learned with the session's fuzziness) and the memory
        reports the difference through `overridden()`.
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
        """What this session uses differently from what the memory stores, for a notice."""
        notes = []
        for field in ("fuzziness", "threshold"):
            stored, used = getattr(self.stored_settings, field), getattr(self.settings, field)
            if stored != used:
                notes.append(f"{field} {used:g} for this session (the memory stores {stored:g})")
        return notes

    def close(self) -> None:
        self._db.close()

    # -- reading -------------------------------------------------------------------------
    def names(self) -> tuple[str, ...]:
        """Learned scene names, in the order they were taught."""
        return tuple(self._scenes)

    def scenes(self) -> Mapping[str, LearnedScene]:
        return dict(self._scenes)

    def resolve(self, name: str) -> str:
        """The stored spelling of `name` (names match regardless of case)."""
        for stored in self._scenes:
            if stored.casefold() == name.casefold():
                return stored
        raise UnknownSceneError(f"I don't know a scene called {name!r}")

    @property
    def table(self) -> ClassTable:
        return self._table

    @property
    def hierarchy(self) -> Hierarchy:
        return self._hierarchy

    # -- changing ------------------------------------------------------------------------
    def learn(self, name: str, example: SceneIndividual) -> LearnedScene:
        """Learn `name` from `example`; returns only after the transaction has committed."""
        scene_class = learn_class(example, fuzziness=self.settings.fuzziness)
        classes = {n: s.scene_class for n, s in self._scenes.items()} | {name: scene_class}
        table = ClassTable.from_classes(classes)
        hierarchy = extended(self._hierarchy, table, table.names.index(name))
        with self._transaction():
            scene_id = self._insert_scene(name, scene_class, example)
            ids = self._ids | {name: scene_id}
            self._db.executemany(
                "INSERT INTO subsumptions (sub_id, sup_id, degree) VALUES (?, ?, ?)",
                [(ids[a], ids[b], d) for (a, b), d in hierarchy.items() if name in (a, b)],
            )
        learned = LearnedScene(name, scene_class, example)
        self._ids[name] = scene_id
        self._scenes[name] = learned
        self._table, self._hierarchy = table, hierarchy
        return learned

    def forget(self, name: str) -> str:
        """Forget the scene `name` (any case); returns the stored spelling once committed."""
        stored = self.resolve(name)
        with self._transaction():
            self._db.execute("DELETE FROM scenes WHERE id = ?", (self._ids[stored],))
        del self._ids[stored], self._scenes[stored]
        self._table = ClassTable.from_classes({n: s.scene_class for n, s in self._scenes.items()})
        self._hierarchy = self._hierarchy.without(stored)
        return stored

    # -- internals -----------------------------------------------------------------------
    @contextmanager
    def _transaction(self) -> Iterator[None]:
        try:
            with self._db:
                self._db.execute("BEGIN IMMEDIATE")
                yield
        except sqlite3.OperationalError as error:
            if "locked" in str(error) or "busy" in str(error):
                raise MemoryInUseError(
                    f"memory {self.location} is in use by another scenechat; try again"
                ) from None
            raise MemoryFileError(f"memory {self.location}: cannot be written ({error})") from None

    def _insert_scene(self, name: str, scene_class: SceneClass, example: SceneIndividual) -> int:
        taught_at = dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
        cursor = self._db.execute(
            "INSERT INTO scenes (name, taught_at, fuzziness) VALUES (?, ?, ?)",
            (name, taught_at, self.settings.fuzziness),
        )
        scene_id = int(cursor.lastrowid or 0)
        self._db.executemany(
            "INSERT INTO class_features VALUES (?, ?, ?, ?)",
            [(scene_id, f, s.lower, s.upper) for f, s in scene_class.items()],
        )
        self._db.executemany(
            "INSERT INTO example_features VALUES (?, ?, ?)",
            [(scene_id, f, c) for f, c in example.items()],
        )
        return scene_id

    def _load(self) -> None:
        rows = self._db.execute("SELECT id, name FROM scenes ORDER BY id").fetchall()
        shoulders: dict[int, dict[str, Shoulder]] = {i: {} for i, _ in rows}
        for i, feature, lower, upper in self._db.execute("SELECT * FROM class_features"):
            shoulders[i][feature] = Shoulder(lower, upper)
        examples: dict[int, dict[str, float]] = {i: {} for i, _ in rows}
        for i, feature, count in self._db.execute("SELECT * FROM example_features"):
            examples[i][feature] = count
        for i, name in rows:
            self._ids[name] = i
            self._scenes[name] = LearnedScene(
                name, SceneClass.of(shoulders[i]), SceneIndividual.of(examples[i])
            )
        names = {i: n for n, i in self._ids.items()}
        self._table = ClassTable.from_classes({n: s.scene_class for n, s in self._scenes.items()})
        self._hierarchy = Hierarchy(
            {
                (names[a], names[b]): d
                for a, b, d in self._db.execute("SELECT sub_id, sup_id, degree FROM subsumptions")
            }
        )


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


def _prepare(connection: sqlite3.Connection, location: str, settings: MemorySettings) -> None:
    """Create the schema in a new memory, or check an existing one without writing to it."""
    try:
        application_id = connection.execute("PRAGMA application_id").fetchone()[0]
        version = connection.execute("PRAGMA user_version").fetchone()[0]
        tables = connection.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]
    except sqlite3.DatabaseError as error:
        raise MemoryFileError(
            f"memory {location}: is damaged or not a scenechat memory ({error}); it was left "
            "untouched"
        ) from None
    if tables == 0 and application_id == 0:
        _create(connection, settings)
        return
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
    _set_durable(connection)


def _create(connection: sqlite3.Connection, settings: MemorySettings) -> None:
    connection.execute("PRAGMA journal_mode = WAL")
    _set_durable(connection)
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


def _set_durable(connection: sqlite3.Connection) -> None:
    connection.execute("PRAGMA synchronous = FULL")


def _read_settings(connection: sqlite3.Connection) -> MemorySettings:
    meta = dict(connection.execute("SELECT key, value FROM meta").fetchall())
    try:
        return MemorySettings(float(meta["fuzziness"]), float(meta["threshold"]))
    except (KeyError, ValueError):
        return MemorySettings()
