"""English words that are never typos: "slide" is not a slip of "side", nor "form" of "from".

The typo fixer corrects a word only when it is no word at all. The list is built from the
word frequencies of the wordfreq package (by `python -m scenechat.language build`, which needs
the `train` extra) and ships with the package as english_words.txt, so reading needs nothing
but the file. A word is on the list when it is common enough (Zipf frequency `COMMON_ZIPF`)
and is not itself a usual slip of a much commoner word ("teh" of "the", "wat" of "what").
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

WORDS_FILE = "english_words.txt"
LISTED = 80_000
"""How many of the most frequent English words are looked at."""
COMMON_ZIPF = 3.0
"""A word this frequent (about once in a million words) is a word people mean."""
SLIP_MARGIN_ZIPF = 2.5
"""...unless a word this much commoner is one slip of the fingers away from it."""


@cache
def english_words() -> frozenset[str]:
    """The shipped list (empty when the package was built without it)."""
    try:
        text = resources.files("scenechat.language").joinpath(WORDS_FILE).read_text("utf-8")
    except FileNotFoundError:
        return frozenset()
    return frozenset(text.split())


def build_word_list(target: Path) -> Path:
    """Write the list from wordfreq's English frequencies (a maintainer's step)."""
    from wordfreq import top_n_list, zipf_frequency  # noqa: PLC0415 - the train extra

    candidates = [w for w in top_n_list("en", LISTED) if w.isalpha() and w.isascii()]
    zipf = {w: zipf_frequency(w, "en") for w in candidates}
    common = [w for w in candidates if zipf[w] >= COMMON_ZIPF]
    by_letters: dict[str, list[str]] = {}
    for word in common:
        by_letters.setdefault("".join(sorted(word)), []).append(word)
    kept = sorted(w for w in common if not _slip_of_commoner(w, zipf, by_letters))
    target.write_text("\n".join(kept) + "\n", encoding="utf-8")
    return target


def _slip_of_commoner(word: str, zipf: dict[str, float], by_letters: dict[str, list[str]]) -> bool:
    """Whether a much commoner word is `word` with two letters swapped or one left out."""
    near = [w for w in by_letters.get("".join(sorted(word)), ()) if w != word]
    near += [word[:i] + word[i + 1 :] for i in range(len(word))]
    return any(zipf.get(other, 0.0) >= zipf[word] + SLIP_MARGIN_ZIPF for other in near)
