"""Nothing is executed from input, and nothing listens on the network unless asked."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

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
    script = Path(sys.executable).with_name("scenechat")
    process = subprocess.Popen(
        [str(script), "--memory", str(tmp_path / "m.sqlite"), "--record", str(tmp_path / "s.rrd")],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert process.stdin is not None
    assert process.stdout is not None
    try:
        process.stdin.write("this is a desk\n")
        process.stdin.flush()
        deadline = time.monotonic() + 60
        seen = ""
        while "I learned" not in seen and time.monotonic() < deadline:
            seen += process.stdout.readline()
        assert "I learned" in seen  # rerun is loaded and recording by now
        assert listening_sockets(process.pid) == []
    finally:
        process.stdin.close()
        process.wait(timeout=60)
