"""The intents about the table: describe, locate, and the demo table's edits.

They talk about the percepts rather than the memory: they read the world and, on an editable
source (the demo table, the paper's simulator in words), replace it; they never touch learned
scenes. "Which one do you mean?" is asked here and answered in answers.py.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from scenechat.dialogue import replies, table_talk
from scenechat.dialogue.choice import Choice
from scenechat.dialogue.context import Context
from scenechat.dialogue.questions import ConfirmReading
from scenechat.dialogue.request import EditAction, Request
from scenechat.dialogue.turn import Turn
from scenechat.grounding import Resolution, demo_frame, resolve
from scenechat.grounding.editing import STEP_M, moved, with_object, with_placed, without
from scenechat.grounding.errors import EditRefusedError


def describe(ctx: Context, utterance: str, _: Request) -> Turn:
    reply = table_talk.description(ctx.world)
    return ctx.turn(utterance, "describe", reply, scene=ctx.individual)


def locate(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "where is the cup?" (`object`) or "what is left of the book?" (`relation`, `landmark`)."""
    phrase = request.object or request.landmark or ""
    relation = request.relation if request.object is None else None
    found = resolve(ctx.world, phrase, synonyms=ctx.synonyms)
    if found.plural and len(found.candidates) > 1:  # all of them, not one to choose
        said = _spoken(ctx, phrase)
        if relation:  # "what is near the books?": near any of them
            reply = table_talk.related(ctx.world, relation, found.candidates, said=said)
        else:  # "where are the cups?"
            reply = table_talk.locations(ctx.world, found.candidates, phrase=said)
        return ctx.turn(utterance, "locate", reply)
    referred = referred_object(ctx, utterance, "locate", phrase, found)
    if isinstance(referred, Turn):
        return referred
    object_id, degree = referred
    if relation:
        reply = table_talk.related(ctx.world, relation, [referred], said=object_id)
    else:
        reply = table_talk.location(
            ctx.world, object_id, degree=degree, phrase=_spoken(ctx, phrase)
        )
    return ctx.turn(utterance, "locate", reply)


def _spoken(ctx: Context, phrase: str) -> str:
    """The phrase as a reply repeats it: "the cups", but an id as it is ("C2")."""
    ids = {object_id.casefold() for object_id in ctx.world.frame.object_ids()}
    return phrase if phrase.casefold() in ids else f"the {phrase}"


def referred_object(
    ctx: Context, utterance: str, intent: str, phrase: str, found: Resolution | None = None
) -> tuple[str, float] | Turn:
    """The object a phrase refers to with its degree, or the turn that asks or says why not
    (`found`: the phrase already resolved, when the caller needed that first)."""
    if found is None:
        found = resolve(ctx.world, phrase, synonyms=ctx.synonyms)
    if ctx.chosen is not None and ctx.chosen[0] == phrase:
        chosen = [c for c in found.candidates if c[0] == ctx.chosen[1]]
        if chosen:
            return chosen[0]
    if not found.candidates:
        return _not_found(ctx, utterance, intent, phrase, found)
    if found.ambiguous:
        return _which(ctx, utterance, phrase, found)
    return found.candidates[0]


def _not_found(ctx: Context, utterance: str, intent: str, phrase: str, found: Resolution) -> Turn:
    if found.unknown_word is None:
        return ctx.turn(utterance, intent, f"I see no {phrase} here.")
    if not found.unknown_word:
        reply = "Which object? Name it by its id or type, as in 'where is the cup?'."
        return ctx.turn(utterance, intent, reply)
    reply = f"I don't know what {found.unknown_word!r} is."
    if found.suggestion is None:
        reply = reply[:-1] + ": no object on the table has that id or type."
    else:
        said = re.sub(
            rf"\b{re.escape(found.unknown_word)}\b",
            found.suggestion.lower(),
            utterance,
            count=1,
            flags=re.IGNORECASE,
        )
        ctx.ask(ConfirmReading(said))
        reply += f" Did you mean {found.suggestion!r}? (yes/no)"
    return ctx.turn(utterance, intent, reply)


def _which(ctx: Context, utterance: str, phrase: str, found: Resolution) -> Turn:
    offered = found.candidates[:3]
    ctx.ask(Choice(utterance, phrase, tuple(i for i, _ in offered)))
    options = replies.alternatives([f"{i} ({replies.degree_text(d)})" for i, d in offered])
    return ctx.turn(utterance, "clarify", f"Which one do you mean: {options}?")


# -- the demo table as a simulator -------------------------------------------------------
def edit(ctx: Context, utterance: str, request: Request) -> Turn:
    if request.action is None:  # "C2" alone: the table is not changed on a guess
        return ctx.turn(utterance, "unknown", replies.WHAT_TO_DO_WITH_THE_TABLE)
    if request.action != "show" and not ctx.world.frame.editable:
        return ctx.turn(
            utterance,
            "edit",
            f"I can only change the demo table; these percepts come from {ctx.world.frame.source}.",
        )
    if request.action == "move":
        return (_move_to if request.landmark else _move)(ctx, utterance, request)
    return _EDITS[request.action](ctx, utterance, request)


def _show(ctx: Context, utterance: str, request: Request) -> Turn:
    scene = f"S{request.scene_number or 1}"
    ctx.edit_frame(demo_frame(scene))
    features = replies.table_features_text(list(ctx.individual.items()))
    reply = f"The demo table now shows the paper's scene {scene}: {features}."
    return ctx.turn(utterance, "edit", reply, scene=ctx.individual)


def _put(ctx: Context, utterance: str, request: Request) -> Turn:
    word = request.object or ""
    type_name = ctx.synonyms.get(word.casefold(), word.rstrip("s").capitalize())
    relation = landmark = None
    if request.relation and request.landmark:
        relation = request.relation
        referred = referred_object(ctx, utterance, "edit", request.landmark)
        if isinstance(referred, Turn):
            return referred
        landmark = referred[0]
    try:
        frame, new = with_object(ctx.world.frame, type_name, relation=relation, landmark=landmark)
    except EditRefusedError as refused:
        return ctx.turn(utterance, "edit", f"I cannot put a {type_name.lower()}: {refused}.")
    ctx.edit_frame(frame)
    where = f" {relation.replace('_', ' ')} {landmark}" if landmark and relation else ""
    return _edited(ctx, utterance, f"I put a {type_name.lower()} ({new}){where}.")


def _target(ctx: Context, utterance: str, phrase: str) -> str | Turn:
    """The demo-table object a move or removal is about, or the turn that says why not."""
    referred = referred_object(ctx, utterance, "edit", phrase)
    return referred if isinstance(referred, Turn) else referred[0]


def _move(ctx: Context, utterance: str, request: Request) -> Turn:
    object_id = _target(ctx, utterance, request.object or "")
    if isinstance(object_id, Turn):
        return object_id
    direction = request.direction or "left"
    distance_m = request.distance_cm / 100 if request.distance_cm else STEP_M
    try:
        move = moved(ctx.world.frame, object_id, direction, distance_m=distance_m)
    except EditRefusedError as refused:
        return ctx.turn(utterance, "edit", str(refused))
    ctx.edit_frame(move.frame)
    done = f"I moved {object_id} {direction} by {move.distance_m * 100:.0f} cm"
    if move.blocked_by is not None:  # stopped short rather than into another box
        done += f" (not {distance_m * 100:.0f}: {move.blocked_by} is in the way)"
    return _edited(ctx, utterance, done + ".")


def _move_to(ctx: Context, utterance: str, request: Request) -> Turn:
    object_id = _target(ctx, utterance, request.object or "")
    if isinstance(object_id, Turn):
        return object_id
    relation = request.relation or "near"
    referred = referred_object(ctx, utterance, "edit", request.landmark or "")
    if isinstance(referred, Turn):
        return referred
    landmark = referred[0]
    place = relation.replace("_", " ")
    if landmark == object_id:
        onto = {"above": "onto", "below": "under"}.get(relation, place)
        return ctx.turn(utterance, "edit", f"I cannot put {object_id} {onto} itself.")
    try:
        frame = with_placed(ctx.world.frame, object_id, relation=relation, landmark=landmark)
    except EditRefusedError as refused:
        return ctx.turn(utterance, "edit", f"I cannot move {object_id}: {refused}.")
    ctx.edit_frame(frame)
    return _edited(ctx, utterance, f"I moved {object_id} {place} {landmark}.")


def _remove(ctx: Context, utterance: str, request: Request) -> Turn:
    object_id = _target(ctx, utterance, request.object or "")
    if isinstance(object_id, Turn):
        return object_id
    ctx.edit_frame(without(ctx.world.frame, object_id))
    return _edited(ctx, utterance, f"I took {object_id} away.")


def _edited(ctx: Context, utterance: str, done: str) -> Turn:
    features = replies.table_features_text(list(ctx.individual.items()))
    reply = f"{done} The table now gives {features}."
    return ctx.turn(utterance, "edit", reply, scene=ctx.individual)


_EDITS: dict[EditAction, Callable[[Context, str, Request], Turn]] = {
    "show": _show,
    "put": _put,
    "remove": _remove,
}
