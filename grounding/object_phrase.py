"""An object phrase as said: "the book D", "the left book", "the second cup from the right",
"the cup between the books", "both of them", "the other one".

`parse_object_phrase` reads the words into an `ObjectPhrase` and nothing more: it knows no
table, no types and no ids, so it never decides what a word means in a scene. A short token that
is no word of its own vocabulary ("b", "C2", "D") becomes a *candidate* id; whether an object has
that id, and which type "mug" is, is for resolution (`grounding/referring.py`) to decide, with
degrees. Typos are kept as said, so resolution can suggest the word that was meant. The words
themselves, and what each says on its own, are the vocabulary's (`grounding/phrase_words.py`);
this module reads how they combine.

Reading conventions (each a choice; docs/semantics.md, "Object phrases"):

- Sides are the observer's: left, right, front (nearer the robot), back (further away), middle.
  "near"/"closer" before a noun mean front, "far"/"further" back; "leftmost", "the far left",
  "furthest left" and "on the very left" set `extreme` as well.
- An ordinal counts from the left unless a side is named: "the second one on the right" and
  "the second from the right" count from the right. "last" is -1 and "second to last" -2,
  counted from the left, so "the last one on the right" (the one at the right end) is
  ordinal -1 counted from the *left*: the side names where the end is, not where counting starts.
- "between B and D" has two landmarks, "between the books" one plural landmark; `landmark` is
  for every other relation.
- "it", "this", "that", "that one", "this one" are `it`; "them", "they", "those", "these",
  "both" (alone or "of them") are `them`; "the other book" and "the other one" are `other`, with
  the head kept. A demonstrative before a noun ("that book") is an article.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from scenechat.grounding.phrase_words import (
    ADJECTIVE_SIDES,
    ARTICLES,
    COUNT_WORDS,
    DEMONSTRATIVES,
    EMPTY_HEADS,
    EVERY,
    EXTREME_MODIFIERS,
    OPPOSITE_SIDES,
    PLACE_STARTS,
    RELATION_PHRASES,
    SIDE_PREPOSITIONS,
    SIDE_SUFFIXES,
    SIDE_WORDS,
    SUPERLATIVE_RELATIONS,
    SUPERLATIVES,
    Pronoun,
    Side,
    is_plural_word,
    looks_like_id,
    ordinal_of,
    tokens,
)


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectPhrase:
    """What a phrase says about the object(s) it means, before any table is looked at."""

    said: str
    head: str | None = None
    """The type word as said ("book", "mugs"); None for "one", "thing", a pronoun, a bare id."""
    object_id: str | None = None
    """A candidate id ("D" in "the book D"); resolution matches it case-insensitively."""
    side: Side | None = None
    extreme: bool = False
    """Said as a superlative: "leftmost", "furthest left", "on the far left"."""
    ordinal: int | None = None
    """1-based position along `ordinal_from`; -1 is "last", -2 "second to last"."""
    ordinal_from: Side | None = None
    relation: str | None = None
    """A relation word of the vocabulary (left_of, near, ...) or "between"."""
    landmark: ObjectPhrase | None = None
    landmarks: tuple[ObjectPhrase, ...] = ()
    """Between's landmarks: two ("between B and D") or one plural ("between the books")."""
    plural: bool = False
    count: int | None = None
    """How many were said: "both" and "the two" are 2."""
    pronoun: Pronoun | None = None
    every: bool = False
    """ "all the cups", "every cup", "all of them"."""

    @property
    def is_empty(self) -> bool:
        """Nothing that could pick an object out ("the", "the one")."""
        return self == ObjectPhrase(said=self.said)


def parse_object_phrase(text: str) -> ObjectPhrase:
    """The structure of `text` (pure: no table, no I/O)."""
    return _phrase(tokens(text), said=text.strip())


def _low(words: Sequence[str]) -> list[str]:
    return [w.casefold() for w in words]


# -- phrases: between, a relation to a landmark, or a core -----------------------------------
def _phrase(words: list[str], *, said: str) -> ObjectPhrase:
    low = _low(words)
    if "between" in low:
        return _between(words, low.index("between"), said=said)
    split = _relation_split(words)
    if split is None:
        return _core(words, said=said, qualified=False)
    head, relation, rest, extreme = split
    core = _core(head, said=said, qualified=True)
    landmark = _phrase(rest, said=" ".join(rest))
    return replace(core, relation=relation, landmark=landmark, extreme=core.extreme or extreme)


def _between(words: list[str], at: int, *, said: str) -> ObjectPhrase:
    """ "the cup (in) between B and D" / "... between the books"."""
    head = words[:at]
    if head and head[-1].casefold() == "in":
        head = head[:-1]
    rest = words[at + 1 :]
    low = _low(rest)
    parts = [rest[: low.index("and")], rest[low.index("and") + 1 :]] if "and" in low else [rest]
    landmarks = tuple(_phrase(p, said=" ".join(p)) for p in parts if p)
    core = _core(head, said=said, qualified=True)
    return replace(core, relation="between", landmarks=landmarks)


def _relation_split(words: list[str]) -> tuple[list[str], str, list[str], bool] | None:
    """(head words, relation, landmark words, superlative) at the first relation phrase that
    has a landmark after it and is not a side ("the book on the left" is no relation)."""
    low = _low(words)
    phrases = sorted(
        [(p, r, False) for p, r in RELATION_PHRASES]
        + [(p, r, True) for p, r in SUPERLATIVE_RELATIONS],
        key=lambda item: -len(item[0].split()),
    )
    for start in range(len(words)):
        for spoken, relation, superlative in phrases:
            said = spoken.split()
            if low[start : start + len(said)] != said:
                continue
            head, rest = words[:start], words[start + len(said) :]
            if _is_relation(low, start, head, rest, superlative=superlative):
                return head, relation, rest, superlative
            break  # the longest phrase at this place decides; try further on
    return None


def _is_relation(
    low: list[str], start: int, head: list[str], rest: list[str], *, superlative: bool
) -> bool:
    if not rest or _side_place(low, start) is not None:
        return False
    if superlative or head:  # "the nearest cup" and "the near cup" are sides
        return any(w.casefold() not in ARTICLES for w in head)
    return True  # "next to the cup": the thing next to it


def _side_place(low: Sequence[str], i: int) -> tuple[int, Side, bool] | None:
    """(end, side, extreme) of a side place starting at `i`: "on the far left", "in front",
    "furthest to the left", "at the back" (but not "at the back of ...", a relation)."""
    j, extreme, preposition = i, False, False
    if j < len(low) and low[j] in EXTREME_MODIFIERS:
        j, extreme = j + 1, True
    if j < len(low) and low[j] in SIDE_PREPOSITIONS:
        j, preposition = j + 1, True
    if j < len(low) and low[j] in ARTICLES:
        j += 1
    if j < len(low) and low[j] in EXTREME_MODIFIERS:
        j, extreme = j + 1, True
    if j >= len(low) or low[j] not in SIDE_WORDS or not (preposition or extreme):
        return None
    side = SIDE_WORDS[low[j]]
    j += 1
    while j < len(low) and low[j] in SIDE_SUFFIXES:
        j += 1
    if preposition and j < len(low) and not _ends_side_place(low, j):
        return None  # "by the left book" is a landmark; "the far left book" a side
    return j, side, extreme


def _ends_side_place(low: Sequence[str], j: int) -> bool:
    """Whether the word at `j` may follow a side place: another place, not a noun or "of"."""
    return low[j] != "of" and (low[j] in PLACE_STARTS or low[j] in EMPTY_HEADS)


# -- the core: what is left when the relation is taken off ------------------------------------
@dataclass(slots=True)
class _Draft:
    """The fields of a core phrase as its words are read (one per parse, never shared)."""

    side: Side | None = None
    extreme: bool = False
    ordinal: int | None = None
    ordinal_from: Side | None = None
    count: int | None = None
    every: bool = False
    pronoun: Pronoun | None = None
    plural: bool = False
    partitive: bool = False
    demonstrative: str | None = None
    empty_head: bool = False


def _core(words: list[str], *, said: str, qualified: bool) -> ObjectPhrase:
    """A phrase without a relation; `qualified` when a relation or between follows it (then
    "that one" means "the one", not a pronoun)."""
    draft = _Draft()
    placed = _take_places(draft, words)
    kept = [w for i, w in enumerate(placed) if _kept(draft, placed, i)]
    rest, object_id = _split_id(kept)
    head = " ".join(rest) or None
    _settle(draft, head=head, object_id=object_id, qualified=qualified)
    return ObjectPhrase(
        said=said,
        head=head,
        object_id=object_id,
        side=draft.side,
        extreme=draft.extreme,
        ordinal=draft.ordinal,
        ordinal_from=draft.ordinal_from,
        plural=draft.plural,
        count=draft.count,
        pronoun=draft.pronoun,
        every=draft.every,
    )


def _take_places(draft: _Draft, words: list[str]) -> list[str]:
    """`words` without the side places ("on the far left") and "from the right", which are
    read into `draft`."""
    low = _low(words)
    kept: list[str] = []
    i = 0
    while i < len(words):
        if low[i] == "from" and (found := _side_place(["to", *low[i + 1 :]], 0)) is not None:
            draft.ordinal_from = found[1]
            i += found[0]
        elif (place := _side_place(low, i)) is not None:
            i, draft.side, extreme = place
            draft.extreme = draft.extreme or extreme
        else:
            kept.append(words[i])
            i += 1
    return kept


def _kept(draft: _Draft, words: list[str], i: int) -> bool:
    """Whether the word at `i` stays for the head or the id; every other word is read into
    `draft` here."""
    word = words[i].casefold()
    last = i == len(words) - 1
    if word in ARTICLES and not (word == "a" and last and (i > 0 or words[i] == "A")):
        return False  # "a" said last is an id: "the book a", "A", "between A and C"
    if word.isdigit() and not last:  # "the 2 cups"; a digit said last is an id ("cup 2")
        draft.count = int(word)
        return False
    return not _read(draft, word)


def _read(draft: _Draft, word: str) -> bool:
    """Read one word of the vocabulary into `draft`; False for a word that names the object."""
    readers = (_read_position, _read_quantity, _read_reference)
    return any(reader(draft, word) for reader in readers)


def _read_position(draft: _Draft, word: str) -> bool:
    if (ordinal := ordinal_of(word)) is not None:
        draft.ordinal = ordinal
    elif word in SUPERLATIVES:
        draft.side, draft.extreme = SUPERLATIVES[word], True
    elif word in SIDE_WORDS or word in ADJECTIVE_SIDES or word == "behind":
        draft.side = SIDE_WORDS.get(word) or ADJECTIVE_SIDES.get(word) or "back"
    elif word in EXTREME_MODIFIERS:
        draft.extreme = True
    else:
        return word in SIDE_SUFFIXES or word == "number"
    return True


def _read_quantity(draft: _Draft, word: str) -> bool:
    if word == "both" or word in COUNT_WORDS:
        draft.count = COUNT_WORDS.get(word, 2)
    elif word in EVERY:
        draft.every = True
    elif word == "of":
        draft.partitive = True
    elif word in EMPTY_HEADS:
        draft.empty_head = True
        draft.plural = draft.plural or EMPTY_HEADS[word]
    else:
        return False
    return True


def _read_reference(draft: _Draft, word: str) -> bool:
    if word in ("other", "others"):
        draft.pronoun = "other"
        draft.plural = draft.plural or word == "others"
    elif word in ("them", "they"):
        draft.pronoun = "them"
    elif word == "it":
        draft.pronoun = "it"
    elif word in DEMONSTRATIVES:
        draft.demonstrative = word
    else:
        return False
    return True


def _split_id(words: list[str]) -> tuple[list[str], str | None]:
    """The words without the last one shaped like an id, and that candidate id."""
    for i in range(len(words) - 1, -1, -1):
        if looks_like_id(words[i]):
            return words[:i] + words[i + 1 :], words[i]
    return words, None


def _settle(draft: _Draft, *, head: str | None, object_id: str | None, qualified: bool) -> None:
    """What the words mean together: a demonstrative or quantifier alone is a pronoun, an
    ordinal takes a named side as where it counts from, and plurality follows from all."""
    bare = head is None and object_id is None and draft.pronoun is None
    bare = bare and not qualified and draft.side is None and draft.ordinal is None
    if bare and draft.demonstrative is not None:
        draft.pronoun = "it" if DEMONSTRATIVES[draft.demonstrative] == "it" else "them"
    elif bare and not draft.empty_head and (draft.count is not None or draft.every):
        draft.pronoun = "them"  # "both", "all", "the two"
    if draft.ordinal is not None:
        _settle_ordinal(draft)
    draft.plural = _is_plural(draft, head)


def _settle_ordinal(draft: _Draft) -> None:
    """ "the second one on the right" counts from the right; "the last one on the right" is
    last counted from the left (the side names the end it is at)."""
    ordinal = draft.ordinal or 1
    if draft.ordinal_from is None and draft.side not in (None, "middle"):
        side: Side = draft.side or "left"
        draft.ordinal_from = side if ordinal > 0 else OPPOSITE_SIDES[side]
        draft.side = None
    draft.ordinal_from = draft.ordinal_from or "left"


def _is_plural(draft: _Draft, head: str | None) -> bool:
    if draft.pronoun == "them" and not (draft.partitive and draft.count is None):
        return not (draft.empty_head and not draft.plural)  # "one of them" is one
    if draft.every or (draft.count or 0) >= 2 or draft.demonstrative in ("these", "those"):
        return True
    singled = draft.partitive and (draft.ordinal is not None or draft.side is not None)
    if singled or (draft.partitive and draft.empty_head and not draft.plural):
        return False  # "the first of the books", "one of the cups"
    return draft.plural or is_plural_word(head)
