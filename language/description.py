"""The one description of the language: language.toml, read into forms, examples and templates.

Each form of saying something (teach, "where is X?", "put a X by Y", ...) lists how the help
text shows it, what Tab completes, and examples with their slots marked the way Rasa marks
entities: "this is a [reading desk](name)". The examples train the intent model; with their
slots cut out they are the templates slots are read by. Help, completion, the README's table
and understanding are all read from here.
"""

from __future__ import annotations

import hashlib
import json
import re
import textwrap
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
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
    marked in language.toml (what slot_templates makes its template from)."""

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


class Description:
    """The language as one value: its forms (with their examples), the words for things, and
    the text it was read from (what anything built from it is keyed by).

    Reading the examples out of language.toml takes about half a second, and only building
    the trained files needs them: the package also ships the forms without their examples
    (`outline.json`, written by `build`), which is what answering an utterance needs, so a
    start with the shipped files never parses the examples at all."""

    def __init__(
        self,
        text: str,
        *,
        forms: tuple[Form, ...] | None = None,
        outline: tuple[Form, ...] | None = None,
        things: frozenset[str] | None = None,
    ) -> None:
        self.text = text
        self._forms = forms
        self._outline = outline
        self._things = things

    @classmethod
    def parse(cls, text: str) -> Description:
        """The description in `text` (language.toml), checked: a bad form or slot is refused."""
        described = cls(text)
        _ = described.forms  # read now: a malformed language is refused here, not mid-chat
        return described

    @classmethod
    def shipped(cls) -> Description:
        """The package's own language.toml, with its shipped outline when it is of this text."""
        text = shipped_text()
        outline = _shipped_outline(text)
        if outline is None:
            return cls.parse(text)
        forms, things = outline
        return cls(text, outline=forms, things=things)

    @cached_property
    def _data(self) -> Mapping[str, Any]:
        try:
            return tomllib.loads(self.text)
        except tomllib.TOMLDecodeError as error:
            raise LanguageSourceError(f"language.toml: not TOML ({error})") from error

    @cached_property
    def forms(self) -> tuple[Form, ...]:
        """Every form with its examples, in the order help lists them."""
        if self._forms is None:
            self._forms = tuple(_form(entry) for entry in self._data.get("form", ()))
        return self._forms

    @cached_property
    def outline(self) -> tuple[Form, ...]:
        """Every form without its examples: what reading an utterance needs of them."""
        if self._outline is None:
            self._outline = tuple(replace(form, examples=()) for form in self.forms)
        return self._outline

    @cached_property
    def things(self) -> frozenset[str]:
        """Words for what stands on a table ("kettle", "stapler"): read as an object wherever
        they are said, and what makes "where is the kettle" a question about the table."""
        if self._things is None:
            self._things = frozenset(str(w).casefold() for w in self._data.get("things", ()))
        return self._things

    def help_text(self) -> str:
        """What `help` says: each form's phrasings and what it does."""
        return help_text(self.outline)

    def readme_table(self) -> str:
        return readme_table(self.outline)

    def completions(self) -> tuple[tuple[str, ...], tuple[str, ...]]:
        return completions(self.outline)

    def outline_json(self) -> str:
        """The outline as `outline.json` keeps it, keyed by the text it is the outline of."""
        forms = [
            {"id": f.id, "intent": f.intent, "say": list(f.say), "does": f.does,
             "complete": list(f.complete), "fixed": dict(f.fixed)}
            for f in self.outline
        ]  # fmt: skip
        return json.dumps(
            {"text_sha256": _digest(self.text), "things": sorted(self.things), "forms": forms},
            indent=1,
            ensure_ascii=False,
        )


OUTLINE_FILE = "outline.json"


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _shipped_outline(text: str) -> tuple[tuple[Form, ...], frozenset[str]] | None:
    """The shipped outline, when it is the outline of `text` (else None: parse the text)."""
    try:
        raw = resources.files("scenechat.language").joinpath(OUTLINE_FILE).read_text("utf-8")
        data = json.loads(raw)
    except (OSError, ValueError):
        return None
    if data.get("text_sha256") != _digest(text):
        return None
    forms = tuple(
        Form(
            id=f["id"], intent=cast(Intent, f["intent"]), say=tuple(f["say"]), does=f["does"],
            complete=tuple(f["complete"]), fixed=dict(f["fixed"]), examples=(),
        )
        for f in data["forms"]
    )  # fmt: skip
    return forms, frozenset(data["things"])


def shipped_text() -> str:
    """language.toml as the package ships it."""
    return resources.files("scenechat.language").joinpath("language.toml").read_text("utf-8")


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
        if slot not in SLOT_NAMES and slot not in ("distance_m", "attribute"):
            raise LanguageSourceError(f"language.toml: unknown slot {slot!r} in {marked!r}")
    text = _MARK.sub(lambda m: m["value"], marked)
    return Example(text=text, slots=slots, marked=marked, batch=batch)


def help_text(forms: Sequence[Form]) -> str:
    """What `help` says: each form's phrasings and what it does, from the one description."""
    lines = ["I understand:"]
    for form in forms:
        if form.say:
            line = f"{' / '.join(form.say)}: {form.does}"
            lines += textwrap.wrap(line, width=96, initial_indent="  ", subsequent_indent="      ")
    closing = (
        "I ask when I am not sure what you mean; answer yes or no, with a name, or, when I ask "
        "which object you mean, with its id (C2), its place (the second) or more words (the one "
        "near D)."
    )
    return "\n".join([*lines, *textwrap.wrap(closing, width=96)])


def readme_table(forms: Sequence[Form]) -> str:
    """The README's table of what scenechat understands, in markdown, from the same forms."""
    rows = ["| say | intent | does |", "|---|---|---|"]
    for form in forms:
        if form.say:
            said = ", ".join(f"`{s}`" for s in form.say)
            rows.append(f"| {said} | `{form.intent}` | {form.does} |")
    return "\n".join(rows)


def completions(forms: Sequence[Form]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(phrases after which scene names complete, phrases after which objects complete)."""
    scene: list[str] = []
    table: list[str] = []
    for form in forms:
        about_objects = form.intent in ("locate", "edit")
        (table if about_objects else scene).extend(form.complete)
    return tuple(dict.fromkeys(scene)), tuple(dict.fromkeys(table))
