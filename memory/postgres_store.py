"""The PostgreSQL store: one server that several robots share (`--memory postgresql://...`).

Connections are libpq's: the URI gives the server, and the password comes from the URI,
`PGPASSWORD` or `~/.pgpass` as libpq reads them. The connection runs in autocommit, so a robot
between two turns holds no transaction open; reads that must agree (loading, catching up) run
in one REPEATABLE READ READ ONLY transaction.

Writers exclude each other with one transaction-scoped advisory lock (`LOCK_KEY`) taken first
in every write transaction, at READ COMMITTED: once the lock is held, every statement sees
everything committed before, so the writer brings its view up to date and computes the new
scene's hierarchy pairs against every scene really stored, and no other writer can commit a
scene in between. That is what keeps the pairs between scenes taught at the same moment by
different robots, and what lets exactly one of two robots teaching the same name have it (the
other finds it taken). docs/memory.md says why not SERIALIZABLE.

A connection lost (the server restarted) is made again on the next use. A write whose commit
got no answer is looked for by the token its `changes` rows carry: found, it committed; not
found, `MemoryUnavailableError` says the change was not made. The password is never part of
a message: `location` is masked, and the server's own messages are scrubbed of it.
"""

from __future__ import annotations

import uuid
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np
import psycopg
from psycopg import pq

from scenechat.memory import records
from scenechat.memory.errors import MemoryInUseError, MemoryUnavailableError, SceneNameError
from scenechat.memory.memory_file import MemorySettings
from scenechat.memory.postgres_schema import LOCK_KEY, SCHEMA, prepare
from scenechat.memory.store import masked
from scenechat.reasoner import ClassTable

CONNECT_TIMEOUT_S = 10
"""How long to wait for the server at start: the command then exits within 15 s."""
LOCK_TIMEOUT = "5s"
"""How long a write waits for another robot's write to finish (they take milliseconds)."""
_LOST = (psycopg.OperationalError, psycopg.InterfaceError)


class PostgresStore:
    def __init__(self, conninfo: str) -> None:
        self._conninfo = conninfo
        self._password = _password_of(conninfo)
        self.location = masked(conninfo)
        self.upgrade_backup = None
        self.token = ""
        self._sql: dict[str, str] = {}
        self._conn = self._connect()

    @classmethod
    def open(cls, location: str, settings: MemorySettings) -> PostgresStore:
        store = cls(location)
        try:
            prepare(store._conn, settings, store.location)
        except _LOST as error:
            store.close()
            raise store._unavailable(error, "could not be prepared") from None
        except BaseException:
            store.close()
            raise
        return store

    # -- connecting ----------------------------------------------------------------------
    def _connect(self) -> psycopg.Connection[Any]:
        try:
            connection = psycopg.connect(
                self._conninfo,
                autocommit=True,
                connect_timeout=CONNECT_TIMEOUT_S,
                application_name="scenechat",
            )
        except psycopg.Error as error:
            raise self._unavailable(error, "cannot be reached") from None
        connection.execute(f"SET search_path TO {SCHEMA}")
        connection.execute(f"SET lock_timeout = '{LOCK_TIMEOUT}'")
        return connection

    def reconnect_if_lost(self) -> bool:
        if not (self._conn.closed or self._conn.broken):
            return False
        self._conn = self._connect()
        return True

    def _unavailable(self, error: BaseException, what: str) -> MemoryUnavailableError:
        """One line naming the memory (password masked) and the server's reason."""
        reason = " ".join(str(error).split()) or type(error).__name__
        if self._password:
            reason = reason.replace(self._password, "***")
        return MemoryUnavailableError(f"memory {self.location} {what} ({reason})")

    # -- statements ----------------------------------------------------------------------
    @property
    def in_transaction(self) -> bool:
        return self._conn.info.transaction_status != pq.TransactionStatus.IDLE

    def _translated(self, sql: str) -> str:
        if sql not in self._sql:
            self._sql[sql] = sql.replace("?", "%s")
        return self._sql[sql]

    def execute(self, sql: str, params: Sequence[Any] = (), /) -> psycopg.Cursor[Any]:
        try:
            return self._conn.execute(self._translated(sql), params)
        except _LOST as error:
            raise self._unavailable(error, "lost its connection") from None

    def executemany(self, sql: str, rows: Sequence[Sequence[Any]], /) -> None:
        try:
            with self._conn.cursor() as cursor:
                cursor.executemany(self._translated(sql), rows)
        except _LOST as error:
            raise self._unavailable(error, "lost its connection") from None

    def insert(self, sql: str, params: Sequence[Any] = ()) -> int:
        (new_id,) = self.execute(f"{sql} RETURNING id", params).fetchone() or (0,)
        return int(new_id)

    # -- transactions --------------------------------------------------------------------
    @contextmanager
    def write(self) -> Iterator[None]:
        if self.in_transaction:
            yield
            return
        self.token = uuid.uuid4().hex
        try:  # pipelined: statements whose results are not read go out without a round trip
            with self._conn.pipeline(), self._conn.transaction():
                self._conn.execute("SELECT pg_advisory_xact_lock(%s)", (LOCK_KEY,))
                yield
        except psycopg.errors.LockNotAvailable:
            raise MemoryInUseError(
                f"memory {self.location} is busy with another robot's change; try again"
            ) from None
        except psycopg.errors.UniqueViolation:
            raise SceneNameError(
                "another robot took that name at the same moment; choose another"
            ) from None
        except (*_LOST, MemoryUnavailableError) as error:
            if self._committed_after_all():
                return  # the commit happened; only its answer was lost
            raise MemoryUnavailableError(
                f"memory {self.location} lost its connection, so that change was not made; "
                "say it again"
            ) from error

    def _committed_after_all(self) -> bool:
        try:
            self.reconnect_if_lost()
            return records.committed(self, self.token)
        except (*_LOST, MemoryUnavailableError):
            return False

    @contextmanager
    def snapshot(self) -> Iterator[None]:
        if self.in_transaction:
            yield
            return
        try:
            with self._conn.transaction():
                self._conn.execute("SET TRANSACTION ISOLATION LEVEL REPEATABLE READ READ ONLY")
                yield
        except _LOST as error:
            raise self._unavailable(error, "lost its connection") from None

    def live_table(self) -> tuple[list[int], ClassTable]:
        """One row per feature with arrays of the classes that have it, read in binary: at
        100,000 scenes that is 70 rows instead of millions (one Python tuple each)."""
        scenes = self.execute(
            "SELECT id, name FROM scenes WHERE forgotten = 0 ORDER BY id"
        ).fetchall()
        ids = np.array([i for i, _ in scenes], dtype=np.int64)
        columns = {}
        try:
            with self._conn.cursor(binary=True) as cursor:
                for feature, scene_ids, lower, upper in cursor.execute(
                    "SELECT c.feature, array_agg(c.scene_id), array_agg(c.lower), "
                    "array_agg(c.upper) FROM class_features c JOIN scenes s "
                    "ON s.id = c.scene_id WHERE s.forgotten = 0 GROUP BY c.feature"
                ):
                    rows = np.searchsorted(ids, np.array(scene_ids, dtype=np.int64))
                    columns[feature] = (rows, np.array(lower), np.array(upper))
        except _LOST as error:
            raise self._unavailable(error, "lost its connection") from None
        return ids.tolist(), ClassTable.from_columns([n for _, n in scenes], columns)

    def may_have_changed(self, seen_change: int) -> bool:
        return records.last_change(self) != seen_change

    def close(self) -> None:
        self._conn.close()


def _password_of(conninfo: str) -> str:
    """The password written in the URI itself, to keep it out of messages ('' if none)."""
    try:
        return str(psycopg.conninfo.conninfo_to_dict(conninfo).get("password") or "")
    except psycopg.ProgrammingError:
        return ""
