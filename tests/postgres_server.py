"""A real PostgreSQL 15 server for the shared-memory tests: private, on a Unix socket only.

Debian's binaries (/usr/lib/postgresql/15/bin, or `SCENECHAT_PG_BIN`) make a cluster in a
temporary folder with password authentication (scram-sha-256) for every connection and
`listen_addresses=''`: no TCP port is opened. `initdb` and `postgres` refuse to run as root, so
when the tests run as root (CI does) the server runs as the `postgres` user, or as a system
user created for it, and the folder is handed to that user. Without the binaries the tests that
need a server are skipped, saying why.
"""

from __future__ import annotations

import contextlib
import os
import pwd
import secrets
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import quote

import pytest

PG_BIN = Path(os.environ.get("SCENECHAT_PG_BIN", "/usr/lib/postgresql/15/bin"))
ADMIN = "scenechat_test"
SERVER_USER = "postgres"
CREATED_USER = "scenechat-pg"


def missing_binaries() -> str | None:
    """Why the server cannot be started here, or None."""
    for program in ("initdb", "pg_ctl", "postgres"):
        if not (PG_BIN / program).is_file():
            return (
                f"PostgreSQL 15 is not installed ({PG_BIN / program} is missing); install "
                "Debian's postgresql-15 to run the shared-memory tests"
            )
    return None


def _server_user() -> str | None:
    """Who runs the server: None for the current user, else an unprivileged one (as root)."""
    if os.geteuid() != 0:
        return None
    for name in (SERVER_USER, CREATED_USER):
        with contextlib.suppress(KeyError):
            pwd.getpwnam(name)
            return name
    subprocess.run(
        ["useradd", "--system", "--no-create-home", "--shell", "/usr/sbin/nologin", CREATED_USER],
        check=True,
        capture_output=True,
    )
    return CREATED_USER


@dataclass
class PostgresServer:
    """One running cluster: its folder, its socket folder, and the admin role's password."""

    folder: Path
    user: str | None
    password: str = field(default_factory=lambda: secrets.token_hex(12))
    databases: int = 0
    fsync: bool = False
    """Off for the tests (they kill clients and restart the server, never the machine); on
    for the benchmarks, whose commits must cost what they cost in use."""

    @property
    def data(self) -> Path:
        return self.folder / "data"

    @property
    def sockets(self) -> Path:
        return self.folder / "sockets"

    def _run(self, *command: str) -> subprocess.CompletedProcess[str]:
        prefix = ["runuser", "-u", self.user, "--"] if self.user else []
        return subprocess.run(
            [*prefix, *command], check=True, capture_output=True, text=True, timeout=120
        )

    def init(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        self.sockets.mkdir()
        secret = self.folder / "password"
        secret.write_text(self.password + "\n")
        if self.user:
            entry = pwd.getpwnam(self.user)
            for path in (self.folder, self.sockets, secret):
                os.chown(path, entry.pw_uid, entry.pw_gid)
        self.folder.chmod(0o755)
        self._run(
            str(PG_BIN / "initdb"),
            "-D",
            str(self.data),
            "-U",
            ADMIN,
            f"--pwfile={secret}",
            "--auth=scram-sha-256",
            "-E",
            "UTF8",
            "--locale=C",
            "--no-sync",
        )
        secret.unlink()

    def start(self) -> None:
        fsync = "on" if self.fsync else "off"
        options = f"-c listen_addresses='' -k {self.sockets} -c fsync={fsync}"
        self._run(
            str(PG_BIN / "pg_ctl"),
            "-D",
            str(self.data),
            "-l",
            str(self.folder / "server.log"),
            "-o",
            options,
            "-w",
            "start",
        )

    def stop(self, *, mode: str = "fast") -> None:
        self._run(str(PG_BIN / "pg_ctl"), "-D", str(self.data), "-m", mode, "-w", "stop")

    def restart(self) -> None:
        """Stopped and started again: every client's connection is cut."""
        self.stop(mode="fast")
        self.start()

    def uri(self, database: str = "postgres", *, password: bool = True) -> str:
        secret = f":{quote(self.password)}" if password else ""
        return f"postgresql://{ADMIN}{secret}@/{database}?host={quote(str(self.sockets))}"

    def new_database(self) -> str:
        """A fresh, empty database's name."""
        import psycopg  # noqa: PLC0415 - the postgres extra, present when the server is

        self.databases += 1
        name = f"memory_{self.databases}"
        with psycopg.connect(self.uri(), autocommit=True) as admin:
            admin.execute(f"CREATE DATABASE {name}")
        return name


@contextlib.contextmanager
def running_server(*, fsync: bool = False) -> Iterator[PostgresServer]:
    why = missing_binaries()
    if why is not None:
        pytest.skip(why)
    pytest.importorskip("psycopg", reason="the 'postgres' extra (psycopg) is not installed")
    folder = Path(tempfile.mkdtemp(prefix="scenechat-pg-"))
    folder.chmod(0o755)  # the server's user must reach its cluster inside
    server = PostgresServer(folder / "cluster", _server_user(), fsync=fsync)
    try:
        server.init()
        server.start()
        yield server
    finally:
        with contextlib.suppress(subprocess.SubprocessError, OSError):
            server.stop(mode="immediate")
        shutil.rmtree(folder, ignore_errors=True)
