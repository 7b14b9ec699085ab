"""What `SceneMemory` needs of a database: one interface, an SQLite and a PostgreSQL store.

The memory's logic (names, classes, the hierarchy, undo) is written once against this
interface, in SQL both databases read alike (`?` placeholders; the PostgreSQL store turns them
into psycopg's). What differs is behind it: how a connection is made and checked, how a write
transaction excludes the other writers, and how a store learns that others changed it.

`open_store` chooses by the location: `postgresql://` or `postgres://` is a server (psycopg is
imported only then), anything else an SQLite file or `:memory:`.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from contextlib import AbstractContextManager
from typing import Any, Protocol

from scenechat.memory.database import Rows
from scenechat.memory.memory_file import MemorySettings
from scenechat.reasoner import ClassTable

POSTGRES_PREFIXES = ("postgresql://", "postgres://")


_USERINFO_PASSWORD = re.compile(r"^(postgres(?:ql)?://[^/@:?#]*):[^@/?#]*@")
_QUERY_PASSWORD = re.compile(r"([?&]password=)[^&#]*")
_KEYWORDS = re.compile(r"^\s*(host|hostaddr|dbname|user|port|service|password)\s*=")
_KEYWORD_PASSWORD = re.compile(r"(\bpassword\s*=\s*)('(?:[^'\\]|\\.)*'|\S*)")


def is_server(location: str) -> bool:
    """Whether `location` names a PostgreSQL server rather than an SQLite file: a libpq URI
    (`postgresql://`, `postgres://`) or a libpq key=value string (`host=/run/pg dbname=x`)."""
    return location.startswith(POSTGRES_PREFIXES) or _KEYWORDS.match(location) is not None


def masked(location: str) -> str:
    """`location` fit to show or record: a server URI's password (in its user part or its
    `password=` parameter) replaced by `***`. Other locations are returned as they are."""
    if not is_server(location):
        return location
    if not location.startswith(POSTGRES_PREFIXES):
        return _KEYWORD_PASSWORD.sub(r"\1***", location)
    return _QUERY_PASSWORD.sub(r"\1***", _USERINFO_PASSWORD.sub(r"\1:***@", location))


class Store(Protocol):
    """An open memory database, its schema checked (and created or upgraded) already."""

    location: str
    """Where it is, fit to show a person: a server's password is masked."""
    upgrade_backup: Any
    """Where an SQLite file was copied before this open upgraded it, else None."""

    @property
    def in_transaction(self) -> bool: ...

    def execute(self, sql: str, params: Sequence[Any] = (), /) -> Rows: ...

    def executemany(self, sql: str, rows: Sequence[Sequence[Any]], /) -> object: ...

    token: str
    """Names the current write transaction in the rows it adds to `changes`, so that a
    commit whose answer the connection lost can be looked for afterwards."""

    def insert(self, sql: str, params: Sequence[Any] = ()) -> int:
        """Run an INSERT into a table with an `id` column; the new row's id."""
        ...

    def write(self) -> AbstractContextManager[None]:
        """One write transaction that excludes every other writer of the memory until it
        commits (or, on an exception, rolls back); nested uses join the outer one."""
        ...

    def snapshot(self) -> AbstractContextManager[None]:
        """One read transaction: every statement in it sees the memory at the same moment."""
        ...

    def may_have_changed(self, seen_change: int) -> bool:
        """False only when nobody can have written since the change `seen_change` (a cheap
        check: one pragma, or one small query)."""
        ...

    def live_table(self) -> tuple[list[int], ClassTable]:
        """The ids of the live scenes, in teaching order, and their class table (rows in the
        same order): what opening reads, the bulk path of each store."""
        ...

    def reconnect_if_lost(self) -> bool:
        """Connect again if the connection was lost (a server restarted); True if it was."""
        ...

    def close(self) -> None: ...


def open_store(location: str, settings: MemorySettings) -> Store:
    """The store at `location`, created with `settings` if it is new."""
    if is_server(location):
        from scenechat.memory.postgres_store import PostgresStore  # noqa: PLC0415 - the extra

        return PostgresStore.open(location, settings)
    from scenechat.memory.sqlite_store import SqliteStore  # noqa: PLC0415 - symmetric

    return SqliteStore.open(location, settings)
