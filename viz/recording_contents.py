"""Reading a recording back: the rows of one entity, in the order they were logged.

Chunks split and merge freely in an .rrd, so an entity's rows are gathered from all of its
non-static chunks and sorted by (turn, row id). A recording without a footer (a killed session)
is read through the stream, which does not need one.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from scenechat.viz import paths


@dataclass(frozen=True, slots=True)
class Row:
    turn: int
    values: dict[str, Any]


def entity_rows(recording: Path, entity: str, columns: tuple[str, ...]) -> list[Row]:
    """Rows of `entity` that hold every one of `columns` (per-row lists, as rerun stores them)."""
    from rerun.chunk import RrdReader  # noqa: PLC0415 - rerun is imported only when reading

    reader = RrdReader(str(recording))
    keyed: list[tuple[int, bytes, dict[str, Any]]] = []
    for chunk in reader.stream().filter(content=entity, is_static=False).to_chunks():
        batch = chunk.to_record_batch()
        names = set(batch.schema.names)
        if paths.TIMELINE not in names or not set(columns) <= names:
            continue
        turns = batch.column(paths.TIMELINE).to_pylist()
        row_ids = batch.column("rerun.controls.RowId").to_pylist()
        data = {c: batch.column(c).to_pylist() for c in columns}
        for i, turn in enumerate(turns):
            keyed.append((turn, row_ids[i], {c: data[c][i] for c in columns}))
    keyed.sort(key=lambda item: (item[0], item[1]))
    return [Row(turn, values) for turn, _, values in keyed]


def entity_paths(recording: Path) -> list[str]:
    """Every entity path that has data in the recording."""
    from rerun.chunk import RrdReader  # noqa: PLC0415

    found = {
        chunk.to_record_batch().schema.metadata.get(b"rerun:entity_path", b"").decode()
        for chunk in RrdReader(str(recording)).stream().to_chunks()
    }
    return sorted(p for p in found if p)


def transcript(recording: Path) -> list[tuple[int, str, str]]:
    """(turn, level, text) of every dialogue line."""
    rows = entity_rows(recording, paths.DIALOGUE, ("TextLog:text", "TextLog:level"))
    return [
        (
            row.turn,
            (row.values["TextLog:level"] or [""])[0],
            (row.values["TextLog:text"] or [""])[0],
        )
        for row in rows
    ]
