"""Run the benchmarks: `python -m bench [--quick] [--only GROUP ...] [--json PATH]`."""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path
from typing import Any

from bench import m1, scale


def main() -> int:
    parser = argparse.ArgumentParser(prog="python -m bench", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="smaller sizes for a first look")
    parser.add_argument(
        "--only",
        nargs="+",
        choices=[
            "scale",
            "m1",
            "reference",
            "recording",
            "latency",
            "session",
            "ros",
            "ros_rclpy",
            "understanding",
            "reader",
            "objects",
        ],
        help="run only these groups",
    )
    parser.add_argument("--json", metavar="PATH", help="also write the figures as JSON")
    options = parser.parse_args()
    groups = options.only or [
        "scale", "m1", "reference", "recording", "latency", "session", "understanding",
        "reader", "objects",
    ]  # fmt: skip
    report: dict[str, Any] = {
        "machine": {
            "python": sys.version.split()[0],
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
        },
    }
    if "scale" in groups:
        sizes = [10, 100, 1000] if options.quick else [10, 100, 1000, 10_000]
        report["scale"] = scale.run(sizes)
    if "m1" in groups:
        sizes = [10, 100] if options.quick else [10, 100, 1000]
        report["m1"] = m1.run(sizes, [1, 3, 7])
        report["geometry"] = m1.run_geometry([10, 100] if options.quick else [10, 100, 1000, 3000])
    if "reference" in groups:
        from bench import reference  # noqa: PLC0415 - needs the optional fuzzy-dl-owl2

        report["reference"] = reference.run(scenes=5 if options.quick else 10)
    if "recording" in groups:
        from bench import recording  # noqa: PLC0415 - imports rerun

        report["recording"] = recording.run([20, 200])
    if "latency" in groups:
        from bench import latency  # noqa: PLC0415

        report["latency"] = latency.run(scenes=100 if options.quick else 1000)
    if "session" in groups:
        from bench import session  # noqa: PLC0415 - imports rerun

        turns = 600 if options.quick else 2400
        report["session"] = session.run(turns=turns)
        report["session_few_plots"] = session.run(turns=turns, degree_plots=20)
        report["session_all_plots"] = session.run(turns=turns, degree_plots=1000)
    if "ros" in groups:
        from bench import ros  # noqa: PLC0415 - needs the optional ros extra

        report["ros"] = ros.run(quick=options.quick)
    if "ros_rclpy" in groups:
        from bench import ros_rclpy  # noqa: PLC0415 - needs ROS 2's rclpy (bash .ci/ros2-jazzy)

        report["ros_rclpy"] = ros_rclpy.run(quick=options.quick)
    if "understanding" in groups:
        from bench import understanding  # noqa: PLC0415

        report["understanding"] = understanding.run()
    if "reader" in groups:
        from bench import reader  # noqa: PLC0415

        report["reader"] = reader.run(quick=options.quick)
    if "objects" in groups:
        from bench import objects  # noqa: PLC0415

        report["objects"] = objects.run()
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
