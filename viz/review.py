"""`scenechat review FILE.rrd`: what happened in a recorded session, as text."""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

from scenechat.viz import paths
from scenechat.viz.recording_contents import entity_paths, entity_rows, transcript

LOOPBACK = "127.0.0.1"


def review(recording: Path, *, web: bool = False, port: int = 9090) -> int:
    """Print transcript, scenes known and their history, final hierarchy and timings; exit
    status as `main`.

    With `web`, serve rerun's web viewer for the file instead, bound to the loopback address
    only (rerun's own default is every interface), until Ctrl-C.
    """
    if not recording.is_file():
        print(f"scenechat: {recording}: no such recording; give an .rrd file", file=sys.stderr)
        return 2
    if web:
        return serve_web(recording, port=port)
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
    _print_frames_dropped(recording)
    return 0


def serve_web(recording: Path, *, port: int) -> int:
    """Run `rerun --serve-web` for the file on 127.0.0.1:`port` (its gRPC proxy on port + 1)."""
    rerun = Path(sys.executable).with_name("rerun")
    command = [
        str(rerun if rerun.exists() else shutil.which("rerun") or "rerun"),
        "--serve-web",
        str(recording),
        "--bind",
        LOOPBACK,
        "--web-viewer-port",
        str(port),
        "--port",
        str(port + 1),
    ]
    print(f"serving {recording} at http://{LOOPBACK}:{port} (Ctrl-C stops)", file=sys.stderr)
    environment = {**os.environ, "CI": "1"}  # rerun sends no usage data when CI is set
    try:
        # its own process group: the `rerun` script starts the viewer binary as a child of its
        # own, and stopping must reach both
        process = subprocess.Popen(command, env=environment, start_new_session=True)
    except OSError as error:
        print(f"scenechat: cannot start the rerun viewer ({error.strerror})", file=sys.stderr)
        return 2
    # The viewer must not outlive us, however we are stopped (Ctrl-C, or a SIGTERM): a SIGTERM
    # ends the wait as Ctrl-C does, and `_stop` then asks rerun to stop and kills it if it does
    # not (started in the background of a shell, it ignores SIGINT and would run on for ever).
    previous = signal.signal(signal.SIGTERM, _interrupted)
    try:
        return process.wait()
    except KeyboardInterrupt:
        return 0
    finally:
        _stop(process)
        signal.signal(signal.SIGTERM, previous)


def _interrupted(*_: object) -> None:
    raise KeyboardInterrupt


def _stop(process: subprocess.Popen[bytes]) -> None:
    """rerun's servers stop on Ctrl-C (SIGINT), not on SIGTERM: the group gets SIGINT, and
    what is left of it 5 s later (a server ignoring SIGINT, as it does when a shell started
    scenechat in the background) gets SIGKILL, so that no viewer outlives us."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGINT)
    with contextlib.suppress(subprocess.TimeoutExpired):
        process.wait(timeout=5)
    with contextlib.suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGKILL)
    process.wait()


def _print_classes(recording: Path, entities: list[str]) -> None:
    """The scenes known at the end with their classes, then when each was defined or dropped."""
    documents: dict[str, tuple[int, str]] = {}  # scene -> (turn, its latest class document)
    events: list[tuple[int, int, str]] = []  # (turn, gone first, what happened)
    for entity in (e for e in entities if e.startswith(paths.CLASSES + "/")):
        scene = re.sub(r"\\(.)", r"\1", entity[len(paths.CLASSES) + 1 :])  # rerun's escapes
        written = [
            (row.turn, 1, (row.values["TextDocument:text"] or [""])[0])
            for row in entity_rows(recording, entity, ("TextDocument:text",))
        ]
        cleared = [
            (row.turn, 0, "") for row in entity_rows(recording, entity, ("Clear:is_recursive",))
        ]
        known = False
        for turn, kind, text in sorted(written + cleared):
            if kind == 0:
                events.append((turn, 0, f"{scene} gone (forgotten, renamed or undone)"))
                documents.pop(scene, None)
            else:
                events.append((turn, 1, f"{scene} {'changed' if known else 'defined'}"))
                documents[scene] = (turn, text)
            known = kind == 1
    print(f"\nScene classes at the end, as recorded ({len(documents)})")
    for turn, text in sorted(documents.values()):
        print(f"  (since turn {turn}) " + text.replace("\n", "\n    "))
    if not documents:
        print("  (none)")
    print("\nScene history")
    for turn, _, event in sorted(events):
        print(f"  turn {turn}: {event}")


def _print_hierarchy(recording: Path) -> None:
    rows = entity_rows(recording, paths.HIERARCHY, ("GraphEdges:edges", "edge_count"))
    print("\nFinal hierarchy (sub ⊑ sup: degree)")
    edges = rows[-1].values["GraphEdges:edges"] if rows else []
    counted = rows[-1].values.get("edge_count") if rows else None
    count = int(counted[0]) if counted else 0
    if not edges and count > 0:
        print(f"  {count} pairs: too many to record them; `scenechat export` writes them all")
        return
    degrees: list[float] = []
    if edges:
        with_degrees = entity_rows(recording, paths.HIERARCHY, ("edge_degrees",))
        degrees = with_degrees[-1].values["edge_degrees"] if with_degrees else []
    for k, edge in enumerate(edges or []):
        degree = f"{degrees[k]:.4g}" if k < len(degrees) else "?"
        print(f"  {edge['first']} ⊑ {edge['second']}: {degree}")
    if not edges:
        print("  (none)")


def _print_timings(recording: Path) -> None:
    rows = entity_rows(recording, paths.TIMING, ("Scalars:scalars",))
    print("\nTurn timings (ms)")
    print("  " + ", ".join(f"{row.turn}: {row.values['Scalars:scalars'][0]:.2f}" for row in rows))


def _print_frames_dropped(recording: Path) -> None:
    """Only for sessions with live percepts: how many frames came faster than the turns."""
    rows = entity_rows(recording, paths.FRAMES_DROPPED, ("Scalars:scalars",))
    if rows:
        dropped = int(rows[-1].values["Scalars:scalars"][0])
        print(f"\nPercept frames dropped (a newer one came before a turn took it): {dropped}")
