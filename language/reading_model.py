"""Stand-in words: learned scene names, object words and numbers as what they are.

Learned names, object words and numbers become stand-in words on both sides of the intent
model (its examples and each utterance), so "delete the breakfast table" (a scene the robot
knows) and "delete the red mug" (an object) look like what they are, whatever the names. The
learned names are looked for with `Names`, an index that grows with the memory.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from scenechat.language.description import FREE_SLOTS, Example
from scenechat.language.slot_templates import ARTICLES
from scenechat.language.wording import Wording, words_of

SCENE, THING, NUMBER = "xscene", "xthing", "xnumber"


class Names:
    """The learned scene names as the reader looks for them in an utterance: by first word,
    longest first, folded for comparison. It grows and shrinks with the memory (`synced`),
    never built again from every name: a teach adds one name, whatever the count."""

    def __init__(self) -> None:
        self._words_of: dict[str, tuple[str, ...]] = {}
        self._by_first: dict[str, dict[int, set[tuple[str, ...]]]] = {}
        self._word_counts: Counter[str] = Counter()
        self.folded: dict[str, str] = {}
        """Each name folded (casefold) -> as it was learned."""
        self._order: tuple[str, ...] = ()
        self._spelt_close: dict[str, bool] = {}
        self._kept: dict[tuple[frozenset[str], frozenset[str]], frozenset[str]] = {}

    def synced(self, names: Sequence[str]) -> Names:
        """This index with exactly `names`: the names added since last time are indexed, those
        gone are dropped (a sequence equal to the last one costs a comparison)."""
        names = tuple(names)
        if names == self._order:
            return self
        now, before = set(names), set(self._words_of)
        for name in before - now:
            self._remove(name)
        for name in names:
            if name not in self._words_of:
                self._add(name)
        self._order = names
        self._spelt_close.clear()
        self._kept.clear()
        return self

    def _add(self, name: str) -> None:
        words = tuple(w.text for w in words_of(name, language=frozenset(), fix=False).words)
        self._words_of[name] = words
        self.folded[name.casefold()] = name
        if words:
            self._by_first.setdefault(words[0], {}).setdefault(len(words), set()).add(words)
            self._word_counts.update(words)

    def _remove(self, name: str) -> None:
        words = self._words_of.pop(name)
        self.folded.pop(name.casefold(), None)
        if words:
            by_length = self._by_first[words[0]]
            by_length[len(words)].discard(words)
            if not by_length[len(words)]:
                del by_length[len(words)]
            if not by_length:
                del self._by_first[words[0]]
            self._word_counts.subtract(words)
            for word in words:
                if self._word_counts[word] <= 0:
                    del self._word_counts[word]

    @property
    def folded_names(self) -> tuple[str, ...]:
        return tuple(self.folded)

    def longest_at(self, words: Sequence[str], start: int) -> int:
        """How many words the longest learned name starting at `words[start]` has (0: none)."""
        by_length = self._by_first.get(words[start])
        if not by_length:
            return 0
        for length in sorted(by_length, reverse=True):
            if tuple(words[start : start + length]) in by_length[length]:
                return length
        return 0

    def kept(self, things: frozenset[str], other_words: frozenset[str]) -> frozenset[str]:
        """The names' words, `things` and English the robot has no use for (`other_words`):
        never typo-corrected (made once per set of names and things)."""
        key = (things, other_words)
        if key not in self._kept:
            self._kept[key] = things | frozenset(self._word_counts) | other_words
        return self._kept[key]

    def spelt_close(self, said: str, *, score: float) -> bool:
        """Whether a learned name is spelt close to `said` (several readings of one utterance
        ask about the same phrase: the search over the names is done once per phrase)."""
        if said not in self._spelt_close:
            from rapidfuzz import fuzz, process  # noqa: PLC0415 - loaded with the first name said

            found = process.extractOne(
                said, self.folded_names, scorer=fuzz.ratio, score_cutoff=score
            )
            self._spelt_close[said] = found is not None
        return self._spelt_close[said]


def delexicalised(
    wording: Wording,
    known: Names,
    things: frozenset[str],
    *,
    names_at: frozenset[int] = frozenset(),
) -> str:
    """The plain words with learned names, object words and numbers as stand-in words; the words
    at `names_at` (a name a template found, maybe new) as one name stand-in."""
    words = [w.text for w in wording.words]
    out, i = [], 0
    while i < len(words):
        if i in names_at:
            out.append(SCENE)
            while i in names_at:
                i += 1
            continue
        length = known.longest_at(words, i)
        if length:
            out.append(SCENE)
            i += length
            continue
        word = words[i]
        thing = word in things and word not in NOT_THINGS
        out.append(NUMBER if _is_number(word) else THING if thing else word)
        i += 1
    return " ".join(out)


NOT_THINGS = ARTICLES | frozenset(
    [
        "i",
        "it",
        "is",
        "on",
        "in",
        "to",
        "of",
        "by",
        "at",
        "me",
        "my",
        "us",
        "we",
        "as",
        "or",
        "and",
        "be",
        "so",
        "do",
        "no",
        "ok",
    ]
)
"""Words never taken for an object, whatever an object is called: "put a cup on A" has an
object called "A", yet "a" is still an article."""


def _is_number(word: str) -> bool:
    return word.replace(".", "", 1).isdigit()


def training_texts(example: Example, *, things: frozenset[str]) -> list[str]:
    """An example as the model sees it: as written, and with its names as stand-in words."""
    plain = words_of(example.text, language=frozenset(), fix=False)
    raw = " ".join(
        NUMBER if _is_number(w.text) else THING if w.text in things else w.text for w in plain.words
    )
    marked = example.marked
    for slot, value in example.slots:
        if slot in FREE_SLOTS - {"object", "landmark"}:
            marked = marked.replace(f"[{value}]({slot})", SCENE, 1)
        elif slot in ("object", "landmark") and len(value.split()) == 1:
            marked = marked.replace(f"[{value}]({slot})", THING, 1)
    delexical = words_of(_unmarked(marked), language=frozenset(), fix=False)
    placed = " ".join(
        NUMBER if _is_number(w.text) else THING if w.text in things else w.text
        for w in delexical.words
    )
    return [raw] if placed == raw else [raw, placed]


def _unmarked(marked: str) -> str:
    from scenechat.language.description import example  # noqa: PLC0415 - the one parser of marks

    return example(marked).text


def slips_of(words: frozenset[str]) -> set[str]:
    """The forms fingers make of `words` by swapping two letters next to each other, or by
    leaving one inside out of a long word ("teh", "forgt"): typos written into examples on
    purpose. A short word with a letter fewer is often a word ("were", "where")."""
    slips: set[str] = set()
    for word in words:
        for i in range(len(word) - 1):
            slips.add(word[:i] + word[i + 1] + word[i] + word[i + 2 :])
        if len(word) > SHORT_SLIP:
            slips.update(word[:i] + word[i + 1 :] for i in range(1, len(word) - 1))
    return slips - words


SHORT_SLIP = 5


TYPO_RARITY = 10
"""A word written this many times less often than a word it is a slip of inside (see
`_inner_slip`) is that word's typo ("waht", "teh", "forgt" in examples written with typos on
purpose), not a word of the language."""


def slip_of_a_commoner(word: str, counts: Counter[str]) -> bool:
    from rapidfuzz import process  # noqa: PLC0415 - with the language, on the warm-up thread
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    common = [w for w, n in counts.items() if n >= TYPO_RARITY * counts[word]]
    return any(
        _inner_slip(word, str(other))
        for other, _, _ in process.extract(word, common, scorer=OSA.distance, score_cutoff=2)
    )


def _inner_slip(word: str, other: str) -> bool:
    """Letters swapped ("waht"), or one left out or doubled inside the word ("forgt"): a
    letter more or less at either end is often a word of its own ("alike", "them")."""
    if len(word) == len(other):
        return sorted(word) == sorted(other)
    longer, shorter = (word, other) if len(word) > len(other) else (other, word)
    return len(longer) == len(shorter) + 1 and any(
        longer[:i] + longer[i + 1 :] == shorter for i in range(1, len(longer) - 1)
    )
