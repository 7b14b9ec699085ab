"""Everything the reader compares with, built from one language description and owned by one
object: the language's own words (what typos are fixed to), the English it has no use for,
the intent model (nearest examples and a linear model over the same vectors) and the slot
templates.

Each part is built the first time it is needed, under the model's own lock, so a warm-up
thread and an utterance typed at once never build anything twice. The trained parts are loaded
from the files the package ships (`python -m scenechat.language train`) when they are of this
language, else built and kept in the user's cache.
"""

from __future__ import annotations

import hashlib
import sys
import threading
from collections import Counter
from functools import cached_property
from pathlib import Path

import numpy as np

from scenechat.grounding import RELATION_PHRASES
from scenechat.language import (
    intent_model,
    linear_model,
    slot_spans,
    slot_templates,
    slot_values,
    weights_cache,
    wording,
)
from scenechat.language.description import Description
from scenechat.language.intent_model import IntentModel, Scores
from scenechat.language.request import Intent
from scenechat.language.slips import slip_of_a_commoner, slips_of
from scenechat.language.slot_spans import ARTICLES
from scenechat.language.slot_templates import Templates
from scenechat.language.slot_values import DIRECTIONS, NUMBERS
from scenechat.language.stand_ins import SCENE, THING, training_texts
from scenechat.language.wording import words_of


class LanguageModel:
    """The built language: words, intent model and templates of one `Description`."""

    def __init__(self, description: Description, *, linear_weight: float = 0.4) -> None:
        """`linear_weight`: how much the linear model's decision value adds to the
        neighbours' cosine (the reader's settings)."""
        self.description = description
        self.linear_weight = linear_weight
        self._lock = threading.RLock()

    @classmethod
    def shipped(cls, *, linear_weight: float = 0.4) -> LanguageModel:
        return cls(Description.shipped(), linear_weight=linear_weight)

    @property
    def things(self) -> frozenset[str]:
        return self.description.things

    # -- words -----------------------------------------------------------------------------
    @cached_property
    def vocabulary(self) -> frozenset[str]:
        """The words of the language, what typos are fixed to (see `_vocabulary`)."""
        return self._words[0]

    @cached_property
    def _words(self) -> tuple[frozenset[str], frozenset[str]]:
        """(vocabulary, other words), loaded when made before from exactly this language."""
        with self._lock:
            saved = weights_cache.load_arrays("language-words", self.neighbours_key)
            if saved is not None and {"vocabulary", "other"} <= saved.keys():
                return frozenset(map(str, saved["vocabulary"])), frozenset(map(str, saved["other"]))
            vocabulary = self._vocabulary()
            other = self._other_words(vocabulary)
            arrays = {"vocabulary": np.array(sorted(vocabulary), dtype=str),
                      "other": np.array(sorted(other), dtype=str)}  # fmt: skip
            weights_cache.save_arrays("language-words", self.neighbours_key, arrays)
            return vocabulary, other

    def _vocabulary(self) -> frozenset[str]:
        """Every word outside the slots of at least two examples (so a typo written into one
        example is not taken for a word), and the places, directions and numbers slots are
        read in."""
        counts: Counter[str] = Counter()
        for form in self.description.forms:
            if form.intent == "out_of_domain":
                continue  # not the language's words: "how much is a desk" must not fix "dsk"
            for ex in form.examples:
                outside = ex.marked
                for slot, value in ex.slots:
                    outside = outside.replace(f"[{value}]({slot})", " ")
                plain = words_of(outside, language=frozenset(), fix=False)
                counts.update(w.text for w in plain.words)
        words = {w for w, n in counts.items() if n >= 2 and not slip_of_a_commoner(w, counts)}
        spoken = " ".join([*(p for p, _ in RELATION_PHRASES), *DIRECTIONS, *NUMBERS])
        words.update(spoken.split())
        words -= self.things  # "nook" is no typo of "book": a misspelt thing is on the table
        kept = frozenset(w for w in words if w.isalpha() and w not in (SCENE, THING))
        return kept | ARTICLES

    @cached_property
    def ordered_vocabulary(self) -> tuple[str, ...]:
        """The vocabulary in one fixed order: a typo is read the same way on every run."""
        return wording.in_order(self.vocabulary)

    @cached_property
    def other_words(self) -> frozenset[str]:
        """Words written at least twice in the out-of-domain examples and not of the language:
        English the robot has no use for, but no typo either ("were" is not "where"); a typo
        is rarely written the same way twice."""
        return self._words[1]

    def _other_words(self, vocabulary: frozenset[str]) -> frozenset[str]:
        counts: Counter[str] = Counter()
        for form in self.description.forms:
            if form.intent == "out_of_domain":
                for ex in form.examples:
                    plain = words_of(ex.text, language=frozenset(), fix=False)
                    counts.update(w.text for w in plain.words)
        words = {w for w, n in counts.items() if n >= 2 and w.isalpha()} - vocabulary
        return frozenset(words - slips_of(vocabulary))

    # -- intents ---------------------------------------------------------------------------
    @cached_property
    def neighbours(self) -> IntentModel:
        """The nearest-examples model, loaded when built before from exactly this language."""
        with self._lock:
            saved = weights_cache.load_arrays("intent-neighbours", self.neighbours_key)
            if saved is not None:
                try:
                    return IntentModel.from_arrays(saved)
                except (KeyError, ValueError, IndexError):
                    pass  # damaged or of another shape: build it again
            pairs = [
                (text, form.intent)
                for form in self.description.forms
                for ex in form.examples
                for text in training_texts(ex, things=self.things)
            ]
            made = IntentModel([t for t, _ in pairs], [i for _, i in pairs])
            weights_cache.save_arrays("intent-neighbours", self.neighbours_key, made.arrays())
            return made

    @cached_property
    def linear(self) -> linear_model.LinearIntentModel:
        """The linear model, trained once on the neighbours' vectors (or loaded)."""
        with self._lock:
            near = self.neighbours
            saved = weights_cache.load(self.linear_key)
            if linear_model.fits(saved, features=len(near.columns), intents=near.intents):
                return linear_model.LinearIntentModel(near.intents, saved["weights"], saved["bias"])
            made = linear_model.trained_on(near)
            weights_cache.save(self.linear_key, weights=made.weights, bias=made.bias)
            return made

    @cached_property
    def neighbours_key(self) -> str:
        """A hash of what the vectors are made from: the language's text, and the code and
        settings that turn it into vectors (a changed line in either builds them again)."""
        modules = (intent_model, sys.modules[Description.__module__], wording)
        sources = [_digest(Path(module.__file__ or "")) for module in modules]
        for made_by in (training_texts, slips_of):  # the stand-ins, and the slips of words
            sources.append(_digest(Path(sys.modules[made_by.__module__].__file__ or "")))
        settings = [intent_model.CHAR_GRAMS, intent_model.COMMON_SHARE, intent_model.WORD_WEIGHT,
                    intent_model.NEIGHBOUR_SHARE]  # fmt: skip
        return weights_cache.key_of([self.description.text, *sources, repr(settings)])

    @cached_property
    def linear_key(self) -> str:
        return weights_cache.key_of(
            [repr(linear_model.SETTINGS), self.neighbours_key, _digest(Path(linear_model.__file__))]
        )

    def trained_keys(self) -> dict[str, str]:
        """The keys of the trained files this language and this code need, by kind."""
        return {
            "intent-neighbours": self.neighbours_key,
            "intent-weights": self.linear_key,
            "language-words": self.neighbours_key,
            "slot-templates": self.templates_key,
        }

    def intent_scores(self, plain: str) -> Scores:
        """Every intent's score for a delexicalised utterance: how near its examples are,
        plus how far the linear model puts it on the intent's side of the margin."""
        near, columns, values = self.neighbours.read(plain)
        if len(columns) == 0:
            return near  # no word or spelling the language has: nothing for either to go on
        separating = self.linear
        decision = separating.decision(columns, values).tolist()
        decided = dict(zip(separating.intents, decision, strict=True))
        weight = self.linear_weight
        mixed = [(intent, score + weight * decided[intent]) for intent, score in near.ranked]
        return Scores(tuple(sorted(mixed, key=lambda item: -item[1])))

    def intent_score(self, plain: str, intent: Intent) -> float:
        """One intent's score as `intent_scores` gives it, at a fraction of the cost."""
        near, columns, values = self.neighbours.score_of(plain, intent)
        if len(columns) == 0:
            return near
        return near + self.linear_weight * self.linear.decision_of(columns, values, intent)

    # -- slots -----------------------------------------------------------------------------
    @cached_property
    def templates(self) -> Templates:
        """The slot templates, loaded when made before from exactly this language."""
        with self._lock:
            saved = weights_cache.load_arrays("slot-templates", self.templates_key)
            if saved is not None:
                try:
                    return Templates.from_arrays(self.description.outline, saved)
                except (KeyError, ValueError):
                    pass  # damaged or of another language: made again
            made = Templates(self.description.forms)
            weights_cache.save_arrays("slot-templates", self.templates_key, made.arrays())
            return made

    @cached_property
    def templates_key(self) -> str:
        modules = (slot_templates, slot_values, slot_spans)
        sources = [_digest(Path(module.__file__ or "")) for module in modules]
        return weights_cache.key_of([self.neighbours_key, *sources])

    def build(self) -> None:
        """Everything built now (the warm-up thread, and `train`), the templates' expressions
        last: nothing waits for those."""
        _ = self.neighbours, self.linear, self.vocabulary, self.ordered_vocabulary
        _ = self.other_words
        self.intent_score("x", "teach")
        self.templates.compile_all()


def _digest(source: Path) -> str:
    return hashlib.sha256(source.read_bytes()).hexdigest()
