"""Utterance understanding: from a line of text to the request it most likely makes.

Three steps, each over the one description of the language (language.toml):
1. the words (wording.py): lower case, contractions spelt out, typos in the language's own
   words fixed (slips of the fingers, never one word into another), every word still
   pointing at what was typed;
2. the intent (reading_model.py): how near the nearest examples are (intent_model.py) plus
   how far a linear SVM puts the utterance on each intent's side (linear_model.py), with
   learned scene names, object words and numbers replaced by stand-in words, so "delete the
   breakfast table" (a scene) and "delete the red mug" (an object) look like what they are;
3. the slots (slot_reading.py): the best template of each likely intent, a matching template
   also counting for its intent; what the slots name is resolved against the learned scenes
   and the things a table holds (name_grounding.py, slot_grounding.py).
The result carries a confidence in [0, 1]; the manager asks instead of acting below
`ASK_BELOW`, and confirms a memory-changing reading below `CONFIRM_BELOW`."""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache

from scenechat.language.description import forms
from scenechat.language.description import things as object_words
from scenechat.language.english import english_words
from scenechat.language.intent_model import Scores
from scenechat.language.name_grounding import clean_name
from scenechat.language.reading_model import (
    THING,
    Names,
    delexicalised,
    intent_score,
    intent_scores,
    language,
    model,
    name_index,
)
from scenechat.language.request import Intent, Request
from scenechat.language.slot_grounding import grounded, names_a_thing
from scenechat.language.slot_reading import SlotReading, read_slots
from scenechat.language.wording import Wording, words_of

MAX_UTTERANCE_CHARS = 2_000
ASK_BELOW = 0.45
"""Below this confidence the robot asks what was meant instead of acting."""
CONFIRM_BELOW = 0.8
"""A reading that would change the memory is confirmed first below this confidence."""
CLOSE_READINGS = 0.12
"""Two readings whose confidences are this close make the robot ask which one was meant."""
UNKNOWN_BELOW = 0.22
"""A best intent score under this (cosine with its nearest examples) understands nothing."""
NOTHING_BELOW = 0.15
"""A best reading less sure than this is no reading: "I did not understand; did you mean"."""
SWAP_ABOVE = 0.15
"""An incomplete best reading gives way to a complete runner-up at least this sure; a surer
best ("move C down a little bit": an edit whose slots no template found) asks instead."""
TEMPLATE_BONUS = 0.2
TEMPERATURE = 0.07
MEMORY_CHANGING: frozenset[Intent] = frozenset({"teach", "forget", "rename", "undo", "correct"})
ABOUT_LEARNED: dict[Intent, float] = {
    "similarity": 0.3,
    "explain": 0.3,
    "forget": 0.1,
    "rename": 0.1,
}
"""A reading about learned scenes that names none of them (not even spelt close) is less
likely by this much: "this is a breakfast table" teaches it rather than comparing with a scene
not known, and "how similar are cats and dogs" is not about scenes at all. A forget or rename
of an unknown name is still one (the robot says which scenes it knows)."""
KNOWN_NAME_SCORE = 70.0
ABOUT_OBJECTS: frozenset[Intent] = frozenset({"locate", "edit", "check"})
UNKNOWN_THING_COST = 0.4
"""Likewise a reading about objects whose phrase has no word for anything on a table."""
EVIDENCE_FLOOR = 0.35
EVIDENCE_FULL = 0.7
"""The best reading's evidence from which confidence is its softmax share in full."""
NEEDS: dict[Intent, tuple[frozenset[str], ...]] = {
    "teach": (frozenset({"name"}),),
    "forget": (frozenset({"name"}),),
    "rename": (frozenset({"name", "new_name"}),),
    "similarity": (frozenset({"name"}),),
    "locate": (frozenset({"object"}), frozenset({"relation", "landmark"})),
    "edit": (frozenset({"scene_number"}), frozenset({"object"})),
    "correct": (frozenset({"new_name"}),),
    "check": (frozenset({"object", "relation", "landmark"}),),
}
"""The slots without which a reading of the intent is incomplete (any one set suffices)."""


@dataclass(frozen=True, slots=True)
class Reading:
    """The best request and, when another reading came close, that one."""

    request: Request
    runner_up: Request | None = None
    said: str = ""
    """The words the request was read from: the whole utterance, or one clause of it."""


def understand(text: str, *, names: Sequence[str] = (), things: Iterable[str] = ()) -> Request:
    """The request an utterance most likely makes (`read` also gives the runner-up)."""
    return read(text, names=names, things=things).request


def read(text: str, *, names: Sequence[str] = (), things: Iterable[str] = ()) -> Reading:
    """How `text` reads against the learned scene `names` and the `things` on the table.

    A long message is also read clause by clause ("so my sister came over yesterday, anyway,
    remember this as the tea party"): the request is where a clause reads as one, most often
    the last, and the reading says which clause it came from (`said`)."""
    on_table = tuple(things)
    text = _undislocated(text, _thing_words(on_table))
    whole = replace(_read_one(text, names=names, things=on_table), said=text)
    clauses = _clauses(text)
    if len(clauses) < 2:
        return whole
    best = whole
    for clause in clauses:
        reading = replace(_read_one(clause, names=names, things=on_table), said=clause)
        if _rank(reading) >= _rank(best):
            best = reading
    return best


_DISLOCATED = re.compile(
    r"^\s*(?P<phrase>[^,:;\-\u2013\u2014]{1,60}?)\s*(?:,|:|\s[-\u2013\u2014]+)\s*"
    r"(?P<rest>.*?)\b(?P<pronoun>it|that one|that|them)\b(?P<tail>.*)$",
    re.IGNORECASE,
)


def _undislocated(text: str, things: frozenset[str]) -> str:
    """ "glass C - put it next to plate A" is "put glass C next to plate A": an object phrase
    said first and then pointed back at ("the left bowl, where is it?") is put in its place,
    when it names a thing."""
    found = _DISLOCATED.match(text)
    if found is None:
        return text
    phrase = found["phrase"].strip()
    words = phrase.casefold().split()
    if not words or not any(w in things for w in words) or len(words) > 8:
        return text
    if words[0] not in ("the", "a", "an", "this", "that", "my") and not _ID.fullmatch(words[-1]):
        phrase = "the " + phrase
    return f"{found['rest']}{phrase}{found['tail']}".strip()


_ID = re.compile(r"[a-z]\d*")
CLAUSE_FROM_WORDS = 8
"""A message this long is read clause by clause too."""
_CLAUSE_BREAK = re.compile(
    r"[.!?;]+\s+|,\s*(?=(?:so|anyway|but|and|well|ok|okay|now|then|please|could|can|would)\b)"
    r"|\s+(?:anyway|but)\s+|\s+-+\s+",
    re.IGNORECASE,
)


def _clauses(text: str) -> list[str]:
    if len(text.split()) < CLAUSE_FROM_WORDS:
        return []
    return [c.strip(" ,") for c in _CLAUSE_BREAK.split(text) if len(c.split()) >= 1]


def _rank(reading: Reading) -> tuple[bool, bool, float]:
    """A reading that can be acted on beats one that is refused, a complete one an incomplete
    one, then the surer; on a tie the later clause (`>=` in `read`)."""
    request = reading.request
    return (not refused(reading), complete(request), request.confidence)


def _read_one(text: str, *, names: Sequence[str], things: tuple[str, ...]) -> Reading:
    thing_words = _thing_words(things)
    known = name_index(tuple(names))
    wording = words_of(
        text, language=language(), keep=known.kept(thing_words), english=english_words()
    )
    if not wording.words:
        return Reading(Request("unknown"))
    plain = delexicalised(wording, known, thing_words)
    if not model().knows_a_word(plain):
        return Reading(Request("unknown"))
    scores = intent_scores(plain)
    likely = [intent for intent, _ in scores.ranked[:4]]
    slot_readings = grounded(
        read_slots(wording, likely, language=language()),
        wording,
        known,
        things=thing_words,
        language=language(),
        about=ABOUT_LEARNED,
        likely=likely,
    )
    scores = _with_names_placed(scores, slot_readings, wording, known, thing_words)
    ranked = _ranked(scores, slot_readings, names=known, things=thing_words)
    best = _request(ranked[0], slot_readings, wording)
    if not slot_readings and (short := _short_of(wording, likely[:1])) is not None:
        return Reading(Request(short, confidence=ASK_BELOW, corrected=best.corrected))
    if scores.best[1] < UNKNOWN_BELOW or best.confidence < NOTHING_BELOW:
        return Reading(replace(best, intent="unknown", confidence=0.0, closest=_closest(scores)))
    best = _about_what_exists(best, names=known.folded, things=thing_words)
    second = _request(ranked[1], slot_readings, wording) if len(ranked) > 1 else None
    if second is not None and (
        second.intent in ("unknown", "out_of_domain") or not complete(second)
    ):
        second = None  # only a reading that could be carried out is worth offering
    if second is not None and not complete(best) and second.confidence >= SWAP_ABOVE:
        best, second = second, None  # "this is a cup beside the books": the one that can be done
    return Reading(best, second)


@lru_cache(maxsize=8)
def _thing_words(on_table: tuple[str, ...]) -> frozenset[str]:
    """The words for objects: those on the table and language.toml's `things`."""
    return frozenset(t.casefold() for t in on_table) | object_words()


NAMING: frozenset[Intent] = frozenset({"teach"})


def _with_names_placed(
    scores: Scores,
    slot_readings: dict[str, SlotReading],
    wording: Wording,
    known: Names,
    things: frozenset[str],
) -> Scores:
    """Each naming intent scored again with the name its template found as a stand-in word: a
    new name ("this is a long shelf") is compared as the examples' names are, not by spelling."""
    rescored = dict(scores.ranked)
    for intent, reading in slot_readings.items():
        if intent in NAMING and reading.slot_words:
            text = delexicalised(wording, known, things, names_at=reading.slot_words)
            placed = intent_score(text, reading.form.intent)
            rescored[reading.form.intent] = max(rescored[reading.form.intent], placed)
    return Scores(tuple(sorted(rescored.items(), key=lambda item: -item[1])))


def _names_known(reading: SlotReading, known: Names) -> bool:
    said = [str(reading.slots[s]).casefold() for s in ("name", "other") if s in reading.slots]
    return all(s in known.folded or _spelt_close(s, known) for s in said)


def _spelt_close(said: str, known: Names) -> bool:
    """Whether a learned name is spelt close to `said` (several readings of one utterance ask
    about the same phrase: the search over the names is done once per phrase)."""
    if said not in known.spelt_close:
        from rapidfuzz import fuzz, process  # noqa: PLC0415 - loaded with the first name said

        found = process.extractOne(
            said, known.folded_names, scorer=fuzz.ratio, score_cutoff=KNOWN_NAME_SCORE
        )
        known.spelt_close[said] = found is not None
    return known.spelt_close[said]


def _things_named(reading: SlotReading, things: frozenset[str]) -> bool:
    said = [str(reading.slots[s]) for s in ("object", "landmark") if s in reading.slots]
    if not said or reading.slots.get("action") == "put":  # a new object may be anything
        return True
    return all(names_a_thing(s, things=things) for s in said)  # "cpu": a slip of "cup"


def refused(reading: Reading) -> bool:
    """Whether the robot answers that it did not understand (or cannot do that) instead of
    acting or asking: no intent of the domain, or a complete one below `ASK_BELOW` with no
    other reading to offer. What the manager does, and what the benchmark scores."""
    request = reading.request
    if request.intent in ("unknown", "out_of_domain"):
        return True
    return complete(request) and reading.runner_up is None and request.confidence < ASK_BELOW


def complete(request: Request) -> bool:
    """Whether the request has the slots its intent needs (a name to teach, ...)."""
    needs = NEEDS.get(request.intent)
    return needs is None or any(need <= request.slots().keys() for need in needs)


def _ranked(
    scores: Scores,
    slot_readings: dict[str, SlotReading],
    *,
    names: Names,
    things: frozenset[str],
) -> list[tuple[Intent, float]]:
    """Intents by evidence: the model's score, a matching template counting for its intent, a
    reading about learned scenes or table objects counting less when it names none of them.

    Confidence is the softmax share of the best reading, scaled down when even the best has
    little evidence (below `EVIDENCE_FULL`): being the best of poor readings is not being sure.
    """
    combined = []
    for intent, score in scores.ranked:
        reading = slot_readings.get(intent)
        bonus = TEMPLATE_BONUS * min(1.0, max(0.0, reading.fit + 1) / 3) if reading else 0.0
        if reading is None and intent in NEEDS:
            bonus = -0.1  # the intent would want slots no template could find
        if reading is not None and intent in ABOUT_LEARNED and not _names_known(reading, names):
            bonus -= ABOUT_LEARNED[intent]
        if reading is not None and intent in ABOUT_OBJECTS and not _things_named(reading, things):
            bonus -= UNKNOWN_THING_COST
        combined.append((intent, score + bonus))
    combined.sort(key=lambda item: -item[1])
    top = combined[0][1]
    weights = [math.exp((s - top) / TEMPERATURE) for _, s in combined]
    total = sum(weights)
    sure = min(1.0, max(0.0, (top - EVIDENCE_FLOOR) / (EVIDENCE_FULL - EVIDENCE_FLOOR)))
    return [(intent, sure * w / total) for (intent, _), w in zip(combined, weights, strict=True)]


def _request(
    ranked: tuple[Intent, float], slot_readings: dict[str, SlotReading], wording: Wording
) -> Request:
    intent, confidence = ranked
    reading = slot_readings.get(intent)
    slots = dict(reading.slots) if reading else {}
    complete = intent not in NEEDS or any(need <= slots.keys() for need in NEEDS[intent])
    if not complete and _stopped_short(wording, intent):
        complete = True  # "where is the": the handler asks for what is missing
    return Request(
        intent,
        confidence=confidence if complete else min(confidence, ASK_BELOW - 0.01),
        corrected=_corrected(wording, keep=reading.slot_words if reading else frozenset()),
        **{k: v for k, v in slots.items() if k in _REQUEST_SLOTS},
    )


def _short_of(wording: Wording, intents: Sequence[Intent]) -> Intent | None:
    """The intent whose template the utterance is, all but its slot ("this is a", "forget
    the"): the handler then asks for what is missing."""
    return next((i for i in intents if i in NEEDS and _stopped_short(wording, i)), None)


def _stopped_short(wording: Wording, intent: Intent) -> bool:
    """Whether the utterance is one of the intent's templates with its slot still to say."""
    longer = words_of(wording.typed + " " + THING, language=frozenset(), fix=False)
    return intent in read_slots(longer, [intent], language=language())


_REQUEST_SLOTS = frozenset(
    {"name", "other", "new_name", "object", "relation", "landmark", "action", "scene_number",
     "direction", "distance_cm", "missing", "region"}
)  # fmt: skip


def _corrected(wording: Wording, *, keep: frozenset[int]) -> str | None:
    """The utterance with the typos of its own words fixed, and names and object phrases (the
    words at `keep`) exactly as typed: "thsi is a reading nook" is "this is a reading nook"."""
    fixes = [w for k, w in enumerate(wording.words) if w.corrected and k not in keep]
    if not fixes:
        return None
    text, shift = wording.typed, 0
    for word in fixes:
        start, end = word.start + shift, word.end + shift
        text = text[:start] + word.text + text[end:]
        shift += len(word.text) - (word.end - word.start)
    return " ".join(text.split()).rstrip(".!?")


def _about_what_exists(
    request: Request, *, names: Mapping[str, str], things: frozenset[str]
) -> Request:
    """An action on a phrase that names a learned scene and no object is about the scene; a
    question or change about objects that names nothing a table holds ("where is Rome", "take
    out the bin") is not about the table (a new object may be anything)."""
    folded = names
    if request.intent == "edit" and request.action == "remove" and request.object:
        phrase = request.object.casefold()
        if phrase in folded and not set(phrase.split()) & things:
            return Request(
                "forget",
                name=request.object,
                confidence=min(request.confidence, CONFIRM_BELOW - 0.01),
                corrected=request.corrected,
            )
    if request.intent == "forget" and request.name and request.name.casefold() not in folded:
        words = set(request.name.casefold().split())
        if words & things and not any(set(n.split()) & words - things for n in folded):
            return Request(
                "edit",
                action="remove",
                object=request.name,
                confidence=request.confidence,
                corrected=request.corrected,
            )
    on_the_table = request.intent in ABOUT_OBJECTS and request.action != "put"
    if on_the_table and not names_a_thing(
        request.object, request.landmark, things=things
    ):  # "where is Rome"
        return Request("out_of_domain", confidence=request.confidence)
    return request


def _closest(scores: Scores) -> str | None:
    """The phrasing of the likeliest form, for "did you mean ...?"."""
    intent = next((i for i, _ in scores.ranked if i not in ("out_of_domain", "unknown")), None)
    form = next((f for f in forms() if f.intent == intent and f.say), None)
    return form.say[0] if form else None


def bare_name(typed: str) -> str:
    """The name in a bare answer to "what is it?": "it's a kitchen, I think" -> "kitchen"."""
    words = clean_name(typed).rstrip(".!?").split(" ")
    lead = ("it's", "its", "it", "is", "this", "that's", "that", "i", "think", "maybe", "a",
            "an", "the", "my", "our", "call", "called")  # fmt: skip
    while len(words) > 1 and words[0].casefold().strip(",") in lead:
        words = words[1:]
    return " ".join(words).strip(",")
