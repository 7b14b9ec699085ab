"""Shared fixtures: a private scenechat home per test, one private weights cache per test
session (trained once, then loaded by every process the tests start), and rerun kept quiet and
strict."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.postgres_server import PostgresServer, running_server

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


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[PostgresServer]:
    """One private PostgreSQL server for the session (skips, saying why, without one)."""
    with running_server() as server:
        yield server


@pytest.fixture
def postgres_uri(postgres_server: PostgresServer) -> str:
    """A URI of a fresh, empty database on the test server (password in it)."""
    return postgres_server.uri(postgres_server.new_database())


@pytest.fixture(params=["sqlite", "postgres"])
def memory_location(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """Where a new memory is, in each store: a new SQLite file, or a fresh database."""
    if request.param == "sqlite":
        return str(tmp_path / "memory.sqlite")
    server: PostgresServer = request.getfixturevalue("postgres_server")
    return server.uri(server.new_database())
