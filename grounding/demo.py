"""The embedded demo table: the three scenes of the paper's Table 1, shipped with the package.

They carry the paper's relation degrees explicitly (its GUI simulated perception) and positions
that agree with them, so the recording can draw them.
"""

from __future__ import annotations

from dataclasses import replace
from importlib import resources

from scenechat.grounding.errors import FrameError
from scenechat.grounding.frame import Frame, parse_frame_text

DEMO_SCENES: tuple[str, ...] = ("S1", "S2", "S3")
DEFAULT_DEMO_SCENE = "S1"


def demo_frame(name: str = DEFAULT_DEMO_SCENE) -> Frame:
    """The paper's scene `name` (S1, S2 or S3) as a frame."""
    key = name.strip().upper()
    if key not in DEMO_SCENES:
        raise FrameError(f"demo table: no scene {name!r}; the demo has {', '.join(DEMO_SCENES)}")
    text = (
        resources.files("scenechat.grounding.demo_tables")
        .joinpath(f"{key}.json")
        .read_text("utf-8")
    )
    return replace(parse_frame_text(text, source=f"demo {key}"), editable=True)
