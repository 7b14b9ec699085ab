"""`scenechat review FILE.rrd`: what happened in a recorded session, as text."""

from __future__ import annotations

import sys
from pathlib import Path

from viz import paths
from viz.reading import entity_paths, entity_rows, transcript


def review(recording: Path) -> int:
    """Print transcript, scenes taught, final hierarchy and timings; exit status as `main`."""
    if not recording.is_file():
        print(f"scenechat: {recording}: no such recording; give an .rrd file", file=sys.stderr)
        return 2
    try:
        lines = transcript(recording)
        entities = entity_paths(recording)
    except Exception as error:  # noqa: BLE001 - rerun raises plain exceptions for bad files
        print(f"scenechat: {recording}: cannot be read as a recording ({error})", file=sys.stderr)
        return 2
    print(f"Recording {recording}: {len({t for t, _, _ in lines})} turns\n\nTranscript")
    for turn, _, text in lines:
        print(f"  [{turn}] {text}")
    _print_classes(recording, entities)
    _print_hierarchy(recording)
    _print_timings(recording)
    return 0


def _print_classes(recording: Path, entities: list[str]) -> None:
    print("\nScenes taught")
    for entity in (e for e in entities if e.startswith(paths.CLASSES + "/")):
        for row in entity_rows(recording, entity, ("TextDocument:text",)):
            text = (row.values["TextDocument:text"] or [""])[0]
            print(f"  (turn {row.turn}) " + text.replace("\n", "\n    "))


def _print_hierarchy(recording: Path) -> None:
    rows = entity_rows(recording, paths.HIERARCHY, ("GraphEdges:edges",))
    print("\nFinal hierarchy (sub -> sup)")
    edges = rows[-1].values["GraphEdges:edges"] if rows else []
    for edge in edges or []:
        print(f"  {edge['first']} -> {edge['second']}")
    if not edges:
        print("  (none)")


def _print_timings(recording: Path) -> None:
    rows = entity_rows(recording, paths.TIMING, ("Scalars:scalars",))
    print("\nTurn timings (ms)")
    print("  " + ", ".join(f"{row.turn}: {row.values['Scalars:scalars'][0]:.2f}" for row in rows))
