"""The hierarchy on disk: one block of packed arrays per scene (memory schema 2).

Whenever a scene becomes live or its class changes, one block is written for it: its pairs
(degree > 0, both directions) against every scene live at that moment, as little-endian int64
ids and float64 degrees. The degree of a pair of live scenes is the one in the newer of their
two blocks (absent there: 0), because that block was computed when both had the classes they
have now. Reading a million pairs this way takes a sixth of a second; one row per pair (schema
1) took most of a second, one Python tuple each.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from scenechat.memory.database import Executes

IntArray = npt.NDArray[np.int64]
FloatArray = npt.NDArray[np.float64]
_IDS = np.dtype("<i8")
_DEGREES = np.dtype("<f8")
_NEWEST_OF_LIVE = (
    "SELECT max(b.id) AS id, b.scene_id FROM pair_blocks b JOIN scenes s "
    "ON s.id = b.scene_id WHERE s.forgotten = 0 GROUP BY b.scene_id"
)


def write_block(
    connection: Executes,
    scene_id: int,
    sub: list[int],
    sup: list[int],
    degrees: list[float],
) -> None:
    """One scene's block, after its older ones (which can never count again) are gone."""
    drop_blocks(connection, scene_id)
    connection.execute(
        "INSERT INTO pair_blocks (scene_id, sub, sup, degrees) VALUES (?, ?, ?, ?)",
        (
            scene_id,
            np.asarray(sub, dtype=_IDS).tobytes(),
            np.asarray(sup, dtype=_IDS).tobytes(),
            np.asarray(degrees, dtype=_DEGREES).tobytes(),
        ),
    )


def drop_blocks(connection: Executes, scene_id: int) -> None:
    """A scene's blocks gone (it was forgotten: a restored scene gets a fresh block)."""
    connection.execute("DELETE FROM pair_blocks WHERE scene_id = ?", (scene_id,))


def newest_block(connection: Executes, scene_id: int) -> tuple[int, IntArray, IntArray, FloatArray]:
    """(block id, sub ids, sup ids, degrees) of the scene's newest block: its pairs against
    every scene live when its class last changed (id 0 and no pairs when it has no block)."""
    found = connection.execute(
        "SELECT id, sub, sup, degrees FROM pair_blocks WHERE scene_id = ? ORDER BY id DESC LIMIT 1",
        (scene_id,),
    ).fetchone()
    if found is None:
        return 0, np.empty(0, dtype=np.int64), np.empty(0, dtype=np.int64), np.empty(0)
    block_id, *blobs = found
    sub, sup, degrees = (bytes(blob) for blob in blobs)
    return (
        int(block_id),
        np.frombuffer(sub, dtype=_IDS).astype(np.int64),
        np.frombuffer(sup, dtype=_IDS).astype(np.int64),
        np.frombuffer(degrees, dtype=_DEGREES).astype(np.float64),
    )


def read_pairs(connection: Executes) -> tuple[IntArray, IntArray, FloatArray]:
    """(sub ids, sup ids, degrees) of every pair of live scenes with a degree > 0."""
    live = [i for (i,) in connection.execute("SELECT id FROM scenes WHERE forgotten = 0")]
    newest = {scene_id: block_id for block_id, scene_id in connection.execute(_NEWEST_OF_LIVE)}
    sub, sup, owners, degrees = _newest_blocks(connection, newest)
    size = max([*live, int(sub.max(initial=0)), int(sup.max(initial=0))]) + 1
    newest_block = np.zeros(size, dtype=np.int64)  # 0: the scene has no block
    newest_block[list(newest)] = list(newest.values())
    alive = np.zeros(size, dtype=bool)
    alive[live] = True
    others = np.where(sub == owners, sup, sub)
    keep = alive[others]
    keep &= newest_block[others] < newest_block[owners]  # else the other's block decides
    if keep.all():
        return sub, sup, degrees
    return sub[keep], sup[keep], degrees[keep]


def _newest_blocks(
    connection: Executes, newest: dict[int, int]
) -> tuple[IntArray, IntArray, IntArray, FloatArray]:
    """The newest blocks' pairs end to end, with each pair's block owner; read one block at a
    time into arrays sized beforehand, so the blobs never all sit in memory."""
    (size_bytes,) = connection.execute(
        "SELECT coalesce(sum(length(degrees)), 0) FROM pair_blocks "
        f"WHERE id IN (SELECT id FROM ({_NEWEST_OF_LIVE}) AS newest)"
    ).fetchone()
    count = size_bytes // _DEGREES.itemsize
    sub, sup, owners = (np.empty(count, dtype=np.int64) for _ in range(3))
    degrees = np.empty(count)
    start = 0
    for block_id, owner, sub_blob, sup_blob, degree_blob in connection.execute(
        "SELECT id, scene_id, sub, sup, degrees FROM pair_blocks ORDER BY id"
    ):
        if newest.get(owner) != block_id:
            continue
        end = start + len(degree_blob) // _DEGREES.itemsize
        sub[start:end] = np.frombuffer(sub_blob, dtype=_IDS)
        sup[start:end] = np.frombuffer(sup_blob, dtype=_IDS)
        degrees[start:end] = np.frombuffer(degree_blob, dtype=_DEGREES)
        owners[start:end] = owner
        start = end
    return sub[:start], sup[:start], owners[:start], degrees[:start]
