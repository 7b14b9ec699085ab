"""The one description of the language: language.toml, read into forms, examples and templates.

Each form of saying something (teach, "where is X?", "put a X by Y", ...) lists how the help
text shows it, what Tab completes, and examples with their slots marked the way Rasa marks
entities: "this is a [reading desk](name)". The examples train the intent model; with their
slots cut out they are the templates slots are read by. Help, completion, the README's table
and understanding are all read from here.
"""

from __future__ import annotations

import re
import textwrap
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any, cast

from scenechat.language.errors import LanguageSourceError
from scenechat.language.request import INTENTS, SLOT_NAMES, Intent

_MARK = re.compile(r"\[(?P<value>[^\]]+)\]\((?P<slot>[a-z_]+)\)")
FREE_SLOTS = frozenset({"name", "other", "new_name", "object", "landmark"})
"""Slots whose words are the person's own (names, object phrases), cut from what they typed."""


@dataclass(frozen=True, slots=True)
class Example:
    """One example utterance: its text, its slots as (slot, value) in order, and the text as
    marked in language.toml (what slot_reading makes its template from)."""

    text: str
    slots: tuple[tuple[str, str], ...]
    marked: str
    batch: str = ""
    """The batch (one writer, one style) the example came from: what cross-validation leaves
    out together."""


@dataclass(frozen=True, slots=True)
class Form:
    """One way of asking for something, as language.toml describes it."""

    id: str
    intent: Intent
    say: tuple[str, ...]
    does: str
    complete: tuple[str, ...]
    fixed: Mapping[str, Any]
    """Slots every utterance of the form has (`action = "put"`, `missing = true`)."""
    examples: tuple[Example, ...]


@cache
def language_text() -> str:
    """language.toml as written (what a cache of things built from it is keyed by)."""
    return resources.files("scenechat.language").joinpath("language.toml").read_text("utf-8")


@cache
def _description() -> Mapping[str, Any]:
    text = language_text()
    return tomllib.loads(text)


@cache
def forms() -> tuple[Form, ...]:
    """Every form of the language, in the order help lists them."""
    return tuple(_form(entry) for entry in _description()["form"])


@cache
def things() -> frozenset[str]:
    """Words for what stands on a table ("kettle", "stapler"): read as an object wherever
    they are said, and what makes "where is the kettle" a question about the table."""
    return frozenset(str(word).casefold() for word in _description().get("things", ()))


def _form(entry: Mapping[str, Any]) -> Form:
    intent = entry["intent"]
    if intent not in INTENTS:
        raise LanguageSourceError(
            f"language.toml: form {entry['id']!r} has an unknown intent {intent!r}"
        )
    marked = [
        (str(batch.get("name", "")), line.strip())
        for batch in entry.get("batch", ())
        for line in str(batch.get("examples", "")).splitlines()
    ]
    marked += [("", line.strip()) for line in entry.get("examples", "").splitlines()]
    return Form(
        id=entry["id"],
        intent=cast(Intent, intent),
        say=tuple(entry.get("say", ())),
        does=entry.get("does", ""),
        complete=tuple(entry.get("complete", ())),
        fixed=dict(entry.get("slots", {})),
        examples=tuple(
            example(line, batch=batch)
            for batch, line in marked
            if line and not line.startswith("#")
        ),
    )


def example(marked: str, *, batch: str = "") -> Example:
    """An example from its marked text: "put a [cup](object) [on](relation) [B](landmark)"."""
    slots = tuple((m["slot"], m["value"]) for m in _MARK.finditer(marked))
    for slot, _ in slots:
        if slot not in SLOT_NAMES and slot != "distance_m":
            raise LanguageSourceError(f"language.toml: unknown slot {slot!r} in {marked!r}")
    text = _MARK.sub(lambda m: m["value"], marked)
    return Example(text=text, slots=slots, marked=marked, batch=batch)


def help_text() -> str:
    """What `help` says: each form's phrasings and what it does, from the one description."""
    lines = ["I understand:"]
    for form in forms():
        if form.say:
            line = f"{' / '.join(form.say)}: {form.does}"
            lines += textwrap.wrap(line, width=96, initial_indent="  ", subsequent_indent="      ")
    closing = (
        "I ask when I am not sure what you mean; answer yes or no, with a name, or, when I ask "
        "which object you mean, with its id (C2), its place (the second) or more words (the one "
        "near D)."
    )
    return "\n".join([*lines, *textwrap.wrap(closing, width=96)])


def readme_table() -> str:
    """The README's table of what scenechat understands, in markdown, from the same forms."""
    rows = ["| say | intent | does |", "|---|---|---|"]
    for form in forms():
        if form.say:
            said = ", ".join(f"`{s}`" for s in form.say)
            rows.append(f"| {said} | `{form.intent}` | {form.does} |")
    return "\n".join(rows)


def completions() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(phrases after which scene names complete, phrases after which objects complete)."""
    scene: list[str] = []
    table: list[str] = []
    for form in forms():
        about_objects = form.intent in ("locate", "edit")
        (table if about_objects else scene).extend(form.complete)
    return tuple(dict.fromkeys(scene)), tuple(dict.fromkeys(table))
