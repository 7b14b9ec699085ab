"""The reader: from a line of text to the request it most likely makes.

Three steps, each over one built language (`LanguageModel`):
1. the words (wording.py): lower case, contractions spelt out, fillers and repeated words
   dropped, homophones a recogniser writes put right, typos in the language's own words fixed
   (slips of the fingers, never one real word into another), every word still pointing at
   what was typed;
2. the intent: how near the nearest examples are plus how far a linear model puts the
   utterance on each intent's side, with learned scene names, object words and numbers as
   stand-in words, so "delete the breakfast table" (a scene) and "delete the red mug" (an
   object) look like what they are;
3. the slots: the best template of each likely intent, a matching template also counting for
   its intent; what the slots name is resolved against the learned scenes and the things a
   table holds (slot_grounding.py).
A long message is read clause by clause too, and an object said first and pointed back at
("glass C - put it next to the plate") is put in its place. The result carries a confidence;
the dialogue asks instead of acting below the settings' `ask_below`.

A `Reader` owns everything it builds: the language model, the index of learned names (which
grows with the memory), and its settings. `default_reader()` is the package's one reader,
built once per process, which the chat, the scripts and the tests share.
"""

from __future__ import annotations

import math
import re
import threading
from collections.abc import Iterable, Sequence
from dataclasses import replace
from functools import cache

from scenechat.grounding import parse_object_phrase
from scenechat.language.english import english_words
from scenechat.language.intent_model import Scores
from scenechat.language.language_model import LanguageModel
from scenechat.language.name_index import Names
from scenechat.language.request import INTENTS, Intent, Request
from scenechat.language.settings import ReaderSettings
from scenechat.language.slot_grounding import grounded, names_a_thing
from scenechat.language.slot_templates import TemplateMatch, match_templates
from scenechat.language.stand_ins import THING, delexicalised
from scenechat.language.understanding import (
    ABOUT_OBJECTS,
    NAMING,
    NEEDS,
    REQUEST_SLOTS,
    Reading,
    about_an_attribute,
    about_what_exists,
    clauses,
    complete,
    corrected_text,
    refused,
    undislocated,
)
from scenechat.language.wording import Wording, words_of

LIKELY = 4
"""How many of the best-scored intents have their slots read."""


class Reader:
    """Reads utterances against one language, the learned names and the table's things."""

    def __init__(self, model: LanguageModel, *, settings: ReaderSettings) -> None:
        self.model = model
        self.settings = settings
        self._names = Names()
        self._lock = threading.Lock()
        self._things: dict[tuple[str, ...], frozenset[str]] = {}

    @classmethod
    def shipped(cls) -> Reader:
        """A new reader of the package's language with its shipped settings."""
        settings = ReaderSettings.shipped()
        return cls(LanguageModel.shipped(linear_weight=settings.linear_weight), settings=settings)

    def warm_up(self) -> threading.Thread:
        """Build the model and the templates on a background thread while the person reads
        the first prompt, so that neither the prompt nor (usually) the first utterance waits."""
        worker = threading.Thread(target=self.model.build, name="scenechat-language", daemon=True)
        worker.start()
        return worker

    # -- reading ---------------------------------------------------------------------------
    def understand(
        self, text: str, *, names: Sequence[str] = (), things: Iterable[str] = ()
    ) -> Request:
        """The request an utterance most likely makes (`read` also gives the runner-up)."""
        return self.read(text, names=names, things=things).request

    def read(self, text: str, *, names: Sequence[str] = (), things: Iterable[str] = ()) -> Reading:
        """How `text` reads against the learned scene `names` and the `things` on the table.

        A long message is also read clause by clause ("so my sister came over yesterday,
        anyway, remember this as the tea party"): the request is where a clause reads as one,
        most often the last, and the reading says which clause it came from (`said`)."""
        with self._lock:  # one utterance at a time: the name index follows the memory
            known = self._names.synced(names)
            thing_words = self._thing_words(tuple(things))
            text = undislocated(text, thing_words)
            whole = best = replace(self._read_one(text, known, thing_words), said=text)
            if self._unsure(whole):
                for clause in clauses(text):
                    read = self._read_one(clause, known, thing_words)
                    reading = replace(read, said=clause, from_clause=True)
                    if not _points_back(reading) and self._rank(reading) >= self._rank(best):
                        best = reading
        return _with_phrases(best)

    def _unsure(self, reading: Reading) -> bool:
        """A reading of a whole message that its clauses may do better than."""
        request = reading.request
        if request.intent == "out_of_domain" and request.confidence >= self.settings.ask_below:
            return False  # the whole message is something the robot does not do
        sure = request.confidence >= self.settings.confirm_below and complete(request)
        return self.refused(reading) or not sure or reading.runner_up is not None

    def refused(self, reading: Reading) -> bool:
        return refused(reading, ask_below=self.settings.ask_below)

    def _rank(self, reading: Reading) -> tuple[bool, bool, float]:
        """A reading that can be acted on beats one that is refused, a complete one an
        incomplete one, then the surer; on a tie the later clause."""
        request = reading.request
        return (not self.refused(reading), complete(request), request.confidence)

    def _thing_words(self, on_table: tuple[str, ...]) -> frozenset[str]:
        """The words for objects: those on the table and the language's `things`."""
        if on_table not in self._things:
            if len(self._things) > THING_SETS_KEPT:
                self._things.clear()
            folded = frozenset(t.casefold() for t in on_table)
            self._things[on_table] = folded | self.model.things
        return self._things[on_table]

    def _read_one(self, text: str, known: Names, things: frozenset[str]) -> Reading:
        model, settings = self.model, self.settings
        wording = words_of(
            text,
            language=model.vocabulary,
            keep=known.kept(things, model.other_words),
            english=english_words(),
            ordered=model.ordered_vocabulary,
        )
        if not wording.words:
            return Reading(Request("unknown"))
        plain = delexicalised(wording, known, things)
        if not model.neighbours.knows_a_word(plain):
            return Reading(Request("unknown"))
        scores = model.intent_scores(plain)
        likely = [intent for intent, _ in scores.ranked[:LIKELY]]
        matches = grounded(
            self._slots(wording, likely),
            wording,
            known,
            things=things,
            language=model.vocabulary,
            about=tuple(i for i in INTENTS if i in settings.about_learned),
            likely=likely,
            forms=model.description.outline,
        )
        scores = self._with_names_placed(scores, matches, wording, known, things)
        ranked = self._ranked(scores, matches, names=known, things=things, wording=wording)
        best = self._request(ranked[0], matches, wording)
        if not matches and (short := self._short_of(wording, likely[:1])) is not None:
            return Reading(Request(short, confidence=settings.ask_below, corrected=best.corrected))
        if scores.best[1] < settings.unknown_below or best.confidence < settings.nothing_below:
            closest = self._closest(scores)
            return Reading(replace(best, intent="unknown", confidence=0.0, closest=closest))
        best = about_what_exists(  # a property asked of "it" is of an object, not the table
            about_an_attribute(best),
            names=known.folded,
            things=things,
            confirm_below=settings.confirm_below,
        )
        second = self._request(ranked[1], matches, wording) if len(ranked) > 1 else None
        if second is not None and (
            second.intent in ("unknown", "out_of_domain") or not complete(second)
        ):
            second = None  # only a reading that could be carried out is worth offering
        if second is not None and not complete(best) and second.confidence >= settings.swap_above:
            best, second = second, None  # "this is a cup beside the books": one that can be done
        return Reading(best, second)

    def _slots(self, wording: Wording, intents: Sequence[str]) -> dict[str, TemplateMatch]:
        model = self.model
        return match_templates(
            wording,
            intents,
            language=model.vocabulary,
            templates=model.templates,
            things=model.things,
        )

    def _with_names_placed(
        self,
        scores: Scores,
        matches: dict[str, TemplateMatch],
        wording: Wording,
        known: Names,
        things: frozenset[str],
    ) -> Scores:
        """Each naming intent scored again with the name its template found as a stand-in
        word: a new name ("this is a long shelf") is compared as the examples' names are."""
        rescored = dict(scores.ranked)
        for intent, matched in matches.items():
            if intent in NAMING and matched.slot_words:
                text = delexicalised(wording, known, things, names_at=matched.slot_words)
                placed = self.model.intent_score(text, matched.form.intent)
                rescored[matched.form.intent] = max(rescored[matched.form.intent], placed)
        return Scores(tuple(sorted(rescored.items(), key=lambda item: -item[1])))

    def _names_known(self, matched: TemplateMatch, known: Names) -> bool:
        said = [str(matched.slots[s]).casefold() for s in ("name", "other") if s in matched.slots]
        score = self.settings.known_name_score
        return all(s in known.folded or known.spelt_close(s, score=score) for s in said)

    def _ranked(
        self,
        scores: Scores,
        matches: dict[str, TemplateMatch],
        *,
        names: Names,
        things: frozenset[str],
        wording: Wording,
    ) -> list[tuple[Intent, float]]:
        """Intents by evidence: the model's score, a matching template counting for its
        intent, a reading about learned scenes or table objects counting less when it names
        none of them.

        Confidence is the softmax share of the best reading, scaled down when even the best
        has little evidence (below `evidence_full`): the best of poor readings is not sure."""
        settings = self.settings
        about = settings.about_learned
        combined = []
        for intent, score in scores.ranked:
            matched = matches.get(intent)
            bonus = 0.0
            if matched is not None:
                bonus = settings.template_bonus * min(1.0, max(0.0, matched.fit + 1) / 3)
                if intent in about and not self._names_known(matched, names):
                    bonus -= about[intent]
                if intent in ABOUT_OBJECTS and not _things_named(matched, things):
                    bonus -= settings.unknown_thing_cost
                elif intent in ABOUT_OBJECTS and _points_at_a_scene(matched, names, wording):
                    bonus -= settings.unknown_thing_cost  # "the tea corner ..., get rid of it"
                if intent == "edit" and _EDITING.search(wording.plain) is None:
                    bonus -= settings.unknown_thing_cost  # "is the cup in front of the book?"
            elif intent in NEEDS:
                bonus = -0.1  # the intent would want slots no template could find
            combined.append((intent, score + bonus))
        combined.sort(key=lambda item: -item[1])
        top = combined[0][1]
        weights = [math.exp((s - top) / settings.temperature) for _, s in combined]
        total = sum(weights)
        floor, full = settings.evidence_floor, settings.evidence_full
        sure = min(1.0, max(0.0, (top - floor) / (full - floor)))
        return [(i, sure * w / total) for (i, _), w in zip(combined, weights, strict=True)]

    def _request(
        self, ranked: tuple[Intent, float], matches: dict[str, TemplateMatch], wording: Wording
    ) -> Request:
        intent, confidence = ranked
        matched = matches.get(intent)
        slots = dict(matched.slots) if matched else {}
        has_all = intent not in NEEDS or any(need <= slots.keys() for need in NEEDS[intent])
        if not has_all and self._stopped_short(wording, intent):
            has_all = True  # "where is the": the handler asks for what is missing
        return Request(
            intent,
            confidence=confidence if has_all else min(confidence, self.settings.ask_below - 0.01),
            corrected=corrected_text(wording, keep=matched.slot_words if matched else frozenset()),
            **{k: v for k, v in slots.items() if k in REQUEST_SLOTS},
        )

    def _short_of(self, wording: Wording, intents: Sequence[Intent]) -> Intent | None:
        """The intent whose template the utterance is, all but its slot ("this is a", "forget
        the"): the handler then asks for what is missing."""
        return next((i for i in intents if i in NEEDS and self._stopped_short(wording, i)), None)

    def _stopped_short(self, wording: Wording, intent: Intent) -> bool:
        """Whether the utterance is one of the intent's templates with its slot still to say."""
        longer = words_of(wording.typed + " " + THING, language=frozenset(), fix=False)
        return intent in self._slots(longer, [intent])

    def _closest(self, scores: Scores) -> str | None:
        """The phrasing of the likeliest form, for "did you mean ...?"."""
        intent = next((i for i, _ in scores.ranked if i not in ("out_of_domain", "unknown")), None)
        forms = self.model.description.outline
        form = next((f for f in forms if f.intent == intent and f.say), None)
        return form.say[0] if form else None


THING_SETS_KEPT = 16
"""How many tables' sets of object words are kept (a live table changes its objects)."""


def _things_named(matched: TemplateMatch, things: frozenset[str]) -> bool:
    said = [str(matched.slots[s]) for s in ("object", "landmark") if s in matched.slots]
    if not said or matched.slots.get("action") == "put":  # a new object may be anything
        return True
    return all(names_a_thing(s, things=things) for s in said)  # "cpu": a slip of "cup"


_EDITING = re.compile(
    r"\b(?:move|moves|moving|put|place|shift|slide|push|pull|nudge|take|remove|delete|drop|"
    r"swap|switch|exchange|trade|set|add|bring|get|lift|raise|lower|show|load|display|go|"
    r"change|give|make|want|need|stick|pop|lay|position|stand|carry|drag|scoot|bump|toss|"
    r"throw|clear|scene|table|demo|away|off|left|right|back|forward|up|down|closer|farther|"
    r"further|xnumber|cm|m)\b"
)
"""Words an edit of the table is said with: a verb of moving, or where to ("C left 10 cm")."""
_POINTERS = frozenset({"it", "that", "this", "them", "that one", "this one"})


def _points_back(reading: Reading) -> bool:
    """A clause whose object only points back ("please get rid of it"): what it points at was
    said in another clause, so the clause alone cannot be the reading."""
    said = (reading.request.object or reading.request.landmark or "").casefold()
    return said in _POINTERS


def _points_at_a_scene(matched: TemplateMatch, names: Names, wording: Wording) -> bool:
    """An object phrase about a learned scene rather than a thing: one that only points back
    ("it") in an utterance that says a scene's name ("the tea corner was a mistake, get rid
    of it"), or one that holds a scene's name ("a photo of grandma's kitchen")."""
    said = str(matched.slots.get("object", "")).casefold()
    if said in _POINTERS:
        words = [w.text for w in wording.words]
        return any(names.longest_at(words, k) for k in range(len(words)))
    phrase = said.split()
    return any(names.longest_at(phrase, k) for k in range(len(phrase)))


def _with_phrases(reading: Reading) -> Reading:
    """The reading with its object phrases as structures (head, id, side, landmark, ...)."""
    request = reading.request
    if request.object is None and request.landmark is None:
        return reading
    phrased = replace(
        request,
        object_phrase=parse_object_phrase(request.object) if request.object else None,
        landmark_phrase=parse_object_phrase(request.landmark) if request.landmark else None,
    )
    return replace(reading, request=phrased)


@cache
def default_reader() -> Reader:
    """The package's one reader, built once per process and shared by every conversation."""
    return Reader.shipped()


def read(text: str, *, names: Sequence[str] = (), things: Iterable[str] = ()) -> Reading:
    """`default_reader().read`: how `text` reads against the names and the table's things."""
    return default_reader().read(text, names=names, things=things)


def understand(text: str, *, names: Sequence[str] = (), things: Iterable[str] = ()) -> Request:
    """`default_reader().understand`."""
    return default_reader().understand(text, names=names, things=things)
