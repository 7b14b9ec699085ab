"""Errors of the dialogue layer: memory files, scripts, names and command-line use."""

from __future__ import annotations

from reasoner.errors import ScenechatError


class DialogueError(ScenechatError):
    """The root of the dialogue layer's errors."""


class MemoryFileError(DialogueError, ValueError):
    """A memory file cannot be opened as scenechat's memory (and so is left untouched)."""


class MemoryInUseError(DialogueError, OSError):
    """Another process holds the memory for longer than we are prepared to wait."""


class ScriptError(DialogueError, ValueError):
    """A dialogue script cannot be read, or one of its directives is malformed."""


class UnknownSceneError(DialogueError, LookupError):
    """A scene name the memory does not hold."""


class SceneNameError(DialogueError, ValueError):
    """A scene name that cannot be used (empty, too long, or taken by a different scene)."""
