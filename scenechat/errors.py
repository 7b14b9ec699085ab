"""Errors of the composition root: a command line that cannot be carried out as given."""

from __future__ import annotations

from scenechat.reasoner import ScenechatError


class CommandError(ScenechatError):
    """The root of the command line's errors."""


class UsageError(CommandError, ValueError):
    """An option or input file the command cannot use; the message says what was expected."""
