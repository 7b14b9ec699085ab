"""The dialogue layer: understanding utterances, the manager and its intents, replies, scripts.

The public surface: `DialogueManager` (one utterance in, one `Turn` out), `understand`
(utterance -> `Request`), and `play` (dialogue scripts). What it learns lives in
`scenechat.memory`; what it sees comes from `scenechat.grounding`.
"""

from scenechat.dialogue.errors import DialogueError, ScriptError
from scenechat.dialogue.manager import DialogueManager
from scenechat.dialogue.script import ScriptResult, parse_script, play, read_script
from scenechat.dialogue.turn import Match, Subsumption, Turn, TurnEvent
from scenechat.language import understand
from scenechat.language.request import Request

__all__ = [
    "DialogueError",
    "DialogueManager",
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
