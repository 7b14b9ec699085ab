"""The increasing shoulder: the only membership function a learned class uses.

fuzzyDL calls it `right-shoulder`. Kept as plain numpy functions over breakpoint arrays so that
recognition and subsumption can evaluate thousands of shoulders in one pass; `Shoulder` is the
thin value type a person or a memory file deals with.

The function follows fuzzyDL's convention for degenerate shoulders (the fixture of the original
system depends on it): with `a == b > 0` it is a step at `b`, and a scene value of 0 (the feature
is absent) always gives 0, even when `b == 0`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.reasoner.errors import ShoulderError

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Shoulder:
    """0 up to `lower`, rising linearly, 1 from `upper` on (both are sigma counts, >= 0)."""

    lower: float
    upper: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lower) and math.isfinite(self.upper)):
            raise ShoulderError(
                f"a shoulder needs finite breakpoints, got ({self.lower}, {self.upper})"
            )
        if not 0.0 <= self.lower <= self.upper:
            raise ShoulderError(
                f"a shoulder needs 0 <= lower <= upper, got lower={self.lower}, upper={self.upper}"
            )

    def __call__(self, value: float) -> float:
        return float(shoulder_values(np.float64(self.lower), np.float64(self.upper), value))


def shoulder_values(lower: npt.ArrayLike, upper: npt.ArrayLike, x: npt.ArrayLike) -> FloatArray:
    """Degrees of `x` in the shoulders (lower, upper), broadcast elementwise."""
    a, b, v = np.broadcast_arrays(
        np.asarray(lower, float), np.asarray(upper, float), np.asarray(x, float)
    )
    return np.where((v >= b) & (v > 0.0), 1.0, _ramp(a, b, v))


def shoulder_left_limits(
    lower: npt.ArrayLike, upper: npt.ArrayLike, x: npt.ArrayLike
) -> FloatArray:
    """lim of the shoulder as the value rises to `x` (differs from the value only at a step)."""
    a, b, v = np.broadcast_arrays(
        np.asarray(lower, float), np.asarray(upper, float), np.asarray(x, float)
    )
    return np.where(v > b, 1.0, _ramp(a, b, v))


def shoulder_right_limits(
    lower: npt.ArrayLike, upper: npt.ArrayLike, x: npt.ArrayLike
) -> FloatArray:
    """lim of the shoulder as the value falls to `x` (differs from the value only at 0 = b)."""
    a, b, v = np.broadcast_arrays(
        np.asarray(lower, float), np.asarray(upper, float), np.asarray(x, float)
    )
    return np.where(v >= b, 1.0, _ramp(a, b, v))


def _ramp(a: FloatArray, b: FloatArray, v: FloatArray) -> FloatArray:
    """The rising part, 0 below `a`; only consulted where v < b, so b - a > 0 there."""
    width = np.where(b > a, b - a, 1.0)
    return np.clip((v - a) / width, 0.0, 1.0) * (b > a)
