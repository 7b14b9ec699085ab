"""A memory written by schema 1 (one row per hierarchy pair) opens as schema 2 (pair blocks).

tests/data/memory-schema1.sqlite was written by scenechat's schema-1 code: the paper's three
scenes (Scene3 since renamed 'desk'), a 'kitchen' widened with a second example, and a scene
'gone' learned and forgotten; its undo log holds all of that.
"""

from __future__ import annotations

import shutil
import sqlite3
from pathlib import Path

import pytest

from scenechat.memory import SceneMemory, Undone
from scenechat.reasoner import ClassTable, Shoulder, hierarchy_of
from tests.helpers import DATA, scenechat


def exact(memory: SceneMemory) -> dict[tuple[str, str], float]:
    """The hierarchy from scratch over the live classes: what the stored one must equal."""
    classes = {name: memory.scene_class(name) for name in memory.names()}
    return dict(hierarchy_of(ClassTable.from_classes(classes)))


@pytest.fixture
def schema1(tmp_path: Path) -> Path:
    path = tmp_path / "memory.sqlite"
    shutil.copyfile(DATA / "memory-schema1.sqlite", path)
    return path


def test_the_hierarchy_survives_the_upgrade_with_the_papers_degrees(schema1: Path) -> None:
    memory = SceneMemory.open(schema1)
    assert memory.names() == ("Scene1", "Scene2", "desk", "kitchen")
    hierarchy = dict(memory.hierarchy)
    assert hierarchy == exact(memory)
    # README: Scene2 and Scene3 are each a Scene1 fully; Scene3 is a Scene2 to 2/3, the other
    # way round to 3/7
    assert hierarchy[("Scene2", "Scene1")] == 1.0
    assert hierarchy[("desk", "Scene1")] == 1.0
    assert hierarchy[("desk", "Scene2")] == pytest.approx(2 / 3)
    assert hierarchy[("Scene2", "desk")] == pytest.approx(3 / 7)
    memory.close()
    assert dict(SceneMemory.open(schema1).hierarchy) == hierarchy


def test_the_upgrade_keeps_a_copy_and_leaves_one_block_per_live_scene(schema1: Path) -> None:
    SceneMemory.open(schema1).close()
    with sqlite3.connect(schema1) as upgraded:
        assert upgraded.execute("PRAGMA user_version").fetchone()[0] == 3
        tables = {r[0] for r in upgraded.execute("SELECT name FROM sqlite_master")}
        assert "subsumptions" not in tables
        assert upgraded.execute("SELECT count(*) FROM pair_blocks").fetchone()[0] == 4
    with sqlite3.connect(schema1.with_name("memory.sqlite.schema1.bak")) as copy:
        assert copy.execute("PRAGMA user_version").fetchone()[0] == 1
        assert copy.execute("SELECT count(*) FROM subsumptions").fetchone()[0] == 5


def test_the_undo_history_written_by_schema_1_still_walks_back(schema1: Path) -> None:
    memory = SceneMemory.open(schema1)
    assert memory.undo() == Undone("rename", "Scene3", "desk")
    assert memory.undo() == Undone("widen", "kitchen")
    assert dict(memory.scene_class("kitchen")) == {
        "hasBookRight": Shoulder(0.25, 0.5),
        "hasCupNear": Shoulder(0.5, 1.0),
    }
    assert dict(memory.hierarchy) == exact(memory)
    assert memory.undo() == Undone("forget", "gone")  # back: its pairs are computed afresh
    assert memory.names() == ("Scene1", "Scene2", "Scene3", "kitchen", "gone")
    # gone needs hasBookRight from 1.0 (0 below), where Scene1's shoulder (.4 to .8) is 1 already
    assert memory.hierarchy.degree("gone", "Scene1") == 1.0
    assert dict(memory.hierarchy) == exact(memory)
    memory.close()
    reopened = SceneMemory.open(schema1)
    assert dict(reopened.hierarchy) == exact(reopened)
    assert reopened.undo() == Undone("learn", "gone")
    assert dict(reopened.hierarchy) == exact(reopened)


def test_the_person_is_told_of_the_upgrade_and_where_the_old_file_is(schema1: Path) -> None:
    result = scenechat("--memory", str(schema1), "--no-record", stdin="what do you know?\nquit\n")
    assert result.returncode == 0, result.stderr
    backup = schema1.with_name("memory.sqlite.schema1.bak")
    assert f"was upgraded for this version; the file as it was is kept as {backup}" in (
        result.stderr
    )
    assert "I know 4 scenes: Scene1, Scene2, desk and kitchen." in result.stdout
    again = scenechat("--memory", str(schema1), "--no-record", stdin="quit\n")
    assert "upgraded" not in again.stderr  # once only
