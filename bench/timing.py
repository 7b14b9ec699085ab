"""Timing helpers: medians of repeated runs, in milliseconds."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any


def median_ms(action: Callable[[], Any], *, repeats: int = 50, minimum_s: float = 0.0) -> float:
    """Median wall time of `action` over `repeats` runs (at least `minimum_s` in all)."""
    samples: list[float] = []
    started = time.perf_counter()
    while len(samples) < repeats or time.perf_counter() - started < minimum_s:
        t0 = time.perf_counter_ns()
        action()
        samples.append((time.perf_counter_ns() - t0) / 1e6)
    return statistics.median(samples)


def samples_ms(actions: list[Callable[[], Any]]) -> list[float]:
    """Wall time of each action once, in order."""
    samples = []
    for action in actions:
        t0 = time.perf_counter_ns()
        action()
        samples.append((time.perf_counter_ns() - t0) / 1e6)
    return samples


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def print_table(title: str, header: list[str], rows: list[list[Any]]) -> None:
    cells = [header] + [[_cell(v) for v in row] for row in rows]
    widths = [max(len(str(row[i])) for row in cells) for i in range(len(header))]
    print(f"\n{title}")
    for k, row in enumerate(cells):
        print("  " + "  ".join(str(v).rjust(w) for v, w in zip(row, widths, strict=True)))
        if k == 0:
            print("  " + "  ".join("-" * w for w in widths))


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3f}" if value < 100 else f"{value:.0f}"
    return str(value)
