"""What the reader compares with: the intent model, the language's words, stand-ins.

Built from language.toml once per process (a few tens of milliseconds, `warm_up` does it on
a background thread at start). Learned scene names, object words and numbers become
stand-in words on both sides, so "delete the breakfast table" (a scene the robot knows) and
"delete the red mug" (an object) look like what they are, whatever the names.
"""

from __future__ import annotations

import hashlib
import sys
import threading
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cache, lru_cache
from pathlib import Path

from scenechat.grounding.referring import RELATION_PHRASES
from scenechat.language import linear_model, weights_cache
from scenechat.language.description import FREE_SLOTS, Example, forms, language_text, things
from scenechat.language.intent_model import IntentModel, Scores
from scenechat.language.request import Intent
from scenechat.language.slot_templates import ARTICLES
from scenechat.language.slot_values import DIRECTIONS, NUMBERS
from scenechat.language.wording import Wording, words_of

SCENE, THING, NUMBER = "xscene", "xthing", "xnumber"


@dataclass(frozen=True, slots=True)
class Names:
    by_first: dict[str, tuple[tuple[int, frozenset[tuple[str, ...]]], ...]]
    """By first word: the lengths of the names it starts, longest first, each with the names
    of that length (a lookup per length, however many names share the word)."""
    words: frozenset[str]
    folded: dict[str, str]
    folded_names: tuple[str, ...]
    spelt_close: dict[str, bool] = field(default_factory=dict, compare=False)
    """Phrases already looked for among the names, and whether one was spelt close."""
    kept_with: dict[frozenset[str], frozenset[str]] = field(default_factory=dict, compare=False)

    def longest_at(self, words: Sequence[str], start: int) -> int:
        """How many words the longest learned name starting at `words[start]` has (0: none)."""
        for length, names in self.by_first.get(words[start], ()):
            if tuple(words[start : start + length]) in names:
                return length
        return 0

    def kept(self, things: frozenset[str]) -> frozenset[str]:
        """The names' words, `things` and the words people wrote in examples of what the robot
        does not do: never typo-corrected (made once per pair)."""
        if things not in self.kept_with:
            self.kept_with[things] = things | self.words | other_words()
        return self.kept_with[things]


@lru_cache(maxsize=4)
def name_index(names: tuple[str, ...]) -> Names:
    """Learned names as word sequences, by their first word, longest first."""
    index: dict[str, dict[int, set[tuple[str, ...]]]] = {}
    name_words: set[str] = set()
    for name in names:
        words = tuple(w.text for w in words_of(name, language=frozenset(), fix=False).words)
        if words:
            index.setdefault(words[0], {}).setdefault(len(words), set()).add(words)
            name_words.update(words)
    return Names(
        {first: _longest_first(by_length) for first, by_length in index.items()},
        frozenset(name_words),
        {name.casefold(): name for name in names},
        tuple(name.casefold() for name in names),
    )


def _longest_first(
    by_length: dict[int, set[tuple[str, ...]]],
) -> tuple[tuple[int, frozenset[tuple[str, ...]]], ...]:
    return tuple((n, frozenset(seqs)) for n, seqs in sorted(by_length.items(), reverse=True))


def delexicalised(
    wording: Wording,
    known: Names,
    things: frozenset[str],
    *,
    names_at: frozenset[int] = frozenset(),
) -> str:
    """The plain words with learned names, object words and numbers as stand-in words; the words
    at `names_at` (a name a template found, maybe new) as one name stand-in."""
    words = [w.text for w in wording.words]
    out, i = [], 0
    while i < len(words):
        if i in names_at:
            out.append(SCENE)
            while i in names_at:
                i += 1
            continue
        length = known.longest_at(words, i)
        if length:
            out.append(SCENE)
            i += length
            continue
        word = words[i]
        thing = word in things and word not in NOT_THINGS
        out.append(NUMBER if _is_number(word) else THING if thing else word)
        i += 1
    return " ".join(out)


NOT_THINGS = ARTICLES | frozenset(
    [
        "i",
        "it",
        "is",
        "on",
        "in",
        "to",
        "of",
        "by",
        "at",
        "me",
        "my",
        "us",
        "we",
        "as",
        "or",
        "and",
        "be",
        "so",
        "do",
        "no",
        "ok",
    ]
)
"""Words never taken for an object, whatever an object is called: "put a cup on A" has an
object called "A", yet "a" is still an article."""


def _is_number(word: str) -> bool:
    return word.replace(".", "", 1).isdigit()


def _training_texts(example: Example) -> list[str]:
    """An example as the model sees it: as written, and with its names as stand-in words."""
    plain = words_of(example.text, language=frozenset(), fix=False)
    raw = " ".join(
        NUMBER if _is_number(w.text) else THING if w.text in things() else w.text
        for w in plain.words
    )
    marked = example.marked
    for slot, value in example.slots:
        if slot in FREE_SLOTS - {"object", "landmark"}:
            marked = marked.replace(f"[{value}]({slot})", SCENE, 1)
        elif slot in ("object", "landmark") and len(value.split()) == 1:
            marked = marked.replace(f"[{value}]({slot})", THING, 1)
    delexical = words_of(_unmarked(marked), language=frozenset(), fix=False)
    placed = " ".join(
        NUMBER if _is_number(w.text) else THING if w.text in things() else w.text
        for w in delexical.words
    )
    return [raw] if placed == raw else [raw, placed]


def _unmarked(marked: str) -> str:
    from scenechat.language.description import example  # noqa: PLC0415 - the one parser of marks

    return example(marked).text


_BUILDING = threading.Lock()


def model() -> IntentModel:
    """The intent model, built once (a second caller waits for the first to finish)."""
    with _BUILDING:
        return _built_model()


@cache
def _training_pairs() -> tuple[tuple[str, Intent], ...]:
    return tuple(
        (text, form.intent)
        for form in forms()
        for ex in form.examples
        for text in _training_texts(ex)
    )


@cache
def _built_model() -> IntentModel:
    """Loaded from the cache when built before from exactly this language and this code."""
    saved = weights_cache.load_arrays("intent-neighbours", _model_key())
    if saved is not None:
        try:
            return IntentModel.from_arrays(saved)
        except (KeyError, ValueError, IndexError):
            pass  # damaged or of another shape: build it again
    pairs = _training_pairs()
    made = IntentModel([t for t, _ in pairs], [i for _, i in pairs])
    weights_cache.save_arrays("intent-neighbours", _model_key(), made.arrays())
    return made


def _digest(source: Path) -> str:
    return hashlib.sha256(source.read_bytes()).hexdigest()


@cache
def _model_key() -> str:
    """A hash of what the vectors are made from: the language's text, and the code and
    settings that turn it into vectors (a changed line in either builds them again)."""
    from scenechat.language import description as language  # noqa: PLC0415
    from scenechat.language import intent_model, wording  # noqa: PLC0415

    modules = (intent_model, language, wording, sys.modules[__name__])
    sources = [_digest(Path(module.__file__ or "")) for module in modules]
    settings = [intent_model.CHAR_GRAMS, intent_model.COMMON_SHARE, intent_model.WORD_WEIGHT,
                intent_model.NEIGHBOUR_SHARE]  # fmt: skip
    return weights_cache.key_of([language_text(), *sources, repr(settings)])


LINEAR_WEIGHT = 0.4
"""How much the linear model's decision value adds to the neighbours' cosine."""


def intent_scores(plain: str) -> Scores:
    """Every intent's score for a delexicalised utterance: how near its examples are, plus
    how far the linear model puts it on the intent's side of the margin."""
    near, columns, values = model().read(plain)
    if len(columns) == 0:
        return near  # no word or spelling the language has: nothing for either to go on
    separating = linear()
    decision = separating.decision(columns, values).tolist()
    decided = dict(zip(separating.intents, decision, strict=True))
    mixed = [(intent, score + LINEAR_WEIGHT * decided[intent]) for intent, score in near.ranked]
    return Scores(tuple(sorted(mixed, key=lambda item: -item[1])))


def intent_score(plain: str, intent: Intent) -> float:
    """One intent's score as `intent_scores` gives it, at a fraction of the cost."""
    near, columns, values = model().score_of(plain, intent)
    if len(columns) == 0:
        return near
    separating = linear()
    return near + LINEAR_WEIGHT * separating.decision_of(columns, values, intent)


def linear() -> linear_model.LinearIntentModel:
    """The linear intent model, trained once on the neighbours' vectors."""
    with _BUILDING:
        return _trained_linear()


def trained_keys() -> dict[str, str]:
    """The cache keys of the trained files this language and this code need, by kind."""
    return {"intent-neighbours": _model_key(), "intent-weights": _linear_key()}


def _linear_key() -> str:
    return weights_cache.key_of(
        [repr(linear_model.SETTINGS), _model_key(), _digest(Path(linear_model.__file__))]
    )


@cache
def _trained_linear() -> linear_model.LinearIntentModel:
    """Loaded from the cache when trained before on exactly these examples and features."""
    near = _built_model()
    key = _linear_key()
    saved = weights_cache.load(key)
    if linear_model.fits(saved, features=len(near.columns), intents=near.intents):
        return linear_model.LinearIntentModel(near.intents, saved["weights"], saved["bias"])
    made = linear_model.trained_on(near)
    weights_cache.save(key, weights=made.weights, bias=made.bias)
    return made


@cache
def language() -> frozenset[str]:
    """The words of the language, what typos are fixed to: every word outside the slots of at
    least two examples (so a typo written into one example is not taken for a word), and the
    places, directions and numbers slots are read in."""
    counts: Counter[str] = Counter()
    for form in forms():
        if form.intent == "out_of_domain":
            continue  # not the language's words: "how much is a desk" must not fix "dsk"
        for ex in form.examples:
            outside = ex.marked
            for slot, value in ex.slots:
                outside = outside.replace(f"[{value}]({slot})", " ")
            counts.update(w.text for w in words_of(outside, language=frozenset(), fix=False).words)
    words = {w for w, n in counts.items() if n >= 2 and not _slip_of_a_commoner(w, counts)}
    vocabulary = " ".join([*(p for p, _ in RELATION_PHRASES), *DIRECTIONS, *NUMBERS])
    words.update(vocabulary.split())
    words -= things()  # "nook" is no typo of "book": a misspelt thing is found on the table
    return frozenset(w for w in words if w.isalpha() and w not in (SCENE, THING)) | ARTICLES


@cache
def other_words() -> frozenset[str]:
    """Words written at least twice in the out-of-domain examples and not of the language:
    English the robot has no use for, but no typo either ("were" is not "where", "year" not
    "yea"); a typo is rarely written the same way twice."""
    counts: Counter[str] = Counter()
    for form in forms():
        if form.intent == "out_of_domain":
            for ex in form.examples:
                plain = words_of(ex.text, language=frozenset(), fix=False)
                counts.update(w.text for w in plain.words)
    words = {w for w, n in counts.items() if n >= 2 and w.isalpha()} - language()
    return frozenset(words - _slips_of(language()))


def _slips_of(words: frozenset[str]) -> set[str]:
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


def _slip_of_a_commoner(word: str, counts: Counter[str]) -> bool:
    from rapidfuzz import process  # noqa: PLC0415 - with the language, on the warm-up thread
    from rapidfuzz.distance import OSA  # noqa: PLC0415

    common = [w for w, n in counts.items() if n >= TYPO_RARITY * counts[word]]
    return any(
        _inner_slip(word, str(other))
        for other, _, _ in process.extract(word, common, scorer=OSA.distance, score_cutoff=2)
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


def warm_up() -> threading.Thread:
    """Build the model and the templates on a background thread while the person reads the
    first prompt, so that neither the prompt nor (usually) the first utterance waits; then
    compile the templates' expressions, which an utterance does not wait for."""
    from scenechat.language.slot_templates import compile_all, templates  # noqa: PLC0415

    def build() -> None:
        model()
        linear()
        intent_score("x", "teach")
        language()
        other_words()
        templates()
        compile_all()

    worker = threading.Thread(target=build, name="scenechat-language", daemon=True)
    worker.start()
    return worker
