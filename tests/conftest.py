"""Shared fixtures: a private scenechat home per test, one private weights cache per test
session (trained once, then loaded by every process the tests start), and rerun kept quiet and
strict."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

os.environ.setdefault("CI", "1")  # rerun: no analytics from tests
os.environ["SCENECHAT_RERUN_STRICT"] = "1"  # recordings made by the tests use strict mode
# Every ROS 2 process the tests start (and this one) discovers on loopback only: DDS would
# otherwise announce itself by multicast on the machine's network interface.
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"


@pytest.fixture(autouse=True, scope="session")
def private_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """No test reads or writes the person's real cache of trained weights."""
    cache = tmp_path_factory.mktemp("scenechat-cache")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("SCENECHAT_CACHE_DIR", str(cache))
        yield cache


@pytest.fixture(autouse=True)
def private_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """No test reads or writes the person's real memory or recordings."""
    home = tmp_path / "scenechat-home"
    monkeypatch.setenv("SCENECHAT_HOME", str(home))
    return home
