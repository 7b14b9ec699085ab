"""Where scenechat keeps things by default.

$SCENECHAT_HOME, else $XDG_DATA_HOME/scenechat, else ~/.local/share/scenechat
    memory.sqlite          learned scenes (--memory PATH chooses another)
    recordings/*.rrd       one recording per session (--record PATH, --no-record)
    history                the chat's input history
"""

from __future__ import annotations

import datetime as dt
import os
from pathlib import Path


def home() -> Path:
    if explicit := os.environ.get("SCENECHAT_HOME"):
        return Path(explicit).expanduser()
    data = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data).expanduser() / "scenechat"


def default_memory() -> Path:
    return home() / "memory.sqlite"


def default_recording(now: dt.datetime | None = None) -> Path:
    stamp = (now or dt.datetime.now()).strftime("%Y%m%d-%H%M%S")
    return home() / "recordings" / f"session-{stamp}.rrd"


def history() -> Path:
    return home() / "history"
