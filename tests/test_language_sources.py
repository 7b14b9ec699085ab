"""The language is rebuilt from the repository: its sources build the file the reader reads,
the shipped trained files are those of that file, and every batch says who wrote it."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from scenechat.language import sources, weights_cache
from scenechat.language.description import OUTLINE_FILE, Description
from scenechat.language.errors import LanguageSourceError
from scenechat.language.training import shipped_keys


def test_the_built_language_is_what_the_sources_build() -> None:
    assert sources.BUILT.read_text(encoding="utf-8") == sources.built_text(), (
        "language.toml is out of date: run `python -m scenechat.language build`"
    )


def test_the_shipped_outline_is_that_of_the_built_language() -> None:
    """A start reads the forms from outline.json instead of parsing every example."""
    shipped = (sources.BUILT.parent / OUTLINE_FILE).read_text(encoding="utf-8")
    assert shipped == Description.parse(sources.built_text()).outline_json() + "\n"
    outlined = Description.shipped()
    parsed = Description.parse(sources.BUILT.read_text(encoding="utf-8"))
    assert outlined.outline == parsed.outline
    assert outlined.things == parsed.things


def test_the_shipped_trained_files_are_those_of_this_language() -> None:
    shipped = {path.name for path in weights_cache.SHIPPED.glob("*.npz")}
    needed = {f"{kind}-{key}.npz" for kind, key in shipped_keys().items()}
    assert shipped == needed, "run `python -m scenechat.language train` and commit trained/"


def test_every_batch_names_its_writer_and_style_and_uses_known_forms() -> None:
    ids = {form.id for form in Description.shipped().forms}
    batches = sources.load_batches()
    assert len(batches) >= 4
    for batch in batches:
        assert batch.writer, batch.name
        assert batch.style, batch.name
        assert set(batch.lines) <= ids, batch.name


def test_every_example_keeps_the_batch_it_came_from() -> None:
    marked = {ex.batch for form in Description.shipped().forms for ex in form.examples}
    assert marked == {batch.name for batch in sources.load_batches()}


def test_a_batch_naming_a_form_that_does_not_exist_is_refused_with_its_name(
    tmp_path: Path,
) -> None:
    bad = tmp_path / "typo.toml"
    bad.write_text('writer = "w"\nstyle = "s"\n[examples]\ntaech = """\nthis is a [x](name)\n"""\n')
    with pytest.raises(LanguageSourceError, match=r"typo\.toml: no form is called taech"):
        sources.built_text(batches=[sources.load_batch(bad)])


def test_the_built_file_reads_back_as_toml() -> None:
    built = tomllib.loads(sources.built_text())
    assert [form["id"] for form in built["form"]] == [
        form.id for form in Description.shipped().forms
    ]
