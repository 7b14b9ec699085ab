"""Which intent an utterance is most like: nearest neighbours over the language's examples.

Each example and each utterance becomes a sparse TF-IDF vector of word unigrams and bigrams
and character 3- and 4-grams (with word boundaries), L2-normalised; an intent's score is the
mean cosine of its best `NEIGHBOURS` examples. No network, no model files: the vectors are
built from language.toml in a few tens of milliseconds, and an utterance is scored by one
pass over the postings of its own features (numpy's bincount), in well under a millisecond.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from scenechat.language.request import INTENTS, Intent

NEIGHBOURS = 2
"""An intent scores the mean cosine of its two examples nearest the utterance."""
CHAR_GRAMS = (3, 4)
COMMON_SHARE = 0.2
"""Features in more than this share of the examples (" th", "the") tell intents apart too
little to be worth their long postings: they are left out."""
NEIGHBOUR_SHARE = 0.1
"""Features in more than this share of the examples are left out of the nearest-neighbour
search (the linear model still weighs them): their postings are most of its time."""
WORD_WEIGHT = 1.5
"""Whole words and word pairs count more than the character grams that spell them."""

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


def features(plain: str) -> Counter[str]:
    """The feature counts of a plain utterance (lower case, single spaces)."""
    words = plain.split(" ") if plain else []
    counts: Counter[str] = Counter()
    for word in words:
        counts.update(_word_features(word))
    counts.update(f"b:{first} {second}" for first, second in itertools.pairwise(words))
    return counts


def _word_features(word: str) -> tuple[str, ...]:
    """A word and its character grams (with word boundaries)."""
    padded = f" {word} "
    grams = (
        "c:" + padded[i : i + n] for n in CHAR_GRAMS for i in range(max(1, len(padded) - n + 1))
    )
    return ("w:" + word, *grams)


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
        self._examples = total
        self.columns: dict[str, int] = {f: j for j, f in enumerate(postings)}
        """Each feature's column, for the linear model trained on the same vectors."""
        lengths = [len(rows) for rows, _ in postings.values()]
        self._column_starts: IntArray = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
        self._rows: IntArray = np.fromiter(
            (r for rows, _ in postings.values() for r in rows), dtype=np.int64
        )
        self._values: FloatArray = np.fromiter(
            (v for _, values in postings.values() for v in values), dtype=np.float64
        )
        """The examples' unit vectors by column: the rows that have each feature, and its value."""
        self._words = frozenset(f[2:] for f in frequency if f.startswith("w:"))
        self._derive()

    def _derive(self) -> None:
        """What follows from the stored arrays (built or loaded)."""
        total = self._examples
        self._searched = np.diff(self._column_starts) <= NEIGHBOUR_SHARE * total
        self._once = np.array([_weight(f, 1) * self._idf[f] for f in self.columns])
        """A feature's weight when it occurs once, as it nearly always does in an utterance."""
        self._parts: dict[int, tuple[IntArray, IntArray, FloatArray, int]] = {}

    def arrays(self) -> dict[str, npt.NDArray[Any]]:
        """Everything `from_arrays` needs, as plain arrays of numbers and strings."""
        features = list(self.columns)
        return {
            "intents": np.array(self._intents, dtype=str),
            "label": self._label,
            "starts": np.asarray(self._starts, dtype=np.int64),
            "features": np.array(features, dtype=str),
            "idf": np.array([self._idf[f] for f in features]),
            "column_starts": self._column_starts,
            "rows": self._rows.astype(np.int32),  # fewer than 2**31 examples: half the file
            "values": self._values,
            "words": np.array(sorted(self._words), dtype=str),
            "examples": np.array([self._examples], dtype=np.int64),
        }

    @classmethod
    def from_arrays(cls, saved: Mapping[str, npt.NDArray[Any]]) -> IntentModel:
        """The model `arrays` describes, as it was built (raises KeyError or ValueError on
        arrays that do not describe one)."""
        made = cls.__new__(cls)
        made._intents = tuple(_intent(str(i)) for i in saved["intents"])
        made._label = np.asarray(saved["label"], dtype=np.int64)
        made._starts = np.asarray(saved["starts"], dtype=np.int64)
        features = [str(f) for f in saved["features"]]
        made.columns = {f: j for j, f in enumerate(features)}
        made._idf = dict(zip(features, saved["idf"].tolist(), strict=True))
        made._column_starts = np.asarray(saved["column_starts"], dtype=np.int64)
        made._rows = np.asarray(saved["rows"], dtype=np.int64)
        made._values = np.asarray(saved["values"], dtype=np.float64)
        made._words = frozenset(str(w) for w in saved["words"])
        made._examples = int(saved["examples"][0])
        if len(made._column_starts) != len(features) + 1 or len(made._rows) != len(made._values):
            raise ValueError("inconsistent intent model arrays")
        made._derive()
        return made

    @property
    def intents(self) -> tuple[Intent, ...]:
        return self._intents

    def knows_a_word(self, plain: str) -> bool:
        """Whether any word of `plain` is a word of some example ("qwzx vbnm" has none: what
        its letters share with examples is no evidence)."""
        return any(word in self._words for word in plain.split(" "))

    def read(self, plain: str) -> tuple[Scores, IntArray, npt.NDArray[np.float32]]:
        """The scores of `plain`, and its unit TF-IDF vector as (columns, values) for the
        linear model trained on the same vectors (features are counted once for both)."""
        columns, unit = self._vector(features(plain))
        searched = self._searched[columns]
        similarity = self._similarities(columns[searched], unit[searched])
        best = np.maximum.reduceat(similarity, self._starts)
        at_best = similarity >= best[self._label]
        rest = np.where(at_best, -1.0, similarity)
        second = np.maximum(np.maximum.reduceat(rest, self._starts), 0.0)
        ties = np.bincount(self._label, weights=at_best)
        second = np.where(ties > 1, best, second)  # two examples equally near: both count
        mean = (best + second) / NEIGHBOURS
        order = np.argsort(-mean, kind="stable").tolist()
        named = [self._intents[k] for k in order]
        scores = Scores(tuple(zip(named, mean[order].tolist(), strict=True)))
        return scores, columns, unit.astype(np.float32)

    def training_rows(self) -> tuple[IntArray, IntArray, npt.NDArray[np.float32], IntArray]:
        """Every example's unit vector in compressed sparse rows (starts, columns, values),
        and its intent's index."""
        columns = np.repeat(np.arange(len(self.columns)), np.diff(self._column_starts))
        order = np.lexsort((columns, self._rows))
        starts = np.searchsorted(self._rows[order], np.arange(self._examples + 1))
        return starts, columns[order], self._values[order].astype(np.float32), self._label

    def _vector(self, counts: Counter[str]) -> tuple[IntArray, FloatArray]:
        """The unit TF-IDF vector of an utterance's feature counts, as (columns, values)."""
        found = [(self.columns[f], f, n) for f, n in counts.items() if f in self.columns]
        columns = np.fromiter((j for j, _, _ in found), dtype=np.int64, count=len(found))
        weights = self._once[columns]
        for k, (_, f, n) in enumerate(found):
            if n > 1:
                weights[k] = _weight(f, n) * self._idf[f]
        norm = math.sqrt(float(weights @ weights)) or 1.0
        return columns, weights / norm

    def score_of(
        self, plain: str, intent: Intent
    ) -> tuple[float, IntArray, npt.NDArray[np.float32]]:
        """One intent's score as `read` gives it, and the vector, comparing `plain` with that
        intent's examples only (a second look at an utterance costs a tenth of the first)."""
        columns, unit = self._vector(features(plain))
        column_starts, rows, values, size = self._part(self._intents.index(intent))
        searched = self._searched[columns]
        similarity = _cosines(
            column_starts, rows, values, columns[searched], unit[searched], size=size
        )
        best = float(similarity.max())
        nearest = similarity >= best
        rest = float(similarity[~nearest].max(initial=0.0))
        second = best if int(nearest.sum()) > 1 else max(rest, 0.0)
        return (best + second) / NEIGHBOURS, columns, unit.astype(np.float32)

    def _part(self, index: int) -> tuple[IntArray, IntArray, FloatArray, int]:
        """One intent's examples by column, as `_column_starts`, `_rows`, `_values` are for
        all, and how many examples it has."""
        if index not in self._parts:
            first = int(self._starts[index])
            end = int(self._starts[index + 1]) if index + 1 < len(self._starts) else self._examples
            mine = (self._rows >= first) & (self._rows < end)
            columns = np.repeat(np.arange(len(self.columns)), np.diff(self._column_starts))[mine]
            starts = np.searchsorted(columns, np.arange(len(self.columns) + 1)).astype(np.int64)
            self._parts[index] = (starts, self._rows[mine] - first, self._values[mine], end - first)
        return self._parts[index]

    def _similarities(self, columns: IntArray, unit: FloatArray) -> FloatArray:
        return _cosines(
            self._column_starts, self._rows, self._values, columns, unit, size=self._examples
        )


def _intent(name: str) -> Intent:
    if name not in INTENTS:
        raise ValueError(f"not an intent: {name!r}")
    return name


def _cosines(
    column_starts: IntArray,
    rows: IntArray,
    values: FloatArray,
    columns: IntArray,
    unit: FloatArray,
    *,
    size: int,
) -> FloatArray:
    """The cosine of every example with the unit vector (`columns`, `unit`), the examples
    given by column: one gather over the columns' postings and one bincount, no Python loop."""
    if len(columns) == 0 or size == 0:
        return np.zeros(size)
    starts = column_starts[columns]
    lengths = column_starts[columns + 1] - starts
    ends = np.cumsum(lengths)
    if ends[-1] == 0:
        return np.zeros(size)
    at = np.arange(ends[-1]) + np.repeat(starts - (ends - lengths), lengths)
    weights = values[at] * np.repeat(unit, lengths)
    return np.bincount(rows[at], weights=weights, minlength=size).astype(np.float64)
