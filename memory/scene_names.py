"""What a scene name may be: checked where names enter the memory, whoever calls it.

The dialogue cleans what a person said ("the reading desk, please" -> "reading desk"); the
memory only refuses what it cannot store faithfully or show back to a person.
"""

from __future__ import annotations

from scenechat.memory.errors import SceneNameError

MAX_NAME_CHARS = 80


def checked_name(name: str) -> str:
    """`name` itself when the memory can hold it; else a `SceneNameError` saying why not."""
    if not name.strip():
        raise SceneNameError("a scene needs a name: say 'this is a NAME'")
    if len(name) > MAX_NAME_CHARS:
        raise SceneNameError(f"a scene name may have at most {MAX_NAME_CHARS} characters")
    if any("\ud800" <= ch <= "\udfff" for ch in name):
        raise SceneNameError("that name is not valid UTF-8 text; type it again")
    if any(not ch.isprintable() for ch in name):
        raise SceneNameError("a scene name may not contain control characters")
    return name
