"""The memory file: its schema, the checks before SQLite may touch it, and its upgrades.

Opening never writes to an existing file that is not a scenechat memory of a schema this
version reads: the SQLite header, the application id and the schema version are checked first,
through a read-only connection. An older schema is upgraded by the registered steps in one
transaction, after a copy of the file is kept beside it.

Schema (version 3):
    meta(key, value)                         application, schema_version, fuzziness, threshold
    scenes(id, name, taught_at, fuzziness, forgotten, robot)   live names unique in any case
    class_features(scene_id, feature, lower, upper)     the class as it stands
    examples(id, scene_id, taught_at)                   every example taught for a scene
    example_features(example_id, feature, count)
    pair_blocks(id, scene_id, sub, sup, degrees)        the hierarchy, one block per scene
    acts(id, kind, scene_id, payload, at, robot)   the undo log: learn, widen, forget, rename
    changes(id, scene_id, effect, robot, token, at)   what each commit changed, for the others

`robot` is who taught the scene or made the change (`--robot`, the host name by default);
undo takes back the newest act of this robot only. `changes` lets every open memory bring its
view up to date by reading only the rows after the last one it saw (memory/scene_memory.py).

The hierarchy is one block of packed arrays per scene (memory/pair_blocks.py), written
whenever a scene becomes live or its class changes. Schema 1 kept one row per pair; its
migration puts each pair in the block of the later-learned of its two scenes; schema 2 had no
robots (its scenes and acts migrate as taught by no one in particular, robot '') and no changes.
"""

from __future__ import annotations

import contextlib
import sqlite3
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from scenechat.memory.database import Executes
from scenechat.memory.errors import MemoryFileError
from scenechat.memory.pair_blocks import write_block
from scenechat.reasoner import DEFAULT_FUZZINESS, DEFAULT_THRESHOLD

SCHEMA_VERSION = 3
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
    forgotten INTEGER NOT NULL DEFAULT 0,
    robot TEXT NOT NULL DEFAULT ''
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
    at TEXT NOT NULL,
    robot TEXT NOT NULL DEFAULT ''
);
CREATE TABLE changes (
    id INTEGER PRIMARY KEY,
    scene_id INTEGER NOT NULL,
    effect TEXT NOT NULL,
    robot TEXT NOT NULL,
    token TEXT NOT NULL,
    at TEXT NOT NULL
);
"""


@dataclass(frozen=True, slots=True)
class MemorySettings:
    """phi used to learn new classes and theta used to call a scene recognised."""

    fuzziness: float = DEFAULT_FUZZINESS
    threshold: float = DEFAULT_THRESHOLD


def connect(location: str) -> sqlite3.Connection:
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


def prepare(connection: sqlite3.Connection, location: str, settings: MemorySettings) -> Path | None:
    """Create the schema in a new memory, or check an existing one without writing to it
    (unless it is of an older schema: then upgrade it). Returns the copy kept of an upgraded
    memory, for the person to be told."""
    application_id, _, tables = _identity(connection, location)
    if tables == 0 and application_id == 0:
        _create(connection, settings)
        return None
    _check_identity(connection, location)
    connection.execute("PRAGMA synchronous = FULL")
    return _migrate(connection, location)


def _migrate(connection: sqlite3.Connection, location: str) -> Path | None:
    """Upgrade an older memory to SCHEMA_VERSION, keeping a copy of it as it was."""
    _, version, _ = _identity(connection, location)
    if version >= SCHEMA_VERSION:
        return None
    backup = Path(f"{location}.schema{version}.bak")
    with contextlib.closing(sqlite3.connect(backup)) as copy:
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
    return backup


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


def read_settings(connection: Executes) -> MemorySettings:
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
    1: (  # the table written out as schema 2 has it: later schemas migrate from this one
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
    2: (
        "ALTER TABLE scenes ADD COLUMN robot TEXT NOT NULL DEFAULT ''",
        "ALTER TABLE acts ADD COLUMN robot TEXT NOT NULL DEFAULT ''",
        """CREATE TABLE changes (
            id INTEGER PRIMARY KEY,
            scene_id INTEGER NOT NULL,
            effect TEXT NOT NULL,
            robot TEXT NOT NULL,
            token TEXT NOT NULL,
            at TEXT NOT NULL
        )""",
    ),
}
"""What takes a memory from schema version k to k + 1 (SQL, or a function of the connection),
for every k below SCHEMA_VERSION; `open` upgrades an older memory in one transaction, after
copying it aside."""
