"""The example programs run and say what the paper and the README say."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from scenechat.viz.recording_contents import transcript
from tests.helpers import EXAMPLES


def run_example(name: str, *arguments: str, cwd: Path) -> str:
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *arguments],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_the_reasoner_alone_gives_the_papers_numbers(tmp_path: Path) -> None:
    out = run_example("paper_reasoner.py", cwd=tmp_path)
    assert "Scene1: hasBookRight 0.80" in out
    assert "Scene2: hasBookRight 1.20, hasCupRight 0.50" in out
    assert "Scene3: hasBookRight 1.00, hasCupRight 0.70" in out  # the equation, not the misprint
    assert "Scene2's example is Scene1 1.00, Scene2 1.00, Scene3 0.43" in out  # 3/7
    assert "Scene3's example is Scene1 1.00, Scene3 1.00, Scene2 0.67" in out  # 2/3
    assert "Scene3 ⊑ Scene2: 0.6667" in out
    assert "Scene2 ⊑ Scene3: 0.4286" in out


def test_the_robot_loop_recognises_the_scene_again_and_records_it(tmp_path: Path) -> None:
    out = run_example("robot_loop.py", "--record", "loop.rrd", cwd=tmp_path)
    assert "robot: This is cup beside the books (definitely, 1.00)." in out
    assert "the closest is 'cup beside the books'" in out
    assert "[turn 7: list," in out
    lines = [text for _, _, text in transcript(tmp_path / "loop.rrd")]
    assert "you: where is the cup?" in lines
