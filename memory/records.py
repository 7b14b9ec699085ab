"""The memory's rows: scenes, their classes, their examples, the acts undo walks back and the
changes the other robots read.

Plain functions over an open store (SQLite or PostgreSQL, memory/store.py), each one statement
or a few; the caller (`SceneMemory`) holds the transaction, so a change is all of its rows or
none.
"""

from __future__ import annotations

import datetime as dt
import json
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from scenechat.memory.database import Executes
from scenechat.memory.store import Store
from scenechat.reasoner import SceneClass, SceneIndividual

Triples = list[tuple[str, float, float]]
"""A class as (feature, lower, upper) breakpoints: how it is stored and logged."""


def triples(scene_class: SceneClass) -> Triples:
    return [(f, s.lower, s.upper) for f, s in scene_class.items()]


def class_of(rows: Triples) -> SceneClass:
    return SceneClass.of({f: (a, b) for f, a, b in rows})


def insert_scene(db: Store, name: str, *, fuzziness: float, robot: str) -> int:
    return db.insert(
        "INSERT INTO scenes (name, taught_at, fuzziness, robot) VALUES (?, ?, ?, ?)",
        (name, _now(), fuzziness, robot),
    )


def write_class(
    db: Executes, scene_id: int, scene_class: SceneClass, *, replace: bool = False
) -> None:
    if replace:
        db.execute("DELETE FROM class_features WHERE scene_id = ?", (scene_id,))
    db.executemany(
        "INSERT INTO class_features VALUES (?, ?, ?, ?)",
        [(scene_id, f, s.lower, s.upper) for f, s in scene_class.items()],
    )


def read_class(db: Executes, scene_id: int) -> SceneClass:
    rows = db.execute(
        "SELECT feature, lower, upper FROM class_features WHERE scene_id = ?", (scene_id,)
    ).fetchall()
    return class_of(rows)


def insert_example(db: Store, scene_id: int, example: SceneIndividual) -> int:
    example_id = db.insert(
        "INSERT INTO examples (scene_id, taught_at) VALUES (?, ?)", (scene_id, _now())
    )
    db.executemany(
        "INSERT INTO example_features VALUES (?, ?, ?)",
        [(example_id, f, c) for f, c in example.items()],
    )
    return example_id


def log_act(db: Store, kind: str, scene_id: int, payload: dict[str, Any], *, robot: str) -> None:
    """One act (learn, widen, forget, rename) for undo, with what undoing it needs."""
    db.execute(
        "INSERT INTO acts (kind, scene_id, payload, at, robot) VALUES (?, ?, ?, ?, ?)",
        (kind, scene_id, json.dumps(payload), _now(), robot),
    )
    log_change(db, scene_id, effect=EFFECTS[kind], robot=robot)


EFFECTS = {"learn": "class", "widen": "class", "forget": "gone", "rename": "name"}
"""What an act does to the others' view of its scene: a new class (with a new block of
pairs), the scene gone, or only its name."""
UNDONE = {"learn": "gone", "widen": "class", "forget": "class", "rename": "name"}
"""What undoing an act does to it."""


def log_change(db: Store, scene_id: int, *, effect: str, robot: str) -> None:
    """A row the other open memories read to bring their views up to date (see `changes`)."""
    db.execute(
        "INSERT INTO changes (scene_id, effect, robot, token, at) VALUES (?, ?, ?, ?, ?)",
        (scene_id, effect, robot, db.token, _now()),
    )


def last_act(db: Executes, *, robot: str) -> tuple[int, str, int, dict[str, Any]] | None:
    """(act id, kind, scene id, payload) of this robot's newest act, or None. Acts recorded
    before memories knew robots (robot '') are every robot's."""
    row = db.execute(
        "SELECT id, kind, scene_id, payload FROM acts WHERE robot IN (?, '') "
        "ORDER BY id DESC LIMIT 1",
        (robot,),
    )
    found = row.fetchone()
    if found is None:
        return None
    act_id, kind, scene_id, payload = found
    return int(act_id), str(kind), int(scene_id), json.loads(payload)


def later_robots(db: Executes, act_id: int, scene_id: int, *, robot: str) -> list[str]:
    """The other robots that changed the scene after the act `act_id` (undo must not)."""
    rows = db.execute(
        "SELECT DISTINCT robot FROM acts WHERE id > ? AND scene_id = ? AND robot NOT IN (?, '')",
        (act_id, scene_id, robot),
    ).fetchall()
    return sorted(str(r) for (r,) in rows)


def last_change(db: Executes) -> int:
    (newest,) = db.execute("SELECT coalesce(max(id), 0) FROM changes").fetchone()
    return int(newest)


@dataclass(frozen=True, slots=True)
class News:
    """What changed since a view was last brought up to date: scene id -> the effects."""

    effects: dict[int, set[str]]
    newest: int
    """The id of the last change read."""


def changes_since(db: Executes, seen: int) -> News:
    effects: dict[int, set[str]] = {}
    newest = seen
    for change_id, scene_id, effect in db.execute(
        "SELECT id, scene_id, effect FROM changes WHERE id > ? ORDER BY id", (seen,)
    ):
        effects.setdefault(int(scene_id), set()).add(str(effect))
        newest = max(newest, int(change_id))
    return News(effects, newest)


def committed(db: Executes, token: str) -> bool:
    """Whether the write transaction that added changes with `token` committed."""
    return (
        db.execute("SELECT 1 FROM changes WHERE token = ? LIMIT 1", (token,)).fetchone() is not None
    )


@dataclass(frozen=True, slots=True)
class SceneState:
    name: str
    live: bool
    scene_class: SceneClass


def scene_states(db: Executes, scene_ids: Iterable[int]) -> dict[int, SceneState]:
    """The stored state of the scenes that still exist among `scene_ids`."""
    ids = sorted(set(scene_ids))
    if not ids:
        return {}
    marks = ", ".join("?" * len(ids))
    found = {
        int(i): (str(name), not forgotten)
        for i, name, forgotten in db.execute(
            f"SELECT id, name, forgotten FROM scenes WHERE id IN ({marks})", ids
        )
    }
    rows: dict[int, Triples] = {i: [] for i in found}
    for scene_id, feature, lower, upper in db.execute(
        f"SELECT scene_id, feature, lower, upper FROM class_features WHERE scene_id IN ({marks})",
        ids,
    ):
        rows[int(scene_id)].append((feature, lower, upper))
    return {i: SceneState(name, live, class_of(rows[i])) for i, (name, live) in found.items()}


def live_classes(db: Executes) -> list[tuple[int, str, Triples]]:
    """(scene id, name, class) of every scene not forgotten, in the order they were taught."""
    scenes = db.execute("SELECT id, name FROM scenes WHERE forgotten = 0 ORDER BY id").fetchall()
    rows: dict[int, Triples] = {i: [] for i, _ in scenes}
    for scene_id, feature, lower, upper in db.execute(
        "SELECT c.scene_id, c.feature, c.lower, c.upper FROM class_features c "
        "JOIN scenes s ON s.id = c.scene_id WHERE s.forgotten = 0"
    ):
        rows[scene_id].append((feature, lower, upper))
    return [(scene_id, name, rows[scene_id]) for scene_id, name in scenes]


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
