"""A stand-in robot for the ROS 2 tests: a Zenoh router on a loopback port, and bags.

Messages are built and CDR-encoded by rosbags (through scenechat's registered vision_msgs
types); the router is a Zenoh session in router mode listening on 127.0.0.1 only, with
scouting off, as the robot's rmw_zenoh router (rmw_zenohd) would be.
"""

from __future__ import annotations

import json
import socket
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

zenoh = pytest.importorskip("zenoh", reason="the 'ros' extra (eclipse-zenoh) is not installed")
pytest.importorskip("rosbags", reason="the 'ros' extra (rosbags) is not installed")

from scenechat.grounding import ros_messages  # noqa: E402
from scenechat.grounding.ros_messages import Detected  # noqa: E402
from tests.helpers import read_until, say, start_scenechat  # noqa: E402

DETECTIONS = ros_messages.DETECTIONS_TYPE
DETECTIONS_HASH = "RIHS01_793f5eab9595ac1c0da07873cc859db42eae51f0ee76056db8562515d830e018"
"""vision_msgs/msg/Detection3DArray's type hash as published for ROS 2 (Jazzy and later)."""
STRING_HASH = "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
"""std_msgs/msg/String's type hash as published for ROS 2."""


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def endpoint(port: int) -> str:
    return f"tcp/127.0.0.1:{port}"


def open_router(port: int) -> Any:
    config = {
        "mode": "router",
        "listen": {"endpoints": [endpoint(port)]},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
    }
    return zenoh.open(zenoh.Config.from_json5(json.dumps(config)))


@contextmanager
def router(port: int | None = None) -> Iterator[tuple[Robot, str]]:
    """A router session (as a Robot) and the endpoint it listens on."""
    port = port or free_port()
    session = open_router(port)
    try:
        yield Robot(session), endpoint(port)
    finally:
        session.close()


def rmw_key(topic: str = "detections", *, domain: int = 0, type_part: str | None = None) -> str:
    """rmw_zenoh's key, spelled out here (not with scenechat's helper) from its documented form."""
    type_part = type_part or "vision_msgs::msg::dds_::Detection3DArray_"
    return f"{domain}/{topic}/{type_part}/{DETECTIONS_HASH}"


def table(
    objects: Sequence[tuple[str, str, float, tuple[float, float, float]]],
    *,
    frame_id: str = "base_link",
    size_m: tuple[float, float, float] = (0.1, 0.1, 0.1),
) -> bytes:
    """CDR bytes of a Detection3DArray: (id, class_id, score, centre) per detection."""
    detected = [Detected(i, ((c, s),), centre_m=p, size_m=size_m) for i, c, s, p in objects]
    message = ros_messages.detections_message(detected, frame_id=frame_id, stamp_ns=1)
    return ros_messages.encode(message, DETECTIONS)


# The scene INTERFACES.md shows, in the REP 103 body frame: table (x, y, z) is body (y, -x, z).
BOOK_AND_CUP_RIGHT = [("B", "book", 1.0, (0.40, 0.0, 0.02)), ("D", "mug", 0.9, (0.42, -0.30, 0.02))]
BOOK_AND_CUP_LEFT = [("B", "book", 1.0, (0.40, 0.0, 0.02)), ("D", "mug", 0.9, (0.42, 0.30, 0.02))]


def write_bag(
    path: Path,
    messages: Sequence[tuple[int, bytes]],
    *,
    topic: str = "/detections",
    storage: str = "mcap",
    typename: str = DETECTIONS,
) -> Path:
    """A rosbag2 bag (version 9) of (stamp_ns, CDR) messages on one topic."""
    from rosbags.rosbag2 import StoragePlugin, Writer  # noqa: PLC0415

    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(path, version=9, storage_plugin=plugin) as writer:
        connection = writer.add_connection(topic, typename, typestore=ros_messages.typestore())
        for stamp, raw in messages:
            writer.write(connection, stamp, raw)
    return path


def wait_until(condition: Any, timeout_s: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.02)
    return bool(condition())


class Robot:
    """Publishes on a router session once a subscriber has been matched (no lost first message)."""

    def __init__(self, session: Any) -> None:
        self.session = session
        self._publishers: dict[str, Any] = {}

    def put(self, key: str, raw: bytes, *, attachment: bytes | None = None) -> None:
        if key not in self._publishers:
            publisher = self.session.declare_publisher(key)
            assert wait_until(lambda: publisher.matching_status.matching, 30.0), (
                f"no subscriber matched {key}"
            )
            self._publishers[key] = publisher
        self._publishers[key].put(raw, attachment=attachment)


class Detector:
    """A detector publishing a table at `rate_hz` on a thread until stopped."""

    def __init__(self, robot: Robot, *, key: str, raw: bytes, rate_hz: float = 30.0) -> None:
        import threading  # noqa: PLC0415

        self.robot, self.key, self.raw, self.rate_hz = robot, key, raw, rate_hz
        self.published = 0
        self._stop = threading.Event()
        robot.put(key, raw)  # waits for the subscriber
        self.published = 1
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.wait(1.0 / self.rate_hz):
            self.robot.put(self.key, self.raw)
            self.published += 1

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(2.0)


def sockets_of(pid: int) -> list[tuple[str, str, str, str]]:
    """(protocol, local address, remote address, state) of every inet socket `pid` holds."""
    import os  # noqa: PLC0415

    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:[") : -1])
    found = []
    for protocol in ("tcp", "tcp6", "udp", "udp6"):
        with open(f"/proc/{pid}/net/{protocol}", encoding="ascii") as table_file:
            next(table_file)
            for line in table_file:
                fields = line.split()
                if fields[9] in inodes:
                    found.append((protocol, _address(fields[1]), _address(fields[2]), fields[3]))
    return found


def _address(hex_address: str) -> str:
    """/proc/net's hex ip:port as text (IPv4 and IPv6)."""
    import ipaddress  # noqa: PLC0415

    host, port = hex_address.split(":")
    raw = bytes.fromhex(host)
    if len(raw) == 4:
        return f"{ipaddress.IPv4Address(raw[::-1])}:{int(port, 16)}"
    words = b"".join(raw[i : i + 4][::-1] for i in range(0, 16, 4))
    ip = ipaddress.IPv6Address(words)
    shown = str(ip.ipv4_mapped) if ip.ipv4_mapped else str(ip)
    return f"{shown}:{int(port, 16)}"


TCP_LISTEN = "0A"


class Chat:
    """`scenechat chat --json` with pipes: one utterance in, one JSON turn out."""

    def __init__(self, *args: str) -> None:
        self.process = start_scenechat("chat", "--json", *args)

    def turn(self, text: str) -> dict[str, Any]:
        say(self.process, text + "\n")
        line = read_until(self.process, "\n", timeout_s=60.0)
        assert line.strip(), f"no turn for {text!r}; stderr: {self.stderr()}"
        return json.loads(line)  # type: ignore[no-any-return]

    def stderr(self) -> str:
        self.close()
        assert self.process.stderr is not None
        return self.process.stderr.read()

    def close(self) -> int:
        if self.process.poll() is None:
            assert self.process.stdin is not None
            self.process.stdin.close()
            self.process.wait(30)
        return self.process.returncode
