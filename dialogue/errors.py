"""Errors of the dialogue layer: scripts that cannot be played."""

from __future__ import annotations

from scenechat.reasoner import ScenechatError


class DialogueError(ScenechatError):
    """The root of the dialogue layer's errors."""


class ScriptError(DialogueError, ValueError):
    """A dialogue script cannot be read, or one of its directives is malformed."""
