"""Shared fixtures: a private scenechat home per test, and rerun kept quiet and strict."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("CI", "1")  # rerun: no analytics from tests
os.environ["SCENECHAT_RERUN_STRICT"] = "1"  # recordings made by the tests use strict mode


@pytest.fixture(autouse=True)
def private_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """No test reads or writes the person's real memory or recordings."""
    home = tmp_path / "scenechat-home"
    monkeypatch.setenv("SCENECHAT_HOME", str(home))
    return home
