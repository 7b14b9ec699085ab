"""Several robots, one PostgreSQL server: what one robot is taught, the others know at once.

Against the real server of tests/postgres_server.py (Unix socket only, password auth): a live
session sees another robot's teach, rename and forget on its next turn; four processes teach at
once and nothing is lost; two robots teaching one name get one scene; a server restart
mid-conversation is survived; an unreachable server ends the command with one line; the
password is never shown or recorded; a memory moves between the stores, verified. The tests
taking `memory_location` hold for the SQLite store too.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from scenechat.grounding import demo_frame, ground
from scenechat.memory import (
    MemoryConflictError,
    MemoryFileError,
    MemoryUnavailableError,
    SceneMemory,
    SceneNameError,
    Undone,
    masked,
)
from scenechat.reasoner import ClassTable, SceneClass, SceneIndividual, hierarchy_of
from tests import strategies as sst
from tests.helpers import SCENECHAT, read_until, say, scenechat, start_scenechat
from tests.postgres_server import ADMIN, PostgresServer

DESK = SceneIndividual.of({"hasBookRight": 0.8})
SHELF = SceneIndividual.of({"hasBookRight": 1.6, "hasCupRight": 0.5})


class Chat:
    """`scenechat chat --json` with pipes: one utterance in, one JSON turn out."""

    def __init__(self, *args: str) -> None:
        self.process = start_scenechat("chat", "--json", "--no-record", *args)

    def turn(self, text: str) -> dict[str, Any]:
        say(self.process, text + "\n")
        line = read_until(self.process, "\n", timeout_s=60.0)
        assert line.strip(), f"no turn for {text!r}; stderr: {self.close()[1]}"
        return json.loads(line)  # type: ignore[no-any-return]

    def close(self) -> tuple[int, str]:
        if self.process.poll() is None:
            assert self.process.stdin is not None
            self.process.stdin.close()
            self.process.wait(30)
        assert self.process.stderr is not None
        return self.process.returncode, self.process.stderr.read()


def exact_hierarchy(memory: SceneMemory) -> dict[tuple[str, str], float]:
    classes = {name: memory.scene_class(name) for name in memory.names()}
    return dict(hierarchy_of(ClassTable.from_classes(classes)))


def test_a_live_session_sees_another_robots_changes_on_its_next_turn(postgres_uri: str) -> None:
    hall = Chat("--memory", postgres_uri, "--robot", "hall")
    kitchen = SceneMemory.open(postgres_uri, robot="kitchen")
    try:
        assert hall.turn("what scenes do you know?")["scenes"] == []
        kitchen.learn("tea corner", ground(demo_frame()).individual)  # the table hall sees
        turn = hall.turn("what is this?")
        assert turn["intent"] == "recognise"
        assert turn["matches"] == [{"name": "tea corner", "degree": 1.0}]
        kitchen.rename("tea corner", "breakfast nook")
        assert hall.turn("what scenes do you know?")["scenes"] == ["breakfast nook"]
        kitchen.forget("breakfast nook")
        assert hall.turn("what scenes do you know?")["scenes"] == []
    finally:
        kitchen.close()
        status, stderr = hall.close()
    assert status == 0, stderr


def script(path: Path, prefix: str, count: int) -> Path:
    lines = []
    for k in range(count):
        lines += [f"show scene {k % 3 + 1}", f"this is {prefix} {k}"]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_four_robots_teaching_at_once_lose_nothing_and_keep_the_hierarchy_exact(
    tmp_path: Path, postgres_uri: str
) -> None:
    SceneMemory.open(postgres_uri).close()
    robots = [
        start_scenechat(
            "run",
            str(script(tmp_path / f"r{k}.txt", f"robot{k} scene", 10)),
            "--memory",
            postgres_uri,
            "--robot",
            f"robot{k}",
            "--no-record",
            "--json",
        )
        for k in range(4)
    ]
    outputs = [robot.communicate(timeout=180) for robot in robots]
    learned: list[str] = []
    for robot, (out, err) in zip(robots, outputs, strict=True):
        assert robot.returncode == 0, err
        turns = [json.loads(line) for line in out.splitlines()]
        assert [t for t in turns if t["intent"] == "error"] == []
        learned += [t["learned"] for t in turns if t.get("learned")]
    assert len(learned) == 4 * 10
    memory = SceneMemory.open(postgres_uri)
    assert sorted(memory.names()) == sorted(learned)
    assert dict(memory.hierarchy) == exact_hierarchy(memory)
    assert {memory.taught_by(f"robot{k} scene 0")[0] for k in range(4)} == {
        "robot0",
        "robot1",
        "robot2",
        "robot3",
    }


def test_robots_teaching_one_name_at_once_get_one_scene(memory_location: str) -> None:
    """Each robot's own connection, started together: one learns it, the others are told."""
    SceneMemory.open(memory_location).close()
    start = threading.Barrier(4)
    outcomes: list[str] = []

    def teach(robot: str) -> None:
        memory = SceneMemory.open(memory_location, robot=robot)
        try:
            start.wait()
            memory.learn("tea corner", DESK)
            outcomes.append("learned")
        except SceneNameError as error:
            outcomes.append(str(error))
        finally:
            memory.close()

    threads = [threading.Thread(target=teach, args=(f"r{k}",)) for k in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(60)
    assert outcomes.count("learned") == 1, outcomes
    assert len(outcomes) == 4
    assert all("tea corner" in o and "exists" in o for o in outcomes if o != "learned")
    memory = SceneMemory.open(memory_location)
    assert memory.names() == ("tea corner",)
    memory.close()


def test_undo_takes_back_this_robots_own_last_change_only(memory_location: str) -> None:
    kitchen = SceneMemory.open(memory_location, robot="kitchen")
    hall = SceneMemory.open(memory_location, robot="hall")
    kitchen.learn("desk", DESK)
    hall.learn("shelf", SHELF)
    kitchen.refresh()
    assert kitchen.undo() == Undone("learn", "desk")
    assert kitchen.names() == ("shelf",)
    kitchen.learn("desk", DESK)
    hall.refresh()
    hall.widen("desk", SHELF)
    with pytest.raises(MemoryConflictError, match="hall changed that scene"):
        kitchen.undo()
    assert hall.undo() == Undone("widen", "desk")
    hall.refresh()
    assert hall.undo() == Undone("learn", "shelf")
    kitchen.refresh()
    assert kitchen.names() == ("desk",)
    assert kitchen.taught_by("desk")[0] == "kitchen"


def test_a_server_restart_mid_conversation_is_survived(
    postgres_server: PostgresServer, postgres_uri: str
) -> None:
    chat = Chat("--memory", postgres_uri, "--robot", "hall")
    try:
        assert chat.turn("this is the tea corner")["learned"] == "tea corner"
        postgres_server.restart()
        turn = chat.turn("what is this?")
        assert turn["intent"] == "recognise", turn
        assert turn["matches"] == [{"name": "tea corner", "degree": 1.0}]
        assert chat.turn("show scene 2")["intent"] != "error"
        assert chat.turn("this is the reading corner")["learned"] == "reading corner"
    finally:
        status, stderr = chat.close()
    assert status == 0, stderr
    memory = SceneMemory.open(postgres_uri)
    assert memory.names() == ("tea corner", "reading corner")


def test_a_teach_cut_off_from_the_server_is_reported_as_not_learned(
    postgres_server: PostgresServer, postgres_uri: str
) -> None:
    import psycopg  # noqa: PLC0415 - the postgres extra

    memory = SceneMemory.open(postgres_uri, robot="hall")
    database = postgres_uri.split("@/", 1)[1].split("?", 1)[0]
    with psycopg.connect(postgres_server.uri(), autocommit=True) as admin:
        admin.execute(  # as a server restart or a network cut would: the connection is gone
            "SELECT pg_terminate_backend(pid) FROM pg_stat_activity "
            "WHERE application_name = 'scenechat' AND datname = %s",
            (database,),
        )
    with pytest.raises(MemoryUnavailableError, match="was not made"):
        memory.learn("desk", DESK)
    assert memory.names() == ()
    memory.refresh()  # the next turn connects again
    memory.learn("desk", DESK)
    assert SceneMemory.open(postgres_uri).names() == ("desk",)


def test_an_unreachable_server_ends_the_command_with_one_masked_line(tmp_path: Path) -> None:
    uri = f"postgresql://robot:s3cr3t-pw@/fleet?host={tmp_path / 'no-server-here'}"
    teach = tmp_path / "teach.txt"
    teach.write_text("this is the tea corner\n")
    done = subprocess.run(
        [str(SCENECHAT), "run", str(teach), "--memory", uri, "--no-record"],
        capture_output=True,
        text=True,
        timeout=15,  # the command's own promise: it never waits longer for a server
        check=False,
    )
    assert done.returncode == 2
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith("scenechat: memory postgresql://robot:***@/fleet")
    assert "s3cr3t-pw" not in done.stderr + done.stdout


def test_the_password_is_never_printed_or_recorded(
    tmp_path: Path, postgres_server: PostgresServer, postgres_uri: str
) -> None:
    recording = tmp_path / "session.rrd"
    teach = tmp_path / "teach.txt"
    teach.write_text("this is the tea corner\nwhat scenes do you know?\nforget the moon\nundo\n")
    done = scenechat(
        "run", str(teach), "--memory", postgres_uri, "--json", "--record", str(recording)
    )
    assert done.returncode == 0, done.stderr
    wrong = postgres_uri.replace("/memory_", "/no_such_database_")
    refused = scenechat("run", str(teach), "--memory", wrong, "--no-record")
    assert refused.returncode == 2
    secret = postgres_server.password
    for text in (done.stdout, done.stderr, refused.stdout, refused.stderr):
        assert secret not in text
    assert secret.encode() not in recording.read_bytes()
    assert "***" in refused.stderr


@given(password=st.text("abcdefghijkLMNOP0123456789-_.~", min_size=8, max_size=30))
def test_a_masked_location_never_holds_the_password(password: str) -> None:
    for uri in (
        f"postgresql://robot:{password}@db.lab/fleet",
        f"postgres://robot:{password}@/fleet?host=/run/pg",
        f"postgresql:///fleet?user=robot&password={password}&host=/run/pg",
        f"host=/run/pg dbname=fleet password={password} user=robot",
        f"dbname=fleet password='{password}'",
    ):
        assert password not in masked(uri)
        assert "***" in masked(uri)


def test_the_sqlite_store_never_imports_psycopg(tmp_path: Path) -> None:
    program = (
        "import sys\n"
        "from scenechat.memory import SceneMemory\n"
        "from scenechat.reasoner import SceneIndividual\n"
        f"m = SceneMemory.open({str(tmp_path / 'm.sqlite')!r})\n"
        "m.learn('desk', SceneIndividual.of({'hasBookRight': 0.8}))\n"
        "m.refresh()\n"
        "print('psycopg' in sys.modules)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", program], capture_output=True, text=True, check=False
    )
    assert done.stdout.strip() == "False", done.stderr


def test_a_memory_moves_between_the_stores_verified(tmp_path: Path, postgres_uri: str) -> None:
    original = tmp_path / "robot.sqlite"
    memory = SceneMemory.open(original, robot="kitchen", fuzziness=0.4)
    memory.learn("desk", DESK)
    memory.learn("shelf", SHELF)
    memory.widen("desk", SceneIndividual.of({"hasBookRight": 1.0}))
    memory.learn("moon", SceneIndividual.of({"hasBookRight": 0.8, "hasCupLeft": 3.0}))
    memory.forget("moon")
    expected = {n: memory.scene_class(n) for n in memory.names()}, dict(memory.hierarchy)
    memory.close()
    up = scenechat("memory", "copy", str(original), postgres_uri)
    assert up.returncode == 0, up.stderr
    assert "verified" in up.stderr
    back = tmp_path / "back.sqlite"
    down = scenechat("memory", "copy", postgres_uri, str(back))
    assert down.returncode == 0, down.stderr
    for location in (postgres_uri, str(back)):
        copied = SceneMemory.open(location, robot="kitchen")
        assert copied.names() == ("desk", "shelf")
        assert ({n: copied.scene_class(n) for n in copied.names()}, dict(copied.hierarchy)) == (
            expected
        )
        assert copied.settings.fuzziness == 0.4
        assert copied.taught_by("shelf")[0] == "kitchen"
        assert copied.undo() == Undone("forget", "moon")  # the undo history came along
        copied.close()
    exported = scenechat("export", "--fuzzydl", str(tmp_path / "kb.fdl"), "--memory", postgres_uri)
    assert exported.returncode == 0, exported.stderr
    assert "(define-concept shelf" in (tmp_path / "kb.fdl").read_text()
    again = scenechat("memory", "copy", str(original), postgres_uri)
    assert again.returncode == 2
    assert "holds" in again.stderr


@given(classes=st.dictionaries(st.sampled_from("abcdef"), sst.scene_classes(), max_size=6))
def test_the_servers_bulk_table_is_the_files(classes: dict[str, SceneClass]) -> None:
    """`ClassTable.from_columns` (the server's load path) builds `from_rows`'s table."""
    names = list(classes)
    by_feature: dict[str, tuple[list[int], list[float], list[float]]] = {}
    for row, scene_class in enumerate(classes.values()):
        for feature, shoulder in scene_class.items():
            rows, lower, upper = by_feature.setdefault(feature, ([], [], []))
            rows.append(row)
            lower.append(shoulder.lower)
            upper.append(shoulder.upper)
    columns = {
        f: (np.array(r), np.array(lo), np.array(up)) for f, (r, lo, up) in by_feature.items()
    }
    table = ClassTable.from_columns(names, columns)
    expected = ClassTable.from_classes(classes)
    assert table.names == expected.names
    assert table.features == expected.features
    for row, name in enumerate(names):
        assert table.scene_class(row) == expected.scene_class(row) == classes[name]


def test_a_libpq_key_value_string_names_the_server_too(postgres_server: PostgresServer) -> None:
    database = postgres_server.new_database()
    location = (
        f"host={postgres_server.sockets} dbname={database} user={ADMIN} "
        f"password={postgres_server.password}"
    )
    memory = SceneMemory.open(location, robot="hall")
    memory.learn("desk", DESK)
    assert postgres_server.password not in memory.location
    memory.close()
    assert SceneMemory.open(postgres_server.uri(database)).names() == ("desk",)


def test_the_servers_schema_is_upgraded_in_place_and_a_newer_one_refused(
    postgres_uri: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The migration path, exercised with a schema 2 that adds a column (test-only)."""
    import psycopg  # noqa: PLC0415 - the postgres extra

    import scenechat.memory.postgres_schema as schema  # noqa: PLC0415

    memory = SceneMemory.open(postgres_uri, robot="hall")
    memory.learn("desk", DESK)
    memory.close()
    monkeypatch.setattr(schema, "SCHEMA_VERSION", 2)
    monkeypatch.setitem(
        schema.MIGRATIONS, 1, ("ALTER TABLE scenechat.scenes ADD COLUMN note text",)
    )
    assert SceneMemory.open(postgres_uri).names() == ("desk",)
    with psycopg.connect(postgres_uri) as check:
        meta: dict[str, str] = dict(
            check.execute("SELECT key, value FROM scenechat.meta").fetchall()
        )
        columns = check.execute(
            "SELECT column_name FROM information_schema.columns "
            "WHERE table_schema = 'scenechat' AND table_name = 'scenes'"
        ).fetchall()
    assert meta["schema_version"] == "2"
    assert ("note",) in columns
    monkeypatch.setattr(schema, "SCHEMA_VERSION", 1)
    with pytest.raises(MemoryFileError, match="newer scenechat"):
        SceneMemory.open(postgres_uri)


def test_a_schema_of_that_name_that_is_not_a_memory_is_refused_untouched(
    postgres_uri: str,
) -> None:
    import psycopg  # noqa: PLC0415 - the postgres extra

    with psycopg.connect(postgres_uri, autocommit=True) as other:
        other.execute("CREATE SCHEMA scenechat")
        other.execute("CREATE TABLE scenechat.orders (id int)")
        other.execute("INSERT INTO scenechat.orders VALUES (7)")
    with pytest.raises(MemoryFileError, match="not a scenechat memory"):
        SceneMemory.open(postgres_uri)
    with psycopg.connect(postgres_uri) as check:
        tables = check.execute(
            "SELECT tablename FROM pg_tables WHERE schemaname = 'scenechat'"
        ).fetchall()
        assert tables == [("orders",)]
        assert check.execute("SELECT id FROM scenechat.orders").fetchall() == [(7,)]
