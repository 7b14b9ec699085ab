"""The bad-input corpus: every case gets one clear message, no traceback, and changes nothing.

Each case runs the real command line against a memory that already holds the paper's three
scenes, and checks the exit status, that the message says what was wrong, that no traceback
reached the person, and that the memory file is byte for byte what it was.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sqlite3
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.helpers import EXAMPLES, scenechat

GOOD = {"id": "B", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.02]}


def frame_text(frame: object) -> str:
    return json.dumps(frame)


@dataclass(frozen=True)
class Case:
    name: str
    kind: str  # frame | script | utterance | cli | memory
    content: str | bytes | Callable[[Path], str] | None
    fragment: str
    status: int = 2


def objects(*items: object, relations: object = None) -> str:
    frame: dict[str, object] = {"objects": list(items)}
    if relations is not None:
        frame["relations"] = relations
    return frame_text(frame)


FRAMES = [
    Case("bad JSON", "frame", '{"objects": [', "not valid JSON"),
    Case("empty file", "frame", "", "is empty"),
    Case("only white space", "frame", "  \n\t\n", "is empty"),
    Case("not an object", "frame", "[1, 2]", "expected a JSON object"),
    Case("no objects key", "frame", "{}", "missing 'objects'"),
    Case("objects not a list", "frame", '{"objects": {}}', "objects: expected a list"),
    Case("unknown top-level key", "frame", objects(GOOD)[:-1] + ', "colour": 1}', "only the keys"),
    Case(
        "NaN degree",
        "frame",
        '{"objects": [{"id": "B", "types": {"Book": NaN}, "position": [0,0,0]}]}',
        "NaN is not a number",
    ),
    Case(
        "Infinity position",
        "frame",
        '{"objects": [{"id": "B", "types": {"Book": 1}, "position": [Infinity,0,0]}]}',
        "Infinity is not a number",
    ),
    Case(
        "-Infinity",
        "frame",
        '{"objects": [{"id": "B", "types": {"Book": 1}, "position": [-Infinity,0,0]}]}',
        "-Infinity is not a number",
    ),
    Case(
        "degree above 1",
        "frame",
        objects({**GOOD, "types": {"Book": 1.5}}),
        "expected a degree in [0, 1], got 1.5",
    ),
    Case(
        "degree below 0",
        "frame",
        objects({**GOOD, "types": {"Book": -0.2}}),
        "expected a degree in [0, 1], got -0.2",
    ),
    Case(
        "degree as text",
        "frame",
        objects({**GOOD, "types": {"Book": "high"}}),
        "expected a degree in [0, 1]",
    ),
    Case(
        "degree as bool",
        "frame",
        objects({**GOOD, "types": {"Book": True}}),
        "expected a degree in [0, 1], got true",
    ),
    Case("no types", "frame", objects({**GOOD, "types": {}}), "with at least one"),
    Case(
        "lowercase type",
        "frame",
        objects({**GOOD, "types": {"book": 1}}),
        "a capitalised type name",
    ),
    Case("duplicate ids", "frame", objects(GOOD, GOOD), "an id not used by another object"),
    Case(
        "id not a string",
        "frame",
        objects({**GOOD, "id": 7}),
        "objects[0].id: expected a non-empty string",
    ),
    Case(
        "missing position",
        "frame",
        objects({"id": "B", "types": {"Book": 1}}),
        "objects[0].position",
    ),
    Case(
        "position of two numbers", "frame", objects({**GOOD, "position": [0, 1]}), "three numbers"
    ),
    Case("huge integer", "frame", objects({**GOOD, "position": [0, 0, 10**400]}), "three numbers"),
    Case(
        "zero size", "frame", objects({**GOOD, "size": [0.1, 0.0, 0.1]}), "three positive numbers"
    ),
    Case(
        "unknown relation word",
        "frame",
        objects(
            GOOD,
            {**GOOD, "id": "D"},
            relations=[{"relation": "on_top_of", "reference": "B", "target": "D", "degree": 1}],
        ),
        "relations[0].relation: expected one of",
    ),
    Case(
        "unknown id in relation",
        "frame",
        objects(
            GOOD, relations=[{"relation": "right_of", "reference": "B", "target": "Z", "degree": 1}]
        ),
        "relations[0].target: expected the id of an object",
    ),
    Case(
        "relation to itself",
        "frame",
        objects(
            GOOD, relations=[{"relation": "right_of", "reference": "B", "target": "B", "degree": 1}]
        ),
        "an object other than the reference",
    ),
    Case(
        "relation degree out of range",
        "frame",
        objects(
            GOOD,
            {**GOOD, "id": "D"},
            relations=[{"relation": "right_of", "reference": "B", "target": "D", "degree": 2}],
        ),
        "relations[0].degree: expected a degree in [0, 1], got 2",
    ),
    Case(
        "relation stated twice",
        "frame",
        objects(
            GOOD,
            {**GOOD, "id": "D"},
            relations=[{"relation": "near", "reference": "B", "target": "D", "degree": 1}] * 2,
        ),
        "each relation stated once",
    ),
    Case(
        "relations not a list", "frame", objects(GOOD, relations={}), "relations: expected a list"
    ),
    Case("invalid UTF-8", "frame", b'{"objects": [{"id": "\xff"}]}', "not UTF-8"),
    Case(
        "observer not an object",
        "frame",
        frame_text({"objects": [GOOD], "observer": 180}),
        'observer: expected an object such as {"yaw_deg": 180}',
    ),
    Case(
        "observer with neither facing nor place",
        "frame",
        frame_text({"objects": [GOOD], "observer": {}}),
        'observer: expected "yaw_deg" (where the observer faces) or "position"',
    ),
    Case(
        "observer yaw not a number",
        "frame",
        frame_text({"objects": [GOOD], "observer": {"yaw_deg": "left"}}),
        "observer.yaw_deg: expected a number of degrees",
    ),
    Case(
        "observer position of two numbers",
        "frame",
        frame_text({"objects": [GOOD], "observer": {"position": [1, 2]}}),
        "observer.position: expected three numbers [x, y, z] in metres",
    ),
    Case(
        "observer in the middle of the objects",
        "frame",
        frame_text({"objects": [GOOD], "observer": {"position": [0.0, 0.4, 1.5]}}),
        "observer.position: expected a place away from the middle of the objects",
    ),
    Case("a directory", "frame", str, "is a directory"),
    Case("no such file", "frame", lambda folder: str(folder / "missing.json"), "no such file"),
    Case(
        "100,000 objects",
        "frame",
        frame_text(
            {
                "objects": [
                    {"id": f"o{i}", "types": {"Cup": 1}, "position": [i, 0, 0]}
                    for i in range(3_001)
                ]
            }
        ),
        "at most 3000 objects",
    ),
]

GOOD_LINE = objects(GOOD, {**GOOD, "id": "D", "position": [0.3, 0.4, 0.02]})

STREAMS = [
    Case(
        "a line of bad JSON", "stream", GOOD_LINE + "\n{oops\n", "line 2: not valid JSON", status=0
    ),
    Case(
        "a NaN line",
        "stream",
        GOOD_LINE + '\n{"objects": [{"id": "B", "types": {"Book": NaN}}]}\n',
        "line 2: NaN is not a number",
        status=0,
    ),
    Case(
        "a degree out of range",
        "stream",
        GOOD_LINE + "\n" + objects({**GOOD, "types": {"Book": 3}}) + "\n",
        "line 2: objects[0].types.Book: expected a degree in [0, 1], got 3",
        status=0,
    ),
    Case(
        "duplicate ids in a line",
        "stream",
        GOOD_LINE + "\n" + objects(GOOD, GOOD) + "\n",
        "line 2: objects[1].id",
        status=0,
    ),
    Case(
        "a line that is a list",
        "stream",
        GOOD_LINE + "\n[1, 2]\n",
        "line 2: expected a JSON object",
        status=0,
    ),
    Case(
        "a line not in UTF-8",
        "stream",
        GOOD_LINE.encode() + b'\n{"objects": [{"id": "\xff"}]}\n',
        "line 2: not UTF-8 text",
        status=0,
    ),
    Case("a stream that is a directory", "stream", str, "is a directory"),
    Case("a missing stream", "stream", lambda folder: str(folder / "none.jsonl"), "no such file"),
]

SCRIPTS = [
    Case("missing script", "script", lambda folder: str(folder / "nope.txt"), "no such file"),
    Case("script is a directory", "script", str, "is a directory"),
    Case("script not UTF-8", "script", b"what is this?\n\xff\xfe\n", "not UTF-8"),
    Case(
        "bad inline frame",
        "script",
        "!percepts {not json\nwhat is this?\n",
        "not valid JSON",
        status=0,
    ),
    Case("missing frame file", "script", "!percepts nowhere.json\n", "no such file", status=0),
    Case(
        "directive without argument", "script", "!percepts\n", "needs a frame file path", status=0
    ),
    Case("unknown directive", "script", "!teleport\n", "unknown directive '!teleport'", status=0),
    Case(
        "expectation before any utterance",
        "script",
        "< hello\n",
        "no utterance came before it",
        status=1,
    ),
]

UTTERANCES = [
    Case("a 1 MB utterance", "utterance", "this is " + "a" * 1_000_000, "too long"),
    Case("control characters in a name", "utterance", "this is a \x01desk", "control characters"),
    Case("a name too long", "utterance", "this is a " + "x" * 200, "at most 80 characters"),
    Case("an empty name", "utterance", "this is a ''", "needs a name"),
    Case("renaming onto a taken name", "utterance", "rename Scene1 to scene2", "exists already"),
    Case(
        "forgetting an unknown scene",
        "utterance",
        "forget the kitchen",
        "I don't know a scene called 'kitchen'",
    ),
    Case("gibberish", "utterance", "\x1b[31mhello\x1b[0m", "I did not understand"),
]

CLI = [
    Case("fuzziness out of range", "cli", "--fuzziness 1.5", "expected a number in (0, 1]"),
    Case("fuzziness not a number", "cli", "--fuzziness lots", "expected a number in (0, 1]"),
    Case("threshold zero", "cli", "--threshold 0", "expected a number in (0, 1]"),
    Case("arrows above 2", "cli", "--arrows-above 2", "expected a degree in [0, 1]"),
    Case("unknown option", "cli", "--colour red", "unrecognized arguments: --colour"),
    Case("run without scripts", "cli", "run", "the following arguments are required: SCRIPT"),
    Case("review a missing file", "cli", "review nowhere.rrd", "no such recording"),
    Case(
        "review a text file",
        "cli",
        lambda folder: f"review {folder / 'not.rrd'}",
        "cannot be read as a recording",
    ),
    Case(
        "export without a path", "cli", "export", "the following arguments are required: --fuzzydl"
    ),
]

MEMORIES = [
    Case("a text file", "memory", b"hello, I am a text file\n", "not an SQLite file"),
    Case(
        "a damaged SQLite file",
        "memory",
        b"SQLite format 3\x00" + b"\x07" * 300,
        "damaged or not a scenechat memory",
    ),
    Case("a memory folder", "memory", str, "is a directory"),
    Case(
        "a missing folder",
        "memory",
        lambda folder: str(folder / "no" / "m.sqlite"),
        "does not exist",
    ),
]


def another_programs_sqlite(path: Path) -> None:
    with sqlite3.connect(path) as other:
        other.execute("CREATE TABLE accounts (id INTEGER)")


def newer_scenechat_memory(path: Path) -> None:
    scenechat("run", str(EXAMPLES / "paper.txt"), "--memory", str(path), "--no-record")
    with sqlite3.connect(path) as memory:
        memory.execute("PRAGMA user_version = 99")


MEMORY_FILES = [
    ("another program's SQLite", another_programs_sqlite, "SQLite file of another program"),
    ("a newer scenechat's memory", newer_scenechat_memory, "written by a newer scenechat"),
]


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def taught_template(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("template") / "memory.sqlite"
    result = scenechat("run", str(EXAMPLES / "paper.txt"), "--memory", str(path), "--no-record")
    assert result.returncode == 0
    return path


@pytest.fixture
def memory(taught_template: Path, tmp_path: Path) -> Path:
    """A memory holding the paper's three scenes (a fresh copy for each case)."""
    path = tmp_path / "memory.sqlite"
    shutil.copyfile(taught_template, path)
    return path


def written(case: Case, folder: Path, suffix: str) -> str:
    if callable(case.content):
        return case.content(folder)
    path = folder / f"input{suffix}"
    if isinstance(case.content, bytes):
        path.write_bytes(case.content)
    else:
        path.write_text(case.content or "", encoding="utf-8")
    return str(path)


def check(result_status: int, output: str, case: Case) -> None:
    assert result_status == case.status, output
    assert case.fragment in output
    assert "Traceback" not in output


@pytest.mark.parametrize("case", FRAMES, ids=[c.name for c in FRAMES])
def test_bad_frames(case: Case, memory: Path, tmp_path: Path) -> None:
    before = digest(memory)
    frame = written(case, tmp_path, ".json")
    result = scenechat(
        "--percepts", frame, "--memory", str(memory), "--no-record", stdin="this is a desk\n"
    )
    check(result.returncode, result.stderr, case)
    assert len(result.stderr.strip().splitlines()) == 1  # one message
    assert digest(memory) == before


@pytest.mark.parametrize("case", STREAMS, ids=[c.name for c in STREAMS])
def test_bad_stream_lines_are_reported_and_skipped(
    case: Case, memory: Path, tmp_path: Path
) -> None:
    before = digest(memory)
    stream = written(case, tmp_path, ".jsonl")
    result = scenechat(
        "--percepts",
        stream,
        "--memory",
        str(memory),
        "--no-record",
        "--json",
        stdin="what is this?\n",
    )
    check(result.returncode, result.stderr, case)
    if case.status == 0:
        assert "percepts stay as they were" in result.stderr or "skipped" in result.stderr
        (turn,) = (json.loads(line) for line in result.stdout.splitlines())
        good = {"hasBookLeft": 1.0, "hasBookNear": 0.8, "hasBookRight": 1.0}
        assert turn["scene"] == pytest.approx(good)  # the good line's
    assert digest(memory) == before


@pytest.mark.parametrize("case", SCRIPTS, ids=[c.name for c in SCRIPTS])
def test_bad_scripts(case: Case, memory: Path, tmp_path: Path) -> None:
    before = digest(memory)
    script = written(case, tmp_path, ".txt")
    result = scenechat("run", script, "--memory", str(memory), "--no-record")
    check(result.returncode, result.stdout + result.stderr, case)
    assert digest(memory) == before


@pytest.mark.parametrize("case", UTTERANCES, ids=[c.name for c in UTTERANCES])
def test_bad_utterances_get_an_answer_and_the_chat_goes_on(case: Case, memory: Path) -> None:
    before = digest(memory)
    assert isinstance(case.content, str)
    result = scenechat(
        "--memory", str(memory), "--no-record", "--json", stdin=case.content + "\nwhat is this?\n"
    )
    assert result.returncode == 0
    first, second = (json.loads(line) for line in result.stdout.splitlines())
    assert case.fragment in first["reply"]
    assert second["intent"] == "recognise"  # the chat went on
    assert "Traceback" not in result.stderr
    assert digest(memory) == before


@pytest.mark.parametrize("case", CLI, ids=[c.name for c in CLI])
def test_bad_command_lines(case: Case, memory: Path, tmp_path: Path) -> None:
    (tmp_path / "not.rrd").write_text("not a recording")
    before = digest(memory)
    words = case.content(tmp_path) if callable(case.content) else str(case.content)
    extra = (
        [] if words.split()[0] in ("review", "export") else ["--memory", str(memory), "--no-record"]
    )
    result = scenechat(*words.split(), *extra)
    check(result.returncode, result.stderr, case)
    assert digest(memory) == before


@pytest.mark.parametrize("case", MEMORIES, ids=[c.name for c in MEMORIES])
def test_bad_memory_files_are_refused_and_left_untouched(case: Case, tmp_path: Path) -> None:
    path = Path(written(case, tmp_path, ".sqlite"))
    before = digest(path) if path.is_file() else None
    result = scenechat("--memory", str(path), "--no-record", stdin="this is a desk\n")
    check(result.returncode, result.stderr, case)
    if before is not None:
        assert digest(path) == before


@pytest.mark.parametrize(
    ("name", "make", "fragment"), MEMORY_FILES, ids=[m[0] for m in MEMORY_FILES]
)
def test_foreign_and_future_memories_are_refused_and_left_untouched(
    name: str, make: Callable[[Path], None], fragment: str, tmp_path: Path
) -> None:
    path = tmp_path / "memory.sqlite"
    make(path)
    before = digest(path)
    result = scenechat("--memory", str(path), "--no-record", stdin="this is a desk\n")
    check(result.returncode, result.stderr, Case(name, "memory", None, fragment))
    assert digest(path) == before


def test_the_corpus_has_at_least_fifty_cases() -> None:
    kinds = (FRAMES, STREAMS, SCRIPTS, UTTERANCES, CLI, MEMORIES, MEMORY_FILES)
    assert sum(len(kind) for kind in kinds) >= 50
