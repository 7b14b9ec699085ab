"""M2: a scene class, the conjunction (min) of one shoulder restriction per feature.

    Scene = AND over f of  exists has_f . atLeast_f,   atLeast_f = shoulder((1 - phi) e_f, e_f)

A class is a value: learned from one example by `learn_class`, or written by hand (or read from
the fuzzyDL fixture) by `SceneClass.of` with explicit shoulders.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field

from scenechat.reasoner.errors import (
    EmptySceneError,
    FuzzinessError,
    GeneralisationError,
    ThresholdError,
)
from scenechat.reasoner.individual import SceneIndividual
from scenechat.reasoner.shoulder import Shoulder

DEFAULT_FUZZINESS = 0.5
"""phi of the paper's 2017 experiments; fuzzy_sit later used 0.4 and 0.7."""


@dataclass(frozen=True, eq=False)  # equality is Mapping's: equal to any equal mapping
class SceneClass(Mapping[str, Shoulder]):
    """An immutable mapping feature -> shoulder, sorted by feature name."""

    _shoulders: tuple[tuple[str, Shoulder], ...] = field(default=())

    @classmethod
    def of(cls, shoulders: Mapping[str, Shoulder | tuple[float, float]]) -> SceneClass:
        """A class from explicit shoulders, as a researcher or the fixture gives them."""
        return cls(
            tuple(
                (name, s if isinstance(s, Shoulder) else Shoulder(float(s[0]), float(s[1])))
                for name, s in sorted(shoulders.items())
            )
        )

    def __getitem__(self, key: str) -> Shoulder:
        for name, shoulder in self._shoulders:
            if name == key:
                return shoulder
        raise KeyError(key)

    def __iter__(self) -> Iterator[str]:
        return (name for name, _ in self._shoulders)

    def __len__(self) -> int:
        return len(self._shoulders)


def check_fuzziness(fuzziness: float) -> float:
    """phi must lie in (0, 1]: 0 would make every class a crisp step, above 1 a negative a_f."""
    if not (math.isfinite(fuzziness) and 0.0 < fuzziness <= 1.0):
        raise FuzzinessError(f"fuzziness must be a number in (0, 1], got {fuzziness!r}")
    return fuzziness


def check_threshold(threshold: float) -> float:
    """theta must lie in (0, 1]: a threshold of 0 would recognise every scene as everything."""
    if not (math.isfinite(threshold) and 0.0 < threshold <= 1.0):
        raise ThresholdError(f"threshold must be a number in (0, 1], got {threshold!r}")
    return threshold


def learn_class(individual: SceneIndividual, *, fuzziness: float = DEFAULT_FUZZINESS) -> SceneClass:
    """The class whose shoulders reach 1 exactly at the example's counts."""
    phi = check_fuzziness(fuzziness)
    if not individual:
        raise EmptySceneError("a scene with no features cannot define a class: it would match all")
    return SceneClass.of(
        {name: Shoulder((1.0 - phi) * count, count) for name, count in individual.items()}
    )


def generalised_class(
    examples: Sequence[SceneIndividual], *, fuzziness: float = DEFAULT_FUZZINESS
) -> SceneClass:
    """The most specific class that recognises every example at 1.

    Keeps the features all examples have, each with its apex at the smallest count among them
    (and the lower breakpoint at (1 - phi) times that), so every example reaches 1 and any scene
    that has at least as much of each shared feature as the least of them does too.
    """
    phi = check_fuzziness(fuzziness)
    if not examples:
        raise EmptySceneError("a class needs at least one example")
    shared = set(examples[0]).intersection(*examples[1:])
    if not shared:
        raise GeneralisationError(
            "these examples share no feature, so no class covers them all without matching "
            "every scene"
        )
    apex = {f: min(e[f] for e in examples) for f in sorted(shared)}
    return SceneClass.of({f: Shoulder((1.0 - phi) * b, b) for f, b in apex.items()})
