"""The root of every error scenechat raises on purpose, and the reasoner's own.

Each package family has one root under `ScenechatError`, and each leaf also subclasses the
built-in a caller would naturally catch (`ValueError`, `LookupError`), so code that knows
nothing of scenechat still handles it correctly.
"""

from __future__ import annotations


class ScenechatError(Exception):
    """Anything scenechat refuses on purpose: the message is meant for a person."""


class ReasonerError(ScenechatError):
    """The numeric core was given something outside its mathematics."""


class ShoulderError(ReasonerError, ValueError):
    """A shoulder's breakpoints are not finite, negative, or out of order."""


class IndividualError(ReasonerError, ValueError):
    """A scene individual has a count that is not a finite non-negative number."""


class FuzzinessError(ReasonerError, ValueError):
    """The fuzziness phi of new classes lies outside (0, 1]."""


class ThresholdError(ReasonerError, ValueError):
    """The recognition threshold theta lies outside (0, 1]."""


class EmptySceneError(ReasonerError, ValueError):
    """A scene with no features was to be learned: its class would recognise every scene."""


class GeneralisationError(ReasonerError, ValueError):
    """Examples that share no feature: a class covering them all would recognise any scene."""
