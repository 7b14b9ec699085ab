"""The intents that compare: how alike a scene is to a learned one, two learned ones to each
other, and why (feature by feature, or what the scene lacks)."""

from __future__ import annotations

import numpy as np

from scenechat.dialogue import replies
from scenechat.dialogue.context import Context
from scenechat.dialogue.explanations import explanation, what_is_missing
from scenechat.dialogue.names import match_name
from scenechat.dialogue.scene_intents import unknown_name_reply
from scenechat.dialogue.turn import Subsumption, Turn
from scenechat.language import Request
from scenechat.reasoner import lacking_counts


def similarity(ctx: Context, utterance: str, request: Request) -> Turn:
    named = named_scene(ctx, utterance, "similarity", request.name or "")
    if isinstance(named, Turn):
        return named
    if request.other:
        other = named_scene(ctx, utterance, "similarity", request.other)
        return other if isinstance(other, Turn) else _relation(ctx, utterance, named, other)
    degree = ctx.degrees().get(named, 0.0)
    ctx.topic = named
    ctx.object_answer = None
    if degree >= ctx.memory.settings.threshold:
        reply = f"Yes: this is {replies.graded(named, degree)}."
    elif degree > 0.0:
        reply = (
            f"Not quite: this is {replies.degree_word(degree)} like {named!r} "
            f"({replies.degree_text(degree)}). Ask 'why?' to hear what differs."
        )
    else:
        reply = f"No: this is not like {named!r} at all (0.00). Ask 'why?' to hear why."
    return ctx.turn(
        utterance, "similarity", reply, scene=ctx.individual, matches=tuple(ctx.matches())
    )


def _relation(ctx: Context, utterance: str, first: str, second: str) -> Turn:
    hierarchy = ctx.memory.hierarchy
    down, up = hierarchy.degree(first, second), hierarchy.degree(second, first)
    if first == second:
        reply = f"{first!r} and {second!r} are the same scene."
    elif down == 0.0 and up == 0.0:
        reply = f"Neither is a kind of the other: {first!r} and {second!r} share too little."
    else:
        reply = (
            f"Every {first} is a {second} to {replies.degree_text(down)} "
            f"({replies.degree_word(down)}), and every {second} a {first} to "
            f"{replies.degree_text(up)} ({replies.degree_word(up)})."
        )
    pairs = (Subsumption(first, second, down), Subsumption(second, first, up))
    return ctx.turn(utterance, "similarity", reply, hierarchy=pairs)


def explain(ctx: Context, utterance: str, request: Request) -> Turn:
    if request.missing:
        return _missing(ctx, utterance, request)
    if request.name:
        named = named_scene(ctx, utterance, "explain", request.name)
        if isinstance(named, Turn):
            return named
    elif ctx.topic is not None and ctx.topic in ctx.memory.names():
        named = ctx.topic
    elif matches := ctx.matches():
        named = matches[0].name
    elif (closest := _closest(ctx)) is not None:
        reply = f"Nothing I know fits this scene; the closest is {closest!r}. " + explanation(
            closest, ctx.memory.scene_class(closest), ctx.individual, 0.0
        )
        return ctx.turn(utterance, "explain", reply, scene=ctx.individual)
    else:
        reply = "There is nothing to explain yet: I know no scenes."
        return ctx.turn(utterance, "explain", reply)
    degree = ctx.degrees().get(named, 0.0)
    reply = explanation(named, ctx.memory.scene_class(named), ctx.individual, degree)
    return ctx.turn(utterance, "explain", reply, scene=ctx.individual)


def _missing(ctx: Context, utterance: str, request: Request) -> Turn:
    named = named_scene(ctx, utterance, "explain", request.name or "")
    if isinstance(named, Turn):
        return named
    reply = what_is_missing(
        named,
        ctx.memory.scene_class(named),
        ctx.individual,
        ctx.degrees().get(named, 0.0),
        threshold=ctx.memory.settings.threshold,
    )
    return ctx.turn(utterance, "explain", reply, scene=ctx.individual)


def _closest(ctx: Context) -> str | None:
    """The learned scene this one lacks the fewest features of (the first taught on ties)."""
    table = ctx.memory.table
    lacking = lacking_counts(table, ctx.individual)
    live = table.live_rows()
    if live.size == 0:
        return None
    return table.name(int(live[np.argmin(lacking[live])]))


def named_scene(ctx: Context, utterance: str, intent: str, said: str) -> str | Turn:
    """The known scene a person means, or the turn that asks or says it is unknown."""
    found = match_name(said, ctx.memory.names())
    if found.name is not None:
        return found.name
    if found.candidates:
        options = replies.alternatives([repr(c) for c in found.candidates])
        reply = f"I don't know a scene called {said!r}. Do you mean {options}?"
        return ctx.turn(utterance, "clarify", reply)
    return ctx.turn(utterance, intent, unknown_name_reply(ctx, said))
