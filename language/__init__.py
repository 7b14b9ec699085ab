"""The language layer: what the robot understands, and the reader that turns an utterance into
a request.

It is data first: `language.toml` (built from the example sources by
`python -m scenechat.language build`) lists each way of asking with its examples. The public
surface: `read` and `understand` (utterance -> `Reading` / `Request`), `Request` and its
intents, the language's forms (`forms`, `help_table`), and `warm_up`, which builds the reader
before the first utterance. It knows nothing of the memory or the dialogue manager.
"""

from scenechat.language.request import INTENTS, EditAction, Intent, Request
from scenechat.language.understanding import Reading, read, refused, understand

__all__ = [
    "INTENTS",
    "EditAction",
    "Intent",
    "Reading",
    "Request",
    "read",
    "refused",
    "understand",
]
