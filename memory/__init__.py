"""The memory layer: what the robot learned, durable in SQLite.

The public surface: `SceneMemory` (learn, widen, forget, rename, undo; each committed before it
returns), its settings, the fuzzyDL export, and the errors. It depends on the reasoner only.
"""

from scenechat.memory.errors import (
    ExportError,
    MemoryFileError,
    MemoryInUseError,
    MemoryStoreError,
    SceneNameError,
    UnknownSceneError,
)
from scenechat.memory.fuzzydl_export import knowledge_base, write_knowledge_base
from scenechat.memory.memory_file import IN_MEMORY, MemorySettings
from scenechat.memory.scene_memory import SceneMemory, Undone
from scenechat.memory.scene_names import MAX_NAME_CHARS, checked_name

__all__ = [
    "IN_MEMORY",
    "MAX_NAME_CHARS",
    "ExportError",
    "MemoryFileError",
    "MemoryInUseError",
    "MemorySettings",
    "MemoryStoreError",
    "SceneMemory",
    "SceneNameError",
    "Undone",
    "UnknownSceneError",
    "checked_name",
    "knowledge_base",
    "write_knowledge_base",
]
