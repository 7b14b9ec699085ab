"""The SQLite store: one file (or `:memory:`) on this machine, the embedded default.

A write holds the file's write lock (`BEGIN IMMEDIATE`) for its whole transaction, committed
with `synchronous=FULL` in WAL mode; SQLite's `data_version` tells cheaply whether another
process wrote since we last looked. The file itself (schema, checks, upgrades) is
memory/memory_file.py.
"""

from __future__ import annotations

import sqlite3
import uuid
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from scenechat.memory import records
from scenechat.memory.errors import MemoryFileError, MemoryInUseError
from scenechat.memory.memory_file import MemorySettings, connect, prepare
from scenechat.reasoner import ClassTable


class SqliteStore:
    def __init__(self, connection: sqlite3.Connection, *, location: str) -> None:
        self._db = connection
        self.location = location
        self.upgrade_backup: Path | None = None
        self._data_version = -1
        self.token = ""

    @classmethod
    def open(cls, location: str, settings: MemorySettings) -> SqliteStore:
        connection = connect(location)
        try:
            backup = prepare(connection, location, settings)
        except BaseException:
            connection.close()
            raise
        store = cls(connection, location=location)
        store.upgrade_backup = backup
        return store

    @property
    def in_transaction(self) -> bool:
        return self._db.in_transaction

    def execute(self, sql: str, params: Sequence[Any] = (), /) -> sqlite3.Cursor:
        return self._db.execute(sql, params)

    def executemany(self, sql: str, rows: Sequence[Sequence[Any]], /) -> None:
        self._db.executemany(sql, rows)

    def insert(self, sql: str, params: Sequence[Any] = ()) -> int:
        return int(self._db.execute(sql, params).lastrowid or 0)

    @contextmanager
    def write(self) -> Iterator[None]:
        if self._db.in_transaction:
            yield
            return
        try:
            with self._db:
                self._db.execute("BEGIN IMMEDIATE")
                self.token = uuid.uuid4().hex
                yield
        except sqlite3.OperationalError as error:
            if "locked" in str(error) or "busy" in str(error):
                raise MemoryInUseError(
                    f"memory {self.location} is in use by another scenechat; try again"
                ) from None
            raise MemoryFileError(f"memory {self.location}: cannot be written ({error})") from None

    @contextmanager
    def snapshot(self) -> Iterator[None]:
        if self._db.in_transaction:
            yield
            return
        self._db.execute("BEGIN")
        try:
            yield
        finally:
            self._db.execute("COMMIT")

    def may_have_changed(self, seen_change: int) -> bool:  # noqa: ARG002 - the pragma tells
        version = int(self._db.execute("PRAGMA data_version").fetchone()[0])
        changed, self._data_version = version != self._data_version, version
        return changed

    def live_table(self) -> tuple[list[int], ClassTable]:
        scenes = records.live_classes(self)
        table = ClassTable.from_rows([n for _, n, _ in scenes], [c for _, _, c in scenes])
        return [i for i, _, _ in scenes], table

    def reconnect_if_lost(self) -> bool:
        return False  # a file cannot go away between two turns the way a server can

    def close(self) -> None:
        self._db.close()
