"""What a reading is and the rules it is judged by: the request an utterance makes, whether
it has what its intent needs, whether the robot would refuse it, and how the words it was read
from are put back (the typed text with only its typos fixed; a bare name in an answer).

The reader itself (reader.py) makes readings; these are the parts of them the dialogue layer
and the benchmarks also judge by.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, replace

from scenechat.language.request import Intent, Request
from scenechat.language.slot_grounding import THIS_TABLE, clean_name, names_a_thing
from scenechat.language.wording import Wording

MAX_UTTERANCE_CHARS = 2_000
MEMORY_CHANGING: frozenset[Intent] = frozenset({"teach", "forget", "rename", "undo", "correct"})
ABOUT_OBJECTS: frozenset[Intent] = frozenset({"locate", "edit", "check"})
NAMING: frozenset[Intent] = frozenset({"teach"})
NEEDS: dict[Intent, tuple[frozenset[str], ...]] = {
    "teach": (frozenset({"name"}),),
    "forget": (frozenset({"name"}),),
    "rename": (frozenset({"name", "new_name"}),),
    "similarity": (frozenset({"name"}),),
    "locate": (frozenset({"object"}), frozenset({"relation", "landmark"})),
    "edit": (frozenset({"scene_number"}), frozenset({"object"})),
    "correct": (frozenset({"new_name"}),),
    "check": (frozenset({"object", "relation", "landmark"}), frozenset({"object", "region"})),
}
"""The slots without which a reading of the intent is incomplete (any one set suffices)."""


@dataclass(frozen=True, slots=True)
class Reading:
    """The best request and, when another reading came close, that one."""

    request: Request
    runner_up: Request | None = None
    said: str = ""
    """The words the request was read from: the whole utterance, or one clause of it."""
    from_clause: bool = False
    """Read from one clause of a longer message, the rest of which may take it back."""


_DISLOCATED = re.compile(
    r"^\s*(?P<phrase>[^,:;\-\u2013\u2014]{1,60}?)\s*(?:,|:|\s[-\u2013\u2014]+)\s*"
    r"(?P<rest>.*?)\b(?P<pronoun>it|that one|that|them)\b(?P<tail>.*)$",
    re.IGNORECASE,
)


_ASKED_AFTER = re.compile(
    r"^\s*(?P<phrase>(?:the |this |that )?[\w' ]{1,50}?)\s+"
    r"(?P<rest>(?:what|whats|what's|where|wheres|where's|how|which|is|can you|could you)\b.*?)"
    r"\b(?P<pronoun>it|that one|that)\b(?P<tail>.*)$",
    re.IGNORECASE,
)
"""The same said without a comma: "the right phone what is it exactly", "book D whats it
like" (as a speech recogniser writes it)."""


def undislocated(text: str, things: frozenset[str]) -> str:
    """ "glass C - put it next to plate A" is "put glass C next to plate A": an object phrase
    said first and then pointed back at ("the left bowl, where is it?") is put in its place,
    when it names a thing."""
    found = _DISLOCATED.match(text) or _ASKED_AFTER.match(text)
    if found is None:
        return text
    phrase = found["phrase"].strip()
    words = phrase.casefold().split()
    named = any(w in things or w in _STAND_INS for w in words) or bool(_ID.fullmatch(words[-1]))
    if not words or not named or len(words) > 8:
        return text
    if words[0] not in ("the", "a", "an", "this", "that", "my") and not _ID.fullmatch(words[-1]):
        phrase = "the " + phrase
    return f"{found['rest']}{phrase}{found['tail']}".strip()


_ID = re.compile(r"[a-z]\d*")
_STAND_INS = frozenset({"one", "thing", "object", "item", "ones", "things"})
CLAUSE_FROM_WORDS = 8
"""A message this long is read clause by clause too."""
_CLAUSE_BREAK = re.compile(
    r"[.!?;]+\s+|,\s*(?=(?:so|anyway|but|and|well|ok|okay|now|then|please|could|can|would)\b)"
    r"|\s+(?:anyway|but)\s+|\s+-+\s+",
    re.IGNORECASE,
)


def clauses(text: str) -> list[str]:
    if len(text.split()) < CLAUSE_FROM_WORDS:
        return []
    found = [c.strip(" ,") for c in _CLAUSE_BREAK.split(text) if c.split()]
    return found if len(found) > 1 else []


def refused(reading: Reading, *, ask_below: float = 0.45) -> bool:
    """Whether the robot answers that it did not understand (or cannot do that) instead of
    acting or asking: no intent of the domain, or a complete one below `ask_below` with no
    other reading to offer. What the manager does, and what the benchmark scores."""
    request = reading.request
    if request.intent in ("unknown", "out_of_domain"):
        return True
    return complete(request) and reading.runner_up is None and request.confidence < ask_below


def complete(request: Request) -> bool:
    """Whether the request has the slots its intent needs (a name to teach, ...)."""
    needs = NEEDS.get(request.intent)
    return needs is None or any(need <= request.slots().keys() for need in needs)


REQUEST_SLOTS = frozenset(
    {"name", "other", "new_name", "object", "relation", "landmark", "action", "scene_number",
     "direction", "distance_cm", "missing", "region", "attribute"}
)  # fmt: skip


def corrected_text(wording: Wording, *, keep: frozenset[int]) -> str | None:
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


_POINTERS = frozenset({"it", "that", "this", "them", "all that"})
_THE_WHOLE_TABLE = (THIS_TABLE - {"one", "desk"}) | frozenset(
    {"everything", "all", "can", "perceive", "for", "me", "there", "is", "on", "things",
     "stuff", "situation", "you're", "youre", "pls", "please", "currently", "right", "we", "i",
     "have", "got", "entire", "full", "lot"}
)  # fmt: skip
"""Words that, all together, say the table itself ("the current scene", "everything you see"):
those that say the table in front of the robot when it is compared with a scene, less "one"
("describe this one" is an object) and "desk", and the words of asking to see it all."""


def about_what_exists(
    request: Request, *, names: Mapping[str, str], things: frozenset[str], confirm_below: float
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
                confidence=min(request.confidence, confirm_below - 0.01),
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
    if request.intent == "forget" and (request.name or "").casefold() in _POINTERS:
        return replace(request, intent="no", name=None)  # "forget it": never mind
    if request.intent == "describe" and request.object is not None:
        words = set(request.object.casefold().split())
        if words <= _THE_WHOLE_TABLE:  # "describe the current scene": the table
            return replace(request, object=None)
    on_the_table = (request.intent in ABOUT_OBJECTS and request.action != "put") or (
        request.intent == "describe" and request.object is not None
    )
    if on_the_table and not names_a_thing(
        request.object, request.landmark, things=things
    ):  # "where is Rome"
        return Request("out_of_domain", confidence=request.confidence)
    return request


def about_an_attribute(request: Request) -> Request:
    """A question about one property of an object ("how tall is the vase?", "what colour is
    the book?") is none of the language's requests (they are about scenes, and where objects
    are); the object and the property are kept, so that the dialogue can answer what the robot
    perceives (a size, from the box) and say plainly what it cannot (a colour)."""
    if request.attribute is None or request.intent != "describe":
        return request
    return Request(
        "out_of_domain",
        object=request.object,
        attribute=request.attribute,
        confidence=request.confidence,
    )


def bare_name(typed: str) -> str:
    """The name in a bare answer to "what is it?": "it's a kitchen, I think" -> "kitchen"."""
    words = clean_name(typed).rstrip(".!?").split(" ")
    lead = ("it's", "its", "it", "is", "this", "that's", "that", "i", "think", "maybe", "a",
            "an", "the", "my", "our", "call", "called")  # fmt: skip
    while len(words) > 1 and words[0].casefold().strip(",") in lead:
        words = words[1:]
    return " ".join(words).strip(",")
