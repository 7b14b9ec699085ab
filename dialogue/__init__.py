"""The dialogue layer: understanding, the manager, replies, chat, scripts, memory, command line.

The public surface: `DialogueManager` (one utterance in, one `Turn` out), `SceneMemory` (the
durable store of learned scenes), `understand` (utterance -> `Request`), and `play` (scripts).
"""

from dialogue.errors import (
    DialogueError,
    MemoryFileError,
    MemoryInUseError,
    SceneNameError,
    ScriptError,
    UnknownSceneError,
)
from dialogue.manager import DialogueManager
from dialogue.memory import SceneMemory, Undone
from dialogue.memory_file import IN_MEMORY, MemorySettings
from dialogue.script import ScriptResult, parse_script, play, read_script
from dialogue.turn import Match, Subsumption, Turn, TurnEvent
from dialogue.understanding import Request, understand

__all__ = [
    "IN_MEMORY",
    "DialogueError",
    "DialogueManager",
    "Match",
    "MemoryFileError",
    "MemoryInUseError",
    "MemorySettings",
    "Request",
    "SceneMemory",
    "SceneNameError",
    "ScriptError",
    "ScriptResult",
    "Subsumption",
    "Turn",
    "TurnEvent",
    "Undone",
    "UnknownSceneError",
    "parse_script",
    "play",
    "read_script",
    "understand",
]
