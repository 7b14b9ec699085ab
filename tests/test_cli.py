"""The `scenechat` command line, driven as a user or another program would drive it."""

from __future__ import annotations

import hashlib
import json
import tomllib
from pathlib import Path
from typing import Any

import pytest

from tests.helpers import EXAMPLES, scenechat

REQUIRED_KEYS = {"turn", "user", "intent", "reply", "ms"}


def turns(stdout: str) -> list[dict[str, Any]]:
    lines = stdout.splitlines()
    parsed = [json.loads(line) for line in lines]
    assert all(isinstance(item, dict) for item in parsed)
    return parsed


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def by_utterance(items: list[dict[str, Any]], user: str) -> list[dict[str, Any]]:
    return [item for item in items if item["user"] == user]


def test_the_paper_script_gives_the_papers_individuals_recognitions_and_hierarchy() -> None:
    result = scenechat(
        "run", str(EXAMPLES / "paper.txt"), "--memory", ":memory:", "--no-record", "--json"
    )
    assert result.returncode == 0, result.stderr
    items = turns(result.stdout)
    assert [item["turn"] for item in items] == list(range(1, len(items) + 1))
    assert all(item.keys() >= REQUIRED_KEYS for item in items)
    teach = [item for item in items if item["intent"] == "teach"]
    assert [t["learned"] for t in teach] == ["Scene1", "Scene2", "Scene3"]
    assert [t["scene"] for t in teach] == [
        {"hasBookRight": 0.8},
        {"hasBookRight": 1.2, "hasCupRight": 0.5},
        {"hasBookRight": 1.0, "hasCupRight": pytest.approx(0.7)},
    ]
    final = by_utterance(items, "what is this?")
    degrees = [{m["name"]: m["degree"] for m in item["matches"]} for item in final]
    assert degrees == [
        {"Scene1": 1.0},
        {"Scene1": 1.0, "Scene2": 1.0, "Scene3": pytest.approx(3 / 7)},
        {"Scene1": 1.0, "Scene3": 1.0, "Scene2": pytest.approx(2 / 3)},
    ]
    assert [m["degree"] for m in final[1]["matches"]] == sorted(
        (m["degree"] for m in final[1]["matches"]), reverse=True
    )
    listing = by_utterance(items, "what do you know?")[0]
    assert listing["scenes"] == ["Scene1", "Scene2", "Scene3"]
    assert {(h["sub"], h["sup"]): h["degree"] for h in listing["hierarchy"]} == pytest.approx(
        {
            ("Scene2", "Scene1"): 1,
            ("Scene3", "Scene1"): 1,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 2 / 3,
        }
    )


def test_the_printed_individuals_give_the_printed_hierarchy() -> None:
    result = scenechat(
        "run", str(EXAMPLES / "paper-printed.txt"), "--memory", ":memory:", "--no-record", "--json"
    )
    assert result.returncode == 0, result.stderr
    listing = by_utterance(turns(result.stdout), "what do you know?")[0]
    assert {(h["sub"], h["sup"]): h["degree"] for h in listing["hierarchy"]} == pytest.approx(
        {
            ("Scene2", "Scene1"): 1,
            ("Scene3", "Scene1"): 1,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 1 / 3,
        }
    )


@pytest.fixture
def memory(tmp_path: Path) -> Path:
    """A memory file that already holds the paper's three scenes."""
    path = tmp_path / "memory.sqlite"
    result = scenechat("run", str(EXAMPLES / "paper.txt"), "--memory", str(path), "--no-record")
    assert result.returncode == 0
    return path


def test_a_malformed_percepts_file_is_one_message_and_the_memory_is_unchanged(
    tmp_path: Path, memory: Path
) -> None:
    before = digest(memory)
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [{"id": "B", "types": {"Book": 1.5}}], "relations": []}')
    result = scenechat(
        "--percepts", str(bad), "--memory", str(memory), "--no-record", stdin="this is a desk\n"
    )
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        f"scenechat: frame {bad}: objects[0].types.Book: expected a degree in [0, 1], got 1.5"
    ]
    assert "Traceback" not in result.stderr
    assert digest(memory) == before


def test_a_failing_directive_is_an_error_turn_and_the_script_goes_on(
    tmp_path: Path, memory: Path
) -> None:
    before = digest(memory)
    script = tmp_path / "bad.txt"
    script.write_text(
        '!percepts {"objects": [{"id": "B", "types": {"Book": NaN}}]}\n'
        "!percepts missing.json\n"
        "what is this?\n"
        "< This is Scene1\n"
    )
    result = scenechat("run", str(script), "--memory", str(memory), "--no-record", "--json")
    assert result.returncode == 0, result.stderr
    first, second, third = turns(result.stdout)
    assert first["intent"] == second["intent"] == "error"
    assert first["user"] == '!percepts {"objects": [{"id": "B", "types": {"Book": NaN}}]}'
    assert "NaN is not a number" in first["error"]
    assert second["user"] == "!percepts missing.json"
    assert "no such file" in second["error"]
    assert third["intent"] == "recognise"
    assert digest(memory) == before


def test_a_failed_expectation_shows_line_expectation_and_reply(tmp_path: Path) -> None:
    script = tmp_path / "wrong.txt"
    script.write_text("what is this?\n< This is a kitchen\n")
    result = scenechat("run", str(script), "--memory", ":memory:", "--no-record")
    assert result.returncode == 1
    assert f"{script}:2" in result.stderr
    assert "'This is a kitchen'" in result.stderr
    assert "I don't know any scenes yet" in result.stderr


def test_chatting_through_a_pipe_teaches_a_scene_that_the_next_session_recognises(
    tmp_path: Path,
) -> None:
    memory = tmp_path / "memory.sqlite"
    first = scenechat(
        "--memory", str(memory), "--no-record", stdin="this is a reading desk\nquit\n"
    )
    assert first.returncode == 0, first.stderr
    assert "you> " in first.stdout
    assert "I learned 'reading desk' from hasBookRight 0.80" in first.stdout
    second = scenechat(
        "chat", "--memory", str(memory), "--no-record", stdin="what does this look like?\n"
    )
    assert second.returncode == 0
    assert "This is reading desk (definitely, 1.00)." in second.stdout
    assert "I remember 1 scene" in second.stdout


def test_chat_with_json_prints_only_json_lines() -> None:
    result = scenechat(
        "--json",
        "--memory",
        ":memory:",
        "--no-record",
        stdin="help\nthis is a desk\nwhat is this?\n",
    )
    assert result.returncode == 0
    items = turns(result.stdout)
    assert [item["intent"] for item in items] == ["help", "teach", "recognise"]
    assert items[2]["matches"] == [{"name": "desk", "degree": 1.0}]


def test_the_default_memory_lives_in_the_scenechat_home(private_home: Path) -> None:
    result = scenechat("--no-record", stdin="this is a desk\n")
    assert result.returncode == 0
    assert (private_home / "memory.sqlite").is_file()


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (("--fuzziness", "2"), "expected a number in (0, 1]"),
        (("--threshold", "zero"), "expected a number in (0, 1]"),
        (("run",), "the following arguments are required: SCRIPT"),
        (("run", "no-such-script.txt", "--memory", ":memory:"), "no such file"),
        (("--memory", "/"), "is a directory"),
    ],
)
def test_bad_command_lines_get_one_message_and_status_two(
    args: tuple[str, ...], fragment: str
) -> None:
    result = scenechat(*args, "--no-record")
    assert result.returncode == 2
    assert fragment in result.stderr
    assert "Traceback" not in result.stderr


def test_synonyms_from_a_file_name_types_for_this_robot(tmp_path: Path) -> None:
    words = tmp_path / "words.json"
    words.write_text('{"tome": "Book", "beaker": "Cup"}')
    result = scenechat(
        "--memory",
        ":memory:",
        "--no-record",
        "--synonyms",
        str(words),
        stdin="show scene 2\nwhere is the tome left of the beaker?\n",
    )
    assert result.returncode == 0
    assert "B (a book, 0.70; 'the tome left of the beaker' to 0.50)" in result.stdout
    words.write_text('{"tome": 3}')
    bad = scenechat("--memory", ":memory:", "--no-record", "--synonyms", str(words), stdin="")
    assert bad.returncode == 2
    assert "expected an object of words to type names" in bad.stderr


def test_the_version_is_the_one_pyproject_declares() -> None:
    declared = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())
    result = scenechat("--version")
    assert result.stdout.strip() == f"scenechat {declared['project']['version']}"
