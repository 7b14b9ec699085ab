"""Nothing is executed from input, and nothing listens on the network unless asked."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from tests.helpers import read_until, say, start_scenechat

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("reasoner", "grounding", "dialogue", "viz")
FORBIDDEN = re.compile(
    r"(?<![.\w])(eval|exec|compile)\(|\bpickle\b|\bmarshal\b|shell\s*=\s*True|__import__\(|yaml\.load\("
)


@pytest.mark.parametrize("package", PACKAGES)
def test_no_code_is_run_from_data(package: str) -> None:
    offenders = [
        f"{path.relative_to(ROOT)}:{number}: {line.strip()}"
        for path in sorted((ROOT / package).rglob("*.py"))
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1)
        if FORBIDDEN.search(line)
    ]
    assert offenders == []


def listening_sockets(pid: int) -> list[str]:
    """Local addresses of the TCP sockets in LISTEN state that process `pid` holds."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        target = os.readlink(fd) if fd.is_symlink() else ""
        if target.startswith("socket:["):
            inodes.add(target[len("socket:[") : -1])
    listening = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:
                listening.append(fields[1])
    return listening


def test_a_recorded_chat_opens_no_listening_socket(tmp_path: Path) -> None:
    process = start_scenechat(
        "--memory", str(tmp_path / "m.sqlite"), "--record", str(tmp_path / "s.rrd")
    )
    assert process.stdin is not None
    try:
        say(process, "this is a desk\n")
        assert "I learned" in read_until(
            process, "I learned"
        )  # rerun is loaded and recording by now
        assert listening_sockets(process.pid) == []
    finally:
        process.stdin.close()
        process.wait(timeout=60)
