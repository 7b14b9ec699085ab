"""The memory layer: what the robot learned, durable in SQLite or shared on a PostgreSQL server.

The public surface: `SceneMemory` (learn, widen, forget, rename, undo; each committed before it
returns), its settings, the fuzzyDL export, the copy between stores, and the errors. It depends
on the reasoner only (and, for a server, on psycopg: imported only when a server is opened).
"""

from scenechat.memory.errors import (
    ExportError,
    MemoryConflictError,
    MemoryFileError,
    MemoryInUseError,
    MemoryStoreError,
    MemoryUnavailableError,
    SceneNameError,
    UnknownSceneError,
)
from scenechat.memory.fuzzydl_export import knowledge_base, write_knowledge_base
from scenechat.memory.memory_copy import CopyReport, copy_memory
from scenechat.memory.memory_file import IN_MEMORY, MemorySettings
from scenechat.memory.scene_memory import SceneMemory, default_robot
from scenechat.memory.scene_names import MAX_NAME_CHARS, checked_name
from scenechat.memory.store import is_server, masked
from scenechat.memory.undo_acts import Undone

__all__ = [
    "IN_MEMORY",
    "MAX_NAME_CHARS",
    "CopyReport",
    "ExportError",
    "MemoryConflictError",
    "MemoryFileError",
    "MemoryInUseError",
    "MemorySettings",
    "MemoryStoreError",
    "MemoryUnavailableError",
    "SceneMemory",
    "SceneNameError",
    "Undone",
    "UnknownSceneError",
    "checked_name",
    "copy_memory",
    "default_robot",
    "is_server",
    "knowledge_base",
    "masked",
    "write_knowledge_base",
]
