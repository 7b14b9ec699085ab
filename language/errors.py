"""Errors of the language layer: example sources, held-out sets and trained files that cannot
be used as they are."""

from __future__ import annotations

from scenechat.reasoner import ScenechatError


class LanguageError(ScenechatError):
    """The root of the language layer's errors."""


class LanguageSourceError(LanguageError, ValueError):
    """An example source, the built language file or an evaluation set is malformed: the
    message names the file and what to change."""
