"""Should scikit-learn replace the hand-written code of the reader's intent model? Measured.

Two questions, on the language's own examples only (language.toml's forms and their batches;
no corpus under tests/data/ is opened):

- training: the numpy trainer (`linear_model.trained_on`, squared hinge by dual coordinate
  descent) against `sklearn.svm.LinearSVC` with the same loss, the same C (`linear_model.COST`)
  and an intercept, fitted on exactly the same sparse rows (`IntentModel.training_rows()` as a
  `scipy.sparse.csr_matrix`): wall time on all examples (median of 3), how often the two
  models read the same intent on all examples, and each one's intent accuracy when each marked
  batch is left out in turn (the batches `evaluation.ALWAYS_TRAINED` are always trained on, as
  `python -m scenechat.language evaluate --folds` does). A fold builds its vectors (vocabulary
  and IDF) from its own training batches, so both trainers of a fold get the same rows; the
  left-out examples are read as the model sees an example with its names found (the last of
  `training_texts`) through the fold's `IntentModel.read`, and each linear model alone decides.
- reading: one utterance's vector by `IntentModel.read` (and its vector alone, without the
  nearest-neighbour scores `read` also gives) against a fitted sklearn TfidfVectorizer pair
  (word 1-2-grams and char_wb 3-4-grams, sublinear tf) over the same texts: per-utterance time,
  median and p95 over 500 example utterances (each the best of 3 passes), and how long a fresh
  interpreter takes to import sklearn.

scikit-learn (and scipy) are this script's alone: nothing in the package imports them.

    python -m bench.trainer_comparison [--quick] [--out PATH.json]

The report is written as JSON and, beside it, as the text printed (PATH.txt).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import platform
import statistics
import subprocess
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from bench.timing import percentile, print_table
from scenechat.language import Description
from scenechat.language import linear_model as hand
from scenechat.language.evaluation import ALWAYS_TRAINED
from scenechat.language.intent_model import IntentModel, features
from scenechat.language.language_model import LanguageModel
from scenechat.language.request import Intent
from scenechat.language.stand_ins import training_texts

RESULTS = Path(__file__).resolve().parent / "results"
TRAIN_REPEATS = 3
UTTERANCES = 500
READ_PASSES = 3
IMPORT_REPEATS = 5
READ_P95_TARGET_MS = 1.0
"""The run-time reader's budget for one utterance (docs/performance.md, bench/reader.py)."""
SEED = 0


@dataclass(frozen=True)
class Labelled:
    """One example as the model sees it: its texts (as written, and with names as stand-ins),
    its intent and its batch."""

    texts: tuple[str, ...]
    intent: Intent
    batch: str

    @property
    def read_as(self) -> str:
        """The text a reader that found the example's names would score."""
        return self.texts[-1]


def examples(description: Description) -> list[Labelled]:
    things = description.things
    return [
        Labelled(tuple(training_texts(ex, things=things)), form.intent, ex.batch)
        for form in description.forms
        for ex in form.examples
    ]


def neighbours_of(labelled: Sequence[Labelled]) -> IntentModel:
    """The intent model's vectors of these examples, built as `LanguageModel.neighbours` does."""
    pairs = [(text, ex.intent) for ex in labelled for text in ex.texts]
    return IntentModel([t for t, _ in pairs], [i for _, i in pairs])


# --------------------------------------------------------------------------- the two trainers


def rows_of(near: IntentModel) -> tuple[Any, np.ndarray[Any, np.dtype[np.int64]]]:
    """`training_rows()` as a scipy CSR matrix (examples x features) and the label indices."""
    from scipy import sparse  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415

    starts, columns, values, labels = near.training_rows()
    matrix = sparse.csr_matrix(
        (values, columns, starts), shape=(len(starts) - 1, len(near.columns))
    )
    return matrix, labels


def sklearn_svm() -> Any:
    """LinearSVC set up as the hand-written trainer is: squared hinge, dual, C, an intercept."""
    from sklearn.svm import LinearSVC  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415

    return LinearSVC(
        loss="squared_hinge", dual=True, C=hand.COST, fit_intercept=True, random_state=SEED
    )


@dataclass
class Fitted:
    hand: hand.LinearIntentModel
    sklearn: Any
    hand_s: float
    sklearn_s: float
    sklearn_warnings: list[str]


def fit_both(near: IntentModel) -> Fitted:
    matrix, labels = rows_of(near)
    started = time.perf_counter()
    mine = hand.trained_on(near, seed=SEED)
    hand_s = time.perf_counter() - started
    theirs = sklearn_svm()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        started = time.perf_counter()
        theirs.fit(matrix, labels)
        sklearn_s = time.perf_counter() - started
    return Fitted(mine, theirs, hand_s, sklearn_s, sorted({str(w.message) for w in caught}))


def hand_intents(model: hand.LinearIntentModel, matrix: Any) -> list[int]:
    """The hand-written model's best intent (index) for each row, by its own `decision`."""
    out = []
    for k in range(matrix.shape[0]):
        start, end = matrix.indptr[k], matrix.indptr[k + 1]
        columns = np.asarray(matrix.indices[start:end], dtype=np.int64)
        values = np.asarray(matrix.data[start:end], dtype=np.float32)
        out.append(int(np.argmax(model.decision(columns, values))))
    return out


def sklearn_intents(model: Any, matrix: Any) -> list[int]:
    return [int(k) for k in model.predict(matrix)]


def training(near: IntentModel, *, repeats: int) -> dict[str, Any]:
    """Both trainers on all examples' rows: times (median of `repeats`) and how alike they read."""
    runs = [fit_both(near) for _ in range(repeats)]
    last = runs[-1]
    matrix, labels = rows_of(near)
    mine, theirs = hand_intents(last.hand, matrix), sklearn_intents(last.sklearn, matrix)
    truth = [int(k) for k in labels]
    # the decision values themselves, over the same rows (sklearn's in float64)
    their_decision = np.asarray(last.sklearn.decision_function(matrix), dtype=np.float64)
    my_decision = np.asarray(matrix @ last.hand.weights + last.hand.bias, dtype=np.float64)
    return {
        "rows": int(matrix.shape[0]),
        "features": int(matrix.shape[1]),
        "nonzeros": int(matrix.nnz),
        "intents": len(near.intents),
        "hand_train_s": statistics.median(r.hand_s for r in runs),
        "sklearn_train_s": statistics.median(r.sklearn_s for r in runs),
        "hand_train_s_runs": [r.hand_s for r in runs],
        "sklearn_train_s_runs": [r.sklearn_s for r in runs],
        "sklearn_iterations": int(np.max(last.sklearn.n_iter_)),
        "sklearn_warnings": last.sklearn_warnings,
        "agreement": _share(a == b for a, b in zip(mine, theirs, strict=True)),
        "disagreements": sum(a != b for a, b in zip(mine, theirs, strict=True)),
        "hand_training_accuracy": _share(a == t for a, t in zip(mine, truth, strict=True)),
        "sklearn_training_accuracy": _share(b == t for b, t in zip(theirs, truth, strict=True)),
        "hand_primal_objective": primal(my_decision, truth, last.hand.weights, last.hand.bias),
        "sklearn_primal_objective": primal(
            their_decision, truth, last.sklearn.coef_.T, last.sklearn.intercept_
        ),
        "decision_max_abs_difference": float(np.abs(their_decision - my_decision).max()),
        "decision_correlation": float(
            np.corrcoef(their_decision.ravel(), my_decision.ravel())[0, 1]
        ),
    }


def primal(decision: Any, labels: Sequence[int], weights: Any, bias: Any) -> float:
    """The one-against-the-rest problem both solve, summed over intents: half the squared
    norm of the weights and intercept plus C times the squared hinge losses (lower is nearer
    the optimum)."""
    signs = -np.ones(decision.shape)
    signs[np.arange(len(labels)), np.asarray(labels)] = 1.0
    losses = np.maximum(0.0, 1.0 - signs * decision) ** 2
    norms = float(np.sum(np.asarray(weights, dtype=np.float64) ** 2))
    norms += float(np.sum(np.asarray(bias, dtype=np.float64) ** 2))
    return 0.5 * norms + hand.COST * float(losses.sum())


def _share(hits: Iterable[bool]) -> float:
    found = list(hits)
    return sum(found) / max(1, len(found))


# --------------------------------------------------------------------------- leave one batch out


def fold(batch: str) -> dict[str, Any]:
    """Both trainers on every batch but `batch`; each alone reads the left-out examples."""
    labelled = examples(Description.shipped())
    kept = [ex for ex in labelled if ex.batch != batch]
    left_out = [ex for ex in labelled if ex.batch == batch]
    near = neighbours_of(kept)
    fitted = fit_both(near)
    index = {intent: k for k, intent in enumerate(near.intents)}
    mine = theirs = agreed = only_mine = only_theirs = 0
    for ex in left_out:
        _, columns, values = near.read(ex.read_as)
        hand_best = int(np.argmax(fitted.hand.decision(columns, values)))
        row = _row(columns, values, width=len(near.columns))
        sklearn_best = int(fitted.sklearn.predict(row)[0])
        truth = index.get(ex.intent, -1)
        mine += hand_best == truth
        theirs += sklearn_best == truth
        agreed += hand_best == sklearn_best
        only_mine += hand_best == truth != sklearn_best
        only_theirs += sklearn_best == truth != hand_best
    count = max(1, len(left_out))
    return {
        "batch": batch,
        "lines": len(left_out),
        "hand_intent_accuracy": mine / count,
        "sklearn_intent_accuracy": theirs / count,
        "agreement": agreed / count,
        "only_hand_right": only_mine,
        "only_sklearn_right": only_theirs,
        "hand_train_s": fitted.hand_s,
        "sklearn_train_s": fitted.sklearn_s,
    }


def _row(columns: Any, values: Any, *, width: int) -> Any:
    from scipy import sparse  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415

    order = np.argsort(columns)
    return sparse.csr_matrix(
        (np.asarray(values)[order], np.asarray(columns)[order], [0, len(columns)]),
        shape=(1, width),
    )


def leave_one_batch_out(labelled: Sequence[Labelled], *, limit: int | None) -> dict[str, Any]:
    """Every marked batch left out in turn (folds run two at a time: only accuracy counts)."""
    batches = sorted({ex.batch for ex in labelled} - ALWAYS_TRAINED)[:limit]
    workers = max(1, min(2, os.cpu_count() or 1))
    with ProcessPoolExecutor(max_workers=workers) as pool:
        folds = list(pool.map(fold, batches))
    lines = sum(int(f["lines"]) for f in folds)

    def pooled(key: str) -> float:
        return float(sum(f[key] * f["lines"] for f in folds)) / max(1, lines)

    return {
        "always_trained": sorted(ALWAYS_TRAINED),
        "left_out_text": "the example with its names as stand-ins (last of training_texts)",
        "folds": folds,
        "lines": lines,
        "hand_intent_accuracy": pooled("hand_intent_accuracy"),
        "sklearn_intent_accuracy": pooled("sklearn_intent_accuracy"),
        "agreement": pooled("agreement"),
        "only_hand_right": sum(int(f["only_hand_right"]) for f in folds),
        "only_sklearn_right": sum(int(f["only_sklearn_right"]) for f in folds),
        "hand_mean_of_folds": statistics.mean(f["hand_intent_accuracy"] for f in folds),
        "sklearn_mean_of_folds": statistics.mean(f["sklearn_intent_accuracy"] for f in folds),
    }


# --------------------------------------------------------------------------- reading


def sklearn_vectoriser() -> Any:
    """Word 1-2-grams and character 3-4-grams within word bounds, sublinear tf, each L2-normed."""
    from sklearn.feature_extraction.text import TfidfVectorizer  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415
    from sklearn.pipeline import FeatureUnion  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415

    return FeatureUnion(
        [
            ("words", TfidfVectorizer(analyzer="word", ngram_range=(1, 2), sublinear_tf=True)),
            ("chars", TfidfVectorizer(analyzer="char_wb", ngram_range=(3, 4), sublinear_tf=True)),
        ]
    )


def per_utterance_ms(action: Callable[[str], Any], texts: Sequence[str]) -> list[float]:
    """Each text's best time over `READ_PASSES` passes, after one warm-up call."""
    action(texts[0])
    best = [float("inf")] * len(texts)
    for _ in range(READ_PASSES):
        for k, text in enumerate(texts):
            started = time.perf_counter_ns()
            action(text)
            best[k] = min(best[k], (time.perf_counter_ns() - started) / 1e6)
    return best


def reading(labelled: Sequence[Labelled], near: IntentModel, *, utterances: int) -> dict[str, Any]:
    texts = [text for ex in labelled for text in ex.texts]
    started = time.perf_counter()
    vectoriser = sklearn_vectoriser().fit(texts)
    fit_s = time.perf_counter() - started
    rng = np.random.default_rng(SEED)
    picked = [
        labelled[int(k)].read_as for k in rng.choice(len(labelled), utterances, replace=False)
    ]

    def vector_only(text: str) -> Any:
        return near._vector(features(text))  # what `read` does before the neighbours' scores

    timed = {
        "intent_model_read": per_utterance_ms(near.read, picked),
        "intent_model_vector_only": per_utterance_ms(vector_only, picked),
        "sklearn_transform": per_utterance_ms(lambda t: vectoriser.transform([t]), picked),
    }
    figures: dict[str, Any] = {
        "utterances": len(picked),
        "passes": READ_PASSES,
        "hand_features": len(near.columns),
        "sklearn_features": int(sum(len(v.vocabulary_) for _, v in vectoriser.transformer_list)),
        "sklearn_fit_s": fit_s,
    }
    for name, times in timed.items():
        figures[f"{name}_p50_ms"] = percentile(times, 0.5)
        figures[f"{name}_p95_ms"] = percentile(times, 0.95)
    figures["import_s"] = import_times()
    return figures


def import_times() -> dict[str, float]:
    """Median wall time of a fresh interpreter doing each import (and doing nothing)."""
    statements = {
        "nothing": "pass",
        "numpy": "import numpy",
        "scenechat.language": "import scenechat.language",
        "sklearn.feature_extraction.text": "import sklearn.feature_extraction.text",
        "sklearn.svm": "import sklearn.svm",
    }
    times: dict[str, float] = {}
    for name, statement in statements.items():
        runs = []
        for _ in range(IMPORT_REPEATS):
            started = time.perf_counter()
            subprocess.run([sys.executable, "-c", statement], check=True, capture_output=True)
            runs.append(time.perf_counter() - started)
        times[name] = statistics.median(runs)
    times["sklearn.feature_extraction.text_over_nothing"] = (
        times["sklearn.feature_extraction.text"] - times["nothing"]
    )
    return times


# --------------------------------------------------------------------------- the report


def recommendation(train: dict[str, Any], folds: dict[str, Any], read: dict[str, Any]) -> str:
    faster = train["sklearn_train_s"] <= train["hand_train_s"]
    lobo_gap = folds["sklearn_intent_accuracy"] - folds["hand_intent_accuracy"]
    as_good = lobo_gap >= -0.005
    sklearn_p95 = read["sklearn_transform_p95_ms"]
    hand_p95 = read["intent_model_read_p95_ms"]
    imported = read["import_s"]["sklearn.feature_extraction.text_over_nothing"]
    nearer = (
        "its solution the nearer the optimum of that problem"
        if train["sklearn_primal_objective"] <= train["hand_primal_objective"]
        else "the numpy solution the nearer the optimum of that problem"
    )
    training_verdict = (
        "sklearn does the same thing and should train the weights in the `train` extra"
        if faster and as_good
        else "sklearn is no improvement here and the numpy trainer should stay"
    )
    return (
        f"Training: LinearSVC solves the same problem as linear_model.py (squared hinge, dual "
        f"coordinate descent, C={hand.COST}, regularised intercept) on the same rows in "
        f"{train['sklearn_train_s']:.2f} s against {train['hand_train_s']:.2f} s "
        f"({train['hand_train_s'] / max(train['sklearn_train_s'], 1e-9):.0f}x), reads the same "
        f"intent as the numpy model on {train['agreement']:.2%} of the example rows, "
        f"{nearer} (primal objective {train['sklearn_primal_objective']:.0f} against "
        f"{train['hand_primal_objective']:.0f}), and leaving each batch out it reads "
        f"{folds['sklearn_intent_accuracy']:.2%} of the left-out examples right against "
        f"{folds['hand_intent_accuracy']:.2%} ({lobo_gap:+.2%}; where the two differ sklearn "
        f"alone is right on {folds['only_sklearn_right']} and numpy alone on "
        f"{folds['only_hand_right']}): "
        f"{training_verdict} (`python -m scenechat.language train`, which writes the shipped "
        f"weights), with the weights saved as the same arrays so reading never imports it. The "
        f"numpy trainer cannot simply go: when a user's language differs from the shipped one "
        f"the core install retrains into the cache without sklearn, so it would stay as that "
        f"fallback (its weights are close, not identical, to sklearn's; the cache key must name "
        f"the trainer). Reading: sklearn's vectoriser takes {sklearn_p95:.3f} ms at p95 for one "
        f"utterance against {read['intent_model_vector_only_p95_ms']:.3f} ms for the hand-written "
        f"vector ({hand_p95:.3f} ms with the neighbours' scores `read` also gives, which sklearn "
        f"does not), and importing it adds {imported:.2f} s to a fresh start; it builds other "
        f"vectors too (no WORD_WEIGHT on words, no COMMON_SHARE cut, each half normalised apart), "
        f"so the shipped weights would not fit it. The run-time reader (<= "
        f"{READ_P95_TARGET_MS:.0f} ms at p95, core install without sklearn) should keep "
        f"IntentModel."
    )


def machine() -> dict[str, Any]:
    import scipy  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415
    import sklearn  # type: ignore[import-not-found, import-untyped, unused-ignore]  # noqa: PLC0415

    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "load_average_1_5_15_min": list(os.getloadavg()),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "scikit_learn": sklearn.__version__,
    }


def run(*, quick: bool = False) -> dict[str, Any]:
    box = machine()  # the load average before this script adds to it
    description = Description.shipped()
    labelled = examples(description)
    near = neighbours_of(labelled)
    train = {"examples": len(labelled), **training(near, repeats=1 if quick else TRAIN_REPEATS)}
    folds = leave_one_batch_out(labelled, limit=1 if quick else None)
    read = reading(labelled, near, utterances=50 if quick else UTTERANCES)
    report: dict[str, Any] = {
        "date": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "machine": box,
        "language_key": LanguageModel(description).neighbours_key,
        "settings": {
            "hand": hand.SETTINGS,
            "sklearn": "LinearSVC(loss='squared_hinge', dual=True, "
            f"C={hand.COST}, fit_intercept=True, random_state={SEED}), tol and max_iter default",
            "vectoriser": "FeatureUnion(TfidfVectorizer(word, 1-2, sublinear_tf), "
            "TfidfVectorizer(char_wb, 3-4, sublinear_tf))",
        },
        "training": train,
        "leave_one_batch_out": folds,
        "reading": read,
        "targets": {"read_p95_ms": READ_P95_TARGET_MS},
    }
    report["recommendation"] = recommendation(train, folds, read)
    show(report)
    return report


def show(report: dict[str, Any]) -> None:
    train, folds, read = report["training"], report["leave_one_batch_out"], report["reading"]
    box = report["machine"]
    print(
        f"Python {box['python']} on {box['platform']}, {box['cpus']} CPUs, load average "
        f"{box['load_average_1_5_15_min'][0]:.1f} at the start; scikit-learn "
        f"{box['scikit_learn']}, scipy {box['scipy']}, numpy {box['numpy']}"
    )
    print_table(
        f"Training on all {train['examples']} examples ({train['rows']} rows, "
        f"{train['features']} features)",
        ["measure", "numpy (linear_model.py)", "sklearn LinearSVC"],
        [
            ["train s (median of runs)", train["hand_train_s"], train["sklearn_train_s"]],
            ["accuracy on its training rows", train["hand_training_accuracy"],
             train["sklearn_training_accuracy"]],
            ["same intent as the other", train["agreement"], train["agreement"]],
            ["primal objective (lower: nearer optimum)", train["hand_primal_objective"],
             train["sklearn_primal_objective"]],
            ["leave one batch out, pooled", folds["hand_intent_accuracy"],
             folds["sklearn_intent_accuracy"]],
        ],
    )  # fmt: skip
    print_table(
        "Leave one batch out: intent of the linear model alone",
        ["batch", "lines", "numpy", "sklearn", "agree", "only numpy right",
         "only sklearn right"],
        [
            [f["batch"], f["lines"], f["hand_intent_accuracy"], f["sklearn_intent_accuracy"],
             f["agreement"], f["only_hand_right"], f["only_sklearn_right"]]
            for f in folds["folds"]
        ],
    )  # fmt: skip
    imports = read["import_s"]
    print_table(
        f"Reading one utterance ({read['utterances']} from the examples, best of "
        f"{read['passes']} passes each)",
        ["measure", "p50 ms", "p95 ms"],
        [
            ["IntentModel.read (vector + neighbours)", read["intent_model_read_p50_ms"],
             read["intent_model_read_p95_ms"]],
            ["IntentModel vector only", read["intent_model_vector_only_p50_ms"],
             read["intent_model_vector_only_p95_ms"]],
            ["sklearn TfidfVectorizer pair", read["sklearn_transform_p50_ms"],
             read["sklearn_transform_p95_ms"]],
        ],
    )  # fmt: skip
    print_table(
        "A fresh interpreter's import (median s)",
        ["import", "s"],
        [[name, seconds] for name, seconds in imports.items()],
    )
    print(f"\nRecommendation: {report['recommendation']}")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--quick", action="store_true", help="one fold, one run, 50 utterances")
    parser.add_argument("--out", type=Path, help="the JSON report (the .txt is written beside)")
    args = parser.parse_args(argv)
    printed = io.StringIO()
    with contextlib.redirect_stdout(_Tee(sys.stdout, printed)):
        report = run(quick=args.quick)
    out: Path | None = args.out
    if out is None and not args.quick:
        out = RESULTS / f"{report['date'][:10]}-trainer-comparison.json"
    if out is not None:
        out.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
        out.with_suffix(".txt").write_text(printed.getvalue(), encoding="utf-8")
        print(f"\nwrote {out} and {out.with_suffix('.txt').name}")
    return 0


class _Tee(io.TextIOBase):
    """Writes to two streams: the terminal and the text report."""

    def __init__(self, *streams: Any) -> None:
        self._streams = streams

    def write(self, text: str) -> int:
        for stream in self._streams:
            stream.write(text)
        return len(text)

    def flush(self) -> None:
        for stream in self._streams:
            stream.flush()


if __name__ == "__main__":
    raise SystemExit(main())
