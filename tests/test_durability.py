"""Nothing the robot said it learned is lost: killed processes, and two processes at once, in
either store (an SQLite file, a PostgreSQL server)."""

from __future__ import annotations

import os
import random
import signal
import time
from pathlib import Path

from scenechat.memory import SceneMemory
from scenechat.reasoner import ClassTable, hierarchy_of
from tests.helpers import start_scenechat

SCENES = 40


def teaching_script(path: Path, prefix: str, *, count: int = SCENES) -> Path:
    """Teach `count` scenes, switching the demo table between them so features differ."""
    lines = []
    for k in range(count):
        lines += [f"show scene {k % 3 + 1}", f"this is {prefix} {k}"]
    path.write_text("\n".join(lines) + "\n")
    return path


def learned_names(stdout: str) -> list[str]:
    """Names the robot said it learned (in the --json turns it printed)."""
    import json  # noqa: PLC0415

    names = []
    for line in stdout.splitlines():
        try:
            turn = json.loads(line)
        except json.JSONDecodeError:
            continue  # the line being written when the process was killed
        if turn.get("learned"):
            names.append(turn["learned"])
    return names


def assert_memory_is_whole(path: str) -> SceneMemory:
    """Every scene whole (a class and an example) and the hierarchy exact."""
    memory = SceneMemory.open(path)
    classes = {name: memory.scene_class(name) for name in memory.names()}
    assert all(classes.values()), "a scene without a class"
    assert all(memory.examples(name) for name in memory.names()), "a scene without an example"
    assert dict(memory.hierarchy) == dict(hierarchy_of(ClassTable.from_classes(classes)))
    return memory


def test_killing_the_process_at_random_moments_loses_no_learned_scene(
    tmp_path: Path, memory_location: str
) -> None:
    memory_path = memory_location
    script = teaching_script(tmp_path / "teach.txt", "scene", count=400)
    rng = random.Random(7)
    said: set[str] = set()
    for _ in range(6):
        process = start_scenechat(
            "run", str(script), "--memory", str(memory_path), "--no-record", "--json"
        )
        assert process.stdout is not None
        first = process.stdout.readline()  # teaching has begun (however slow the start was)
        time.sleep(rng.uniform(0.05, 0.8))
        os.kill(process.pid, signal.SIGKILL)
        stdout, _ = process.communicate()
        said |= set(learned_names(first + stdout))
        memory = assert_memory_is_whole(memory_path)
        assert said <= set(memory.names()), "a scene the robot said it learned is missing"
        memory.close()
    assert len(said) > 10  # the kills did land in the middle of teaching


def test_two_processes_teaching_one_memory_lose_nothing(
    tmp_path: Path, memory_location: str
) -> None:
    memory_path = memory_location
    SceneMemory.open(memory_path).close()
    first = start_scenechat(
        "run",
        str(teaching_script(tmp_path / "a.txt", "a")),
        "--memory",
        str(memory_path),
        "--no-record",
        "--json",
    )
    second = start_scenechat(
        "run",
        str(teaching_script(tmp_path / "b.txt", "b")),
        "--memory",
        str(memory_path),
        "--no-record",
        "--json",
    )
    out_a, err_a = first.communicate(timeout=120)
    out_b, err_b = second.communicate(timeout=120)
    assert first.returncode == 0, err_a
    assert second.returncode == 0, err_b
    said = set(learned_names(out_a)) | set(learned_names(out_b))
    assert [line for line in (out_a + out_b).splitlines() if '"intent": "error"' in line] == []
    assert len(said) == 2 * SCENES
    memory = assert_memory_is_whole(memory_path)
    assert set(memory.names()) == said


def test_a_process_sees_what_another_taught_before_it_answers(memory_location: str) -> None:
    memory_path = memory_location
    mine = SceneMemory.open(memory_path)
    other = SceneMemory.open(memory_path)
    from scenechat.reasoner import SceneIndividual  # noqa: PLC0415

    other.learn("desk", SceneIndividual.of({"hasBookRight": 0.8}))
    assert mine.names() == ()
    assert mine.refresh() is True
    assert mine.names() == ("desk",)
    mine.learn("shelf", SceneIndividual.of({"hasBookRight": 1.6}))
    assert mine.hierarchy.degree("shelf", "desk") == 1.0  # computed against other's desk too
    other.close()
    mine.close()
