"""The benchmarks still run (tiny sizes): a figure nobody can reproduce is not a figure.

Speed is not asserted here (see bench/); only that each benchmark runs and reports what the
README quotes from it.
"""

from __future__ import annotations

import pytest

from bench import latency, m1, recording, scale, session


def test_scale_reports_recognition_learning_and_opening() -> None:
    (row,) = scale.run([10], kinds=("typical",))
    assert {"recognise_ms", "learn_ms", "open_s", "hierarchy_load_s", "rss_mb"} <= set(row)


def test_m1_and_grounding_report_every_size() -> None:
    assert [(r["objects"], r["relations"]) for r in m1.run([10], [1, 7])] == [(10, 1), (10, 7)]
    (row,) = m1.run_geometry([10])
    assert row["ground_ms"] > 0.0


def test_recording_reports_time_and_bytes_per_turn() -> None:
    (row,) = recording.run([5])
    assert row["new_percepts"]["bytes_per_turn"] > 0


def test_latency_reports_every_intent_and_the_crowded_table(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(latency, "ROUNDS", 1)
    monkeypatch.setattr(latency, "CROWDED_OBJECTS", 30)
    report = latency.run(scenes=10)
    assert {"describe", "locate", "teach", "list"} <= set(report["by_intent"])
    assert set(report["crowded_table"]) == set(latency.TABLE_UTTERANCES)


def test_a_long_session_reports_each_window_of_turns() -> None:
    rows = session.run(turns=24, window=12, degree_plots=5)
    assert [r["turns"] for r in rows] == [12, 24]
    assert rows[-1]["scenes"] >= 2
    assert rows[-1]["recording_mb"] > 0


def test_ros_reports_decoding_and_the_end_to_end_delay() -> None:
    pytest.importorskip("zenoh", reason="the 'ros' extra (eclipse-zenoh) is not installed")
    from bench import ros  # noqa: PLC0415 - needs the optional ros extra

    (row,) = ros.run_decoding([5], scenes=10)
    assert row["detections"] == 5
    assert row["decode_map_ground_ms"] > 0.0
    report = ros.run_end_to_end(seconds=0.5, count=5)
    assert report["published"] >= 10
    assert report["handled"] == report["published"]  # every message handled, none queued


def test_the_fleet_benchmark_reports_both_stores() -> None:
    """Tiny sizes, against the benchmark's own server (skipped, saying why, without one)."""
    from bench import fleet  # noqa: PLC0415 - needs the postgres extra

    report = fleet.run(sizes=[20], fleet_at=20, turns=8)
    assert [(r["store"], r["scenes"]) for r in report["single"]] == [
        ("postgres", 20),
        ("sqlite", 20),
    ]
    assert {"open_s", "recognise_ms", "teach_ms", "refresh_ms", "rss_mb"} <= set(
        report["single"][0]
    )
    assert report["fleet"]["postgres"]["scenes_after"] == 20 + 4 * 2  # each robot taught 2
