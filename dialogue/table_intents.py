"""The questions about the table: describe (all of it, or one object), locate (an object, what
stands in a relation to one, or a side of the table), and check ("is the cup between the two
books?").

They read the percepts, never the memory, and change nothing; the objects a phrase means are
found in reference.py, which asks when the phrase does not pick them out.
"""

from __future__ import annotations

import re

from scenechat.dialogue import replies, table_talk
from scenechat.dialogue.context import Context
from scenechat.dialogue.reference import referred_object, referred_objects, resolution
from scenechat.dialogue.turn import Turn
from scenechat.grounding import relation_holds, resolve_region
from scenechat.language import Request


def describe(ctx: Context, utterance: str, request: Request) -> Turn:
    """The whole table, or one object when one is named ("tell me about the left book"), or
    one property of it ("and the right one?" after "how big is the left cup?")."""
    if request.object and request.attribute:
        return attribute(ctx, utterance, request)
    if request.object:
        referred = referred_object(ctx, utterance, "describe", request.object)
        if isinstance(referred, Turn):
            return referred
        object_id, degree = referred
        said = spoken(ctx, request.object)
        reply = table_talk.location(ctx.world, object_id, degree=degree, phrase=said)
        return ctx.turn(utterance, "describe", reply, objects=[object_id])
    reply = table_talk.description(ctx.world)
    return ctx.turn(utterance, "describe", reply, scene=ctx.individual)


def attribute(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "how tall is the vase?": its height, from its box; "what colour is the left book?":
    that the robot cannot see colours, said of the object meant with what it does perceive.
    When the words fit no object on the table, that it cannot answer such questions at all."""
    found = resolution(ctx, request.object or "")
    if not found.candidates and found.pronoun is None:  # "how big is the moon?"
        return ctx.turn(utterance, "unknown", replies.OUT_OF_DOMAIN)
    referred = referred_object(ctx, utterance, "describe", request.object or "", found)
    if isinstance(referred, Turn):
        return referred
    object_id, degree = referred
    said = spoken(ctx, request.object or "")
    reply = table_talk.attribute(
        ctx.world, object_id, request.attribute or "", degree=degree, phrase=said
    )
    return ctx.turn(utterance, "describe", reply, objects=[object_id])


def locate(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "where is the cup?" (`object`), "what is left of the book?" (`relation`, `landmark`),
    or "what is on the left side of the table?" (`region`)."""
    if request.region and not (request.object or request.landmark):
        return _region(ctx, utterance, request.region)
    phrase = request.object or request.landmark or ""
    relation = request.relation if request.object is None else None
    found = resolution(ctx, phrase)
    if found.plural and len(found.candidates) > 1:  # all of them, not one to choose
        ctx.mention(*(i for i, _ in found.candidates))
        said = spoken(ctx, phrase)
        if relation:  # "what is near the books?": near any of them
            reply = table_talk.related(ctx.world, relation, found.candidates, said=said)
        else:  # "where are the cups?"
            reply = table_talk.locations(ctx.world, found.candidates, phrase=said)
        return ctx.turn(utterance, "locate", reply, objects=[i for i, _ in found.candidates])
    referred = referred_object(ctx, utterance, "locate", phrase, found)
    if isinstance(referred, Turn):
        return referred
    object_id, degree = referred
    if relation:
        reply = table_talk.related(ctx.world, relation, [referred], said=object_id)
    else:
        reply = table_talk.location(ctx.world, object_id, degree=degree, phrase=spoken(ctx, phrase))
    return ctx.turn(utterance, "locate", reply, objects=[object_id])


def _region(ctx: Context, utterance: str, region: str) -> Turn:
    side = {"left": "left", "right": "right", "front": "front", "back": "back"}.get(region)
    found = resolve_region(ctx.world, side or "middle")
    where = f"on the {region} side of the table" if side else "in the middle of the table"
    clearly = [(i, d) for i, d in found if d >= REGION_SURE]
    if not clearly:
        partly = replies.joined([f"{i} ({d:.2f})" for i, d in found])
        reply = f"I see nothing {where}" + (f"; only partly: {partly}." if found else ".")
        return ctx.turn(utterance, "locate", reply, objects=[])
    ctx.mention(*(i for i, _ in clearly))
    listed = [f"{i} ({table_talk.typed(table_talk.object_of(ctx.world, i))}; {d:.2f} there)"
              for i, d in clearly]  # fmt: skip
    shown = replies.joined(replies.cut(listed, table_talk.DESCRIBE_OBJECTS))
    reply = f"{where.capitalize()}: {shown}."
    return ctx.turn(utterance, "locate", reply, objects=[i for i, _ in clearly])


REGION_SURE = 0.5
"""An object on a side to at least this is named as there; less, as only partly there."""


def check(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "is the cup between the two books?": how far the relation holds, as yes or no; "is
    there a book left of the cup?": whether any book does, and which one does most; "is book A
    on the right?": how far it stands on that side of the table."""
    if request.region and not request.landmark:
        return _on_the_side(ctx, utterance, request)
    landmarks = referred_objects(ctx, utterance, "check", request.landmark or "")
    if isinstance(landmarks, Turn):
        return landmarks
    relation = request.relation or "near"
    if _EXISTS.match(utterance):
        return _any_such(ctx, utterance, request, relation, [i for i, _ in landmarks])
    referred = referred_object(ctx, utterance, "check", request.object or "")
    if isinstance(referred, Turn):
        return referred
    object_id = referred[0]
    landmark_ids = [i for i, _ in landmarks if i != object_id]
    each = len(landmark_ids) > 1 and relation != "between"
    if each:  # "is the cup right of both books?": of each of them, not of the best one
        degree = min(relation_holds(ctx.world, object_id, relation, [one]) for one in landmark_ids)
    else:
        degree = relation_holds(ctx.world, object_id, relation, landmark_ids)
    ctx.mention(object_id)
    reply = _answered(_fact(object_id, relation, landmark_ids, each=each), degree)
    return ctx.turn(utterance, "check", reply, objects=[object_id, *landmark_ids])


def _on_the_side(ctx: Context, utterance: str, request: Request) -> Turn:
    meant = referred_objects(ctx, utterance, "check", request.object or "")
    if isinstance(meant, Turn):
        return meant
    region = request.region or "middle"
    degrees = dict(resolve_region(ctx.world, region))
    where = f"in the {region}" if region == "middle" else f"on the {region}"
    said = [
        _answered(f"{object_id} is {where} of the table", degrees.get(object_id, 0.0))
        for object_id, _ in meant
    ]
    ids = [object_id for object_id, _ in meant]
    return ctx.turn(utterance, "check", " ".join(said), objects=ids)


_EXISTS = re.compile(r"^\W*(?:(?:so|and|ok|um)\W+)*(?:is|are) there\b", re.IGNORECASE)


def _any_such(
    ctx: Context, utterance: str, request: Request, relation: str, landmark_ids: list[str]
) -> Turn:
    found = resolution(ctx, request.object or "")
    held = [
        (i, relation_holds(ctx.world, i, relation, [m for m in landmark_ids if m != i]))
        for i, _ in found.candidates
    ]
    best = max(held, key=lambda item: item[1], default=None)
    if best is None:
        return ctx.turn(utterance, "check", f"No: I see no {request.object} here.", objects=[])
    object_id, degree = best
    ctx.mention(object_id)
    fact = _fact(object_id, relation, [m for m in landmark_ids if m != object_id])
    return ctx.turn(utterance, "check", _answered(fact, degree), objects=[object_id, *landmark_ids])


def _fact(object_id: str, relation: str, landmark_ids: list[str], *, each: bool = False) -> str:
    place = replies.place_words(relation)
    others = replies.joined(landmark_ids) if landmark_ids else "itself"
    if each:
        others = f"both {others}" if len(landmark_ids) == 2 else f"each of {others}"
    return f"{object_id} is {place} {others}"


def _answered(fact: str, degree: float) -> str:
    if degree >= CHECK_YES:
        return f"Yes: {fact} ({replies.degree_word(degree)}, {replies.degree_text(degree)})."
    if degree > 0.0:
        return f"Only partly: {fact} to {replies.degree_text(degree)}."
    return f"No: {fact.replace(' is ', ' is not ', 1)} (0.00)."


CHECK_YES = 0.5
"""A relation that holds to at least this is answered "yes"; below it, "only partly"."""


def spoken(ctx: Context, phrase: str) -> str:
    """The phrase as a reply repeats it: "the cups", but an id as it is ("C2")."""
    ids = {object_id.casefold() for object_id in ctx.world.frame.object_ids()}
    return phrase if phrase.casefold() in ids else f"the {phrase}"
