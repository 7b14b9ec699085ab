"""The benchmarks still run (tiny sizes): a figure nobody can reproduce is not a figure.

Speed is not asserted here (see bench/); only that each benchmark runs as a maintainer runs it
(`python -m bench --smoke`) and reports what docs/performance.md quotes from it.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _bench(tmp_path: Path, *groups: str) -> dict[str, Any]:
    report = tmp_path / "report.json"
    done = subprocess.run(
        [sys.executable, "-m", "bench", "--smoke", "--only", *groups, "--json", str(report)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    found: dict[str, Any] = json.loads(report.read_text(encoding="utf-8"))
    return found


def test_every_core_benchmark_runs_and_reports_its_figures(tmp_path: Path) -> None:
    report = _bench(tmp_path, "scale", "m1", "recording", "latency", "session")
    (scale,) = report["scale"]
    assert {"recognise_ms", "learn_ms", "open_s", "hierarchy_load_s", "rss_mb"} <= set(scale)
    assert [(r["objects"], r["relations"]) for r in report["m1"]] == [(10, 1), (10, 7)]
    assert report["geometry"][0]["ground_ms"] > 0.0
    assert report["recording"][0]["new_percepts"]["bytes_per_turn"] > 0
    latency = report["latency"]
    assert {"describe", "locate", "teach", "list"} <= set(latency["by_intent"])
    assert latency["crowded_table"]  # every table utterance timed on the crowded table
    sessions = report["session"]
    assert [r["turns"] for r in sessions] == [12, 24]
    assert sessions[-1]["scenes"] >= 2
    assert sessions[-1]["recording_mb"] > 0


@pytest.mark.skipif(
    importlib.util.find_spec("zenoh") is None,
    reason="the 'ros' extra (eclipse-zenoh) is not installed",
)
def test_ros_reports_decoding_and_the_end_to_end_delay(tmp_path: Path) -> None:
    ros = _bench(tmp_path, "ros")["ros"]
    (row,) = ros["decoding"]
    assert row["detections"] == 5
    assert row["decode_map_ground_ms"] > 0.0
    end_to_end = ros["end_to_end"]
    assert end_to_end["published"] >= 10
    assert end_to_end["handled"] == end_to_end["published"]  # every message handled, none queued


@pytest.mark.skipif(
    importlib.util.find_spec("psycopg") is None
    or not Path("/usr/lib/postgresql/15/bin/initdb").exists(),
    reason="the fleet benchmark needs the postgres extra and Debian's PostgreSQL 15 binaries",
)
def test_the_fleet_benchmark_reports_both_stores(tmp_path: Path) -> None:
    """Tiny sizes, against the benchmark's own private server on a Unix socket."""
    report = _bench(tmp_path, "fleet")["fleet"]
    assert [(r["store"], r["scenes"]) for r in report["single"]] == [
        ("postgres", 20),
        ("sqlite", 20),
    ]
    assert {"open_s", "recognise_ms", "teach_ms", "refresh_ms", "rss_mb"} <= set(
        report["single"][0]
    )
    assert report["fleet"]["postgres"]["scenes_after"] == 20 + 4 * 2  # each robot taught 2
