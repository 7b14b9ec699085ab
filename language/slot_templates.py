"""Slot templates: each example of the language, its slots cut out, as a regular expression.

"forget the [cafe](name)" becomes the template `forget (the) {name}`: articles optional,
anything before it allowed ("ok robot, could you forget the cafe"). A template keeps its
expression's source and compiles it the first time an utterance has all its own words; the
warm-up thread compiles the rest (`Templates.compile_all`). `match_templates` matches them
against an utterance: the template that matches with the most of its own words wins; its free
slots (names, object phrases) are cut from the typed text as slot_spans.py says, the others
(places, directions, numbers) are read as their vocabulary's values.
"""

from __future__ import annotations

import re
import time
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from scenechat.language.description import FREE_SLOTS, Form
from scenechat.language.slot_spans import (
    ARTICLES,
    DEMONSTRATIVES,
    NEVER_FIRST_IN_A_NAME,
    PHRASE_WORDS,
    before_a_clause,
    trimmed,
)
from scenechat.language.slot_values import SLOT_PATTERNS, word_slot
from scenechat.language.wording import Wording, words_of

TAIL = "tail"
TAIL_INTENTS = frozenset({"edit"})
MAX_TAIL_WORDS = 3


@dataclass(frozen=True, slots=True)
class Template:
    form: Form
    source: str
    """The regular expression, compiled the first time an utterance has all the `needs`: of
    8,000 templates a conversation tries a few hundred, so the rest are never compiled."""
    literal_words: int
    needs: frozenset[str]
    """Its own words: a template is tried only on an utterance that has them all."""


INDEFINITE = ("a", "an", "another", "some", "one more")
DEFINITE = ("the", "my", "our", "your", "this", "that", "these", "those")
_ANY_ARTICLE = r"(?:(?:a|an|the|my|our|your) )?"
_NO_ARTICLE = "(?!(?:" + "|".join((*INDEFINITE, *DEFINITE)) + r") \S)"
"""No article before a slot's first word; a last word spelt like one is an object ("next to
A")."""
STRICT_ARTICLES = frozenset({"edit"})
"""Intents whose articles mean something: "put a cup on B" adds one, "put the cup on B"
moves the one there. Elsewhere any article stands for any other."""


def _article(word: str, *, strict: bool) -> str:
    if not strict:
        return _ANY_ARTICLE
    kind = INDEFINITE if word in INDEFINITE else DEFINITE
    return "(?:" + "|".join(re.escape(a) for a in kind) + ") "


def _template_source(form: Form, marked: str) -> tuple[str, int, frozenset[str]] | None:
    """An example's template as regular-expression source, with its number of own words and
    those words (compiled only once per distinct source: many examples share one)."""
    strict = form.intent in STRICT_ARTICLES
    pieces: list[str] = [r"(?:.+? )?"]  # anything before: greetings, "could you", ...
    literal = 0
    needs: set[str] = set()
    seen: set[str] = set()
    ends_free = False
    for chunk in re.split(r"(\[[^\]]+\]\([a-z_]+\))", marked):
        slot = re.fullmatch(r"\[[^\]]+\]\((?P<slot>[a-z_]+)\)", chunk)
        if slot is not None:
            name = slot["slot"]
            if name in seen:
                return None
            seen.add(name)
            body = SLOT_PATTERNS.get(name, r".+?")
            guard = _NO_ARTICLE if strict and name in FREE_SLOTS else ""
            if not strict and name in FREE_SLOTS and pieces[-1] != _ANY_ARTICLE:
                guard = _ANY_ARTICLE  # "call the study corner ...": never part of the name
            pieces.append(rf"{guard}(?P<{name}>{body}) ")
            ends_free = name in FREE_SLOTS
            continue
        for word in words_of(chunk, language=frozenset(), fix=False).words:
            if (
                word.text in ARTICLES
                or word.text in INDEFINITE
                or (strict and word.text in DEMONSTRATIVES)
            ):
                pieces.append(_article(word.text, strict=strict))
            elif word.text != "please":
                pieces.append(re.escape(word.text) + " ")
                literal += 1
                needs.add(word.text)
                ends_free = False
    if literal == 0 and not seen:
        return None  # neither a word of its own nor a slot ("please", "?"): it matches anything
    if form.intent in TAIL_INTENTS and not ends_free:
        pieces.append(rf"(?P<{TAIL}>(?:\S+ ){{1,{MAX_TAIL_WORDS}}})?")
    return "".join(pieces), literal, frozenset(needs)


class Templates:
    """Every intent's templates, the most specific first. Each expression is compiled the first
    time an utterance is tried against it, and kept here."""

    def __init__(self, forms: Sequence[Form], *, made: Sequence[Template] | None = None) -> None:
        """The templates of `forms`' examples, or the `made` ones (as `arrays` kept them)."""
        templates = _made(forms) if made is None else list(made)
        self.by_intent: dict[str, IntentTemplates] = _by_intent(templates)
        self._patterns: dict[str, re.Pattern[str]] = {}

    def arrays(self) -> dict[str, npt.NDArray[Any]]:
        """The templates as plain arrays (what `from_arrays` reads back, in milliseconds
        rather than the seconds making them from the examples takes)."""
        made = [t for known in self.by_intent.values() for t in known.ordered]
        return {
            "form": np.array([t.form.id for t in made], dtype=str),
            "source": np.array([t.source for t in made], dtype=str),
            "literal": np.array([t.literal_words for t in made], dtype=np.int64),
            "needs": np.array([" ".join(sorted(t.needs)) for t in made], dtype=str),
        }

    @classmethod
    def from_arrays(cls, forms: Sequence[Form], saved: Mapping[str, npt.NDArray[Any]]) -> Templates:
        by_id = {form.id: form for form in forms}
        made = [
            Template(by_id[str(f)], str(source), int(literal), frozenset(str(needs).split()))
            for f, source, literal, needs in zip(
                saved["form"], saved["source"], saved["literal"], saved["needs"], strict=True
            )
        ]
        return cls(forms, made=made)

    def get(self, intent: str) -> IntentTemplates | None:
        return self.by_intent.get(intent)

    def pattern(self, template: Template) -> re.Pattern[str]:
        found = self._patterns.get(template.source)
        if found is None:  # two threads may both compile it: the same expression either way
            found = self._patterns[template.source] = re.compile(template.source)
        return found

    def compile_all(self) -> None:
        """Compile every template's expression ahead of need (the warm-up thread does this once
        the reader can answer: an utterance typed meanwhile compiles the few it needs). It
        pauses every few templates, so that the conversation's own thread (and rerun's import)
        are never kept waiting for the interpreter lock by this work nobody waits for."""
        for known in self.by_intent.values():
            for k, template in enumerate(known.ordered):
                self.pattern(template)
                if k % COMPILED_BETWEEN_PAUSES == 0:
                    time.sleep(COMPILE_PAUSE_S)


COMPILED_BETWEEN_PAUSES = 10
COMPILE_PAUSE_S = 0.002


@dataclass(frozen=True, slots=True)
class IntentTemplates:
    """One intent's templates, most specific first, indexed by the rarest word each needs:
    an utterance is tried against the few whose key word it has, not against them all."""

    ordered: tuple[Template, ...]
    by_word: Mapping[str, tuple[int, ...]]
    keyless: tuple[int, ...]

    def candidates(self, present: frozenset[str]) -> list[Template]:
        picks = set(self.keyless)
        for word in present:
            picks.update(self.by_word.get(word, ()))
        return [self.ordered[k] for k in sorted(picks)]


def _indexed(ordered: list[Template]) -> IntentTemplates:
    frequency = Counter(word for made in ordered for word in made.needs)
    by_word: dict[str, list[int]] = {}
    keyless = []
    for k, made in enumerate(ordered):
        if made.needs:
            key = min(made.needs, key=lambda word: (frequency[word], word))
            by_word.setdefault(key, []).append(k)
        else:
            keyless.append(k)
    return IntentTemplates(
        tuple(ordered), {w: tuple(ks) for w, ks in by_word.items()}, tuple(keyless)
    )


def _made(forms: Sequence[Form]) -> list[Template]:
    found: dict[tuple[str, str], Template] = {}
    for form in forms:
        for example in form.examples:
            source = _template_source(form, example.marked)
            if source is not None and (form.id, source[0]) not in found:
                pattern, literal, needs = source
                found[(form.id, pattern)] = Template(form, pattern, literal, needs)
    return list(found.values())


def _by_intent(templates: Sequence[Template]) -> dict[str, IntentTemplates]:
    by_intent: dict[str, list[Template]] = {}
    for made in sorted(templates, key=lambda t: -t.literal_words):
        by_intent.setdefault(made.form.intent, []).append(made)
    return {intent: _indexed(made) for intent, made in by_intent.items()}


OBJECT_SLOTS = frozenset({"object", "landmark"})
TAIL_COST = 0.5
"""An edit may end in a few words its template does not have ("move C right again", "shift
C2 back a little bit"); each costs the template this much of its fit."""
LEAST_FIT = -1.5
"""A template reading whose free slots swallowed this many more words of the language than
the template has of its own ("how similar is this to" read as a scene "similar is this
to") is no reading."""
SWALLOWED_COST = 0.75
"""What a word of the language inside a name or object phrase costs a template's fit."""
NAME_SLOTS = frozenset({"name", "other", "new_name"})


@dataclass(frozen=True, slots=True)
class TemplateMatch:
    """What a template matched: the form, its slots, and how much of the utterance it explained."""

    form: Form
    slots: Mapping[str, Any]
    literal_words: int
    fit: float
    """Its own words, less the language's words its free slots swallowed: the best fit wins."""
    slot_words: frozenset[int] = frozenset()
    """The utterance's words (by index) inside names and object phrases: never corrected."""


def match_templates(
    wording: Wording,
    intents: Sequence[str],
    *,
    language: frozenset[str],
    templates: Templates,
    things: frozenset[str],
) -> dict[str, TemplateMatch]:
    """For each of `intents`, the best template reading of the utterance (if any matched):
    the one with most of its own words, less the `language` words its free slots took."""
    kept = [i for i, w in enumerate(wording.words) if w.text != "please"]
    text = " ".join(wording.words[i].text for i in kept) + " "
    starts = _word_starts(text)
    present = frozenset(text.split())
    best: dict[str, TemplateMatch] = {}
    for intent in intents:
        known = templates.get(intent)
        reading = _best_match(
            wording,
            known.candidates(present) if known is not None else [],
            text,
            starts,
            kept,
            present=present,
            language=language,
            templates=templates,
            objects=things,
        )
        if reading is not None:
            best[intent] = reading
    return best


def _best_match(
    wording: Wording,
    candidates: Sequence[Template],
    text: str,
    starts: list[int],
    kept: list[int],
    *,
    present: frozenset[str],
    language: frozenset[str],
    templates: Templates,
    objects: frozenset[str],
) -> TemplateMatch | None:
    best: TemplateMatch | None = None
    for template in candidates:
        if best is not None and best.fit >= template.literal_words:
            break  # most specific first: no later template can fit better
        if not template.needs <= present:
            continue
        match = templates.pattern(template).fullmatch(text)
        if match is None:
            continue
        slots = _slots(wording, match, starts, kept)
        if slots is None:
            continue
        inside = frozenset(
            kept[k]
            for name, value in match.groupdict().items()
            if value is not None and name in FREE_SLOTS
            for k in range(starts.index(match.start(name)), starts.index(match.start(name))
                           + value.count(" ") + 1)
        )  # fmt: skip
        groups = match.groupdict()
        swallowed = sum(
            word in language
            and word not in ARTICLES
            and not (name in OBJECT_SLOTS and (word in objects or word in PHRASE_WORDS))
            for name in FREE_SLOTS & slots.keys()
            for word in str(slots[name]).casefold().split()
        )  # what the slot kept, not what its clause's comma cut off; an object word in an
        # object phrase is where it belongs
        fit = template.literal_words - SWALLOWED_COST * swallowed
        fit -= TAIL_COST * len((groups.get(TAIL) or "").split())
        if fit < LEAST_FIT:
            continue
        if best is None or fit > best.fit:
            fixed = template.form.fixed
            best = TemplateMatch(
                template.form, {**fixed, **slots}, template.literal_words, fit, inside
            )
    return best


def _word_starts(text: str) -> list[int]:
    return [m.start() for m in re.finditer(r"\S+", text)]


def _slots(
    wording: Wording, match: re.Match[str], starts: list[int], kept: list[int]
) -> dict[str, Any] | None:
    slots: dict[str, Any] = {}
    for name, value in match.groupdict().items():
        if value is None or name == TAIL:
            continue
        if name in FREE_SLOTS:
            first = starts.index(match.start(name))
            last = first + value.count(" ")
            indices = kept[first : last + 1]
            if name in NAME_SLOTS:
                indices = before_a_clause(wording, indices)
            cut = trimmed(wording, indices, pointing=name in OBJECT_SLOTS)
            if cut is None or (
                name in NAME_SLOTS and cut.split()[0].casefold() in NEVER_FIRST_IN_A_NAME
            ):
                return None
            slots[name] = cut
        else:
            slots.update(word_slot(name, value))
    return slots
