"""The dialogue layer: understanding utterances, the manager and its intents, replies, scripts.

The public surface: `DialogueManager` (one utterance in, one `Turn` out), `understand`
(utterance -> `Request`), and `play` (dialogue scripts). What it learns lives in
`scenechat.memory`; what it sees comes from `scenechat.grounding`.
"""

from scenechat.dialogue.errors import DialogueError, ScriptError
from scenechat.dialogue.manager import DialogueManager
from scenechat.dialogue.replies import GOODBYE
from scenechat.dialogue.script import (
    Failure,
    ScriptResult,
    parse_script,
    play,
    read_script,
)
from scenechat.dialogue.turn import Match, Subsumption, Turn, TurnEvent
from scenechat.language import Request, understand

__all__ = [
    "GOODBYE",
    "DialogueError",
    "DialogueManager",
    "Failure",
    "Match",
    "Request",
    "ScriptError",
    "ScriptResult",
    "Subsumption",
    "Turn",
    "TurnEvent",
    "parse_script",
    "play",
    "read_script",
    "understand",
]
