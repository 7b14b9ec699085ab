"""The memory on a PostgreSQL server: its own schema `scenechat`, created, checked, upgraded.

The tables are the SQLite memory's (memory/memory_file.py), in PostgreSQL's types: ids are
`bigserial`, degrees `double precision`, the hierarchy's packed arrays `bytea` (stored without
compression: they are read whole and do not compress). Live names are unique regardless of
case by an index on `lower(name)`, which backs up the writers' lock (memory/postgres_store.py).

Creating, checking and upgrading happen under the same advisory lock as every write, so two
robots started at once against an empty database create the schema once. A schema called
`scenechat` that is not a memory (no `meta`, or another application in it) is refused and left
as it is; a newer schema version than this scenechat reads is refused too.
"""

from __future__ import annotations

from typing import Any

import psycopg

from scenechat.memory.errors import MemoryFileError
from scenechat.memory.memory_file import MemorySettings

SCHEMA = "scenechat"
SCHEMA_VERSION = 1
LOCK_KEY = 0x5343_4854
"""The advisory lock every writer of a memory holds for its transaction ("SCHT")."""

_TABLES = """
CREATE SCHEMA IF NOT EXISTS scenechat;
CREATE TABLE scenechat.meta (key text PRIMARY KEY, value text NOT NULL);
CREATE TABLE scenechat.scenes (
    id bigserial PRIMARY KEY,
    name text NOT NULL,
    taught_at text NOT NULL,
    fuzziness double precision NOT NULL,
    forgotten integer NOT NULL DEFAULT 0,
    robot text NOT NULL DEFAULT ''
);
CREATE UNIQUE INDEX scenes_live_name ON scenechat.scenes (lower(name)) WHERE forgotten = 0;
CREATE TABLE scenechat.class_features (
    scene_id bigint NOT NULL REFERENCES scenechat.scenes(id) ON DELETE CASCADE,
    feature text NOT NULL,
    lower double precision NOT NULL,
    upper double precision NOT NULL,
    PRIMARY KEY (scene_id, feature)
);
CREATE TABLE scenechat.examples (
    id bigserial PRIMARY KEY,
    scene_id bigint NOT NULL REFERENCES scenechat.scenes(id) ON DELETE CASCADE,
    taught_at text NOT NULL
);
CREATE INDEX examples_scene ON scenechat.examples (scene_id);
CREATE TABLE scenechat.example_features (
    example_id bigint NOT NULL REFERENCES scenechat.examples(id) ON DELETE CASCADE,
    feature text NOT NULL,
    count double precision NOT NULL,
    PRIMARY KEY (example_id, feature)
);
CREATE TABLE scenechat.pair_blocks (
    id bigserial PRIMARY KEY,
    scene_id bigint NOT NULL REFERENCES scenechat.scenes(id) ON DELETE CASCADE,
    sub bytea NOT NULL,
    sup bytea NOT NULL,
    degrees bytea NOT NULL
);
ALTER TABLE scenechat.pair_blocks ALTER COLUMN sub SET STORAGE EXTERNAL;
ALTER TABLE scenechat.pair_blocks ALTER COLUMN sup SET STORAGE EXTERNAL;
ALTER TABLE scenechat.pair_blocks ALTER COLUMN degrees SET STORAGE EXTERNAL;
CREATE INDEX pair_blocks_scene ON scenechat.pair_blocks (scene_id);
CREATE TABLE scenechat.acts (
    id bigserial PRIMARY KEY,
    kind text NOT NULL,
    scene_id bigint NOT NULL,
    payload text NOT NULL,
    at text NOT NULL,
    robot text NOT NULL DEFAULT ''
);
CREATE INDEX acts_robot ON scenechat.acts (robot, id);
CREATE INDEX acts_scene ON scenechat.acts (scene_id, id);
CREATE TABLE scenechat.changes (
    id bigserial PRIMARY KEY,
    scene_id bigint NOT NULL,
    effect text NOT NULL,
    robot text NOT NULL,
    token text NOT NULL,
    at text NOT NULL
);
CREATE INDEX changes_token ON scenechat.changes (token);
"""

MIGRATIONS: dict[int, tuple[str, ...]] = {}
"""What takes the schema from version k to k + 1, for every k below SCHEMA_VERSION; applied
in one transaction under the writers' lock (none yet: version 1 is the first)."""


def prepare(connection: psycopg.Connection[Any], settings: MemorySettings, location: str) -> None:
    """Create the schema in a database that has none, else check (and upgrade) it."""
    with connection.transaction():
        connection.execute("SELECT pg_advisory_xact_lock(%s)", (LOCK_KEY,))
        if _one(connection, "SELECT to_regclass('scenechat.meta')") is None:
            _refuse_foreign_schema(connection, location)
            _create(connection, settings)
            return
        meta = dict(connection.execute("SELECT key, value FROM scenechat.meta").fetchall())
        version = _checked_version(meta, location)
        for step in range(version, SCHEMA_VERSION):
            for statement in MIGRATIONS[step]:
                connection.execute(statement)
        if version < SCHEMA_VERSION:
            connection.execute(
                "UPDATE scenechat.meta SET value = %s WHERE key = 'schema_version'",
                (str(SCHEMA_VERSION),),
            )


def _refuse_foreign_schema(connection: psycopg.Connection[Any], location: str) -> None:
    if _one(connection, "SELECT count(*) FROM pg_tables WHERE schemaname = %s", SCHEMA):
        raise MemoryFileError(
            f"memory {location}: the database has a schema {SCHEMA!r} that is not a scenechat "
            "memory; it was left untouched; use another database"
        )


def _one(connection: psycopg.Connection[Any], sql: str, *params: Any) -> Any:
    """The one value a query of one row gives."""
    row = connection.execute(sql, params).fetchone()
    assert row is not None  # an aggregate or a function call: always one row
    return row[0]


def _checked_version(meta: dict[str, str], location: str) -> int:
    if meta.get("application") != "scenechat":
        raise MemoryFileError(
            f"memory {location}: schema {SCHEMA!r} belongs to another program; it was left "
            "untouched; use another database"
        )
    version = int(meta.get("schema_version", "0"))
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
    return version


def _create(connection: psycopg.Connection[Any], settings: MemorySettings) -> None:
    for statement in _TABLES.split(";"):
        if statement.strip():
            connection.execute(statement)
    with connection.cursor() as cursor:
        cursor.executemany(
            "INSERT INTO scenechat.meta VALUES (%s, %s)",
            [
                ("application", "scenechat"),
                ("schema_version", str(SCHEMA_VERSION)),
                ("fuzziness", repr(settings.fuzziness)),
                ("threshold", repr(settings.threshold)),
            ],
        )
