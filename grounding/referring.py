"""Referring expressions: "the cup", "C", "the left book", "the cup between the books",
"the second one from the right", "it", resolved with degrees.

A phrase is parsed once (`grounding/object_phrase.py`) and resolved here against a grounded
scene. Every degree is read off the scene's own relation degrees (given by perception or
computed from the boxes, `grounding/spatial.py`) or, for ordinals and table regions, off the
boxes along one of the observer's axes. With T(x) the degree of x's type (1 for an id, for
"one" and "thing"), S the candidates (objects of degree > 0 so far) and R(l, x) "x is R of l":

    landmark     deg(x) = min(T(x), max over l != x of min(deg(l), R(l, x)))
    side         deg(x) = min(T(x), min over y in S, y != x of P(y, x))          (1 if S = {x})
    plural side  deg(x) = min(T(x), mean over y in S, y != x of P(y, x))
                 P(y, x) = (1 + Side(y, x) - Side(x, y)) / 2
    between      btw(x; L1, L2) = max over a in L1, b in L2 (a != b, both != x) of
                     min(deg(a), deg(b), max(Right(a, x) & Left(b, x), Left(a, x) & Right(b, x),
                                             Back(a, x) & Front(b, x), Front(a, x) & Back(b, x)))
    middle       deg(x) = min(T(x), btw(x; S, S))
    ordinal k    deg(x) = min(T(x), clip(1 - |before(x) - t|, 0, 1)), t = k - 1 (k > 0), |S| + k
                 (k < 0: last is |S| - 1), before(x) = sum over y in S, y != x of b(y, x)

with Side the relation of the side (left_of, right_of, in_front_of, behind), P(y, x) "x is more
on that side than y" (1/2 when neither is: level, or nothing known), & = min, and b(y, x)
"y comes before x" along the counting axis, graded while the two boxes' shadows on that axis
overlap. A plural keeps the candidates above PLURAL_CUT; when the two best of a singular phrase
are closer than CLOSE_DEGREES the phrase is `ambiguous` and the robot asks; a word that is no
known type gets a "did you mean" from the type names. docs/semantics.md, "Object phrases", has
every law with worked numbers.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.grounding.object_phrase import (
    RELATION_PHRASES,
    ObjectPhrase,
    Side,
    parse_object_phrase,
)
from scenechat.grounding.scene import GroundedScene, RelationDegree
from scenechat.grounding.spatial import COINCIDENT_M
from scenechat.grounding.vocabulary import CONVERSES, RELATION_LABELS

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

__all__ = [
    "BETWEEN",
    "CLOSE_DEGREES",
    "DEFAULT_SYNONYMS",
    "PLURAL_CUT",
    "RELATION_PHRASES",
    "Mention",
    "Related",
    "Resolution",
    "placement",
    "related_to",
    "relation_degrees",
    "relation_holds",
    "relation_named",
    "resolve",
    "resolve_phrase",
    "resolve_region",
    "split_relation",
]

DEFAULT_SYNONYMS: Mapping[str, str] = {
    "mug": "Cup",
    "glass": "Cup",
    "cups": "Cup",
    "novel": "Book",
    "notebook": "Book",
    "books": "Book",
}
"""Words people say for a type; extend per robot with `synonyms=`."""

BETWEEN = "between"
"""The one relation of two landmarks: a phrase's `relation`, and `relation_holds`'s."""
CLOSE_DEGREES = 0.1
"""Two candidates closer than this are both named, and the robot asks."""
_ROUNDING = 1e-9  # 1.0 - 0.9 is 0.0999...98 in floating point: .1 apart is not "closer than .1"
_NOISE = 1e-12  # spatial.DEAD_ZONE_RAD: no direction is exact to better than this
PLURAL_CUT = 0.5
"""A plural means the candidates above this: more in the set than out of it."""
SUGGEST_MAX_EDITS = 1
"""A word one edit (a transposition included: "cpu") from a type name gets a "did you mean"."""
SUGGEST_MIN_SCORE = 70
"""Or one that rapidfuzz's WRatio scores at least this against it ("notebok")."""

SIDE_RELATIONS: Mapping[Side, str] = {
    "left": "left_of",
    "right": "right_of",
    "front": "in_front_of",
    "back": "behind",
}
"""The relation that says "x is on that side of y", for the four sides with a direction."""

Mention = str | tuple[str, ...]
"""An earlier mention: one id, or the ids of a plural ("the books" -> ("B", "D"))."""

_ARTICLES = re.compile(r"^(?:the|a|an|that|this)\s+", re.IGNORECASE)


@dataclass(frozen=True, slots=True)
class Related:
    """`object_id` stands in the relation to `landmark` to `degree` (landmark degree included)."""

    object_id: str
    degree: float
    landmark: str


@dataclass(frozen=True)
class Resolution:
    """Objects the phrase may mean, best first, with degrees > 0 (and why none, if none)."""

    candidates: tuple[tuple[str, float], ...] = ()
    unknown_word: str | None = None
    suggestion: str | None = None
    plural: bool = False
    """Said as a plural ("the books"): all the candidates are meant, not one of them."""
    count: int | None = None
    """How many the phrase said ("both books": 2); see `count_mismatch`."""
    pronoun: str | None = None
    """The phrase's pronoun ("it", "them", "other"); with no candidates, nothing mentioned
    before fits it."""

    @property
    def ambiguous(self) -> bool:
        return (
            len(self.candidates) > 1
            and self.candidates[0][1] - self.candidates[1][1] < CLOSE_DEGREES - _ROUNDING
        )

    @property
    def count_mismatch(self) -> bool:
        """ "both books" with three books above the cut: the phrase does not fit the table."""
        return self.count is not None and len(self.candidates) != self.count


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


def relation_named(words: str) -> str:
    """The relation word for a spoken place ("to the left of" -> left_of, "on top of" and
    "onto" -> above); near for words that name none."""
    return dict(RELATION_PHRASES).get(" ".join(words.casefold().split()), "near")


def split_relation(phrase: str) -> tuple[str, str, str] | None:
    """("book", "left_of", "the cup") from "the book left of the cup", or None."""
    text = _ARTICLES.sub("", phrase.strip())
    for words, relation in sorted(RELATION_PHRASES, key=lambda item: -len(item[0])):
        match = re.match(rf"(?P<head>.+?)\s+{words}\s+(?P<landmark>.+)$", text, re.IGNORECASE)
        if match:
            return match["head"], relation, match["landmark"]
    return None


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


# -- resolving a phrase ----------------------------------------------------------------------
def resolve(
    world: GroundedScene, phrase: str, *, synonyms: Mapping[str, str] = DEFAULT_SYNONYMS
) -> Resolution:
    """The objects `phrase` refers to in `world`, with nothing mentioned before."""
    return resolve_phrase(world, parse_object_phrase(phrase), synonyms=synonyms)


def resolve_phrase(
    world: GroundedScene,
    phrase: ObjectPhrase,
    *,
    synonyms: Mapping[str, str] = DEFAULT_SYNONYMS,
    mentioned: Sequence[Mention] = (),
) -> Resolution:
    """The objects `phrase` refers to, best first; `mentioned` are the objects of earlier
    turns, most recent first (a tuple for a plural mention), for "it", "them", "the other"."""
    named = _named(world, _ARTICLES.sub("", phrase.said.strip(" ?.!") + " ").strip())
    if named:  # the whole phrase is an id, whatever its words would say
        return Resolution(tuple((object_id, 1.0) for object_id in named))
    fit = _kind_fit(world, phrase, synonyms=synonyms, mentioned=mentioned)
    if isinstance(fit, Resolution):
        return fit
    landmark = _landmark_fit(world, phrase, synonyms=synonyms, mentioned=mentioned)
    if isinstance(landmark, Resolution):
        return landmark
    if landmark is not None:
        fit = np.minimum(fit, landmark)
    fit = np.minimum(fit, _place_fit(world, phrase, fit))
    return _chosen(world, phrase, fit)


def _kind_fit(
    world: GroundedScene,
    phrase: ObjectPhrase,
    *,
    synonyms: Mapping[str, str],
    mentioned: Sequence[Mention],
) -> FloatArray | Resolution:
    """T(x): how far each object is what the phrase names (type, id, pronoun)."""
    if phrase.pronoun in ("it", "them"):
        return _referents(world, phrase, mentioned)
    fit = _named_fit(world, phrase, synonyms)
    if isinstance(fit, Resolution) or phrase.pronoun != "other":
        return fit
    return _other(world, phrase, fit, mentioned)


def _named_fit(
    world: GroundedScene, phrase: ObjectPhrase, synonyms: Mapping[str, str]
) -> FloatArray | Resolution:
    """By id ("book D": the id, at D's Book degree), by type word, or every object for "one"."""
    if phrase.object_id is not None:
        return _id_fit(world, phrase.object_id, phrase.head, synonyms)
    if phrase.head is not None:
        pinned = _indicator(world, _named(world, phrase.head))
        return pinned if pinned.any() else _type_fit(world, phrase.head, synonyms)
    if phrase.is_empty:
        return Resolution(unknown_word="")  # "the": no word at all
    return np.ones(len(world.frame.objects))


def _id_fit(
    world: GroundedScene, object_id: str, head: str | None, synonyms: Mapping[str, str]
) -> FloatArray | Resolution:
    """A candidate id: the object it names (at its degree of the head's type, if one was
    said); with no such object, a bare "C3" is read as a word ("TV" may be a type)."""
    pinned = _indicator(world, _named(world, object_id))
    if not pinned.any():
        return (
            _type_fit(world, object_id, synonyms)
            if head is None
            else _unknown(world, object_id, synonyms)
        )
    if head is None:
        return pinned
    types = _type_fit(world, head, synonyms)
    return types if isinstance(types, Resolution) else np.minimum(types, pinned)


def _type_fit(
    world: GroundedScene, word: str, synonyms: Mapping[str, str]
) -> FloatArray | Resolution:
    type_name = _type_of(word, world.type_names, synonyms)
    if type_name is None:
        return _unknown(world, word, synonyms)
    return np.array([o.type_degree(type_name) for o in world.frame.objects], dtype=float)


def _unknown(world: GroundedScene, word: str, synonyms: Mapping[str, str]) -> Resolution:
    return Resolution(unknown_word=word, suggestion=_suggestion(word, world.type_names, synonyms))


def _named(world: GroundedScene, word: str) -> tuple[str, ...]:
    """The ids `word` names: the one spelled exactly so, else all that match ignoring case."""
    ids = world.frame.object_ids()
    if word in ids:
        return (word,)
    folded = word.casefold()
    return tuple(object_id for object_id in ids if object_id.casefold() == folded)


def _indicator(world: GroundedScene, object_ids: Sequence[str]) -> FloatArray:
    wanted = set(object_ids)
    return np.array([1.0 if i in wanted else 0.0 for i in world.frame.object_ids()])


# -- pronouns --------------------------------------------------------------------------------
def _referents(
    world: GroundedScene, phrase: ObjectPhrase, mentioned: Sequence[Mention]
) -> FloatArray | Resolution:
    """ "it": the most recent mention; "them": the last plural mention, else the last two (or
    as many as the phrase counts) mentioned. Each at 1: the conversation fixed them."""
    if phrase.pronoun == "it":
        singles = [m for m in mentioned if isinstance(m, str)]
        meant: tuple[str, ...] = tuple(singles[:1])
    else:
        meant = _plural_mention(mentioned, count=phrase.count)
    found = _indicator(world, [i for m in meant for i in _named(world, m)])
    if not found.any():
        return Resolution(plural=phrase.plural, count=phrase.count, pronoun=phrase.pronoun)
    return found


def _plural_mention(mentioned: Sequence[Mention], *, count: int | None) -> tuple[str, ...]:
    for mention in mentioned:
        if isinstance(mention, tuple) and len(mention) >= 2:
            return mention
    return tuple(_recent_ids(mentioned)[: max(count or 2, 2)])


def _recent_ids(mentioned: Sequence[Mention]) -> list[str]:
    """Every id mentioned, most recent first, each once."""
    flat = [i for m in mentioned for i in ((m,) if isinstance(m, str) else m)]
    return list(dict.fromkeys(flat))


def _other(
    world: GroundedScene, phrase: ObjectPhrase, fit: FloatArray, mentioned: Sequence[Mention]
) -> FloatArray | Resolution:
    """ "the other book": the books but the most recently mentioned one; of those, the ones
    mentioned earlier if any were (the pair being talked about), else all of them."""
    index = {object_id: i for i, object_id in enumerate(world.frame.object_ids())}
    of_kind = [
        index[found]
        for m in _recent_ids(mentioned)
        for found in _named(world, m)
        if fit[index[found]] > 0.0
    ]
    if not of_kind:  # nothing of the kind was mentioned: "other" than what?
        return Resolution(plural=phrase.plural, count=phrase.count, pronoun="other")
    others = fit.copy()
    others[of_kind[0]] = 0.0
    earlier = [i for i in of_kind[1:] if i != of_kind[0]]
    if earlier:
        keep = np.zeros_like(others)
        keep[earlier] = 1.0
        others = np.minimum(others, keep)
    return others


# -- landmarks -------------------------------------------------------------------------------
def _landmark_fit(
    world: GroundedScene,
    phrase: ObjectPhrase,
    *,
    synonyms: Mapping[str, str],
    mentioned: Sequence[Mention],
) -> FloatArray | Resolution | None:
    """How far each object stands in the phrase's relation to its landmark(s); None if the
    phrase has none, the landmark's Resolution if it refers to nothing."""
    single = () if phrase.landmark is None else (phrase.landmark,)
    landmarks = phrase.landmarks if phrase.relation == BETWEEN else single
    if phrase.relation is None or not landmarks:
        return None
    found = [resolve_phrase(world, p, synonyms=synonyms, mentioned=mentioned) for p in landmarks]
    for resolution in found:
        if not resolution.candidates:
            return resolution
    if phrase.relation == BETWEEN:
        return _between_fit(world, found[0].candidates, found[-1].candidates)
    fit = np.zeros(len(world.frame.objects))
    index = {object_id: i for i, object_id in enumerate(world.frame.object_ids())}
    for related in related_to(world, phrase.relation, found[0].candidates):
        fit[index[related.object_id]] = related.degree
    return fit


def _between_fit(
    world: GroundedScene,
    first: Sequence[tuple[str, float]],
    second: Sequence[tuple[str, float]],
) -> FloatArray:
    index = {object_id: i for i, object_id in enumerate(world.frame.object_ids())}
    return _between(
        world,
        np.array([index[i] for i, _ in first], dtype=np.intp),
        np.array([d for _, d in first], dtype=float),
        np.array([index[i] for i, _ in second], dtype=np.intp),
        np.array([d for _, d in second], dtype=float),
    )


def _between(
    world: GroundedScene,
    first: IntArray,
    first_degrees: FloatArray,
    second: IntArray,
    second_degrees: FloatArray,
) -> FloatArray:
    """between(x; P, Q) for every x: right of some p and left of another q, or the other way
    round, or the same front to back (weighed by the landmarks' degrees, min)."""
    best = np.zeros(len(world.frame.objects))
    for towards, away in (("right_of", "left_of"), ("behind", "in_front_of")):
        one, other = relation_degrees(world, towards), relation_degrees(world, away)
        for of_first, of_second in ((one, other), (other, one)):
            f = np.minimum(of_first[first], first_degrees[:, None])
            g = np.minimum(of_second[second], second_degrees[:, None])
            np.maximum(best, _distinct_pair_max(f, first, g, second), out=best)
    return best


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


# -- sides, middle, ordinals -------------------------------------------------------------------
def _place_fit(world: GroundedScene, phrase: ObjectPhrase, fit: FloatArray) -> FloatArray:
    """How far each candidate is at the phrase's place among the candidates (1 if none said)."""
    support = np.flatnonzero(fit > 0.0)
    if phrase.ordinal is not None:
        return _ordinal_fit(world, support, phrase.ordinal, side=phrase.ordinal_from or "left")
    if phrase.side == "middle":
        ones = np.ones(support.size)
        return _between(world, support, ones, support, ones)
    if phrase.side is not None:
        return _side_fit(world, support, phrase.side, plural=phrase.plural)
    return np.ones(len(world.frame.objects))


def _side_fit(world: GroundedScene, support: IntArray, side: Side, *, plural: bool) -> FloatArray:
    """ "the left one": more on the left than every other candidate (min); "the left ones":
    than the others on average, so that a plural keeps those left of most of them."""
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


def _ordinal_fit(
    world: GroundedScene, support: IntArray, ordinal: int, *, side: Side
) -> FloatArray:
    """ "the k-th from the left": k - 1 candidates come before it, counted fuzzily."""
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


# -- the answer ------------------------------------------------------------------------------
def _chosen(world: GroundedScene, phrase: ObjectPhrase, fit: FloatArray) -> Resolution:
    """The candidates best first (ties in frame order); a plural keeps those above the cut,
    and a count the best that many when they stand clear of the rest."""
    ids = world.frame.object_ids()
    order = np.argsort(-fit, kind="stable")
    found = [(ids[i], float(fit[i])) for i in order if fit[i] > 0.0]
    if phrase.plural:
        found = [c for c in found if c[1] > PLURAL_CUT]
    if phrase.count is not None and len(found) > phrase.count >= 1:
        gap = found[phrase.count - 1][1] - found[phrase.count][1]
        if gap >= CLOSE_DEGREES - _ROUNDING:
            found = found[: phrase.count]
    return Resolution(
        tuple(found), plural=phrase.plural, count=phrase.count, pronoun=phrase.pronoun
    )


# -- regions and yes/no checks ---------------------------------------------------------------
def resolve_region(world: GroundedScene, region: str) -> tuple[tuple[str, float], ...]:
    """The objects on that side of the table (or in its middle), best first, degrees > 0;
    `region` is left, right, front, back or middle (anything else is a ValueError).

    Relative to the spread of the object centres in the observer's view: with c its centre
    and s the larger of its two half-widths, left(x) = clip((c_across - x_across) / s, 0, 1)
    (right, front, back alike) and middle(x) = clip(1 - max(|x - c| per axis) / s, 0, 1). One
    scale for both axes keeps a row of objects with a centimetre of depth from having a "front".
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
    else:
        offsets = {
            "left": centre_u - u,
            "right": u - centre_u,
            "front": centre_v - v,
            "back": v - centre_v,
            "middle": scale - np.maximum(np.abs(u - centre_u), np.abs(v - centre_v)),
        }
        degrees = np.clip(offsets[region] / scale, 0.0, 1.0)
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
        return float(_between(world, rows, ones, rows, ones)[x])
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
    named = _named(world, object_id)
    if len(named) != 1:
        raise ValueError(f"no single object {object_id!r} on the table")
    return world.frame.object_ids().index(named[0])


# -- words -----------------------------------------------------------------------------------
def _type_of(word: str, type_names: tuple[str, ...], synonyms: Mapping[str, str]) -> str | None:
    """The type a word names: a type name or its plural, a synonym or a synonym's plural."""
    folded = word.casefold()
    singular = [folded] + [folded[: -len(end)] for end in ("s", "es") if folded.endswith(end)]
    known = set(synonyms.values())  # types people name even when none is on the table now
    for names in (type_names, sorted(known)):
        for name in names:
            if name.casefold() in singular:
                return name
    for form in singular:
        if form in synonyms:
            return synonyms[form]
    return None


def _suggestion(word: str, type_names: tuple[str, ...], synonyms: Mapping[str, str]) -> str | None:
    from rapidfuzz import fuzz, process  # noqa: PLC0415 - only for words it does not know
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    choices = [*type_names, *(s for s, t in synonyms.items() if t in type_names)]
    close = None
    if len(word) >= 3:
        close = process.extractOne(
            word,
            choices,
            scorer=OSA.distance,
            processor=str.casefold,
            score_cutoff=SUGGEST_MAX_EDITS,
        )
    similar = close or process.extractOne(
        word, choices, scorer=fuzz.WRatio, processor=str.casefold, score_cutoff=SUGGEST_MIN_SCORE
    )
    if similar is None:
        return None
    choice = similar[0]
    return synonyms.get(choice, choice)
