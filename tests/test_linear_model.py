"""The linear intent model and the cache of its weights.

The trainer is checked on tiny problems whose answer is known without it: examples of three
intents that share no word are separable, so every example must fall on its own side of every
margin, and a new utterance made of one intent's words must go to that intent. The cache is
checked by what a person would notice: a second start does not train again, and a damaged or
unwritable cache never changes an answer.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenechat.language import linear_model, understand, weights_cache
from scenechat.language.description import Description
from scenechat.language.intent_model import IntentModel
from scenechat.language.language_model import LanguageModel
from scenechat.language.request import Intent

EXAMPLES: list[tuple[str, Intent]] = [
    ("call this the reading desk", "teach"),
    ("name this a breakfast table", "teach"),
    ("label it study corner", "teach"),
    ("quit", "quit"),
    ("bye now", "quit"),
    ("goodbye robot", "quit"),
    ("how similar are these", "similarity"),
    ("how alike is it", "similarity"),
    ("compare them", "similarity"),
]


def _trained(
    examples: list[tuple[str, Intent]],
) -> tuple[IntentModel, linear_model.LinearIntentModel]:
    near = IntentModel([t for t, _ in examples], [i for _, i in examples])
    return near, linear_model.trained_on(near)


def _best(made: linear_model.LinearIntentModel, near: IntentModel, text: str) -> Intent:
    """The intent of the highest decision value for this text."""
    decided = made.decision(*near.read(text)[1:])
    return made.intents[int(decided.argmax())]


def test_every_example_is_on_its_own_side_of_every_margin() -> None:
    near, made = _trained(EXAMPLES)
    for text, intent in EXAMPLES:
        decided = dict(zip(made.intents, made.decision(*near.read(text)[1:]), strict=True))
        assert decided[intent] > 0, (text, decided)
        assert all(score < 0 for other, score in decided.items() if other != intent), text


def test_a_new_utterance_goes_to_the_intent_whose_words_it_uses() -> None:
    near, made = _trained(EXAMPLES)
    assert _best(made, near, "goodbye now") == "quit"
    assert _best(made, near, "how similar is the desk") == "similarity"
    assert _best(made, near, "label this the tea corner") == "teach"


def test_the_model_is_trained_on_the_vectors_it_reads() -> None:
    """Each training row is exactly the vector `read` gives its example (examples are kept
    side by side by intent, in the order of first appearance)."""
    near, _ = _trained(EXAMPLES)
    starts, columns, values, labels = near.training_rows()
    order = sorted(range(len(EXAMPLES)), key=lambda k: near.intents.index(EXAMPLES[k][1]))
    for row, k in enumerate(order):
        text, intent = EXAMPLES[k]
        assert near.intents[labels[row]] == intent
        span = slice(starts[row], starts[row + 1])
        _, read_columns, read_values = near.read(text)
        trained_as = dict(zip(columns[span].tolist(), values[span].tolist(), strict=True))
        read_as = dict(zip(read_columns.tolist(), read_values.tolist(), strict=True))
        assert trained_as.keys() == read_as.keys()
        assert all(trained_as[c] == pytest.approx(read_as[c], abs=1e-6) for c in read_as)
        assert sum(v * v for v in read_as.values()) == pytest.approx(1.0, abs=1e-5)


def test_a_second_look_at_one_intent_scores_as_the_first() -> None:
    """`score_of` compares with one intent's examples only; it must agree with `read`."""
    near, _ = _trained(EXAMPLES)
    for said in ["call this the tea corner", "bye", "how similar is the desk", "zzz", ""]:
        scores, _, _ = near.read(said)
        for intent in near.intents:
            assert near.score_of(said, intent)[0] == pytest.approx(scores.of(intent), abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(min_value=2, max_value=5), st.integers(min_value=0, max_value=2**16))
def test_separable_intents_are_learned_whatever_the_order(intents: int, seed: int) -> None:
    """Intents with words of their own (w0a, w0b, ... for the first) are separable: the
    trainer must get every example right, whichever order it visits them in."""
    names: list[Intent] = ["teach", "quit", "help", "list", "undo"][:intents]  # type: ignore[assignment]
    examples = [(f"w{k}a w{k}b{j} w{k}c", names[k]) for k in range(intents) for j in range(3)]
    near = IntentModel([t for t, _ in examples], [i for _, i in examples])
    made = linear_model.trained_on(near, seed=seed)
    for text, intent in examples:
        assert _best(made, near, text) == intent


def test_saved_weights_are_used_only_when_their_shapes_fit() -> None:
    intents: tuple[Intent, ...] = ("teach", "quit")
    good = {"weights": np.zeros((5, 2), np.float32), "bias": np.zeros(2, np.float32)}
    assert linear_model.fits(good, features=5, intents=intents)
    assert not linear_model.fits(None, features=5, intents=intents)
    assert not linear_model.fits(good, features=6, intents=intents)
    assert not linear_model.fits({"weights": good["weights"]}, features=5, intents=intents)
    broken = {**good, "bias": np.array([0.0, np.nan], np.float32)}
    assert not linear_model.fits(broken, features=5, intents=intents)


def test_the_cache_gives_back_what_was_saved(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path / "cache"))
    weights, bias = np.arange(6, dtype=np.float32).reshape(3, 2), np.ones(2, np.float32)
    key = weights_cache.key_of(["examples", "settings"])
    assert weights_cache.load(key) is None
    weights_cache.save(key, weights=weights, bias=bias)
    saved = weights_cache.load(key)
    assert saved is not None
    assert np.array_equal(saved["weights"], weights)
    assert np.array_equal(saved["bias"], bias)
    assert [p.name for p in (tmp_path / "cache").iterdir()] == [f"intent-weights-{key}.npz"]


def test_a_key_changes_with_any_part_and_its_order() -> None:
    key = weights_cache.key_of(["a", "b"])
    assert key == weights_cache.key_of(["a", "b"])
    assert key != weights_cache.key_of(["b", "a"])
    assert key != weights_cache.key_of(["ab"])
    assert key != weights_cache.key_of(["a", "b", ""])


def test_a_damaged_cache_file_reads_as_none(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path))
    key = weights_cache.key_of(["x"])
    (tmp_path / f"intent-weights-{key}.npz").write_bytes(b"not a numpy archive")
    assert weights_cache.load(key) is None


def test_an_unwritable_cache_is_no_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = tmp_path / "a file"
    blocked.write_text("in the way")
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(blocked / "cache"))
    weights_cache.save("k", weights=np.zeros((1, 1), np.float32), bias=np.zeros(1, np.float32))
    assert weights_cache.load("k") is None


SMALL_LANGUAGE = """
[[form]]
id = "forget"
intent = "forget"
examples = \"\"\"
forget the [reading desk](name)
please forget [cafe](name)
delete the [library](name)
\"\"\"

[[form]]
id = "quit"
intent = "quit"
examples = \"\"\"
bye
quit now
goodbye robot
\"\"\"
"""
"""A language small enough to build in milliseconds, and none the package ships files for."""


def test_a_second_start_loads_the_weights_and_a_damaged_file_is_trained_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path))
    first = LanguageModel(Description.parse(SMALL_LANGUAGE)).linear
    (saved,) = tmp_path.glob("intent-weights-*.npz")

    def no_training(*_: object, **__: object) -> None:
        raise AssertionError("trained again although the weights were saved")

    with monkeypatch.context() as patch:
        patch.setattr(linear_model, "trained", no_training)
        again = LanguageModel(Description.parse(SMALL_LANGUAGE)).linear
    assert np.array_equal(again.weights, first.weights)
    saved.write_bytes(b"damaged")
    mended = LanguageModel(Description.parse(SMALL_LANGUAGE)).linear
    assert np.allclose(mended.weights, first.weights)
    assert understand("forget the reading desk", names=["reading desk"]).intent == "forget"


def test_a_second_start_loads_the_neighbours_and_a_damaged_file_is_built_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path))
    first = LanguageModel(Description.parse(SMALL_LANGUAGE)).neighbours
    (saved,) = tmp_path.glob("intent-neighbours-*.npz")

    def no_building(*_: object, **__: object) -> None:
        raise AssertionError("built again although the vectors were saved")

    with monkeypatch.context() as patch:
        patch.setattr(IntentModel, "__init__", no_building)
        again = LanguageModel(Description.parse(SMALL_LANGUAGE)).neighbours
    assert again.read("forget the cafe")[0] == first.read("forget the cafe")[0]
    saved.write_bytes(b"damaged")
    mended = LanguageModel(Description.parse(SMALL_LANGUAGE)).neighbours
    assert mended.read("forget the cafe")[0] == first.read("forget the cafe")[0]


def test_the_shipped_files_are_found_before_the_users_cache(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The package's own language never trains on a user's machine: its files ship."""
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path))

    def no_training(*_: object, **__: object) -> None:
        raise AssertionError("trained although the package ships the weights")

    with monkeypatch.context() as patch:
        patch.setattr(linear_model, "trained", no_training)
        patch.setattr(IntentModel, "__init__", no_training)
        model = LanguageModel.shipped()
        assert model.linear.weights.shape[0] == len(model.neighbours.columns)
    assert list(tmp_path.iterdir()) == []


def test_the_neighbours_model_read_back_from_its_arrays_scores_exactly_as_built(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A chat that loads the vectors from the cache must answer as one that built them."""
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path / "cache"))
    built = IntentModel([t for t, _ in EXAMPLES], [i for _, i in EXAMPLES])
    weights_cache.save_arrays("intent-neighbours", "k", built.arrays())
    saved = weights_cache.load_arrays("intent-neighbours", "k")
    assert saved is not None
    loaded = IntentModel.from_arrays(saved)
    for said in ["call this the tea corner", "bye", "how similar is the desk", "zzz", ""]:
        scores, columns, unit = built.read(said)
        again, columns_again, unit_again = loaded.read(said)
        assert again == scores
        assert np.array_equal(columns, columns_again)
        assert np.array_equal(unit, unit_again)
        assert loaded.knows_a_word(said) == built.knows_a_word(said)


def test_arrays_that_describe_no_model_are_refused() -> None:
    built = IntentModel([t for t, _ in EXAMPLES], [i for _, i in EXAMPLES])
    damaged = {**built.arrays(), "rows": built.arrays()["rows"][:-1]}
    with pytest.raises(ValueError, match="inconsistent"):
        IntentModel.from_arrays(damaged)
    with pytest.raises(ValueError, match="not an intent"):
        IntentModel.from_arrays({**built.arrays(), "intents": np.array(["teach", "fly"])})


def test_the_cache_keeps_only_the_newest_files_of_a_kind(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Each new language or version writes a new file: old ones must not pile up."""
    monkeypatch.setenv("SCENECHAT_CACHE_DIR", str(tmp_path))
    weights = np.zeros((2, 3), dtype=np.float32)
    for k in range(weights_cache.KEPT_PER_KIND + 2):
        weights_cache.save(f"key{k}", weights=weights, bias=weights[0])
        os.utime(tmp_path / f"intent-weights-key{k}.npz", (1_000 + k, 1_000 + k))
    weights_cache.save_arrays("intent-neighbours", "other", {"a": weights})
    kept = sorted(p.name for p in tmp_path.glob("intent-weights-*.npz"))
    newest = range(2, weights_cache.KEPT_PER_KIND + 2)
    assert kept == [f"intent-weights-key{k}.npz" for k in newest]
    assert (tmp_path / "intent-neighbours-other.npz").exists()  # another kind is left alone
