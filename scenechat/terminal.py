"""The chat's line editor on a real terminal: prompt_toolkit, with history and completion.

History is kept across sessions in the scenechat home; Tab completes the phrases scenechat
understands, the names of learned scenes after the phrases that take one, and the objects on the
table (ids and type words) after the phrases about the table; Ctrl-C abandons the line being
typed; Ctrl-D ends the chat. Imported only when the input is a terminal.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

from prompt_toolkit import PromptSession
from prompt_toolkit.completion import CompleteEvent, Completer, Completion
from prompt_toolkit.document import Document
from prompt_toolkit.history import FileHistory, InMemoryHistory

from scenechat.language import default_reader

PHRASES, TABLE_PHRASES = default_reader().model.description.completions()
"""From the one description of the language: phrases after which scene names complete, and
phrases about the table, after which the objects on it (ids and type words) complete."""


class SceneCompleter(Completer):
    """Phrases at the start of a line; then scene names, or the objects on the table."""

    def __init__(
        self,
        names: Callable[[], Iterable[str]],
        things: Callable[[], Iterable[str]] = tuple,
    ) -> None:
        self._names = names
        self._things = things

    def get_completions(
        self,
        document: Document,
        complete_event: CompleteEvent,  # noqa: ARG002 - prompt_toolkit's signature
    ) -> Iterator[Completion]:
        typed = document.text_before_cursor
        lowered = typed.casefold()
        for phrase in (*PHRASES, *TABLE_PHRASES):
            if phrase.startswith(lowered) and phrase != lowered:
                yield Completion(phrase, start_position=-len(typed))
        for phrases, words in ((PHRASES, self._names), (TABLE_PHRASES, self._things)):
            for phrase in phrases:
                if phrase.endswith(" ") and lowered.startswith(phrase):
                    rest = lowered[len(phrase) :]
                    for word in words():
                        if word.casefold().startswith(rest) and " " not in rest:
                            yield Completion(word, start_position=-len(rest))


class TerminalInput:
    """Reads one line at a time from the person at the terminal."""

    def __init__(
        self,
        *,
        prompt: str,
        history: Path | None,
        names: Callable[[], Iterable[str]],
        things: Callable[[], Iterable[str]] = tuple,
        on_shown: Callable[[], None] = lambda: None,
    ) -> None:
        """`on_shown` is called once, when the first prompt has been drawn."""
        self._prompt = prompt
        self._on_shown: Callable[[], None] | None = on_shown
        stored = None
        if history is not None:
            try:
                history.parent.mkdir(parents=True, exist_ok=True)
                stored = FileHistory(str(history))
            except OSError:
                stored = None  # no history file then; the chat works without it
        self._session: PromptSession[str] = PromptSession(
            history=stored or InMemoryHistory(),
            completer=SceneCompleter(names, things),
            complete_while_typing=False,
        )

    def _shown(self) -> None:
        if self._on_shown is not None:
            shown, self._on_shown = self._on_shown, None
            shown()

    def read(self) -> str | None:
        """The next line; None when the person ends the chat (Ctrl-D)."""
        while True:
            try:
                return self._session.prompt(self._prompt, pre_run=self._shown)
            except KeyboardInterrupt:
                continue  # Ctrl-C: the line is dropped, a new prompt comes
            except EOFError:
                return None
