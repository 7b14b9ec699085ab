"""When a reading that would change something is asked about instead of carried out.

The reader says which request an utterance resembles; whether the person asked for it is a
second question. "Never forget the reading desk", "should I rename the tea corner?", "this is
fun", "let's call it a day" and "remove the cup? nah" all resemble a change, and none of them
asks for one. A change (teach, forget, rename, undo, correct, an edit of the table) is carried
out at once only when it is said as a request and what it names reads as what it should be;
otherwise the robot asks "Shall I ...? (yes/no)", and a question changes nothing.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from scenechat.language import Request

_SHOWN = re.compile(
    r"\b(?:scenes?|tables?|demos?|layouts?|setups?|set-ups?|arrangements?|numbers?|examples?|"
    r"s[123]|[123])\b",
    re.IGNORECASE,
)
"""What a request to show a demo scene names: the scene, the table, a number."""
CHANGES = frozenset({"teach", "forget", "rename", "undo", "correct", "edit"})
"""Intents that change the memory or the table."""
LONGEST_NAME_WORDS = 6

_NOT_ASKED = re.compile(
    r"\b(?:never|don'?t|do not|doesn'?t|didn'?t|not|no need|nah|nope|hate|might|may|maybe|"
    r"perhaps|later|would be|should i|shall i|could i|can i|do i|if i|wonder|forgetting|"
    r"renaming|i forget|i forgot|i'?d never|you forgot|you forget|did you|have you|was it|"
    r"ignore)\b",
    re.IGNORECASE,
)
"""Words that make a change something said about, not asked for: a negation, a hedge, a
question about it, the person's own doing ("I forgot my keys")."""
_POLITE_REQUEST = re.compile(
    r"\b(?:could|can|would|will) you(?: please| kindly)?\b(?! (?:forget|rename|call|name) "
    r"(?:it|that|this) (?:a )?(?:day|quits))|\bplease\b",
    re.IGNORECASE,
)
"""A question that asks for something ("could you remove the cup?"): a request, not a doubt."""
_IDIOMS = re.compile(
    r"\bcall it (?:a day|a night|quits|even|what you (?:like|want|will))\b", re.IGNORECASE
)
_NOT_IN_A_NAME = frozenset(
    {"is", "are", "am", "was", "were", "be", "been", "being", "it's", "i'm", "you're", "getting",
     "going", "taking", "or", "because", "but", "if", "when", "what", "why", "how", "do", "does",
     "did", "can", "could", "would", "should", "will", "yes", "no", "not", "never", "please",
     "you", "i", "me", "it", "came", "from", "than", "um", "uh", "hmm", "mind", "ignore",
     "so", "too", "very", "really", "just", "quite", "anything", "nothing", "something", "to"}
)  # fmt: skip
"""Words of a clause, not of a scene's name: "getting a bit boring", "came from my aunt"."""
_VERDICTS = frozenset(
    {"fun", "weird", "cool", "great", "good", "bad", "nice", "easy", "hard", "impossible",
     "boring", "amazing", "awesome", "terrible", "awful", "silly", "strange", "funny",
     "interesting", "confusing", "wrong", "right", "fine", "ok", "okay", "done", "enough",
     "wonderful", "lovely", "perfect", "broken", "slow", "fast",
     "crazy", "stupid", "annoying", "ridiculous", "tricky", "difficult", "simple", "useless",
     "brilliant", "excellent", "rubbish", "sad", "exciting", "tiring", "it",
     "that", "this", "thing", "mine", "yours"}
)  # fmt: skip
"""What "this is X" says when it judges rather than names: "this is fun", "this is weird"."""
_NO_SCENE = frozenset(
    {"idea", "job", "joke", "mess", "question", "point", "stuff", "deal", "message", "test",
     "mistake", "thought", "try", "attempt"}
)  # fmt: skip
"""Nouns that end a remark, not a scene's name: "a bad idea", "a test message"."""


def should_ask(
    utterance: str,
    request: Request,
    *,
    things: frozenset[str],
    on_table: frozenset[str] = frozenset(),
    from_clause: bool = False,
) -> bool:
    """Whether a change read from `utterance` must be confirmed before it is carried out. A
    change read from one clause of a longer message (`from_clause`) is always confirmed: the
    rest may take it back ("forget the tea corner? no way, I love it")."""
    if request.intent not in CHANGES:
        return False
    if request.intent == "edit" and request.action == "show":
        return _SHOWN.search(utterance) is None  # "move the other one" shows nothing
    if from_clause or _said_about(utterance):
        return True
    if request.intent == "teach":  # "this is a book" with a book on the table: the object?
        return not plausible_name(request.name or "", things=on_table)
    unlike = _UNLIKE.get((request.intent, request.action))
    return unlike is not None and unlike(utterance, request, things)


_PUTTING = re.compile(
    r"\b(?:put|puts|place|add|set|stick|drop|bring|pop|lay|position|stand|plant|insert|"
    r"want|need|give|get|like|make|there)\b",
    re.IGNORECASE,
)


def _puts_a_thing(said: str, request: Request, *, things: frozenset[str]) -> bool:
    """A new object is put on the table when it is asked for with a verb of putting and is a
    kind of thing ("put a cup on B"), not "put a pin in it" or "remove a book"."""
    words = (request.object or "").casefold().split()
    kind = bool(words) and len(words) <= 2 and words[-1] in things
    return kind and _PUTTING.search(said) is not None


def _said_about(utterance: str) -> bool:
    """A change spoken of rather than asked for: negated, hedged, asked, or an idiom."""
    text = utterance.strip()
    return (
        (text.endswith("?") and _POLITE_REQUEST.search(text) is None)
        or "yes or no" in text.casefold()
        or _NOT_ASKED.search(text) is not None
        or _IDIOMS.search(text) is not None
    )


def plausible_name(name: str, *, things: frozenset[str] = frozenset()) -> bool:
    """Whether a taught name reads as a scene's name: a few words, no clause ("getting a bit
    boring"), not a verdict ("fun"), not only words for objects ("book")."""
    words = [w.strip(".,!?;:") for w in name.casefold().split()]
    if not 0 < len(words) <= LONGEST_NAME_WORDS or "..." in name:
        return False
    if set(words) & _NOT_IN_A_NAME:
        return False
    if (len(words) == 1 and words[0] in _VERDICTS) or words[-1] in _NO_SCENE:
        return False
    return not all(word in things for word in words)


def _unlike_a_rename(_: str, request: Request, __: frozenset[str]) -> bool:
    return not _names_a_new_name(request)


def _unlike_a_put(said: str, request: Request, things: frozenset[str]) -> bool:
    return not _puts_a_thing(said, request, things=things)


def _unlike_an_object(_: str, request: Request, __: frozenset[str]) -> bool:
    """An object phrase that is only a side or a direction ("left"): a reading that cut the
    phrase short, not an object anyone names that way."""
    return any(
        (phrase or "").casefold().strip() in _NOT_AN_OBJECT
        for phrase in (request.object, request.landmark)
    )


_NOT_AN_OBJECT = frozenset(
    {"left", "right", "front", "back", "middle", "up", "down", "forward", "side", "end", "top"}
)


_UNLIKE: dict[tuple[str, str | None], Callable[[str, Request, frozenset[str]], bool]] = {
    ("rename", None): _unlike_a_rename,
    ("edit", "put"): _unlike_a_put,
    ("edit", "move"): _unlike_an_object,
    ("edit", "remove"): _unlike_an_object,
    ("edit", "swap"): _unlike_an_object,
}
"""For each change, whether what it names does not read as what it should be."""


def _names_a_new_name(request: Request) -> bool:
    """A rename has a new name of its own: not "to", not a piece of the old name ("rename the
    kids table" read as kids table -> table)."""
    new = (request.new_name or "").casefold().split()
    old = (request.name or "").casefold().split()
    if not new or set(new) <= _NOT_IN_A_NAME:
        return False
    return not (len(new) < len(old) and old[-len(new) :] == new)
