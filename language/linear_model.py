"""Which intent an utterance is: one linear support vector machine per intent.

The nearest examples (intent_model.py) say how close an utterance is to anything the
language has; they tell intents apart less well when an utterance is worded unlike every
example, because two examples decide. A linear model weighs every feature against every
intent at once ("call" for teach, "similar" for similarity) and so generalises to new
wordings better (measured by leaving each batch of examples out in turn). The two are used
together: this one ranks, the neighbours say how much evidence there is.

Trained one-against-the-rest with the squared hinge loss by dual coordinate descent (Hsieh et
al., ICML 2008, the method of LIBLINEAR), on the same TF-IDF vectors as the neighbours. Pure
numpy; a few seconds, so the weights ship in `language/trained/` (written by
`python -m scenechat.language train`, named by the hash of the sources they were trained on);
a changed language trains them again once, into the user's cache.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeGuard

import numpy as np
import numpy.typing as npt

from scenechat.language.intent_model import IntentModel
from scenechat.language.request import Intent

COST = 1.0
"""The SVM's C: how much a misread example costs against the size of the weights."""
EPOCHS = 10
TOLERANCE = 1e-3
"""Training stops when no dual variable moved by more than this in an epoch."""

SETTINGS = f"squared hinge, one against the rest, C={COST}, epochs={EPOCHS}, tol={TOLERANCE}"
"""What the weights depend on besides the examples (part of their cache key)."""

FloatArray = npt.NDArray[np.float32]
IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class SparseRows:
    """Unit-length TF-IDF rows in compressed sparse row form (no scipy needed)."""

    starts: IntArray
    columns: IntArray
    values: FloatArray

    def row(self, k: int) -> tuple[IntArray, FloatArray]:
        start, end = self.starts[k], self.starts[k + 1]
        return self.columns[start:end], self.values[start:end]

    def __len__(self) -> int:
        return len(self.starts) - 1


@dataclass(frozen=True)
class LinearIntentModel:
    """Per-intent weights over feature columns; a score is a signed distance to the margin."""

    intents: tuple[Intent, ...]
    weights: FloatArray
    """(features, intents)"""
    bias: FloatArray

    def decision(self, columns: IntArray, values: FloatArray) -> FloatArray:
        """Each intent's decision value for one unit-length feature vector."""
        if len(columns) == 0:
            return self.bias.copy()
        return np.asarray(values @ self.weights[columns] + self.bias, dtype=np.float32)

    def decision_of(self, columns: IntArray, values: FloatArray, intent: Intent) -> float:
        """One intent's decision value."""
        k = self.intents.index(intent)
        return float(values @ self.weights[columns, k] + self.bias[k])


def fits(
    saved: dict[str, FloatArray] | None, *, features: int, intents: tuple[Intent, ...]
) -> TypeGuard[dict[str, FloatArray]]:
    """Whether saved arrays are weights and bias of the shapes these features and intents need."""
    if saved is None:
        return False
    weights, bias = saved.get("weights"), saved.get("bias")
    return (
        weights is not None
        and bias is not None
        and weights.shape == (features, len(intents))
        and bias.shape == (len(intents),)
        and bool(np.isfinite(weights).all() and np.isfinite(bias).all())
    )


def trained(
    rows: SparseRows,
    labels: Sequence[int],
    *,
    intents: tuple[Intent, ...],
    features: int,
    cost: float = COST,
    seed: int = 0,
) -> LinearIntentModel:
    """One-against-the-rest L2-loss SVMs, all intents updated together per example."""
    count, classes = len(rows), len(intents)
    signs = -np.ones((count, classes), dtype=np.float32)
    signs[np.arange(count), np.asarray(labels)] = 1.0
    weights = np.zeros((features, classes), dtype=np.float32)
    bias = np.zeros(classes, dtype=np.float32)
    duals = np.zeros((count, classes), dtype=np.float32)
    diagonal = 0.5 / cost
    squared = np.array([float(rows.row(k)[1] @ rows.row(k)[1]) + 1.0 for k in range(count)])
    order = np.random.default_rng(seed).permutation(count)
    for _ in range(EPOCHS):
        largest = 0.0
        for k in order:
            columns, values = rows.row(k)
            margin = values @ weights[columns] + bias
            gradient = signs[k] * margin - 1.0 + diagonal * duals[k]
            new = np.maximum(duals[k] - gradient / (squared[k] + diagonal), 0.0)
            step = (new - duals[k]) * signs[k]
            duals[k] = new
            weights[columns] += np.outer(values, step)
            bias += step
            largest = max(largest, float(np.abs(step).max()))
        if largest < TOLERANCE:
            break
        order = order[::-1]
    return LinearIntentModel(intents, weights, bias)


def trained_on(near: IntentModel, *, seed: int = 0) -> LinearIntentModel:
    """The linear model trained on the neighbours' own vectors and labels."""
    starts, columns, values, labels = near.training_rows()
    return trained(
        SparseRows(starts, columns, values),
        [int(k) for k in labels],
        intents=near.intents,
        features=len(near.columns),
        seed=seed,
    )
