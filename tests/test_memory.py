"""The memory: durable and exact after reopening in either store (an SQLite file, a PostgreSQL
server: the tests taking `memory_location` run against both), and never touching a file it does
not own."""

from __future__ import annotations

import hashlib
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from scenechat.memory import (
    IN_MEMORY,
    MemoryFileError,
    SceneMemory,
    SceneNameError,
    Undone,
    UnknownSceneError,
)
from scenechat.reasoner import SceneIndividual, Shoulder

S1 = SceneIndividual.of({"hasBookRight": 0.8})
S2 = SceneIndividual.of({"hasBookRight": 1.2, "hasCupRight": 0.5})
S3 = SceneIndividual.of({"hasBookRight": 1.0, "hasCupRight": 0.7})


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def taught(path: Path | str) -> SceneMemory:
    memory = SceneMemory.open(path)
    for name, scene in (("Scene1", S1), ("Scene2", S2), ("Scene3", S3)):
        memory.learn(name, scene)
    return memory


def test_learned_scenes_and_hierarchy_survive_reopening(memory_location: str) -> None:
    path = memory_location
    taught(path).close()
    memory = SceneMemory.open(path)
    assert memory.names() == ("Scene1", "Scene2", "Scene3")
    assert memory.examples("Scene2") == [S2]
    shoulder = memory.scene_class("Scene2")["hasBookRight"]
    assert (shoulder.lower, shoulder.upper) == pytest.approx((0.6, 1.2))
    assert dict(memory.hierarchy) == pytest.approx(
        {
            ("Scene2", "Scene1"): 1.0,
            ("Scene3", "Scene1"): 1.0,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 2 / 3,
        }
    )


def test_a_learned_scene_is_committed_before_learn_returns(tmp_path: Path) -> None:
    """Another connection sees it at once, and a process killed right after keeps it."""
    path = tmp_path / "memory.sqlite"
    program = (
        "import os, sys\n"
        "from scenechat.memory import SceneMemory\n"
        "from scenechat.reasoner import SceneIndividual, Shoulder\n"
        f"m = SceneMemory.open({str(path)!r})\n"
        "m.learn('desk', SceneIndividual.of({'hasBookRight': 0.8}))\n"
        "os.kill(os.getpid(), 9)\n"
    )
    subprocess.run([sys.executable, "-c", program], check=False)
    with sqlite3.connect(path) as check:
        assert check.execute("SELECT name FROM scenes").fetchall() == [("desk",)]
    assert SceneMemory.open(path).names() == ("desk",)


def test_forgetting_removes_the_scene_and_its_hierarchy_pairs(memory_location: str) -> None:
    path = memory_location
    memory = taught(path)
    assert memory.forget("scene2") == "Scene2"
    assert dict(memory.hierarchy) == {("Scene3", "Scene1"): 1.0}
    memory.close()
    reopened = SceneMemory.open(path)
    assert reopened.names() == ("Scene1", "Scene3")
    assert dict(reopened.hierarchy) == {("Scene3", "Scene1"): 1.0}
    with pytest.raises(UnknownSceneError):
        reopened.forget("Scene2")


def test_names_are_unique_regardless_of_case(memory_location: str) -> None:
    memory = taught(memory_location)
    assert memory.resolve("SCENE1") == "Scene1"


def test_opening_an_existing_memory_writes_nothing(tmp_path: Path) -> None:
    path = tmp_path / "memory.sqlite"
    taught(path).close()
    before = digest(path)
    memory = SceneMemory.open(path, fuzziness=0.3, threshold=0.9)
    assert memory.overridden() == [
        "fuzziness 0.3 for this session (the memory stores 0.5)",
        "threshold 0.9 for this session (the memory stores 0.97)",
    ]
    memory.close()
    assert digest(path) == before


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b"hello, I am a text file\n", "not an SQLite file"),
        (b"SQLite format 3\x00" + b"\x00" * 200, "damaged or not a scenechat memory"),
    ],
)
def test_a_foreign_or_corrupt_file_is_refused_and_left_untouched(
    tmp_path: Path, content: bytes, fragment: str
) -> None:
    path = tmp_path / "notes.sqlite"
    path.write_bytes(content)
    with pytest.raises(MemoryFileError, match=fragment):
        SceneMemory.open(path)
    assert path.read_bytes() == content


def test_another_programs_sqlite_file_is_refused_and_left_untouched(tmp_path: Path) -> None:
    path = tmp_path / "other.db"
    with sqlite3.connect(path) as other:
        other.execute("CREATE TABLE t (x)")
    before = digest(path)
    with pytest.raises(MemoryFileError, match="another program"):
        SceneMemory.open(path)
    assert digest(path) == before


def test_a_directory_or_a_missing_folder_is_refused(tmp_path: Path) -> None:
    with pytest.raises(MemoryFileError, match="is a directory"):
        SceneMemory.open(tmp_path)
    with pytest.raises(MemoryFileError, match="does not exist"):
        SceneMemory.open(tmp_path / "nowhere" / "memory.sqlite")


def test_an_in_memory_store_keeps_nothing() -> None:
    taught(IN_MEMORY).close()
    assert SceneMemory.open(IN_MEMORY).names() == ()


def test_the_memory_stores_its_settings_and_a_schema_version(tmp_path: Path) -> None:
    path = tmp_path / "m.sqlite"
    SceneMemory.open(path, fuzziness=0.4).close()
    with sqlite3.connect(path) as check:
        meta = dict(check.execute("SELECT key, value FROM meta").fetchall())
        version = check.execute("PRAGMA user_version").fetchone()[0]
    assert meta["fuzziness"] == "0.4"
    assert meta["threshold"] == "0.97"
    assert meta["schema_version"] == "3"
    assert version == 3
    assert SceneMemory.open(path).settings.fuzziness == 0.4


def test_widening_keeps_every_example_and_undo_restores_the_class(memory_location: str) -> None:
    path = memory_location
    memory = taught(path)
    memory.widen("Scene2", S3)
    assert dict(memory.scene_class("Scene2")) == {
        "hasBookRight": Shoulder(0.5, 1.0),
        "hasCupRight": Shoulder(0.25, 0.5),
    }
    assert memory.examples("Scene2") == [S2, S3]
    memory.close()
    reopened = SceneMemory.open(path)
    assert reopened.examples("Scene2") == [S2, S3]
    assert reopened.undo() == Undone("widen", "Scene2")
    assert reopened.scene_class("Scene2")["hasBookRight"] == Shoulder(0.6, 1.2)
    assert reopened.examples("Scene2") == [S2]


def test_undo_walks_back_forget_rename_and_learn_in_order(memory_location: str) -> None:
    memory = taught(memory_location)
    memory.forget("Scene1")
    memory.rename("Scene2", "kitchen")
    assert memory.undo() == Undone("rename", "Scene2", "kitchen")
    assert memory.undo() == Undone("forget", "Scene1")
    assert memory.names() == ("Scene1", "Scene2", "Scene3")
    assert memory.hierarchy.degree("Scene2", "Scene1") == 1.0
    assert memory.undo() == Undone("learn", "Scene3")
    assert memory.names() == ("Scene1", "Scene2")


def test_a_forgotten_name_can_be_taught_again(memory_location: str) -> None:
    memory = taught(memory_location)
    memory.forget("Scene1")
    memory.learn("scene1", S2)
    assert memory.names() == ("Scene2", "Scene3", "scene1")


def test_renaming_onto_a_taken_name_is_refused(memory_location: str) -> None:
    memory = taught(memory_location)
    with pytest.raises(SceneNameError, match="exists already"):
        memory.rename("Scene1", "scene2")
    assert memory.rename("Scene1", "SCENE1") == ("Scene1", "SCENE1")


def test_session_settings_apply_to_new_classes_and_recognition_only(memory_location: str) -> None:
    """Made with phi .5, opened with phi .3 and theta .6: old classes keep their shoulders."""
    path = memory_location
    taught(path).close()
    session = SceneMemory.open(path, fuzziness=0.3, threshold=0.6)
    assert (session.settings.fuzziness, session.settings.threshold) == (0.3, 0.6)
    assert session.scene_class("Scene1")["hasBookRight"] == Shoulder(0.4, 0.8)
    session.learn("Scene4", SceneIndividual.of({"hasCupLeft": 1.0}))
    assert session.scene_class("Scene4")["hasCupLeft"] == Shoulder(0.7, 1.0)
    session.close()
    reopened = SceneMemory.open(path)
    assert (reopened.settings.fuzziness, reopened.settings.threshold) == (0.5, 0.97)
    assert reopened.overridden() == []


def test_an_older_memory_is_migrated_after_a_copy_is_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The migration path, exercised with a schema 4 that adds a column (test-only)."""
    import scenechat.memory.memory_file as store  # noqa: PLC0415

    path = tmp_path / "m.sqlite"
    taught(path).close()
    before = path.read_bytes()
    monkeypatch.setattr(store, "SCHEMA_VERSION", 4)
    monkeypatch.setitem(store.MIGRATIONS, 3, ("ALTER TABLE scenes ADD COLUMN note TEXT",))
    memory = SceneMemory.open(path)
    assert memory.names() == ("Scene1", "Scene2", "Scene3")
    memory.close()
    with sqlite3.connect(path) as check:
        assert check.execute("PRAGMA user_version").fetchone()[0] == 4
        assert "note" in [row[1] for row in check.execute("PRAGMA table_info(scenes)")]
    backup = tmp_path / "m.sqlite.schema3.bak"
    with sqlite3.connect(backup) as old:
        assert old.execute("PRAGMA user_version").fetchone()[0] == 3
        assert old.execute("SELECT count(*) FROM scenes").fetchone()[0] == 3
    assert len(before) > 0


def test_a_memory_older_than_any_migration_is_refused_untouched(tmp_path: Path) -> None:
    path = tmp_path / "m.sqlite"
    taught(path).close()
    with sqlite3.connect(path) as old:
        old.execute("PRAGMA user_version = 0")
    before = digest(path)
    with pytest.raises(MemoryFileError, match="no migration from schema 0"):
        SceneMemory.open(path)
    assert digest(path) == before


@pytest.mark.parametrize(
    ("name", "why"),
    [
        ("", "a scene needs a name"),
        ("   ", "a scene needs a name"),
        ("x" * 81, "at most 80 characters"),
        ("desk\x07", "control characters"),
        ("desk\ud800", "not valid UTF-8"),
    ],
)
def test_the_memory_itself_refuses_names_it_cannot_hold(name: str, why: str) -> None:
    """Checked where names enter the memory, whoever calls it, not only by the dialogue."""
    memory = SceneMemory.open(IN_MEMORY)
    scene = SceneIndividual.of({"hasBookRight": 0.8})
    with pytest.raises(SceneNameError, match=why):
        memory.learn(name, scene)
    assert memory.names() == ()
    memory.learn("desk", scene)
    with pytest.raises(SceneNameError, match=why):
        memory.rename("desk", name)
    assert memory.names() == ("desk",)
