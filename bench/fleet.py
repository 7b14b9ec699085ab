"""A fleet's shared memory: PostgreSQL beside SQLite at 10,000 and 100,000 scenes.

`python -m bench.fleet [--quick]` starts a private PostgreSQL 15 (as the tests do: Unix socket
only, password auth, tests/postgres_server.py), and measures, for each store:

- open: `SceneMemory.open` in a fresh process (classes and names read, the hierarchy not yet:
  it is read on first use), its peak resident memory after opening, recognising and teaching;
- recognise: the typical workload of bench/scale.py, median over 200 queries;
- teach: `learn` of a new scene including its hierarchy pairs against every scene and the
  commit, median of 20;
- refresh: one turn's check for other robots' changes when there are none;
- four robots: four processes on one memory of 10,000 scenes, each turn a refresh and then
  a recognise (three turns in four) or a teach, p50 and p95 per turn over all four.

The 100,000-scene memories are written in bulk (COPY for PostgreSQL, one transaction of
executemany for SQLite) with their classes and examples but without their hierarchy blocks:
the typical workload has about 9,000 pairs per 100 scenes at 10,000 scenes (900,000 pairs) and
would have some 90 million at 100,000, which takes too long to compute for a benchmark run;
nothing measured at 100,000 reads the stored hierarchy (teaching computes its new block against
all 100,000 classes as always). The 10,000-scene memories are taught for real (`learn_many`)
and copied to the server with `scenechat memory copy`, hierarchy and all.
Results: bench/results/fleet.json and fleet.txt.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from bench import workload
from bench.timing import percentile, print_table
from scenechat.memory import SceneMemory, copy_memory
from scenechat.reasoner import SceneIndividual, learn_class

RESULTS = Path(__file__).resolve().parent / "results"
TARGETS = {"open_s": 3.0, "recognise_ms": 2.0, "teach_ms": 30.0, "rss_mb": 1024.0}
FLEET_P95_TARGET_MS = 50.0
ROBOTS = 4


# -- making memories ------------------------------------------------------------------------
def bulk_rows(
    scenes: list[SceneIndividual],
) -> tuple[list[tuple[Any, ...]], list[tuple[Any, ...]], list[tuple[Any, ...]], list[Any]]:
    """Rows of scenes, class_features, examples and example_features for `scenes`."""
    at = "2026-12-21T00:00:00+00:00"
    scene_rows, class_rows, example_rows, feature_rows = [], [], [], []
    for k, scene in enumerate(scenes, start=1):
        scene_rows.append((k, f"s{k}", at, 0.5, 0, f"robot{k % ROBOTS}"))
        for feature, shoulder in learn_class(scene).items():
            class_rows.append((k, feature, shoulder.lower, shoulder.upper))
        example_rows.append((k, k, at))
        feature_rows += [(k, feature, count) for feature, count in scene.items()]
    return scene_rows, class_rows, example_rows, feature_rows


TABLES = (
    ("scenes", "id, name, taught_at, fuzziness, forgotten, robot"),
    ("class_features", "scene_id, feature, lower, upper"),
    ("examples", "id, scene_id, taught_at"),
    ("example_features", "example_id, feature, count"),
)


def bulk_postgres(uri: str, scenes: list[SceneIndividual]) -> None:
    import psycopg  # noqa: PLC0415 - the postgres extra

    SceneMemory.open(uri).close()  # the schema
    with psycopg.connect(uri) as connection, connection.cursor() as cursor:
        for (table, columns), rows in zip(TABLES, bulk_rows(scenes), strict=True):
            with cursor.copy(f"COPY scenechat.{table} ({columns}) FROM STDIN") as copy:
                for row in rows:
                    copy.write_row(row)
        for table in ("scenes", "examples"):
            cursor.execute(
                f"SELECT setval(pg_get_serial_sequence('scenechat.{table}', 'id'), "
                f"(SELECT max(id) FROM scenechat.{table}))"
            )
        cursor.execute("ANALYZE")


def bulk_sqlite(path: Path, scenes: list[SceneIndividual]) -> None:
    import sqlite3  # noqa: PLC0415

    SceneMemory.open(path).close()
    with sqlite3.connect(path) as connection:
        for (table, columns), rows in zip(TABLES, bulk_rows(scenes), strict=True):
            marks = ", ".join("?" * len(columns.split(",")))
            connection.executemany(f"INSERT INTO {table} ({columns}) VALUES ({marks})", rows)


# -- measuring one robot --------------------------------------------------------------------
_ONE_ROBOT = """
import json, sys, time
from functools import partial
sys.path.insert(0, {root!r})
from bench import workload
from bench.timing import median_ms
from scenechat.reasoner import ranked, recognition_degrees
t0 = time.perf_counter()
from scenechat.memory import SceneMemory
t1 = time.perf_counter()
memory = SceneMemory.open({location!r}, robot="bench")
t2 = time.perf_counter()
queries = workload.scenes(200, kind="typical", seed=2)
table = memory.table
def recognise_one(q):
    return ranked(table, recognition_degrees(table, q))
recognise = [median_ms(partial(recognise_one, q), repeats=3) for q in queries]
extra = workload.scenes(21, kind="typical", seed=3)
teach = []
for k, scene in enumerate(extra):
    s = time.perf_counter(); memory.learn(f"bench new {{k}}", scene)
    teach.append((time.perf_counter() - s) * 1000)
refresh = median_ms(memory.refresh, repeats=200)
for k in range(len(extra)):
    memory.undo()
status = open('/proc/self/status').read().split('VmHWM:')[1]
rss = int(status.split()[0]) / 1024
recognise.sort(); teach = sorted(teach[1:])
print(json.dumps({{
    "open_s": t2 - t1, "recognise_ms": recognise[len(recognise) // 2],
    "teach_ms": teach[len(teach) // 2], "teach_p95_ms": teach[int(0.95 * (len(teach) - 1))],
    "refresh_ms": refresh, "rss_mb": rss, "scenes": len(memory)}}))
"""


def one_robot(location: str) -> dict[str, Any]:
    program = _ONE_ROBOT.format(root=str(Path(__file__).resolve().parent.parent), location=location)
    done = subprocess.run(
        [sys.executable, "-c", program], capture_output=True, text=True, check=True
    )
    result: dict[str, Any] = json.loads(done.stdout)
    return result


# -- four robots at once --------------------------------------------------------------------
_FLEET_ROBOT = """
import json, sys, time
sys.path.insert(0, {root!r})
from bench import workload
from scenechat.memory import SceneMemory
from scenechat.reasoner import ranked, recognition_degrees
memory = SceneMemory.open({location!r}, robot="robot{k}")
queries = workload.scenes(60, kind="typical", seed=10 + {k})
teach = workload.scenes(20, kind="typical", seed=20 + {k})
start_at = {start_at!r}
while time.time() < start_at:
    time.sleep(0.001)
turns = []
for n in range({turns}):
    s = time.perf_counter()
    memory.refresh()
    if n % 4 == 3:
        memory.learn(f"robot{k} turn {{n}}", teach[n // 4])
        kind = "teach"
    else:
        ranked(memory.table, recognition_degrees(memory.table, queries[n]))
        kind = "recognise"
    turns.append((kind, (time.perf_counter() - s) * 1000))
print(json.dumps(turns))
"""


def four_robots(location: str, *, turns: int = 60) -> dict[str, Any]:
    root = str(Path(__file__).resolve().parent.parent)
    start_at = time.time() + 8.0  # every process open and ready before the first turn
    processes = [
        subprocess.Popen(
            [
                sys.executable,
                "-c",
                _FLEET_ROBOT.format(
                    root=root, location=location, k=k, start_at=start_at, turns=turns
                ),
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for k in range(ROBOTS)
    ]
    samples: list[tuple[str, float]] = []
    for process in processes:
        out, err = process.communicate(timeout=600)
        if process.returncode != 0:
            raise RuntimeError(err)
        samples += [(kind, ms) for kind, ms in json.loads(out)]
    every = [ms for _, ms in samples]
    teach = [ms for kind, ms in samples if kind == "teach"]
    memory = SceneMemory.open(location)
    classes = {name: memory.scene_class(name) for name in memory.names()}
    memory.close()
    return {
        "turns": len(every),
        "p50_ms": statistics.median(every),
        "p95_ms": percentile(every, 0.95),
        "teach_p95_ms": percentile(teach, 0.95),
        "scenes_after": len(classes),
        "target_met": percentile(every, 0.95) <= FLEET_P95_TARGET_MS,
    }


# -- the run --------------------------------------------------------------------------------
@contextmanager
def server() -> Iterator[Any]:
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    from tests.postgres_server import running_server  # noqa: PLC0415 - the tests' own server

    with running_server(fsync=True) as running:  # commits as durable as SQLite's FULL
        yield running


def run(
    *, quick: bool = False, sizes: list[int] | None = None, fleet_at: int = 10_000, turns: int = 60
) -> dict[str, Any]:
    """The figures at `sizes` (default 10,000 and 100,000; 1,000 and 10,000 when `quick`),
    four robots at `fleet_at` scenes, `turns` turns each."""
    sizes = sizes or ([1_000, 10_000] if quick else [10_000, 100_000])
    report: dict[str, Any] = {
        "machine": {"cpus": os.cpu_count(), "load_average_at_start": os.getloadavg()},
        "single": [],
        "fleet": {},
    }
    with server() as postgres, tempfile.TemporaryDirectory() as folder:
        for size in sizes:
            known = workload.scenes(size, kind="typical", seed=1)
            sqlite_path = Path(folder) / f"memory{size}.sqlite"
            uri = postgres.uri(postgres.new_database())
            started = time.perf_counter()
            if size <= 10_000:
                memory = SceneMemory.open(sqlite_path, robot="teacher")
                memory.learn_many((f"s{i}", s) for i, s in enumerate(known))
                memory.close()
                copy_memory(str(sqlite_path), uri)
                made = "taught (learn_many), copied to the server with memory copy"
            else:
                bulk_sqlite(sqlite_path, known)
                bulk_postgres(uri, known)
                made = "bulk-written classes and examples, no hierarchy blocks"
            build_s = time.perf_counter() - started
            for store, location in (("postgres", uri), ("sqlite", str(sqlite_path))):
                row: dict[str, Any] = {
                    "store": store,
                    "scenes": size,
                    "made": made,
                    "build_s": build_s,
                }
                row |= one_robot(location)
                row["targets_met"] = all(row[k] <= v for k, v in TARGETS.items())
                report["single"].append(row)
            if size == fleet_at:
                report["fleet"]["postgres"] = four_robots(uri, turns=turns)
                report["fleet"]["sqlite"] = four_robots(str(sqlite_path), turns=turns)
    report["machine"]["load_average_at_end"] = os.getloadavg()
    return report


def _print(report: dict[str, Any]) -> None:
    print_table(
        "one robot (open in a fresh process; teach includes the commit)",
        [
            "store",
            "scenes",
            "open s",
            "recognise ms",
            "teach ms",
            "teach p95",
            "refresh ms",
            "rss MB",
            "targets",
        ],
        [
            [
                r["store"],
                r["scenes"],
                r["open_s"],
                r["recognise_ms"],
                r["teach_ms"],
                r["teach_p95_ms"],
                r["refresh_ms"],
                r["rss_mb"],
                r["targets_met"],
            ]
            for r in report["single"]
        ],
    )
    print_table(
        f"{ROBOTS} robot processes at once on 10,000 scenes (refresh + recognise or teach)",
        ["store", "turns", "p50 ms", "p95 ms", "teach p95 ms", "scenes after", "p95 <= 50"],
        [
            [
                store,
                f["turns"],
                f["p50_ms"],
                f["p95_ms"],
                f["teach_p95_ms"],
                f["scenes_after"],
                f["target_met"],
            ]
            for store, f in report["fleet"].items()
        ],
    )


def main() -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.fleet", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="1,000 and 10,000 scenes")
    options = parser.parse_args()
    report = run(quick=options.quick)
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        _print(report)
    print(text.getvalue())
    name = "fleet-quick" if options.quick else "fleet"
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / f"{name}.json").write_text(json.dumps(report, indent=2), encoding="utf-8")
    (RESULTS / f"{name}.txt").write_text(text.getvalue(), encoding="utf-8")
    print(f"wrote {RESULTS / name}.json and .txt")
    return 0


if __name__ == "__main__":
    sys.exit(main())
