"""The intents that correct the robot: "no, call it X" after a teach, "that's not a X" after a
recognition, and "how sure are you?" after an answer.

A correction is only ever about the turn just before it: "I meant writing desk" renames what
was just taught (one change, undone by one "undo"), and said at any other time it changes
nothing and says how to rename a scene instead.
"""

from __future__ import annotations

import re
from dataclasses import replace

from scenechat.dialogue import replies
from scenechat.dialogue.caution import plausible_name
from scenechat.dialogue.context import Context, ObjectAnswer
from scenechat.dialogue.explanations import explanation
from scenechat.dialogue.questions import AskName
from scenechat.dialogue.turn import Turn
from scenechat.language import Reading, Request
from scenechat.memory import SceneNameError, UnknownSceneError, checked_name

_CORRECTING = re.compile(
    r"^\W*(?:no+|nope|sorry|actually|wait|oops|not|wrong|i meant|i mean|scratch that)\b",
    re.IGNORECASE,
)
"""How a correction starts: "no wait, call it a study desk", "actually, name it ..."."""
_NAMING = re.compile(
    r"\b(?:call|name|named|called|meant|mean|it's|its|it is|rather|instead)\b", re.I
)
"""Words that give the new name: with a correction's opener, the correction is meant for sure
("no wait, call it a study desk"); "no, is it near?" corrects nothing."""


def as_correction(ctx: Context, utterance: str, reading: Reading) -> Reading:
    """Right after a teach, a correction of it: "no wait, call it a study desk" renames what
    was just taught rather than teaching a second scene, whichever of the two readings the
    reader put first; a new name that is only a filler ("wait", "sorry") is none."""
    if ctx.just_taught is None:
        return reading
    correcting = _CORRECTING.match(utterance) is not None
    for request in (reading.request, reading.runner_up):
        if request is None:
            continue
        first = request is reading.request
        sure = 1.0 if correcting and _NAMING.search(utterance) else request.confidence
        if request.intent == "correct" and (first or correcting) and _a_new_name(request.new_name):
            return Reading(replace(request, confidence=sure), said=reading.said)
        if request.intent == "teach" and correcting and _a_new_name(request.name):
            meant = replace(
                request, intent="correct", new_name=request.name, name=None, confidence=sure
            )
            return Reading(meant, said=reading.said)
    return reading


def _a_new_name(name: str | None) -> bool:
    words = (name or "").casefold().split()
    return bool(words) and not set(words) <= _NOT_A_NAME and plausible_name(name or "")


_NOT_A_NAME = frozenset(
    {"wait", "sorry", "no", "not", "that", "it", "this", "actually", "oops", "meant", "mean"}
)


def correct(ctx: Context, utterance: str, request: Request) -> Turn:
    """Rename the scene the previous turn taught to the name the person meant."""
    taught, new_name = ctx.just_taught, checked_name(request.new_name or "")
    if taught is None or taught not in ctx.memory.names():
        reply = (
            "I have not just learned anything to correct. To rename a scene, say "
            "'rename NAME to NEW'."
        )
        return ctx.turn(utterance, "correct", reply)
    if new_name.casefold() == taught.casefold():
        return ctx.turn(utterance, "correct", f"I have it as {taught!r} already.")
    try:
        old, new = ctx.memory.rename(taught, new_name)  # returns only once committed
    except (SceneNameError, UnknownSceneError) as refused:
        return ctx.turn(utterance, "correct", f"I kept {taught!r}: {refused}.")
    ctx.just_taught = new
    reply = f"Sorry about that: I now call it {new!r} instead of {old!r}."
    return ctx.turn(utterance, "correct", reply, learned=new)


def deny(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "That's not a reading desk": ask what it is, and learn the answer."""
    said = request.name or ctx.topic
    ctx.ask(AskName(ctx.individual))
    if said:
        reply = (
            f"I'm sorry. If this is not {said!r}, what is it? Tell me its name and I'll learn it."
        )
    else:
        reply = "I'm sorry. What is it, then? Tell me its name and I'll learn it."
    return ctx.turn(utterance, "deny", reply, scene=ctx.individual)


def confidence(ctx: Context, utterance: str, _: Request) -> Turn:
    """How sure the last answer was: about an object, how well it fits the words and the next
    best; about a scene, its degree and what it rests on."""
    if ctx.object_answer is not None and _on_the_table(ctx, ctx.object_answer.object_id):
        return ctx.turn(utterance, "confidence", _object_sureness(ctx, ctx.object_answer))
    named = ctx.topic
    if named is None or named not in ctx.memory.names():
        reply = "I have not said what anything is yet: ask 'what is this?' first."
        return ctx.turn(utterance, "confidence", reply)
    degree = ctx.degrees().get(named, 0.0)
    sure = f"As sure as its degree: this is {replies.graded(named, degree)}."
    because = explanation(named, ctx.memory.scene_class(named), ctx.individual, degree)
    return ctx.turn(utterance, "confidence", f"{sure} {because}", scene=ctx.individual)


def _on_the_table(ctx: Context, object_id: str) -> bool:
    return any(o.id == object_id for o in ctx.world.frame.objects)


def _object_sureness(ctx: Context, answer: ObjectAnswer) -> str:
    """ "'the left book' fits B to 0.85; the next best, D, to 0.30. B is a book to 1.00."."""
    said = answer.phrase.strip(" ?.!")
    fits = f"{said!r} fits {answer.object_id} to {replies.degree_text(answer.degree)}"
    if answer.runner_up is not None:
        other, degree = answer.runner_up
        fits += f"; the next best, {other}, to {replies.degree_text(degree)}"
    item = next(o for o in ctx.world.frame.objects if o.id == answer.object_id)
    kind, kind_degree = item.likeliest_type()
    return f"{fits}. {answer.object_id} is a {kind.lower()} to {replies.degree_text(kind_degree)}."
