"""A stand-in 3D detector: publishes a table as ROS 2 vision_msgs/Detection3DArray over Zenoh.

Try scenechat's robot side on one machine, without ROS, in two terminals:

    .venv/bin/python examples/detector.py                        # terminal 1: the "robot"
    scenechat chat --percepts ros2:/detections                   # terminal 2: talk about it

By default this program is itself the Zenoh router, on tcp/127.0.0.1:7447 (loopback only, where
rmw_zenoh's router would listen), so nothing else is needed. With a real router running
(`ros2 run rmw_zenoh_cpp rmw_zenohd`), pass `--connect tcp/127.0.0.1:7447` instead.
It publishes on rmw_zenoh's key (`--key-form ros2dds`: zenoh-bridge-ros2dds's) at `--rate` Hz,
in the REP 103 body frame `base_link` (`--optical`: `camera_color_optical_frame`).

Type a table's name and Enter to change what the robot sees: books, cup-right, cup-left, empty.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
import time
from typing import Any

import zenoh

from scenechat.grounding import ros_messages
from scenechat.grounding.zenoh_source import bridge_key, rmw_zenoh_key

TABLES: dict[str, list[tuple[str, str, float, tuple[float, float, float]]]] = {
    # id, class_id, score, centre in the table frame (x right, y away, z up), metres
    "books": [
        ("book1", "book", 0.95, (-0.15, 0.40, 0.02)),
        ("book2", "book", 0.8, (0.15, 0.42, 0.02)),
    ],
    "cup-right": [
        ("book1", "book", 0.95, (0.0, 0.40, 0.02)),
        ("mug1", "mug", 0.9, (0.30, 0.40, 0.05)),
    ],
    "cup-left": [
        ("book1", "book", 0.95, (0.0, 0.40, 0.02)),
        ("mug1", "mug", 0.9, (-0.30, 0.40, 0.05)),
    ],
    "empty": [],
}
LOOPBACK = "tcp/127.0.0.1:7447"


def body_from_table(v: tuple[float, float, float]) -> tuple[float, float, float]:
    """Table axes -> REP 103 body axes (x forward, y left, z up)."""
    return (v[1], -v[0], v[2])


def optical_from_table(v: tuple[float, float, float]) -> tuple[float, float, float]:
    """Table axes -> camera optical axes (x right, y down, z forward)."""
    return (v[0], -v[2], v[1])


def message(table: str, *, optical: bool) -> Any:
    axes = optical_from_table if optical else body_from_table
    detected = [
        ros_messages.Detected(
            id=i, hypotheses=((c, s),), centre_m=axes(p), size_m=(0.12, 0.12, 0.12)
        )
        for i, c, s, p in TABLES[table]
    ]
    frame_id = "camera_color_optical_frame" if optical else "base_link"
    return ros_messages.detections_message(detected, frame_id=frame_id, stamp_ns=time.time_ns())


def session(connect: str | None, listen: str) -> Any:
    """A router listening on `listen`, or a client of an existing router; never scouts."""
    config: dict[str, object] = {
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}}
    }
    if connect is None:
        config |= {"mode": "router", "listen": {"endpoints": [listen]}}
    else:
        config |= {
            "mode": "client",
            "connect": {"endpoints": [connect]},
            "listen": {"endpoints": []},
        }
    return zenoh.open(zenoh.Config.from_json5(json.dumps(config)))


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--topic", default="/detections")
    parser.add_argument("--rate", type=float, default=10.0, help="messages per second")
    parser.add_argument("--table", choices=sorted(TABLES), default="cup-right")
    parser.add_argument("--connect", metavar="ENDPOINT", help="publish through this router")
    parser.add_argument(
        "--listen", metavar="ENDPOINT", default=LOOPBACK, help=f"be the router here ({LOOPBACK})"
    )
    parser.add_argument("--key-form", choices=("rmw_zenoh", "ros2dds"), default="rmw_zenoh")
    parser.add_argument("--optical", action="store_true", help="publish in an optical frame")
    parser.add_argument("--domain-id", type=int, default=0)
    options = parser.parse_args()
    key = (
        rmw_zenoh_key(
            options.topic, domain_id=options.domain_id, typename=ros_messages.DETECTIONS_TYPE
        )
        if options.key_form == "rmw_zenoh"
        else bridge_key(options.topic)
    )
    shown = {"table": options.table}
    stop = threading.Event()
    try:
        opened = session(options.connect, options.listen)
    except zenoh.ZError as error:
        where = options.connect or options.listen
        print(f"detector: cannot open Zenoh at {where} ({str(error).splitlines()[0][:100]});"
              " if a router already listens there, pass --connect it", file=sys.stderr)  # fmt: skip
        return 2
    with opened as zenoh_session:
        publisher = zenoh_session.declare_publisher(key)
        print(f"detector: publishing {options.table!r} on {key} at {options.rate:g} Hz", flush=True)
        print(f"detector: type a table ({', '.join(TABLES)}) and Enter; Ctrl-D stops", flush=True)

        def publish() -> None:
            while not stop.wait(1.0 / options.rate):
                raw = ros_messages.encode(
                    message(shown["table"], optical=options.optical), ros_messages.DETECTIONS_TYPE
                )
                publisher.put(raw)

        worker = threading.Thread(target=publish, daemon=True)
        worker.start()
        try:
            for line in sys.stdin:
                name = line.strip()
                if name in TABLES:
                    shown["table"] = name
                    print(f"detector: now publishing {name!r}", flush=True)
                elif name:
                    print(f"detector: no table {name!r}; try {', '.join(TABLES)}", flush=True)
        except KeyboardInterrupt:
            pass
        stop.set()
        worker.join(1.0)
    return 0


if __name__ == "__main__":
    sys.exit(main())
