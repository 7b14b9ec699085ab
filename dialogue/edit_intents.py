"""The demo table as a simulator: show one of the paper's scenes, put, move, remove, swap.

An edit changes the table only when every object it names is grounded: the phrase picks out
one object (or exactly the objects a plural names), else reference.py asks which. The table
before the edit is kept, so "undo" puts it back; learned scenes are never touched here.
"""

from __future__ import annotations

from collections.abc import Callable

from scenechat.dialogue import replies
from scenechat.dialogue.context import Context
from scenechat.dialogue.reference import referred_object, referred_objects
from scenechat.dialogue.turn import Turn
from scenechat.grounding import (
    STEP_M,
    EditRefusedError,
    Frame,
    added,
    demo_frame,
    moved,
    moved_away_from,
    moved_closer_to,
    placed,
    swapped,
    with_object,
    without,
)
from scenechat.language import EditAction, Request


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
    relation = request.relation if request.landmark else None
    landmark_ids: tuple[str, ...] = ()
    if relation is not None:
        landmarks = _landmarks(ctx, utterance, relation, request.landmark or "")
        if isinstance(landmarks, Turn):
            return landmarks
        landmark_ids = landmarks
    try:
        if relation is None:
            frame, new = with_object(ctx.world.frame, type_name, relation=None, landmark=None)
        else:
            frame, new = added(
                ctx.world.frame, type_name, relation=relation, landmark_ids=landmark_ids
            )
    except EditRefusedError as refused:
        return ctx.turn(utterance, "edit", f"I cannot put a {type_name.lower()}: {refused}.")
    ctx.edit_frame(frame)
    ctx.mention(new)
    where = (
        f" {replies.place_words(relation)} {replies.joined(list(landmark_ids))}" if relation else ""
    )
    return _edited(
        ctx, utterance, f"I put a {type_name.lower()} ({new}){where}.", objects=landmark_ids
    )


def _landmarks(ctx: Context, utterance: str, relation: str, phrase: str) -> tuple[str, ...] | Turn:
    """The landmark ids a place needs: two for "between" ("the books", "B and D"), else one."""
    if relation == "between":
        found = referred_objects(ctx, utterance, "edit", phrase, count=2)
        return found if isinstance(found, Turn) else tuple(i for i, _ in found)
    one = referred_object(ctx, utterance, "edit", phrase)
    return one if isinstance(one, Turn) else (one[0],)


def _moved(
    ctx: Context, utterance: str, phrase: str, *, excluding: tuple[str, ...] = ()
) -> tuple[str, ...] | Turn:
    """The objects a change is made to: singled out, fitting well enough, never a landmark of
    the same change ("put the book on D" on a table of two books is the other one)."""
    found = referred_objects(ctx, utterance, "edit", phrase, acting=True, excluding=excluding)
    return found if isinstance(found, Turn) else tuple(i for i, _ in found)


def _move(ctx: Context, utterance: str, request: Request) -> Turn:
    targets = _moved(ctx, utterance, request.object or "")
    if isinstance(targets, Turn):
        return targets
    direction = request.direction or "left"
    distance_m = request.distance_cm / 100 if request.distance_cm else STEP_M
    frame, done = ctx.world.frame, []
    for object_id in targets:
        try:
            move = moved(frame, object_id, direction, distance_m=distance_m)
        except EditRefusedError as refused:
            return ctx.turn(utterance, "edit", str(refused))  # nothing moved: all or none
        frame = move.frame
        said = f"{object_id} {direction} by {move.distance_m * 100:.0f} cm"
        if move.blocked_by is not None:  # stopped short rather than into another box
            said += f" (not {distance_m * 100:.0f}: {move.blocked_by} is in the way)"
        done.append(said)
    ctx.edit_frame(frame)
    return _edited(ctx, utterance, f"I moved {replies.joined(done)}.", objects=targets)


def _move_to(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "move the cup next to D", "move them behind the laptop" (each of them, in turn)."""
    relation = request.relation or "near"
    said_before = list(ctx.mentioned)
    landmarks = _landmarks(ctx, utterance, relation, request.landmark or "")
    if isinstance(landmarks, Turn):
        return landmarks
    ctx.mentioned = said_before  # "put it next to D": "it" is what was said before, not D
    targets = _moved(ctx, utterance, request.object or "", excluding=landmarks)
    if isinstance(targets, Turn):
        return targets
    ctx.mention(*landmarks)
    if set(targets) & set(landmarks):
        onto = {"above": "onto", "below": "under"}.get(relation, replies.place_words(relation))
        itself = next(i for i in targets if i in landmarks)
        return ctx.turn(utterance, "edit", f"I cannot put {itself} {onto} itself.")
    frame = ctx.world.frame
    try:
        for object_id in targets:
            frame = _placed(frame, object_id, relation=relation, landmark_ids=landmarks)
    except EditRefusedError as refused:
        return ctx.turn(utterance, "edit", f"I cannot move {object_id}: {refused}.")
    ctx.edit_frame(frame)
    ctx.mention(*targets)
    where = f"{replies.place_words(relation)} {replies.joined(list(landmarks))}"
    moved_ids = replies.joined(list(targets))
    return _edited(ctx, utterance, f"I moved {moved_ids} {where}.", objects=targets)


def _placed(frame: Frame, object_id: str, *, relation: str, landmark_ids: tuple[str, ...]) -> Frame:
    """The table with the object at the place: the composed places move it by a step or to
    touching; a relation or "between" places it there."""
    if relation == "closer_to":
        return moved_closer_to(frame, object_id, landmark_id=landmark_ids[0]).frame
    if relation == "away_from":
        return moved_away_from(frame, object_id, landmark_id=landmark_ids[0]).frame
    return placed(frame, object_id, relation=relation, landmark_ids=landmark_ids)


def _swap(ctx: Context, utterance: str, request: Request) -> Turn:
    """ "swap B and D", "swap the two books", "swap them"."""
    if request.landmark:
        first = referred_object(ctx, utterance, "edit", request.object or "", acting=True)
        if isinstance(first, Turn):
            return first
        second = referred_object(
            ctx, utterance, "edit", request.landmark, acting=True, excluding=(first[0],)
        )
        if isinstance(second, Turn):
            return second
        pair = (first[0], second[0])
    else:
        both = referred_objects(ctx, utterance, "edit", request.object or "", count=2, acting=True)
        if isinstance(both, Turn):
            return both
        pair = (both[0][0], both[1][0])
    try:
        frame = swapped(ctx.world.frame, object_ids=pair)
    except EditRefusedError as refused:
        return ctx.turn(utterance, "edit", f"I cannot swap them: {refused}.")
    ctx.edit_frame(frame)
    ctx.mention(*pair)
    return _edited(ctx, utterance, f"I swapped {pair[0]} and {pair[1]}.", objects=pair)


def _remove(ctx: Context, utterance: str, request: Request) -> Turn:
    targets = _moved(ctx, utterance, request.object or "")
    if isinstance(targets, Turn):
        return targets
    frame = ctx.world.frame
    for object_id in targets:
        frame = without(frame, object_id)
    ctx.edit_frame(frame)
    ctx.mentioned = [m for m in ctx.mentioned if m not in targets]
    return _edited(ctx, utterance, f"I took {replies.joined(list(targets))} away.", objects=targets)


def _edited(ctx: Context, utterance: str, done: str, *, objects: tuple[str, ...]) -> Turn:
    features = replies.table_features_text(list(ctx.individual.items()))
    reply = f"{done} The table now gives {features}."
    return ctx.turn(utterance, "edit", reply, scene=ctx.individual, objects=objects)


_EDITS: dict[EditAction, Callable[[Context, str, Request], Turn]] = {
    "show": _show,
    "put": _put,
    "remove": _remove,
    "swap": _swap,
}
