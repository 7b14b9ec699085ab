"""The degree laws of referring over a grounded scene's geometry: which objects stand in a
relation to landmarks, lie between two, are on a side of the others or k-th counted from one,
are on a side of the table; and how far "x is R of these" holds.

Every degree is read off the scene's own relation degrees (given by perception or computed
from the boxes, `grounding/spatial.py`) or, for ordinals and table regions, off the boxes along
one of the observer's axes. The laws take the candidates as frame indices (S, the objects of
degree > 0 so far) and know nothing of phrases; `grounding/referring.py` resolves a phrase by
applying them. With R(l, x) "x is R of l":

    landmark     deg(x) = max over l != x of min(deg(l), R(l, x))
    side         deg(x) = min over y in S, y != x of P(y, x)                        (1 if S = {x})
    plural side  deg(x) = mean over y in S, y != x of P(y, x)
                 P(y, x) = (1 + Side(y, x) - Side(x, y)) / 2
    between      btw(x; L1, L2) = max over a in L1, b in L2 (a != b, both != x) of
                     min(deg(a), deg(b), max(Right(a, x) & Left(b, x), Left(a, x) & Right(b, x),
                                             Back(a, x) & Front(b, x), Front(a, x) & Back(b, x)))
    middle       deg(x) = btw(x; S, S)
    ordinal k    deg(x) = clip(1 - |before(x) - t|, 0, 1), t = k - 1 (k > 0), |S| + k
                 (k < 0: last is |S| - 1), before(x) = sum over y in S, y != x of b(y, x)

with Side the relation of the side (left_of, right_of, in_front_of, behind), P(y, x) "x is more
on that side than y" (1/2 when neither is: level, or nothing known), & = min, and b(y, x)
"y comes before x" along the counting axis, graded while the two boxes' shadows on that axis
overlap. docs/semantics.md, "Object phrases", has every law with worked numbers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.grounding.phrase_words import RELATION_PHRASES, Side
from scenechat.grounding.scene import GroundedScene, RelationDegree
from scenechat.grounding.spatial import COINCIDENT_M
from scenechat.grounding.vocabulary import CONVERSES, RELATION_LABELS

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

BETWEEN = "between"
SIDE_EDGE_SHARE = 0.25
"""How far past the centre, as a share of the half-width, an object is fully on a side."""
"""The one relation of two landmarks: a phrase's `relation`, and `relation_holds`'s."""
_NOISE = 1e-12  # spatial.DEAD_ZONE_RAD: no direction is exact to better than this

SIDE_RELATIONS: Mapping[Side, str] = {
    "left": "left_of",
    "right": "right_of",
    "front": "in_front_of",
    "back": "behind",
}
"""The relation that says "x is on that side of y", for the four sides with a direction."""


@dataclass(frozen=True, slots=True)
class Related:
    """`object_id` stands in the relation to `landmark` to `degree` (landmark degree included)."""

    object_id: str
    degree: float
    landmark: str


# -- relations to landmarks ---------------------------------------------------------------
def relation_degrees(world: GroundedScene, word: str) -> FloatArray:
    """R[l, x] for "x is `word` of l", using the converse relation when only it was given."""
    n = len(world.frame.objects)
    degrees: FloatArray = np.zeros((n, n))
    if word in world.relation_words:
        degrees = world.relation_degrees[world.relation_words.index(word)]
    elif (converse := CONVERSES.get(word)) in world.relation_words:
        degrees = world.relation_degrees[world.relation_words.index(str(converse))].T
    return degrees


def placement(world: GroundedScene, object_id: str) -> list[RelationDegree]:
    """Where an object is: every "x is R of l" with x the object, strongest first (a relation
    given only as its converse included), from one column of each relation's matrix."""
    ids = world.frame.object_ids()
    x = ids.index(object_id)
    found = [
        RelationDegree(word, ids[int(landmark)], object_id, float(column[landmark]))
        for word in RELATION_LABELS
        for column in [relation_degrees(world, word)[:, x]]
        for landmark in np.flatnonzero(column)
    ]
    return sorted(found, key=lambda r: -r.degree)


def related_to(
    world: GroundedScene, relation: str, landmarks: Sequence[tuple[str, float]]
) -> list[Related]:
    """Every object in `relation` to some landmark, best first, each with its best landmark:

    deg(x) = max over landmarks l != x of min(deg(l), R(l, x))
    """
    if not landmarks:
        return []
    index = {o.id: i for i, o in enumerate(world.frame.objects)}
    ids = world.frame.object_ids()
    rows = np.array([index[landmark] for landmark, _ in landmarks], dtype=np.intp)
    weighted = np.minimum(
        relation_degrees(world, relation)[rows],
        np.array([degree for _, degree in landmarks])[:, None],
    )
    weighted[np.arange(rows.size), rows] = 0.0  # nothing is related to itself
    best = weighted.argmax(axis=0)
    degrees = weighted[best, np.arange(len(ids))]
    found = [
        Related(ids[x], float(degrees[x]), landmarks[int(best[x])][0])
        for x in np.flatnonzero(degrees > 0.0)
    ]
    return sorted(found, key=lambda r: -r.degree)


def named_ids(world: GroundedScene, word: str) -> tuple[str, ...]:
    """The ids `word` names: the one spelled exactly so, else all that match ignoring case
    (several only when the frame has ids differing in case alone; none for no id)."""
    ids = world.frame.object_ids()
    if word in ids:
        return (word,)
    folded = word.casefold()
    return tuple(object_id for object_id in ids if object_id.casefold() == folded)


# -- between -------------------------------------------------------------------------------
def between_degrees(
    world: GroundedScene,
    first: IntArray,
    first_degrees: FloatArray,
    second: IntArray,
    second_degrees: FloatArray,
) -> FloatArray:
    """between(x; P, Q) for every x: right of some p and left of another q, or the other way
    round, or the same front to back (weighed by the landmarks' degrees, min). P and Q are
    frame indices (`first`, `second`) with their degrees; "between the books" passes the
    books as both, and "the middle one" the candidates, each at 1."""
    best = np.zeros(len(world.frame.objects))
    for towards, away in (("right_of", "left_of"), ("behind", "in_front_of")):
        one, other = relation_degrees(world, towards), relation_degrees(world, away)
        for of_first, of_second in ((one, other), (other, one)):
            f = np.minimum(of_first[first], first_degrees[:, None])
            g = np.minimum(of_second[second], second_degrees[:, None])
            np.maximum(best, _distinct_pair_max(f, first, g, second), out=best)
    return best


def between_landmarks(
    world: GroundedScene,
    first: Sequence[tuple[str, float]],
    second: Sequence[tuple[str, float]],
) -> FloatArray:
    """btw(x; L1, L2) for every x, the landmarks given as candidates (id, degree), as a
    resolution finds them; `between_degrees` with the ids turned into frame indices."""
    index = {object_id: i for i, object_id in enumerate(world.frame.object_ids())}
    return between_degrees(
        world,
        np.array([index[i] for i, _ in first], dtype=np.intp),
        np.array([d for _, d in first], dtype=float),
        np.array([index[i] for i, _ in second], dtype=np.intp),
        np.array([d for _, d in second], dtype=float),
    )


def _distinct_pair_max(
    f: FloatArray, f_rows: IntArray, g: FloatArray, g_rows: IntArray
) -> FloatArray:
    """max over p, q naming different objects of min(f[p, x], g[q, x]), for every column x.

    Exact from each side's two best rows: if the best pair used a row outside f's top two,
    one of those two names another object than q and is at least as large; the same for g.
    """
    best = np.zeros(f.shape[1])
    columns = np.arange(f.shape[1])
    for p in _top_two(f):
        for q in _top_two(g):
            value = np.minimum(f[p, columns], g[q, columns])
            value[f_rows[p] == g_rows[q]] = 0.0
            np.maximum(best, value, out=best)
    return best


def _top_two(values: FloatArray) -> list[IntArray]:
    """Per column, the rows of the two largest values (fewer if there are fewer rows)."""
    if values.shape[0] <= 2:
        return [np.full(values.shape[1], row, dtype=np.intp) for row in range(values.shape[0])]
    rows = np.argpartition(-values, 1, axis=0)[:2]
    return [rows[0], rows[1]]


# -- sides and ordinals among the candidates ------------------------------------------------
def side_degrees(
    world: GroundedScene, support: IntArray, side: Side, *, plural: bool
) -> FloatArray:
    """ "the left one": more on the left than every other candidate (min); "the left ones":
    than the others on average, so that a plural keeps those left of most of them. `support`
    is the candidates' frame indices; every other object is at 0."""
    prefer = _more_on_side(world, support, side)  # [y, x]: x more on that side than y
    fit = np.zeros(len(world.frame.objects))
    if support.size == 1:
        fit[support] = 1.0  # the only candidate is the left one of one
    elif plural:
        fit[support] = (prefer.sum(axis=0) - np.diagonal(prefer)) / (support.size - 1)
    else:
        np.fill_diagonal(prefer, 1.0)
        fit[support] = prefer.min(axis=0, initial=1.0)
    return fit


def _more_on_side(world: GroundedScene, support: IntArray, side: Side) -> FloatArray:
    """P[y, x] = (1 + Side(y, x) - Side(x, y)) / 2: 1 with x straight on that side of y, 0
    the other way round, 1/2 when neither is (one straight behind the other, or no relation
    given), so two candidates level on that side are both as much "the left one"."""
    among = relation_degrees(world, SIDE_RELATIONS[side])[np.ix_(support, support)]
    prefer: FloatArray = (1.0 + among - among.T) / 2.0
    prefer[prefer < _NOISE] = 0.0  # 1 - (1 - 1e-16): a direction turned by the observer's yaw
    prefer[prefer > 1.0 - _NOISE] = 1.0
    return prefer


def ordinal_degrees(
    world: GroundedScene, support: IntArray, ordinal: int, *, side: Side
) -> FloatArray:
    """ "the k-th from the left": k - 1 candidates come before it, counted fuzzily (k < 0
    counts from the end: -1 is the last). `support` as for `side_degrees`."""
    fit = np.zeros(len(world.frame.objects))
    target = ordinal - 1 if ordinal > 0 else support.size + ordinal
    if not 0 <= target < support.size:
        return fit
    before = _before(world, support, side).sum(axis=0)
    fit[support] = np.clip(1.0 - np.abs(before - target), 0.0, 1.0)
    return fit


def _before(world: GroundedScene, support: IntArray, side: Side) -> FloatArray:
    """b[y, x]: candidate y comes before candidate x counting from `side`.

    From the boxes when all are placed: 1 once y's shadow on the axis is wholly before x's,
    1/2 at equal centres, linear in between, so near-ties make an ordinal uncertain. Without
    positions, "y is more on that side than x" from the relations (`_more_on_side`).
    """
    placed = _axis(world, side)
    if placed is None or np.isnan(placed[0][support]).any():
        before: FloatArray = _more_on_side(world, support, side).T
        np.fill_diagonal(before, 0.0)
        return before
    key, half = placed[0][support], placed[1][support]
    reach = 2.0 * (half[None, :] + half[:, None])
    shadows: FloatArray = np.clip(0.5 + (key[None, :] - key[:, None]) / reach, 0.0, 1.0)
    np.fill_diagonal(shadows, 0.0)
    return shadows


def _axis(world: GroundedScene, side: Side) -> tuple[FloatArray, FloatArray] | None:
    """(key, half extent) per object along the observer's axis towards `side`, the key
    growing away from that side (NaN for an object without a position), or None if none."""
    across, along, half_across, half_along = _observer_coordinates(world)
    if across.size == 0 or np.isnan(across).all():
        return None
    keys = {"left": across, "right": -across, "front": along, "back": -along}
    halves = {"left": half_across, "right": half_across, "front": half_along, "back": half_along}
    return keys.get(side, across), halves.get(side, half_across)


def _observer_coordinates(
    world: GroundedScene,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Each box centre across (to the observer's right) and along (away from them) their
    view, and its half extents along those axes; NaN where an object has no position."""
    frame = world.frame
    nan = (float("nan"),) * 3
    centres = np.array([o.position_in_table_m or nan for o in frame.objects], dtype=float)
    halves = np.array([o.size_m for o in frame.objects], dtype=float) / 2.0
    centres, halves = centres.reshape(-1, 3), halves.reshape(-1, 3)
    cos, sin = np.cos(frame.observer_yaw_rad), np.sin(frame.observer_yaw_rad)
    across = centres[:, 0] * cos + centres[:, 1] * sin
    along = centres[:, 1] * cos - centres[:, 0] * sin
    half_across = abs(cos) * halves[:, 0] + abs(sin) * halves[:, 1]
    half_along = abs(sin) * halves[:, 0] + abs(cos) * halves[:, 1]
    return across, along, half_across, half_along


# -- regions and yes/no checks ---------------------------------------------------------------
def resolve_region(world: GroundedScene, region: str) -> tuple[tuple[str, float], ...]:
    """The objects on that side of the table (or in its middle), best first, degrees > 0;
    `region` is left, right, front, back or middle (anything else is a ValueError).

    A side is a half of the spread of the object centres in the observer's view, soft at its
    edge: with c the centre of that spread and s the larger of its two half-widths, an object
    is fully on the left once it is a quarter of s left of c, left(x) = clip((c_across -
    x_across) / (s / 4), 0, 1) (right, front, back alike), and middle(x) = clip(1 - max(|x -
    c| per axis) / s, 0, 1). "What is on the left?" means the left half, not a gradient to the
    leftmost object (that is what "the leftmost" asks). One scale for both axes keeps a row of
    objects with a centimetre of depth from having a "front".
    """
    if region not in ("left", "right", "front", "back", "middle"):
        raise ValueError(f"no region {region!r}; expected left, right, front, back or middle")
    across, along, _, _ = _observer_coordinates(world)
    placed = np.flatnonzero(~np.isnan(across))
    if placed.size == 0:
        return ()
    u, v = across[placed], along[placed]
    centre_u, centre_v = (u.min() + u.max()) / 2.0, (v.min() + v.max()) / 2.0
    scale = max(u.max() - u.min(), v.max() - v.min()) / 2.0
    if scale <= COINCIDENT_M:  # one object, or all at one place: no sides, all middle
        degrees = np.full(placed.size, 1.0 if region == "middle" else 0.0)
    elif region == "middle":
        off_centre = np.maximum(np.abs(u - centre_u), np.abs(v - centre_v))
        degrees = np.clip(1.0 - off_centre / scale, 0.0, 1.0)
    else:
        offsets = {
            "left": centre_u - u,
            "right": u - centre_u,
            "front": centre_v - v,
            "back": v - centre_v,
        }
        degrees = np.clip(offsets[region] / (SIDE_EDGE_SHARE * scale), 0.0, 1.0)
    ids = world.frame.object_ids()
    order = np.argsort(-degrees, kind="stable")
    return tuple((ids[placed[i]], float(degrees[i])) for i in order if degrees[i] > 0.0)


def relation_holds(
    world: GroundedScene, object_id: str, relation: str, landmark_ids: Sequence[str]
) -> float:
    """How far "`object_id` is `relation` of the landmarks" holds: the best landmark for a
    relation (max over l != x of R(l, x)), the best pair of distinct landmarks for "between"
    (0 with fewer than two). `relation` is a relation word or a spoken place ("next to")."""
    word = _relation_word(relation)
    x = _index(world, object_id)
    rows = np.array([_index(world, landmark) for landmark in landmark_ids], dtype=np.intp)
    if word == BETWEEN:
        ones = np.ones(rows.size)
        return float(between_degrees(world, rows, ones, rows, ones)[x])
    column = relation_degrees(world, word)[rows, x]
    return float(column.max(initial=0.0))  # R(x, x) is 0: x as its own landmark adds nothing


def _relation_word(relation: str) -> str:
    spoken = " ".join(relation.casefold().replace("_", " ").split())
    words = {**dict(RELATION_PHRASES), "between": BETWEEN, "in between": BETWEEN}
    word = relation if relation in RELATION_LABELS or relation == BETWEEN else words.get(spoken)
    if word is None:
        raise ValueError(f"no relation {relation!r}; expected one of {', '.join(RELATION_LABELS)}")
    return word


def _index(world: GroundedScene, object_id: str) -> int:
    named = named_ids(world, object_id)
    if len(named) != 1:
        raise ValueError(f"no single object {object_id!r} on the table")
    return world.frame.object_ids().index(named[0])
