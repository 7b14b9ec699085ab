"""The example sources: the forms, and the batches of examples each writer wrote, put together.

The language the reader reads (`language.toml`) is built, never edited by hand: its forms come
from `sources/forms.toml`, its examples from `sources/batches/*.toml`, one file per batch with
the writer, the style and the lines by form id. Each example keeps the name of its batch in
the built file, so that cross-validation can leave a whole batch out (a batch is one writer's
voice: leaving lines out at random would let the same voice be trained and tested on).

`python -m scenechat.language build` writes `language.toml`; a test checks that the file in
the repository is the one the sources build.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from scenechat.language.description import OUTLINE_FILE, Description
from scenechat.language.errors import LanguageSourceError

SOURCES = Path(__file__).resolve().parent / "sources"
BUILT = Path(__file__).resolve().parent / "language.toml"
_HEADER = (
    "# Built by `python -m scenechat.language build` from sources/forms.toml and\n"
    "# sources/batches/*.toml: edit those, then build. Each form's examples are listed by the\n"
    "# batch (one writer, one style) they came from.\n\n"
)


@dataclass(frozen=True, slots=True)
class Batch:
    """One writer's examples: who wrote them, in what style, and the lines of each form."""

    name: str
    writer: str
    style: str
    description: str
    lines: Mapping[str, tuple[str, ...]]


def load_batch(path: Path) -> Batch:
    """A batch file, read and checked: every key of `[examples]` must be a form id."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise LanguageSourceError(f"{path.name}: cannot be read as TOML ({error})") from error
    examples = data.get("examples", {})
    lines = {
        form_id: tuple(
            line.strip()
            for line in str(text).splitlines()
            if line.strip() and not line.strip().startswith("#")
        )
        for form_id, text in examples.items()
    }
    return Batch(
        name=path.stem,
        writer=str(data.get("writer", "")),
        style=str(data.get("style", "")),
        description=str(data.get("description", "")),
        lines=lines,
    )


def load_batches(folder: Path = SOURCES / "batches") -> tuple[Batch, ...]:
    """Every batch in `folder`, by file name (the build is the same on every machine)."""
    return tuple(load_batch(path) for path in sorted(folder.glob("*.toml")))


def built_text(
    *, forms_path: Path = SOURCES / "forms.toml", batches: Sequence[Batch] | None = None
) -> str:
    """The text of language.toml as the sources make it."""
    forms_text = forms_path.read_text(encoding="utf-8")
    forms = tomllib.loads(forms_text).get("form", [])
    batches = load_batches() if batches is None else batches
    _check_form_ids(forms, batches)
    header, _, _ = forms_text.partition("\n[[form]]\n")
    blocks = [_HEADER + header.rstrip() + "\n"]
    for form in forms:
        blocks.append(_form_block(form, batches))
    return "\n".join(blocks)


def _check_form_ids(forms: Sequence[Mapping[str, Any]], batches: Sequence[Batch]) -> None:
    ids = {str(form["id"]) for form in forms}
    for batch in batches:
        unknown = sorted(set(batch.lines) - ids)
        if unknown:
            raise LanguageSourceError(
                f"batches/{batch.name}.toml: no form is called {', '.join(unknown)}; "
                f"use one of the ids in forms.toml"
            )


def _form_block(form: Mapping[str, Any], batches: Sequence[Batch]) -> str:
    lines = ["[[form]]"]
    for key, value in form.items():
        lines.append(f"{key} = {_toml_value(value)}")
    for batch in batches:
        examples = batch.lines.get(str(form["id"]), ())
        if examples:
            body = "\n".join(examples).replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
            lines += ["", "[[form.batch]]", f"name = {_toml_value(batch.name)}"]
            lines.append(f'examples = """\n{body}\n"""')
    return "\n".join(lines) + "\n"


def _build_word_list() -> None:
    from scenechat.language.english import WORDS_FILE, build_word_list  # noqa: PLC0415

    try:
        build_word_list(Path(__file__).resolve().parent / WORDS_FILE)
    except ImportError:
        print("wordfreq is not installed (pip install -e '.[train]'): the English word list "
              "is left as it is")  # fmt: skip


def _toml_value(value: Any) -> str:
    """A TOML literal for the few shapes forms.toml holds: strings, lists of them, tables of
    strings and booleans."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return f'"{escaped}"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }"
    return str(value)


def build(*, target: Path = BUILT) -> Path:
    """Write language.toml from the sources (to a temporary name, then renamed: a failed
    build leaves the old file), and the English word list when wordfreq (the `train` extra)
    is installed."""
    _build_word_list()
    text = built_text()
    outline = Description.parse(text).outline_json()  # what is written must read back
    for path, content in ((target, text), (target.parent / OUTLINE_FILE, outline + "\n")):
        partial = path.with_suffix(path.suffix + ".partial")
        partial.write_text(content, encoding="utf-8")
        partial.replace(path)
    return target
