"""How a word or name someone said is matched against the ones known: the one place that
decides it (rapidfuzz, loaded with the first word that is not known exactly).

There are two kinds of likeness, for two kinds of mistake:

- **slips of the fingers** (`within_edits`, `spelling_similarity`): letters left out, doubled,
  swapped or mistyped. Measured by the optimal string alignment distance, where swapping two
  neighbouring letters ("teh") is one edit, not two as in Levenshtein's.
- **a name half remembered** (`resemblance`, `spelt_like`): "the library" for "library
  corner", words in another order. Measured by rapidfuzz's weighted ratio, which also scores
  a name inside a longer phrase and words out of order, or by the plain ratio where a phrase
  must be like the whole name.

Callers keep their own cut-offs beside the reason for them; the measures are decided here.
"""

from __future__ import annotations

from collections.abc import Collection


def within_edits(
    word: str, choices: Collection[str], *, most_edits: int, limit: int | None = None
) -> list[tuple[str, int]]:
    """The choices at most `most_edits` slips from `word` (case folded), closest first."""
    from rapidfuzz import process  # noqa: PLC0415 - loaded with the first unknown word
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    found = process.extract(
        word,
        choices,
        scorer=OSA.distance,
        processor=str.casefold,
        score_cutoff=most_edits,
        limit=limit,
    )
    return [(str(choice), int(edits)) for choice, edits, _ in found]


def spelling_similarity(
    word: str, choices: Collection[str], *, least: float
) -> list[tuple[str, float]]:
    """Every choice whose spelling is at least `least` (0..1) like `word`'s: one minus the
    slips per letter of the longer of the two."""
    from rapidfuzz import process  # noqa: PLC0415 - loaded with the first unknown word
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    found = process.extract(
        word, choices, scorer=OSA.normalized_similarity, score_cutoff=least, limit=None
    )
    return [(str(choice), float(score)) for choice, score, _ in found]


def resemblance(
    said: str, choices: Collection[str], *, least: float = 0.0, limit: int | None = None
) -> list[tuple[str, float]]:
    """The choices that `said` resembles at least `least` (0..100), best first, case folded:
    part of a name, or its words in another order, resemble it too."""
    from rapidfuzz import fuzz, process  # noqa: PLC0415 - loaded on the first fuzzy match

    found = process.extract(
        said, choices, scorer=fuzz.WRatio, processor=str.casefold, score_cutoff=least, limit=limit
    )
    return [(str(choice), float(score)) for choice, score, _ in found]


def spelt_like(said: str, choices: Collection[str], *, least: float) -> bool:
    """Whether a choice is spelt at least `least` (0..100) like the whole of `said`."""
    from rapidfuzz import fuzz, process  # noqa: PLC0415 - loaded with the first name said

    return process.extractOne(said, choices, scorer=fuzz.ratio, score_cutoff=least) is not None
