"""The hierarchy in memory: growable parallel arrays of (sub id, sup id, degree), and its blocks
on disk.

Appends write past the end of the arrays (doubling their capacity when full) and removals build
new arrays, so a view of the first n pairs, once handed out, never changes: snapshots of the
hierarchy are free.
"""

from __future__ import annotations

import sqlite3
from typing import TypeVar

import numpy as np
import numpy.typing as npt

IntArray = npt.NDArray[np.int64]
_T = TypeVar("_T", bound=np.generic)
FloatArray = npt.NDArray[np.float64]
_IDS = np.dtype("<i8")
_DEGREES = np.dtype("<f8")


class PairBuffer:
    def __init__(self, sub: IntArray, sup: IntArray, degrees: FloatArray) -> None:
        self._sub, self._sup, self._degrees = sub, sup, degrees
        self._used = len(degrees)

    @classmethod
    def load(cls, connection: sqlite3.Connection) -> PairBuffer:
        """The live pairs, each from the newer of its two scenes' blocks (see dialogue/memory.py).

        A few thousand blobs become a few arrays; which pairs count is decided in numpy, so a
        million pairs load in tens of milliseconds.
        """
        live = [i for (i,) in connection.execute("SELECT id FROM scenes WHERE forgotten = 0")]
        newest_of_live = (
            "SELECT max(b.id) AS id, b.scene_id FROM pair_blocks b JOIN scenes s "
            "ON s.id = b.scene_id WHERE s.forgotten = 0 GROUP BY b.scene_id"
        )  # older blocks of a scene never count
        newest = {scene_id: block_id for block_id, scene_id in connection.execute(newest_of_live)}
        (count,) = connection.execute(
            "SELECT coalesce(sum(length(degrees)), 0) FROM pair_blocks "
            f"WHERE id IN (SELECT id FROM ({newest_of_live}))"
        ).fetchone()
        sub, sup, owners = (np.empty(count // 8, dtype=np.int64) for _ in range(3))
        degrees = np.empty(count // 8)
        start = 0
        for block_id, owner, sub_blob, sup_blob, degree_blob in connection.execute(
            "SELECT id, scene_id, sub, sup, degrees FROM pair_blocks ORDER BY id"
        ):  # one block at a time: the blobs never all sit in memory
            if newest.get(owner) != block_id:
                continue
            end = start + len(degree_blob) // 8
            sub[start:end] = np.frombuffer(sub_blob, dtype=_IDS)
            sup[start:end] = np.frombuffer(sup_blob, dtype=_IDS)
            degrees[start:end] = np.frombuffer(degree_blob, dtype=_DEGREES)
            owners[start:end] = owner
            start = end
        sub, sup, owners, degrees = sub[:start], sup[:start], owners[:start], degrees[:start]
        size = max([*live, int(sub.max(initial=0)), int(sup.max(initial=0))]) + 1
        newest_block = np.zeros(size, dtype=np.int64)  # 0: the scene has no block
        newest_block[list(newest)] = list(newest.values())
        alive = np.zeros(size, dtype=bool)
        alive[live] = True
        others = np.where(sub == owners, sup, sub)
        keep = alive[others]
        keep &= newest_block[others] < newest_block[owners]
        del others, owners
        if keep.all():
            return cls(sub, sup, degrees)
        return cls(sub[keep], sup[keep], degrees[keep])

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

    def drop_involving(self, scene_id: int) -> None:
        sub, sup, degrees = self.view()
        keep = (sub != scene_id) & (sup != scene_id)
        self._sub, self._sup, self._degrees = sub[keep], sup[keep], degrees[keep]
        self._used = len(self._degrees)


def write_block(
    connection: sqlite3.Connection,
    scene_id: int,
    sub: list[int],
    sup: list[int],
    degrees: list[float],
) -> None:
    """One scene's block: its pairs as packed little-endian arrays (ids int64, degrees float64)."""
    connection.execute(
        "INSERT INTO pair_blocks (scene_id, sub, sup, degrees) VALUES (?, ?, ?, ?)",
        (
            scene_id,
            np.asarray(sub, dtype=_IDS).tobytes(),
            np.asarray(sup, dtype=_IDS).tobytes(),
            np.asarray(degrees, dtype=_DEGREES).tobytes(),
        ),
    )


def _grown(array: npt.NDArray[_T], capacity: int, used: int) -> npt.NDArray[_T]:
    grown: npt.NDArray[_T] = np.zeros(capacity, dtype=array.dtype)
    grown[:used] = array[:used]
    return grown
