"""Which intent an utterance is most like: nearest neighbours over the language's examples.

Each example and each utterance becomes a sparse TF-IDF vector of word unigrams and bigrams
and character 3- to 5-grams (with word boundaries), L2-normalised; an intent's score is the
mean cosine of its best `NEIGHBOURS` examples. No network, no model files: the vectors are
built from language.toml in a few tens of milliseconds, and an utterance is scored by one
pass over the postings of its own features (numpy's bincount), in well under a millisecond.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.dialogue.request import Intent

NEIGHBOURS = 2
"""An intent scores the mean cosine of its two examples nearest the utterance."""
CHAR_GRAMS = (3, 4, 5)
COMMON_SHARE = 0.2
"""Features in more than this share of the examples (" th", "the") tell intents apart too
little to be worth their long postings: they are left out."""
WORD_WEIGHT = 1.5
"""Whole words and word pairs count more than the character grams that spell them."""

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


def features(plain: str) -> Counter[str]:
    """The feature counts of a plain utterance (lower case, single spaces)."""
    words = plain.split(" ") if plain else []
    counts: Counter[str] = Counter()
    for word in words:
        counts["w:" + word] += 1
        padded = f" {word} "
        for n in CHAR_GRAMS:
            for i in range(max(1, len(padded) - n + 1)):
                counts["c:" + padded[i : i + n]] += 1
    for first, second in itertools.pairwise(words):
        counts[f"b:{first} {second}"] += 1
    return counts


def _weight(feature: str, count: int) -> float:
    base = 1.0 + math.log(count)
    return base * WORD_WEIGHT if feature[0] in "wb" else base


@dataclass(frozen=True, slots=True)
class Scores:
    """Every intent's score for one utterance, best first."""

    ranked: tuple[tuple[Intent, float], ...]

    @property
    def best(self) -> tuple[Intent, float]:
        return self.ranked[0]

    def of(self, intent: Intent) -> float:
        return next((s for i, s in self.ranked if i == intent), 0.0)


class IntentModel:
    """TF-IDF nearest neighbours over labelled example texts."""

    def __init__(self, texts: Sequence[str], intents: Sequence[Intent]) -> None:
        self._intents: tuple[Intent, ...] = tuple(dict.fromkeys(intents))
        order = sorted(range(len(texts)), key=lambda k: self._intents.index(intents[k]))
        texts = [texts[k] for k in order]  # each intent's examples side by side
        labels = np.array([self._intents.index(intents[k]) for k in order], dtype=np.int64)
        self._label = labels
        self._starts = np.searchsorted(labels, np.arange(len(self._intents)))
        counted = [features(t) for t in texts]
        frequency: Counter[str] = Counter(f for c in counted for f in c)
        total = len(texts)
        common = COMMON_SHARE * total
        self._idf = {
            f: math.log((1 + total) / (1 + n)) + 1.0 for f, n in frequency.items() if n <= common
        }
        postings: dict[str, tuple[list[int], list[float]]] = {}
        for row, counts in enumerate(counted):
            vector = {f: _weight(f, n) * self._idf[f] for f, n in counts.items() if f in self._idf}
            norm = math.sqrt(sum(v * v for v in vector.values())) or 1.0
            for f, v in vector.items():
                rows, values = postings.setdefault(f, ([], []))
                rows.append(row)
                values.append(v / norm)
        self._postings: dict[str, tuple[IntArray, FloatArray]] = {
            f: (np.array(r, dtype=np.int64), np.array(v)) for f, (r, v) in postings.items()
        }
        self._examples = total
        self._unit = {f: _weight(f, 1) * idf for f, idf in self._idf.items() if f in self._postings}
        """A feature's weight when it occurs once, as it nearly always does in an utterance."""
        self._words = frozenset(f[2:] for f in frequency if f.startswith("w:"))
        self.columns: dict[str, int] = {f: j for j, f in enumerate(self._postings)}
        """Each feature's column, for the linear model trained on the same vectors."""

    @property
    def intents(self) -> tuple[Intent, ...]:
        return self._intents

    def knows_a_word(self, plain: str) -> bool:
        """Whether any word of `plain` is a word of some example ("qwzx vbnm" has none: what
        its letters share with examples is no evidence)."""
        return any(word in self._words for word in plain.split(" "))

    def scores(self, plain: str) -> Scores:
        """Every intent's mean cosine with its nearest examples to `plain`."""
        return self.read(plain)[0]

    def read(self, plain: str) -> tuple[Scores, IntArray, npt.NDArray[np.float32]]:
        """The scores of `plain`, and its unit TF-IDF vector as (columns, values) for the
        linear model trained on the same vectors (features are counted once for both)."""
        vector = self._vector(features(plain))
        weights = np.fromiter(vector.values(), dtype=np.float64, count=len(vector))
        norm = math.sqrt(float(weights @ weights)) or 1.0
        similarity = self._similarities(vector, weights / norm)
        best = np.maximum.reduceat(similarity, self._starts)
        rest = np.where(similarity >= best[self._label], -1.0, similarity)
        second = np.maximum(np.maximum.reduceat(rest, self._starts), 0.0)
        ties = np.bincount(self._label, weights=similarity >= best[self._label])
        second = np.where(ties > 1, best, second)  # two examples equally near: both count
        mean = (best + second) / NEIGHBOURS
        order = np.argsort(-mean, kind="stable")
        scores = Scores(tuple((self._intents[k], float(mean[k])) for k in order))
        columns = np.fromiter((self.columns[f] for f in vector), dtype=np.int64, count=len(vector))
        return scores, columns, (weights / norm).astype(np.float32)

    def training_rows(self) -> tuple[IntArray, IntArray, npt.NDArray[np.float32], IntArray]:
        """Every example's unit vector in compressed sparse rows (starts, columns, values),
        and its intent's index."""
        rows = np.concatenate([r for r, _ in self._postings.values()])
        values = np.concatenate([v for _, v in self._postings.values()]).astype(np.float32)
        columns = np.repeat(
            np.arange(len(self._postings)), [len(r) for r, _ in self._postings.values()]
        )
        order = np.lexsort((columns, rows))
        starts = np.searchsorted(rows[order], np.arange(self._examples + 1))
        return starts, columns[order], values[order], self._label

    def _vector(self, counts: Counter[str]) -> dict[str, float]:
        unit = self._unit
        return {
            f: unit[f] if n == 1 else _weight(f, n) * self._idf[f]
            for f, n in counts.items()
            if f in unit
        }

    def _similarities(self, vector: dict[str, float], unit: FloatArray) -> FloatArray:
        if not vector:
            return np.zeros(self._examples)
        postings = [self._postings[f] for f in vector]
        rows = np.concatenate([r for r, _ in postings])
        lengths = [len(r) for r, _ in postings]
        query = np.repeat(unit, lengths)
        values = np.concatenate([v for _, v in postings]) * query
        return np.bincount(rows, weights=values, minlength=self._examples).astype(np.float64)


def trained(pairs: Iterable[tuple[str, Intent]]) -> IntentModel:
    texts, intents = zip(*pairs, strict=True)
    return IntentModel(list(texts), list(intents))
