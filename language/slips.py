"""Typos written into the examples on purpose ("teh", "forgt", "waht"): which words of the
examples are slips of others, so the reader's vocabulary is words, not the slips of them.
"""

from __future__ import annotations

from collections import Counter

from scenechat.grounding import within_edits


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
    common = [w for w, n in counts.items() if n >= TYPO_RARITY * counts[word]]
    return any(
        _inner_slip(word, other) for other, _ in within_edits(word, common, most_edits=2, limit=5)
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
