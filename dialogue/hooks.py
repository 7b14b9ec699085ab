"""How the command line finds the recording without importing it.

The dialogue layer must not depend on viz (viz observes dialogue, not the other way round), so viz
registers its entry points in the `scenechat.viz` group of the package metadata and the command
line looks them up by name. A missing or broken plugin only costs the recording.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path
from typing import Protocol

from dialogue.turn import TurnEvent

GROUP = "scenechat.viz"


class Recording(Protocol):
    """What a recorder offers the dialogue: observe turns, then close."""

    def __call__(self, event: TurnEvent) -> None: ...

    def close(self) -> None: ...


class RecorderFactory(Protocol):
    def __call__(
        self,
        path: Path | None,
        *,
        connect_url: str | None = None,
        strict: bool = False,
        arrows_above: float = 0.1,
        degree_plots: int = 100,
    ) -> Recording: ...


def plugin(name: str) -> Callable[..., object] | None:
    """The entry point `name` of the viz plugin group, or None when it is not installed."""
    for entry in entry_points(group=GROUP, name=name):
        loaded: Callable[..., object] = entry.load()
        return loaded
    return None


def recorder_factory() -> RecorderFactory | None:
    return plugin("recorder")  # type: ignore[return-value]
