"""The hierarchy in memory: growable parallel arrays of (sub id, sup id, degree).

Appends write past the end of the arrays (doubling their capacity when full) and removals build
new arrays, so a view of the first n pairs, once handed out, never changes: snapshots of the
hierarchy are free.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
import numpy.typing as npt

from scenechat.memory.database import Executes
from scenechat.memory.pair_blocks import read_pairs

IntArray = npt.NDArray[np.int64]
_T = TypeVar("_T", bound=np.generic)
FloatArray = npt.NDArray[np.float64]


class PairBuffer:
    def __init__(self, sub: IntArray, sup: IntArray, degrees: FloatArray) -> None:
        self._sub, self._sup, self._degrees = sub, sup, degrees
        self._used = len(degrees)

    @classmethod
    def load(cls, connection: Executes) -> PairBuffer:
        """The stored hierarchy (memory/pair_blocks.py), ready to grow."""
        return cls(*read_pairs(connection))

    def __len__(self) -> int:
        return self._used

    def view(self) -> tuple[IntArray, IntArray, FloatArray]:
        n = self._used
        return self._sub[:n], self._sup[:n], self._degrees[:n]

    def append(self, sub: list[int], sup: list[int], degrees: list[float]) -> None:
        needed = self._used + len(degrees)
        if needed > len(self._degrees):
            capacity = max(needed, 2 * len(self._degrees), 64)
            self._sub, self._sup, self._degrees = (
                _grown(self._sub, capacity, self._used),
                _grown(self._sup, capacity, self._used),
                _grown(self._degrees, capacity, self._used),
            )
        end = self._used + len(degrees)
        self._sub[self._used : end] = sub
        self._sup[self._used : end] = sup
        self._degrees[self._used : end] = degrees
        self._used = end

    def keep_only(self, scene_ids: IntArray) -> None:
        """Only the pairs of two of `scene_ids` (the scenes a view knows)."""
        sub, sup, degrees = self.view()
        keep = np.isin(sub, scene_ids) & np.isin(sup, scene_ids)
        if not keep.all():
            self._sub, self._sup, self._degrees = sub[keep], sup[keep], degrees[keep]
            self._used = len(self._degrees)

    def drop_involving(self, scene_id: int) -> None:
        sub, sup, degrees = self.view()
        keep = (sub != scene_id) & (sup != scene_id)
        self._sub, self._sup, self._degrees = sub[keep], sup[keep], degrees[keep]
        self._used = len(self._degrees)


def _grown(array: npt.NDArray[_T], capacity: int, used: int) -> npt.NDArray[_T]:
    grown: npt.NDArray[_T] = np.zeros(capacity, dtype=array.dtype)
    grown[:used] = array[:used]
    return grown
