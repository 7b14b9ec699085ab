"""The language layer: what the robot understands, and the reader that turns an utterance into
a request.

It is data first: `language.toml` (built from the example sources by
`python -m scenechat.language build`) lists each way of asking with its examples, and
`reader.toml` holds the reader's settings. The public surface: `Reader` (and
`default_reader()`, the package's one), `read` and `understand` (utterance -> `Reading` /
`Request`), `Request` and its intents, the `Description` of the language (forms, help, the
README's table, completions), and the rules a reading is judged by. It knows nothing of the
memory or the dialogue manager.
"""

from scenechat.language.description import Description
from scenechat.language.errors import LanguageError, LanguageSourceError
from scenechat.language.reader import Reader, default_reader, read, understand
from scenechat.language.request import INTENTS, EditAction, Intent, Request
from scenechat.language.settings import ReaderSettings
from scenechat.language.understanding import (
    MAX_UTTERANCE_CHARS,
    MEMORY_CHANGING,
    Reading,
    bare_name,
    complete,
    refused,
)

__all__ = [
    "INTENTS",
    "MAX_UTTERANCE_CHARS",
    "MEMORY_CHANGING",
    "Description",
    "EditAction",
    "Intent",
    "LanguageError",
    "LanguageSourceError",
    "Reader",
    "ReaderSettings",
    "Reading",
    "Request",
    "bare_name",
    "complete",
    "default_reader",
    "read",
    "refused",
    "understand",
]
