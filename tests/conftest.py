"""Shared fixtures: a private scenechat home per test, and rerun kept quiet and strict."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

os.environ.setdefault("CI", "1")  # rerun: no analytics from tests
os.environ["SCENECHAT_RERUN_STRICT"] = "1"  # recordings made by the tests use strict mode
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(autouse=True)
def private_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """No test reads or writes the person's real memory or recordings."""
    home = tmp_path / "scenechat-home"
    monkeypatch.setenv("SCENECHAT_HOME", str(home))
    return home


def scenechat_command() -> list[str]:
    """The installed console script's module, run with this interpreter."""
    return [sys.executable, "-m", "dialogue.cli"]
