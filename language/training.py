"""`python -m scenechat.language train`: build the reader's trained files into the package.

The neighbours' vectors and the linear model's weights take seconds to build from the
examples; built here, by a maintainer after changing the language, they ship with the package
(`language/trained/`), so a user's first answer never waits for training. They are keyed by a
hash of the language and of the code that reads it: files of an older language are removed,
and a test fails when the shipped files are not those of the language in the repository.
"""

from __future__ import annotations

from pathlib import Path

from scenechat.language import weights_cache
from scenechat.language.language_model import LanguageModel


def train() -> list[Path]:
    """Build the trained files into `weights_cache.SHIPPED` and return them."""
    folder = weights_cache.SHIPPED
    folder.mkdir(exist_ok=True)
    for old in folder.glob("*.npz"):
        old.unlink()
    with weights_cache.kept_in(folder):  # where the builders below save
        model = LanguageModel.shipped()
        _ = model.neighbours, model.linear, model.vocabulary, model.templates
    made = sorted(folder.glob("*.npz"))
    for path in made:
        path.chmod(0o644)  # package data, read by every user
    return made


def shipped_keys() -> dict[str, str]:
    """The keys the current language and code need, by kind (what the shipped files must be)."""
    return LanguageModel.shipped().trained_keys()
