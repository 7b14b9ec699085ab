"""The little of a database connection that the memory's SQL needs, whichever database it is.

Both `sqlite3.Connection` and the stores (memory/store.py) have it, so the functions that read
and write rows (memory/records.py, memory/pair_blocks.py) are written once for both.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any, Protocol


class Rows(Protocol):
    """The result of one statement, as both drivers' cursors give it."""

    def fetchone(self) -> Any: ...

    def fetchall(self) -> list[Any]: ...

    def __iter__(self) -> Iterator[Any]: ...


class Executes(Protocol):
    """Runs SQL with `?` placeholders."""

    def execute(self, sql: str, params: Sequence[Any] = ..., /) -> Rows: ...

    def executemany(self, sql: str, rows: Sequence[Sequence[Any]], /) -> object: ...
