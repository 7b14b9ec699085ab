"""Referring expressions: "the cup", "C", "the book left of the cup", resolved with degrees.

An object is referred to by its id or by a type word ("cup", or a synonym such as "mug"). With a
landmark ("the book left of the cup"), an object's degree is its type degree combined (min)
with the best landmark it stands in that relation to:

    deg(x) = min(T(x), max over landmarks l of min(deg(l), R(l, x)))

where R(l, x) reads "x is R of l". When the two best candidates are close, the robot asks which
one is meant; a word that is no known type gets a "did you mean" from the type names.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.grounding.scene import GroundedScene, RelationDegree
from scenechat.grounding.vocabulary import CONVERSES, RELATION_LABELS

FloatArray = npt.NDArray[np.float64]

DEFAULT_SYNONYMS: Mapping[str, str] = {
    "mug": "Cup",
    "glass": "Cup",
    "cups": "Cup",
    "novel": "Book",
    "notebook": "Book",
    "books": "Book",
}
"""Words people say for a type; extend per robot with `synonyms=`."""

RELATION_PHRASES: tuple[tuple[str, str], ...] = (
    ("in front of", "in_front_of"),
    ("left of", "left_of"),
    ("right of", "right_of"),
    ("to the left of", "left_of"),
    ("to the right of", "right_of"),
    ("behind", "behind"),
    ("above", "above"),
    ("over", "above"),
    ("on", "above"),
    ("below", "below"),
    ("under", "below"),
    ("near", "near"),
    ("next to", "near"),
    ("beside", "near"),
)
CLOSE_DEGREES = 0.1
"""Two candidates closer than this are both named, and the robot asks."""
_ROUNDING = 1e-9  # 1.0 - 0.9 is 0.0999...98 in floating point: .1 apart is not "closer than .1"
SUGGEST_MAX_EDITS = 1
"""A word one edit (a transposition included: "cpu") from a type name gets a "did you mean"."""
SUGGEST_MIN_SCORE = 70
"""Or one that rapidfuzz's WRatio scores at least this against it ("notebok")."""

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

    @property
    def ambiguous(self) -> bool:
        return (
            len(self.candidates) > 1
            and self.candidates[0][1] - self.candidates[1][1] < CLOSE_DEGREES - _ROUNDING
        )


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
    spoken = words.casefold().replace("on top of", "on").replace("onto", "on")
    return dict(RELATION_PHRASES).get(spoken, "near")


def split_relation(phrase: str) -> tuple[str, str, str] | None:
    """("book", "left_of", "the cup") from "the book left of the cup", or None."""
    text = _ARTICLES.sub("", phrase.strip())
    for words, relation in sorted(RELATION_PHRASES, key=lambda item: -len(item[0])):
        match = re.match(rf"(?P<head>.+?)\s+{words}\s+(?P<landmark>.+)$", text, re.IGNORECASE)
        if match:
            return match["head"], relation, match["landmark"]
    return None


def resolve(
    world: GroundedScene, phrase: str, *, synonyms: Mapping[str, str] = DEFAULT_SYNONYMS
) -> Resolution:
    """The objects `phrase` refers to in `world`."""
    split = split_relation(phrase)
    if split is None:
        return _simple(world, phrase, synonyms)
    head, relation, landmark_phrase = split
    heads = _simple(world, head, synonyms)
    landmarks = _simple(world, landmark_phrase, synonyms)
    if not heads.candidates or not landmarks.candidates:
        return heads if not heads.candidates else landmarks
    related = {r.object_id: r.degree for r in related_to(world, relation, landmarks.candidates)}
    scored = [
        (object_id, min(type_degree, related[object_id]))
        for object_id, type_degree in heads.candidates
        if object_id in related
    ]
    return Resolution(tuple(sorted(scored, key=lambda c: -c[1])))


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


def _simple(world: GroundedScene, phrase: str, synonyms: Mapping[str, str]) -> Resolution:
    word = _ARTICLES.sub("", phrase.strip() + " ").strip(" ?.!")  # "the" alone: no word at all
    for item in world.frame.objects:
        if item.id == word:
            return Resolution(((item.id, 1.0),))
    type_name = _type_of(word, world.type_names, synonyms)
    if type_name is None:
        return Resolution(
            unknown_word=word, suggestion=_suggestion(word, world.type_names, synonyms)
        )
    found = [
        (o.id, o.type_degree(type_name))
        for o in world.frame.objects
        if o.type_degree(type_name) > 0
    ]
    plural = word.casefold().endswith("s") and (
        _type_of(word[:-1], world.type_names, synonyms) == type_name
    )
    return Resolution(tuple(sorted(found, key=lambda c: -c[1])), plural=plural)


def _type_of(word: str, type_names: tuple[str, ...], synonyms: Mapping[str, str]) -> str | None:
    folded = word.casefold()
    for name in type_names:
        if folded in (name.casefold(), name.casefold() + "s"):
            return name
    known = set(synonyms.values())  # types people name even when none is on the table now
    for name in known:
        if folded in (name.casefold(), name.casefold() + "s"):
            return name
    return synonyms.get(folded)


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
