"""The intents about learned scenes: teach, recognise, list, forget, rename, undo.

Each handler is a function of the context, what was said and how it was read; whatever
changes the memory returns only once the memory has committed it, so a reply that says "I
learned" is never ahead of the file.
"""

from __future__ import annotations

from scenechat.dialogue import replies
from scenechat.dialogue.context import Context
from scenechat.dialogue.names import match_name
from scenechat.dialogue.questions import AskName, ConfirmForget, ConfirmWiden
from scenechat.dialogue.turn import Edges, Match, Turn
from scenechat.language import Request
from scenechat.memory import UnknownSceneError, checked_name
from scenechat.reasoner import GeneralisationError

LIST_NAMES = 20
"""A list reply names this many scenes; the JSON `scenes` key has them all."""
LIST_RELATIONS = 12
"""...and the strongest this many relations; the JSON `hierarchy` key has every pair."""
NOTHING_TO_LEARN = (
    "I see no typed objects in any relation here, so there is nothing to learn. "
    "Show me a scene with related objects first."
)


def teach(ctx: Context, utterance: str, request: Request) -> Turn:
    return teach_as(ctx, utterance, request.name or "")


def teach_as(ctx: Context, utterance: str, said_name: str) -> Turn:
    """Learn the current scene as `said_name`, or say why not, or ask before widening."""
    name = checked_name(said_name)
    individual = ctx.individual
    if not individual:
        return ctx.turn(utterance, "teach", NOTHING_TO_LEARN, scene=individual)
    existing = _existing(ctx, name)
    if existing is not None:
        return _reteach(ctx, utterance, existing)
    ctx.memory.learn(name, individual)  # returns only once committed
    also = [
        replies.graded(m.name, m.degree)
        for m in ctx.matches()
        if m.name != name and m.degree >= ctx.memory.settings.threshold
    ]
    reply = f"I learned {name!r} from {replies.features_text(list(individual.items()))}."
    if also:
        reply += f" It also counts as {replies.joined(also)}."
    return ctx.turn(utterance, "teach", reply, scene=individual, learned=name)


def _reteach(ctx: Context, utterance: str, name: str) -> Turn:
    """Teaching a known name: nothing to do, or a widening the person must confirm."""
    individual = ctx.individual
    degree = ctx.degrees().get(name, 0.0)
    if degree >= ctx.memory.settings.threshold:
        reply = f"I already know this as {replies.graded(name, degree)}; nothing to change."
        return ctx.turn(utterance, "teach", reply, scene=individual)
    try:
        widened = ctx.memory.widened(name, individual)
    except GeneralisationError:
        reply = (
            f"This scene shares no feature with the {name!r} I know, so I cannot widen it "
            "to cover both. Give this one another name."
        )
        return ctx.turn(utterance, "teach", reply, scene=individual)
    ctx.ask(ConfirmWiden(name, individual))
    reply = (
        f"This does not look like the {name!r} I know ({replies.degree_word(degree)}, "
        f"{replies.degree_text(degree)}). Shall I widen {name!r} to cover both? It would "
        f"then need {replies.class_text(widened)}"
        f"{replies.dropped_text(ctx.memory.scene_class(name), widened)}. Say yes or no."
    )
    return ctx.turn(utterance, "clarify", reply, scene=individual)


def widen(ctx: Context, utterance: str, question: ConfirmWiden) -> Turn:
    """The confirmed widening: the class now covers every example taught for the name."""
    ctx.memory.widen(question.name, question.example)  # returns only once committed
    needs = replies.class_text(ctx.memory.scene_class(question.name))
    reply = f"I widened {question.name!r} to cover both: it now needs {needs}."
    return ctx.turn(utterance, "teach", reply, scene=question.example, learned=question.name)


def recognise(ctx: Context, utterance: str, _: Request) -> Turn:
    ctx.object_answer = None  # the answer is about the scene now, whatever it finds
    matches = ctx.matches()
    reply = _recognition_reply(ctx, matches)
    return ctx.turn(utterance, "recognise", reply, scene=ctx.individual, matches=tuple(matches))


def _recognition_reply(ctx: Context, matches: list[Match]) -> str:
    if not len(ctx.memory):
        ctx.ask(AskName(ctx.individual))
        return "I don't know any scenes yet. What is this? Tell me its name."
    if not ctx.individual:
        return "I see no typed objects in any relation here, so I cannot recognise a scene."
    threshold = ctx.memory.settings.threshold
    sure = [replies.graded(m.name, m.degree) for m in matches if m.degree >= threshold]
    like = [replies.graded(m.name, m.degree) for m in matches if m.degree < threshold]
    if sure:
        ctx.topic = matches[0].name
        ctx.object_answer = None
        reply = f"This is {replies.joined(sure)}."
        return reply + (f" It is also like {replies.joined(like)}." if like else "")
    ctx.ask(AskName(ctx.individual))
    if like:
        ctx.topic = matches[0].name
        ctx.object_answer = None
        return (
            f"I don't recognise this scene. It is most like {replies.joined(like[:3])}. "
            "What is it? Tell me its name."
        )
    return "I don't know this scene. What is it? Tell me its name."


def list_scenes(ctx: Context, utterance: str, _: Request) -> Turn:
    names = ctx.memory.names()
    hierarchy = ctx.memory.hierarchy
    if not names:
        reply = "I don't know any scenes yet. Show me one and say 'this is a ...'."
    else:
        shown = replies.cut(list(names), LIST_NAMES)
        reply = f"I know {len(names)} scene{'s' if len(names) != 1 else ''}: "
        reply += replies.joined(shown) + "."
        reply += "".join(
            f" {sub} is a kind of {replies.graded(sup, degree)}."
            for sub, sup, degree in hierarchy.strongest_first(LIST_RELATIONS)
        )
        if len(hierarchy) > LIST_RELATIONS:
            reply += (
                f" And {len(hierarchy) - LIST_RELATIONS} weaker relations: ask 'how is A "
                "related to B?' about any two."
            )
    return ctx.turn(utterance, "list", reply, scenes=names, hierarchy=Edges(hierarchy))


def undo(ctx: Context, utterance: str, _: Request) -> Turn:
    """The last change taken back: an edit of the demo table when it came after the last
    change to memory ("remove B", "oops, undo that" puts B back), else that change."""
    if ctx.undo_edit():
        features = replies.table_features_text(list(ctx.individual.items()))
        reply = f"I put the table back as it was before that edit. It gives {features}."
        return ctx.turn(utterance, "undo", reply, scene=ctx.individual)
    undone = ctx.memory.undo()  # returns only once committed
    ctx.memory_undone()
    if undone is None:
        return ctx.turn(utterance, "undo", "There is nothing to undo.")
    reply = {
        "learn": f"I undid learning {undone.name!r}: I no longer know it.",
        "widen": f"I undid widening {undone.name!r}: it is as it was before.",
        "forget": f"I remember {undone.name!r} again.",
        "rename": f"{undone.other_name!r} is called {undone.name!r} again.",
    }[undone.kind]
    return ctx.turn(utterance, "undo", reply)


def rename(ctx: Context, utterance: str, request: Request) -> Turn:
    name, new_name = request.name or "", checked_name(request.new_name or "")
    try:
        old, new = ctx.memory.rename(name, new_name)
    except UnknownSceneError:
        return ctx.turn(utterance, "rename", unknown_name_reply(ctx, name))
    return ctx.turn(utterance, "rename", f"I renamed {old!r} to {new!r}.")


def forget(ctx: Context, utterance: str, request: Request) -> Turn:
    name = request.name or ""
    try:
        stored = ctx.memory.forget(name)
    except UnknownSceneError:
        found = match_name(name, ctx.memory.names())
        guess = found.name or (found.candidates[0] if found.candidates else None)
        if guess is not None:  # forgetting is not done on a guess: ask
            ctx.ask(ConfirmForget(guess))
            reply = f"I don't know a scene called {name!r}. Did you mean {guess!r}? (yes/no)"
            return ctx.turn(utterance, "clarify", reply)
        return ctx.turn(utterance, "forget", unknown_name_reply(ctx, name))
    return ctx.turn(utterance, "forget", f"I forgot {stored!r}.")


def unknown_name_reply(ctx: Context, name: str) -> str:
    """ "I don't know a scene called 'X'", with the names it might have meant or knows; with
    no name heard ("how similar is this to"), which scene was meant."""
    known = ctx.memory.names()
    if not name.strip():
        if not known:
            return "Which scene do you mean? I know no scenes yet: say 'this is a NAME'."
        options = replies.alternatives(replies.cut([repr(n) for n in known], 10, more="another"))
        return f"Which scene do you mean: {options}?"
    if not known:
        return f"I don't know a scene called {name!r}; I know no scenes yet."
    found = match_name(name, known)
    close = [found.name] if found.name else list(found.candidates)
    if close:
        options = replies.alternatives([repr(c) for c in close])
        return f"I don't know a scene called {name!r}. Did you mean {options}?"
    listed = replies.joined(replies.cut(list(known), 10, more="more"))
    return f"I don't know a scene called {name!r}. I know {listed}."


def _existing(ctx: Context, name: str) -> str | None:
    try:
        return ctx.memory.resolve(name)
    except UnknownSceneError:
        return None
