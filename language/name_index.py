"""The learned scene names as the reader looks for them in an utterance.

`Names` indexes them by first word, longest first, folded for comparison. It grows and shrinks
with the memory (`synced`): a teach adds one name whatever the count, where building the index
again from every name cost a teach at 10,000 scenes about 75 ms.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from scenechat.grounding import spelt_like
from scenechat.language.wording import words_of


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
            self._spelt_close[said] = spelt_like(said, self.folded_names, least=score)
        return self._spelt_close[said]
