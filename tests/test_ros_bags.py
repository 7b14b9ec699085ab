"""rosbag2 bags (MCAP and SQLite) as percepts: replayed by the chat, picked by a script."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from scenechat.grounding import DEFAULT_SYNONYMS, FrameError, MiddlewareError
from scenechat.grounding import ros_messages as rm
from scenechat.grounding.bag_source import bag_frame, is_bag, read_detections
from tests.helpers import scenechat
from tests.ros_support import BOOK_AND_CUP_LEFT, BOOK_AND_CUP_RIGHT, Chat, table, write_bag

SECOND = 1_000_000_000


def two_tables(path: Path, *, storage: str = "mcap") -> Path:
    """#0 the cup right of the book, #1 the cup left of it, one second apart."""
    return write_bag(
        path,
        [(5 * SECOND, table(BOOK_AND_CUP_RIGHT)), (6 * SECOND, table(BOOK_AND_CUP_LEFT))],
        storage=storage,
    )


def cup_x(frame) -> float:  # type: ignore[no-untyped-def]
    return float(next(o for o in frame.objects if o.id == "D").position_in_table_m[0])


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_a_bag_is_read_from_its_folder_or_its_storage_file(tmp_path: Path, storage: str) -> None:
    bag = two_tables(tmp_path / "bag", storage=storage)
    (file,) = [p for p in bag.iterdir() if p.suffix in (".mcap", ".db3")]
    for path in (bag, file):
        assert is_bag(path)
        assert cup_x(bag_frame(path, 0, topic=None, synonyms=DEFAULT_SYNONYMS)) == pytest.approx(
            0.3
        )
        assert cup_x(bag_frame(path, None, topic=None, synonyms=DEFAULT_SYNONYMS)) == pytest.approx(
            -0.3
        )
    with pytest.raises(FrameError, match=r"has 2 detections messages \(#0 to #1\); there is no #2"):
        bag_frame(bag, 2, topic=None, synonyms=DEFAULT_SYNONYMS)


def test_a_script_picks_bag_messages_and_recognises_them(tmp_path: Path) -> None:
    two_tables(tmp_path / "bag")
    script = tmp_path / "bag.txt"
    script.write_text(
        "!percepts bag#0\nthis is tidy\n< learned\n"
        "!percepts bag\nthis is messy\n"
        "!percepts bag#0\nwhat scene is this\n< tidy\n"
        "!percepts bag#7\n",
        encoding="utf-8",
    )
    result = scenechat("run", "--json", "--memory", ":memory:", "--no-record", str(script))
    turns = [json.loads(line) for line in result.stdout.splitlines()]
    assert result.returncode == 0, result.stderr
    assert "hasCupRight" in turns[0]["scene"]
    assert "hasCupLeft" in turns[1]["scene"]
    assert turns[2]["matches"][0] == {"name": "tidy", "degree": 1.0}
    assert turns[3]["intent"] == "error"
    assert turns[3]["user"] == "!percepts bag#7"
    assert "there is no #7" in turns[3]["error"]


def test_the_chat_replays_a_bag_at_its_recorded_pace(tmp_path: Path) -> None:
    bag = two_tables(tmp_path / "bag")
    chat = Chat("--percepts", str(bag), "--memory", ":memory:", "--no-record")
    try:
        first = chat.turn("what do you see")  # at once: #0
        time.sleep(1.5)  # #1 was recorded 1 s after #0
        second = chat.turn("what do you see")
    finally:
        assert chat.close() == 0
    assert "hasCupRight" in first["scene"]
    assert "hasCupLeft" in second["scene"]


def test_a_bag_without_the_topic_names_what_it_has(tmp_path: Path) -> None:
    bag = two_tables(tmp_path / "bag")
    expected = (
        r"no vision_msgs/msg/Detection3DArray messages on /objects; "
        r"its topics: /detections \(vision_msgs/msg/Detection3DArray\)"
    )
    with pytest.raises(MiddlewareError, match=expected):
        read_detections(bag, topic="/objects")
    strings = write_bag(
        tmp_path / "strings",
        [(SECOND, rm.encode(rm.string_message("hi"), rm.STRING_TYPE))],
        topic="/chatter",
        typename=rm.STRING_TYPE,
    )
    result = scenechat("chat", "--percepts", str(strings), "--memory", ":memory:", stdin="hi\n")
    assert result.returncode == 2
    assert "its topics: /chatter (std_msgs/msg/String)" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_truncated_bag_is_one_message(tmp_path: Path) -> None:
    bag = two_tables(tmp_path / "bag")
    (file,) = bag.glob("*.mcap")
    file.write_bytes(file.read_bytes()[: file.stat().st_size // 2])
    result = scenechat("chat", "--percepts", str(bag), "--memory", ":memory:", stdin="hi\n")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert f"bag {bag}: cannot be read" in lines[0]
    assert "Traceback" not in result.stderr


def test_a_bad_message_in_a_bag_is_skipped_and_the_replay_goes_on(tmp_path: Path) -> None:
    bag = write_bag(
        tmp_path / "bag",
        [(SECOND, table(BOOK_AND_CUP_RIGHT)), (SECOND + 1, b"\x00\x01\x00\x00\xff")],
    )
    result = scenechat(
        "chat", "--json", "--percepts", str(bag), "--memory", ":memory:", "--no-record",
        stdin="what do you see\n",
    )  # fmt: skip
    assert result.returncode == 0
    assert "hasCupRight" in json.loads(result.stdout)["scene"]
    assert result.stderr.count("skipped, the percepts stay as they were") == 1
    assert f"1 message from {bag} was skipped in all" in result.stderr
