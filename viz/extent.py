"""An axis-aligned box around what the Table view draws, in metres, table frame."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Extent:
    """An axis-aligned box around everything drawn, in metres, table frame."""

    low: tuple[float, float, float]
    high: tuple[float, float, float]

    def union(self, other: Extent) -> Extent:
        return Extent(
            tuple(min(a, b) for a, b in zip(self.low, other.low, strict=True)),  # type: ignore[arg-type]
            tuple(max(a, b) for a, b in zip(self.high, other.high, strict=True)),  # type: ignore[arg-type]
        )

    def contains(self, other: Extent) -> bool:
        return all(a <= b for a, b in zip(self.low, other.low, strict=True)) and all(
            a >= b for a, b in zip(self.high, other.high, strict=True)
        )

    def widened(self, *, margin: float = 0.15, least_m: float = 0.8) -> Extent:
        """This extent with `margin` of its width added on every side of the table plane, at
        least `least_m` across, and room for a stack of objects on top: what a view frames, so
        that small moves and new objects stay inside it."""
        pad = [
            max(margin * (h - lo), (least_m - (h - lo)) / 2, 0.0)
            for lo, h in zip(self.low[:2], self.high[:2], strict=True)
        ]
        return Extent(
            (self.low[0] - pad[0], self.low[1] - pad[1], self.low[2] - 0.05),
            (self.high[0] + pad[0], self.high[1] + pad[1], self.high[2] + 0.2),
        )
