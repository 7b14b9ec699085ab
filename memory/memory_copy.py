"""`scenechat memory copy FROM TO`: a memory moved between SQLite and PostgreSQL, verified.

Every row is copied as it is stored, ids included: the scenes with who taught them and when,
their classes and examples, the hierarchy's blocks (so degrees are the same numbers, not
recomputed), the settings and the undo history (each robot can still undo its own acts).
The copy is one transaction of the target's, into a memory that holds nothing yet; then both
are opened afresh and compared, row counts of every table and a checksum of the live classes
(names, features, breakpoints) and of the hierarchy, before success is reported. The log of
changes is not copied: it only tells open sessions of the source what to read again.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from scenechat.memory.errors import MemoryFileError
from scenechat.memory.memory_file import IN_MEMORY, MemorySettings, read_settings
from scenechat.memory.scene_memory import SceneMemory
from scenechat.memory.store import Store, is_server, masked, open_store

TABLES = {
    "scenes": ("id", "name", "taught_at", "fuzziness", "forgotten", "robot"),
    "class_features": ("scene_id", "feature", "lower", "upper"),
    "examples": ("id", "scene_id", "taught_at"),
    "example_features": ("example_id", "feature", "count"),
    "pair_blocks": ("id", "scene_id", "sub", "sup", "degrees"),
    "acts": ("id", "kind", "scene_id", "payload", "at", "robot"),
}
"""What is copied, parents before children, with the columns both stores have."""
_SEQUENCED = ("scenes", "examples", "pair_blocks", "acts")
BATCH_ROWS = 5_000


@dataclass(frozen=True, slots=True)
class CopyReport:
    counts: dict[str, int]
    checksum: str
    """sha256 of the live classes and the hierarchy, the same in both memories."""


def copy_memory(source: str, target: str) -> CopyReport:
    """Copy the memory at `source` into a new (or empty) memory at `target`, and verify it."""
    if not is_server(source) and (source == IN_MEMORY or not Path(source).is_file()):
        raise MemoryFileError(f"memory {source}: no such file; nothing to copy")
    if masked(source) == masked(target):
        raise MemoryFileError("FROM and TO are the same memory; name two different ones")
    origin = open_store(source, MemorySettings())
    try:
        settings = read_settings(origin)
        destination = open_store(target, settings)
        try:
            _refuse_unless_empty(destination)
            _copy_rows(origin, destination, settings)
        finally:
            destination.close()
    finally:
        origin.close()
    return verified(source, target)


def _refuse_unless_empty(store: Store) -> None:
    (scenes,) = store.execute("SELECT count(*) FROM scenes").fetchone()
    (acts,) = store.execute("SELECT count(*) FROM acts").fetchone()
    if scenes or acts:
        raise MemoryFileError(
            f"memory {store.location}: holds {scenes} scene(s) already; copy into a new memory "
            "(nothing was changed)"
        )


def _copy_rows(origin: Store, destination: Store, settings: MemorySettings) -> None:
    with origin.snapshot(), destination.write():
        for table, columns in TABLES.items():
            names = ", ".join(columns)
            marks = ", ".join("?" * len(columns))
            rows = origin.execute(f"SELECT {names} FROM {table} ORDER BY {columns[0]}")
            batch = []
            for row in rows:
                batch.append(tuple(bytes(v) if isinstance(v, memoryview) else v for v in row))
                if len(batch) >= BATCH_ROWS:
                    destination.executemany(
                        f"INSERT INTO {table} ({names}) VALUES ({marks})", batch
                    )
                    batch = []
            if batch:
                destination.executemany(f"INSERT INTO {table} ({names}) VALUES ({marks})", batch)
        for key, value in (("fuzziness", settings.fuzziness), ("threshold", settings.threshold)):
            destination.execute("UPDATE meta SET value = ? WHERE key = ?", (repr(value), key))
        if is_server(destination.location):
            for table in _SEQUENCED:  # ids were given: the next ones follow the copied ones
                destination.execute(
                    f"SELECT setval(pg_get_serial_sequence('{table}', 'id'), "
                    f"coalesce((SELECT max(id) FROM {table}), 0) + 1, false)"
                )


def verified(source: str, target: str) -> CopyReport:
    """Both memories opened afresh: the same counts of every table and the same checksum."""
    reports = [_summary(location) for location in (source, target)]
    if reports[0] != reports[1]:
        raise MemoryFileError(
            f"the copy at {masked(target)} differs from {masked(source)} "
            f"({reports[0].counts} vs {reports[1].counts}); do not use it"
        )
    return reports[0]


def _summary(location: str) -> CopyReport:
    memory = SceneMemory.open(location, robot="copy")
    try:
        counts = {
            table: int(memory.store.execute(f"SELECT count(*) FROM {table}").fetchone()[0])
            for table in TABLES
        }
        digest = hashlib.sha256()
        for name in sorted(memory.names()):
            digest.update(f"scene {name}\n".encode())
            for feature, shoulder in sorted(memory.scene_class(name).items()):
                digest.update(f"{feature} {shoulder.lower!r} {shoulder.upper!r}\n".encode())
        for sub, sup, degree in sorted(memory.hierarchy.edges()):
            digest.update(f"pair {sub} {sup} {degree!r}\n".encode())
        return CopyReport(counts, digest.hexdigest())
    finally:
        memory.close()
