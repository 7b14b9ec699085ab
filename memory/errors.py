"""Errors of the memory layer: files that are not a memory, names it cannot hold, failed writes."""

from __future__ import annotations

from scenechat.reasoner import ScenechatError


class MemoryStoreError(ScenechatError):
    """The root of the memory layer's errors."""


class MemoryFileError(MemoryStoreError, ValueError):
    """A memory file cannot be opened as scenechat's memory (and so is left untouched)."""


class MemoryInUseError(MemoryStoreError, OSError):
    """Another process holds the memory for longer than we are prepared to wait."""


class UnknownSceneError(MemoryStoreError, LookupError):
    """A scene name the memory does not hold."""


class SceneNameError(MemoryStoreError, ValueError):
    """A scene name that cannot be used (empty, too long, or taken by a different scene)."""


class ExportError(MemoryStoreError, OSError):
    """The memory cannot be written out for another reasoner (an unwritable path)."""


class MemoryConflictError(MemoryStoreError, RuntimeError):
    """A change another robot's later change depends on (undo refuses to take it back)."""


class MemoryUnavailableError(MemoryStoreError, ConnectionError):
    """The memory's server cannot be reached (at start, or lost during a change that was then
    not made)."""
