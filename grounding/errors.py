"""Errors of the grounding layer: percepts that cannot be taken as they came."""

from __future__ import annotations

from scenechat.reasoner.errors import ScenechatError


class GroundingError(ScenechatError):
    """The root of grounding's errors."""


class FrameError(GroundingError, ValueError):
    """A malformed percept frame; the message names the frame, the field and what was expected."""


class EditRefusedError(GroundingError, ValueError):
    """A demo-table edit that would leave two boxes inside each other; nothing was changed."""
