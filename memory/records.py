"""The memory file's rows: scenes, their classes, their examples and the acts undo walks back.

Plain functions over an open connection, each one statement or a few; the caller
(`SceneMemory`) holds the transaction, so a change is all of its rows or none.
"""

from __future__ import annotations

import datetime as dt
import json
import sqlite3
from typing import Any

from scenechat.reasoner import SceneClass, SceneIndividual

Triples = list[tuple[str, float, float]]
"""A class as (feature, lower, upper) breakpoints: how it is stored and logged."""


def triples(scene_class: SceneClass) -> Triples:
    return [(f, s.lower, s.upper) for f, s in scene_class.items()]


def class_of(rows: Triples) -> SceneClass:
    return SceneClass.of({f: (a, b) for f, a, b in rows})


def insert_scene(db: sqlite3.Connection, name: str, *, fuzziness: float) -> int:
    cursor = db.execute(
        "INSERT INTO scenes (name, taught_at, fuzziness) VALUES (?, ?, ?)",
        (name, _now(), fuzziness),
    )
    return int(cursor.lastrowid or 0)


def write_class(
    db: sqlite3.Connection, scene_id: int, scene_class: SceneClass, *, replace: bool = False
) -> None:
    if replace:
        db.execute("DELETE FROM class_features WHERE scene_id = ?", (scene_id,))
    db.executemany(
        "INSERT INTO class_features VALUES (?, ?, ?, ?)",
        [(scene_id, f, s.lower, s.upper) for f, s in scene_class.items()],
    )


def read_class(db: sqlite3.Connection, scene_id: int) -> SceneClass:
    rows = db.execute(
        "SELECT feature, lower, upper FROM class_features WHERE scene_id = ?", (scene_id,)
    ).fetchall()
    return class_of(rows)


def insert_example(db: sqlite3.Connection, scene_id: int, example: SceneIndividual) -> int:
    cursor = db.execute(
        "INSERT INTO examples (scene_id, taught_at) VALUES (?, ?)", (scene_id, _now())
    )
    example_id = int(cursor.lastrowid or 0)
    db.executemany(
        "INSERT INTO example_features VALUES (?, ?, ?)",
        [(example_id, f, c) for f, c in example.items()],
    )
    return example_id


def log_act(db: sqlite3.Connection, kind: str, scene_id: int, payload: dict[str, Any]) -> None:
    """One act (learn, widen, forget, rename) for undo, with what undoing it needs."""
    db.execute(
        "INSERT INTO acts (kind, scene_id, payload, at) VALUES (?, ?, ?, ?)",
        (kind, scene_id, json.dumps(payload), _now()),
    )


def last_act(db: sqlite3.Connection) -> tuple[int, str, int, dict[str, Any]] | None:
    """(act id, kind, scene id, payload) of the newest act, or None."""
    row = db.execute("SELECT id, kind, scene_id, payload FROM acts ORDER BY id DESC LIMIT 1")
    found = row.fetchone()
    if found is None:
        return None
    act_id, kind, scene_id, payload = found
    return int(act_id), str(kind), int(scene_id), json.loads(payload)


def live_classes(db: sqlite3.Connection) -> list[tuple[int, str, Triples]]:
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
