"""Live ROS 2 percepts over Zenoh: a router-mode session on a loopback port plays the robot.

The source is driven directly here (what it hands over, what it says about bad messages);
tests/test_ros_cli.py drives the command line a person would use.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable
from pathlib import Path

import pytest

from scenechat.grounding import DEFAULT_SYNONYMS, MiddlewareError
from scenechat.grounding import ros_messages as rm
from scenechat.grounding.zenoh_source import ZenohFrameSource, client_config
from tests.ros_support import (
    BOOK_AND_CUP_LEFT,
    BOOK_AND_CUP_RIGHT,
    Robot,
    rmw_key,
    router,
    table,
    wait_until,
)


class Heard:
    """The warnings a source reports."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def __call__(self, message: str) -> None:
        self.lines.append(message)


def source(endpoint: str, heard: Heard, *, domain: int = 0) -> ZenohFrameSource:
    return ZenohFrameSource(
        "/detections",
        endpoint=endpoint,
        domain_id=domain,
        synonyms=DEFAULT_SYNONYMS,
        report=heard,
    )


def publish(robot: Robot, key: str, raw: bytes) -> None:
    """Put once the source's subscription has reached the router."""
    robot.put(key, raw)


def test_the_configuration_connects_only_and_never_scouts() -> None:
    config = client_config("tcp/127.0.0.1:7447")
    assert config["mode"] == "client"
    assert config["listen"] == {"endpoints": []}
    assert config["scouting"] == {"multicast": {"enabled": False}, "gossip": {"enabled": False}}


@pytest.mark.parametrize("key", [rmw_key(), "detections"], ids=["rmw_zenoh", "ros2dds-bridge"])
def test_both_key_forms_deliver_frames(key: str) -> None:
    heard = Heard()
    with router() as (robot, endpoint):
        frames = source(endpoint, heard)
        try:
            publish(robot, key, table(BOOK_AND_CUP_RIGHT))
            assert frames.wait_for_first(5.0)
            frame = frames.latest()
        finally:
            frames.close()
    assert frame is not None
    positions = {o.id: o.position_in_table_m for o in frame.objects}
    assert positions["B"] == pytest.approx((0.0, 0.40, 0.02))
    assert positions["D"] == pytest.approx((0.30, 0.42, 0.02))
    assert heard.lines == []


def test_the_domain_id_is_part_of_rmw_zenohs_key() -> None:
    heard = Heard()
    with router() as (robot, endpoint):
        frames = source(endpoint, heard, domain=7)
        try:
            publish(robot, rmw_key(domain=7), table(BOOK_AND_CUP_LEFT))
            robot.session.put(rmw_key(domain=0), table(BOOK_AND_CUP_RIGHT))  # another domain
            assert frames.wait_for_first(5.0)
            frame = frames.latest()
            robot.put(rmw_key(domain=7), table([]))  # sent after domain 0's
            assert wait_until(lambda: frames.slot.delivered == 2)
            last = frames.latest()
        finally:
            frames.close()
    assert frame is not None
    assert {o.id: o.position_in_table_m for o in frame.objects}["D"] == pytest.approx(
        (-0.30, 0.42, 0.02)
    )
    assert last is not None
    assert last.objects == ()  # domain 0's table never came in between


def test_newest_frame_wins_and_replaced_frames_are_counted() -> None:
    heard = Heard()
    with router() as (robot, endpoint):
        frames = source(endpoint, heard)
        try:
            for _ in range(5):
                publish(robot, rmw_key(), table(BOOK_AND_CUP_RIGHT))
            publish(robot, rmw_key(), table(BOOK_AND_CUP_LEFT))
            assert wait_until(lambda: frames.slot.delivered == 6)
            frame = frames.latest()
            assert frames.latest() is None  # taken: nothing newer
        finally:
            frames.close()
    assert frame is not None
    assert {o.id: o.position_in_table_m for o in frame.objects}["D"] == pytest.approx(
        (-0.30, 0.42, 0.02)
    )
    assert frames.slot.dropped == 5


def test_an_empty_detection_array_is_an_empty_table() -> None:
    heard = Heard()
    with router() as (robot, endpoint):
        frames = source(endpoint, heard)
        try:
            publish(robot, rmw_key(), table([]))
            assert frames.wait_for_first(5.0)
            frame = frames.latest()
        finally:
            frames.close()
    assert frame is not None
    assert frame.objects == ()
    assert heard.lines == []


def _nan_table() -> bytes:
    return table([("B", "book", 1.0, (math.nan, 0.0, 0.0))])


def _duplicate_ids() -> bytes:
    return table([("B", "book", 1.0, (0.4, 0.0, 0.0)), ("B", "cup", 1.0, (0.4, 0.3, 0.0))])


BAD_MESSAGES: dict[str, tuple[Callable[[], bytes], str]] = {
    "malformed CDR": (lambda: b"\x00\x01\x00\x00\xff\xff\xff", "do not decode as"),
    "truncated CDR": (lambda: table(BOOK_AND_CUP_RIGHT)[:40], "do not decode as"),
    "not CDR at all": (lambda: b"hello", "not CDR"),
    "NaN in a pose": (_nan_table, "objects[0].position"),
    "duplicate ids": (_duplicate_ids, "objects[1].id"),
    "a std_msgs/String on the bridge key": (
        lambda: rm.encode(rm.string_message("hi"), rm.STRING_TYPE),
        "do not decode as",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_MESSAGES))
def test_a_bad_message_is_skipped_with_one_warning_and_the_last_frame_stays(case: str) -> None:
    make, expected = BAD_MESSAGES[case]
    heard = Heard()
    with router() as (robot, endpoint):
        frames = source(endpoint, heard)
        try:
            publish(robot, "detections", table(BOOK_AND_CUP_RIGHT))
            assert frames.wait_for_first(5.0)
            good = frames.latest()
            for _ in range(3):
                publish(robot, "detections", make())
            assert wait_until(lambda: frames.skipped == 3)
            assert frames.latest() is None  # nothing replaced the good frame
        finally:
            frames.close()
    assert good is not None
    assert len(heard.lines) == 1, heard.lines  # said once, then counted
    assert expected in heard.lines[0]
    assert "skipped, the percepts stay as they were" in heard.lines[0]
    assert "Traceback" not in heard.lines[0]


def test_the_wrong_message_type_on_rmw_zenohs_topic_is_named() -> None:
    heard = Heard()
    string_key = "0/detections/std_msgs::msg::dds_::String_/RIHS01_x"
    with router() as (robot, endpoint):
        frames = source(endpoint, heard)
        try:
            publish(robot, string_key, rm.encode(rm.string_message("hi"), rm.STRING_TYPE))
            publish(robot, string_key, rm.encode(rm.string_message("ho"), rm.STRING_TYPE))
            assert wait_until(lambda: frames.skipped == 2)
        finally:
            frames.close()
    (line,) = heard.lines
    assert "carries std_msgs::msg::dds_::String_ messages" in line
    assert frames.slot.delivered == 0


def test_an_unknown_frame_id_and_a_zero_size_box_are_noted_once_and_used() -> None:
    heard = Heard()
    with router() as (robot, endpoint):
        frames = source(endpoint, heard)
        try:
            for _ in range(3):
                publish(
                    robot,
                    rmw_key(),
                    table([("p", "cup", 0.9, (0.4, 0.1, 0.0))], frame_id="tray", size_m=(0, 0, 0)),
                )
            assert wait_until(lambda: frames.slot.delivered == 3)
            frame = frames.latest()
        finally:
            frames.close()
    assert frame is not None
    assert frame.objects[0].position_in_table_m == pytest.approx((-0.1, 0.4, 0.0))
    assert len(heard.lines) == 2, heard.lines
    assert any("'tray'" in line and "body axes" in line for line in heard.lines)
    assert any("default" in line for line in heard.lines)


def test_an_endpoint_with_nothing_behind_it_is_one_message() -> None:
    from tests.ros_support import free_port  # noqa: PLC0415

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    with pytest.raises(MiddlewareError) as raised:
        source(endpoint, Heard())
    message = str(raised.value)
    assert f"cannot reach a Zenoh router at {endpoint}" in message
    assert "\n" not in message
    assert str(Path.home()) + "/" not in message  # no path of the machine it was built on
    assert ".cargo" not in message


def test_the_attachment_layout_is_what_zenoh_ext_deserialises() -> None:
    """rmw_zenoh reads its attachment with zenoh-ext's deserializer: check ours against it."""
    import zenoh  # noqa: PLC0415
    from zenoh.ext import Int64, UInt8, z_deserialize  # noqa: PLC0415

    from scenechat.grounding.zenoh_node import rmw_attachment  # noqa: PLC0415

    gid = bytes(range(16))
    raw = rmw_attachment(41, source_timestamp_ns=1_700_000_000_123_456_789, gid=gid)
    assert len(raw) == 33
    sequence, stamp, decoded_gid = z_deserialize(
        tuple[Int64, Int64, list[UInt8]], zenoh.ZBytes(raw)
    )
    assert (int(sequence), int(stamp)) == (41, 1_700_000_000_123_456_789)
    assert bytes(int(b) for b in decoded_gid) == gid
    assert struct.unpack_from("<q", raw, 0) == (41,)
