"""Referring expressions: "the cup", "C", "the left book", "the cup between the books",
"the second one from the right", "it", resolved with degrees.

A phrase is parsed once (`grounding/object_phrase.py`) and resolved here against a grounded
scene. What it names, its landmark and its place each give every object a degree, and the
phrase's degree is their min. With T(x) the degree of x's type (1 for an id, for "one" and
"thing"), L(x) the landmark law and Place(x; S) the side, middle or ordinal law of
`grounding/object_degrees.py`, taken among S, the objects of degree > 0 after T and L:

    deg(x) = min(T(x), L(x), Place(x; S))         (L and Place 1 when the phrase says none)

"it" and "them" take the objects mentioned before (each at 1), "the other book" the books but
the one mentioned last. A plural keeps the candidates above PLURAL_CUT; when the two best of a
singular phrase are closer than CLOSE_DEGREES the phrase is `ambiguous` and the robot asks; a
word that is no known type gets a "did you mean" from the type names. docs/semantics.md,
"Object phrases", has every law with worked numbers.

The degree laws, table regions and yes/no checks live in `grounding/object_degrees.py`, the
words in `grounding/phrase_words.py`; the names of theirs that callers import from here
(RELATION_PHRASES, relation_holds, resolve_region, ...) are in this module's `__all__` too.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from scenechat.grounding.name_matching import resemblance, within_edits
from scenechat.grounding.object_degrees import (
    BETWEEN,
    Related,
    between_degrees,
    between_landmarks,
    named_ids,
    ordinal_degrees,
    placement,
    related_to,
    relation_degrees,
    relation_holds,
    resolve_region,
    side_degrees,
)
from scenechat.grounding.object_phrase import ObjectPhrase, parse_object_phrase
from scenechat.grounding.phrase_words import (
    LEADING_ARTICLE,
    RELATION_PHRASES,
    split_relation,
)
from scenechat.grounding.scene import GroundedScene

FloatArray = npt.NDArray[np.float64]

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

CLOSE_DEGREES = 0.1
"""Two candidates closer than this are both named, and the robot asks."""
_ROUNDING = 1e-9  # 1.0 - 0.9 is 0.0999...98 in floating point: .1 apart is not "closer than .1"
PLURAL_CUT = 0.5
"""A plural means the candidates above this: more in the set than out of it."""
SUGGEST_MAX_EDITS = 1
"""A word one edit (a transposition included: "cpu") from a type name gets a "did you mean"."""
SUGGEST_MIN_SCORE = 70
"""Or one it resembles at least this much (`name_matching.resemblance`: "notebok")."""

Mention = str | tuple[str, ...]
"""An earlier mention: one id, or the ids of a plural ("the books" -> ("B", "D"))."""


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
    named = named_ids(world, LEADING_ARTICLE.sub("", phrase.said.strip(" ?.!") + " ").strip())
    if named:  # the whole phrase is an id, whatever its words would say
        return Resolution(tuple((object_id, 1.0) for object_id in named))
    fit = _kind_fit(world, phrase, synonyms=synonyms, mentioned=mentioned)
    if isinstance(fit, Resolution):
        return fit
    if _between_the_others(phrase):  # "the book between the other two": the middle book
        phrase = replace(phrase, relation=None, landmarks=(), side="middle")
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
        pinned = _indicator(world, named_ids(world, phrase.head))
        return pinned if pinned.any() else _type_fit(world, phrase.head, synonyms)
    if phrase.is_empty:
        return Resolution(unknown_word="")  # "the": no word at all
    return np.ones(len(world.frame.objects))


def _id_fit(
    world: GroundedScene, object_id: str, head: str | None, synonyms: Mapping[str, str]
) -> FloatArray | Resolution:
    """A candidate id: the object it names (at its degree of the head's type, if one was
    said); with no such object, a bare "C3" is read as a word ("TV" may be a type)."""
    pinned = _indicator(world, named_ids(world, object_id))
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
    found = _indicator(world, [i for m in meant for i in named_ids(world, m)])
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
        for found in named_ids(world, m)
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
def _between_the_others(phrase: ObjectPhrase) -> bool:
    """ "between the other two", "between the others": its landmarks are the rest of its own
    kind, so it is the one in the middle of them."""
    return (
        phrase.relation == BETWEEN
        and len(phrase.landmarks) == 1
        and phrase.landmarks[0].pronoun == "other"
        and phrase.landmarks[0].head in (None, phrase.head)
    )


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
        return between_landmarks(world, found[0].candidates, found[-1].candidates)
    fit = np.zeros(len(world.frame.objects))
    index = {object_id: i for i, object_id in enumerate(world.frame.object_ids())}
    for related in related_to(world, phrase.relation, found[0].candidates):
        fit[index[related.object_id]] = related.degree
    return fit


# -- the place among the candidates: side, middle, ordinal ------------------------------------
def _place_fit(world: GroundedScene, phrase: ObjectPhrase, fit: FloatArray) -> FloatArray:
    """How far each candidate is at the phrase's place among the candidates (1 if none said)."""
    support = np.flatnonzero(fit > 0.0)
    if phrase.ordinal is not None:
        return ordinal_degrees(world, support, phrase.ordinal, side=phrase.ordinal_from or "left")
    if phrase.side == "middle":
        ones = np.ones(support.size)
        return between_degrees(world, support, ones, support, ones)
    if phrase.side is not None:
        return side_degrees(world, support, phrase.side, plural=phrase.plural)
    return np.ones(len(world.frame.objects))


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
    choices = [*type_names, *(s for s, t in synonyms.items() if t in type_names)]
    close = (
        within_edits(word, choices, most_edits=SUGGEST_MAX_EDITS, limit=1) if len(word) >= 3 else []
    )
    similar = close or resemblance(word, choices, least=SUGGEST_MIN_SCORE, limit=1)
    if not similar:
        return None
    choice = similar[0][0]
    return synonyms.get(choice, choice)
