"""Percepts as a JSON Lines stream, read while the person chats."""

from __future__ import annotations

import json
import subprocess
import time
from pathlib import Path

import pytest

from tests.helpers import SCENECHAT, read_until, say, scenechat, start_scenechat

TWO_BOOKS = {
    "objects": [
        {"id": "A", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.0]},
        {"id": "B", "types": {"Book": 0.8}, "position": [0.3, 0.4, 0.0]},
    ]
}
BOOK_AND_CUP = {
    "objects": [
        {"id": "A", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.0]},
        {"id": "C", "types": {"Cup": 0.9}, "position": [0.3, 0.4, 0.0]},
    ]
}


def test_a_followed_file_gives_the_newest_frame_at_each_turn(tmp_path: Path) -> None:
    stream = tmp_path / "percepts.jsonl"
    stream.write_text(json.dumps(TWO_BOOKS) + "\n")
    process = start_scenechat(
        "--percepts", str(stream), "--memory", ":memory:", "--no-record", "--json"
    )
    assert process.stdin is not None
    say(process, "this is a shelf\n")
    first = json.loads(read_until(process, "\n"))
    with stream.open("a") as appending:  # the perception pipeline sees something new
        appending.write(json.dumps(BOOK_AND_CUP) + "\n")
    deadline = time.monotonic() + 30  # the stream is polled: ask until the new frame is in
    while True:
        say(process, "what is this?\n")
        second = json.loads(read_until(process, "\n"))
        if "hasCupRight" in second["scene"] or time.monotonic() > deadline:
            break
        time.sleep(0.1)
    process.stdin.close()
    assert process.wait(timeout=30) == 0
    # 10 cm boxes 30 cm apart: near to (0.30 - 0.20) / 0.25 = 0.4 (see grounding/spatial.py)
    assert first["scene"] == pytest.approx(
        {"hasBookLeft": 1.0, "hasBookNear": 0.8, "hasBookRight": 0.8}
    )
    assert second["scene"] == pytest.approx(
        {"hasBookLeft": 1.0, "hasBookNear": 0.4, "hasCupNear": 0.4, "hasCupRight": 0.9}
    )
    assert second["matches"] == []


def test_a_stream_on_standard_input_feeds_a_script(tmp_path: Path) -> None:
    script = tmp_path / "s.txt"
    script.write_text(
        "this is a shelf\n"
        "< I learned 'shelf' from hasBookLeft 1.00, hasBookNear 0.80, hasBookRight 0.80\n"
    )
    lines = json.dumps(TWO_BOOKS) + "\n"
    result = scenechat(
        "run", str(script), "--percepts", "-", "--memory", ":memory:", "--no-record", stdin=lines
    )
    assert result.returncode == 0, result.stderr


def test_a_stream_with_no_valid_frame_yet_is_an_empty_table(tmp_path: Path) -> None:
    stream = tmp_path / "empty.jsonl"
    stream.write_text("")
    result = scenechat(
        "--percepts", str(stream), "--memory", ":memory:", "--no-record", stdin="this is a desk\n"
    )
    assert result.returncode == 0
    assert "nothing to learn" in result.stdout


def test_chat_with_frames_on_standard_input_needs_a_terminal() -> None:
    result = subprocess.run(
        [str(SCENECHAT), "--percepts", "-", "--no-record"],
        input="",
        capture_output=True,
        text=True,
        timeout=30,
        start_new_session=True,
        check=False,
    )
    assert result.returncode == 2
    assert "what you say is read from the terminal, but there is none" in result.stderr
