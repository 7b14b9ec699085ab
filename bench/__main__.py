"""Run the benchmarks: `python -m bench [--quick | --smoke] [--only GROUP ...] [--json PATH]`.

Three sizes: the full one the reports in bench/results/ come from, `--quick` for a first look,
and `--smoke`, the tiniest, which only shows that a group runs (the tests use it).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

Size = Literal["full", "quick", "smoke"]
Report = dict[str, Any]


def _scale(size: Size) -> Report:
    from bench import scale  # noqa: PLC0415

    sizes = {"smoke": [10], "quick": [10, 100, 1000], "full": [10, 100, 1000, 10_000]}[size]
    kinds = ("typical",) if size == "smoke" else ("typical", "worst")
    return {"scale": scale.run(sizes, kinds=kinds)}


def _m1(size: Size) -> Report:
    from bench import m1  # noqa: PLC0415

    sizes = {"smoke": [10], "quick": [10, 100], "full": [10, 100, 1000]}[size]
    geometry = {"smoke": [10], "quick": [10, 100], "full": [10, 100, 1000, 3000]}[size]
    kinds = [1, 7] if size == "smoke" else [1, 3, 7]
    return {"m1": m1.run(sizes, kinds), "geometry": m1.run_geometry(geometry)}


def _reference(size: Size) -> Report:
    from bench import reference  # noqa: PLC0415 - needs the optional fuzzy-dl-owl2

    return {"reference": reference.run(scenes=10 if size == "full" else 5)}


def _recording(size: Size) -> Report:
    from bench import recording  # noqa: PLC0415 - imports rerun

    return {"recording": recording.run([5] if size == "smoke" else [20, 200])}


def _latency(size: Size) -> Report:
    from bench import latency  # noqa: PLC0415

    if size == "smoke":
        return {"latency": latency.run(scenes=10, rounds=1, crowded_objects=30)}
    return {"latency": latency.run(scenes=100 if size == "quick" else 1000)}


def _session(size: Size) -> Report:
    from bench import session  # noqa: PLC0415 - imports rerun

    if size == "smoke":
        return {"session": session.run(turns=24, window=12, degree_plots=5)}
    turns = 600 if size == "quick" else 2400
    return {
        "session": session.run(turns=turns),
        "session_few_plots": session.run(turns=turns, degree_plots=20),
        "session_all_plots": session.run(turns=turns, degree_plots=1000),
    }


def _ros(size: Size) -> Report:
    from bench import ros  # noqa: PLC0415 - needs the optional ros extra

    return {"ros": ros.run_smoke() if size == "smoke" else ros.run(quick=size == "quick")}


def _ros_rclpy(size: Size) -> Report:
    from bench import ros_rclpy  # noqa: PLC0415 - needs ROS 2's rclpy (bash .ci/ros2-jazzy)

    return {"ros_rclpy": ros_rclpy.run(quick=size != "full")}


def _fleet(size: Size) -> Report:
    from bench import fleet  # noqa: PLC0415 - needs the postgres extra and PostgreSQL 15

    if size == "smoke":
        return {"fleet": fleet.run(sizes=[20], fleet_at=20, turns=8)}
    return {"fleet": fleet.run(quick=size == "quick")}


def _understanding(_: Size) -> Report:
    from bench import understanding  # noqa: PLC0415

    return {"understanding": understanding.run()}


def _reader(size: Size) -> Report:
    from bench import reader  # noqa: PLC0415

    return {"reader": reader.run(quick=size != "full")}


def _objects(_: Size) -> Report:
    from bench import objects  # noqa: PLC0415

    return {"objects": objects.run()}


GROUPS: dict[str, Callable[[Size], Report]] = {
    "scale": _scale,
    "m1": _m1,
    "reference": _reference,
    "recording": _recording,
    "latency": _latency,
    "session": _session,
    "ros": _ros,
    "ros_rclpy": _ros_rclpy,
    "fleet": _fleet,
    "understanding": _understanding,
    "reader": _reader,
    "objects": _objects,
}
DEFAULT_GROUPS = [g for g in GROUPS if not g.startswith("ros") and g != "fleet"]
"""Every group but the robot's and the fleet's, which need optional extras or servers (ROS 2,
PostgreSQL) and run on their own: `--only ros ros_rclpy fleet`."""


def main() -> int:
    parser = argparse.ArgumentParser(prog="python -m bench", description=__doc__)
    sizes = parser.add_mutually_exclusive_group()
    sizes.add_argument("--quick", action="store_true", help="smaller sizes for a first look")
    sizes.add_argument(
        "--smoke", action="store_true", help="the tiniest sizes: that each group runs, no figure"
    )
    parser.add_argument("--only", nargs="+", choices=list(GROUPS), help="run only these groups")
    parser.add_argument("--json", metavar="PATH", help="also write the figures as JSON")
    options = parser.parse_args()
    size: Size = "smoke" if options.smoke else "quick" if options.quick else "full"
    report: Report = {
        "machine": {
            "python": sys.version.split()[0],
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
        },
    }
    for group in options.only or DEFAULT_GROUPS:
        report.update(GROUPS[group](size))
    if options.json:
        Path(options.json).write_text(
            json.dumps(report, indent=2, default=_plain), encoding="utf-8"
        )
        print(f"\nwrote {options.json}")
    return 0


def _plain(value: Any) -> Any:
    """numpy scalars as JSON numbers and booleans."""
    return value.item() if hasattr(value, "item") else str(value)


if __name__ == "__main__":
    sys.exit(main())
