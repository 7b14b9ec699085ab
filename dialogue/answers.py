"""Answers to the robot's own questions: yes or no, a name, an object picked.

The robot asked at most one thing (`Context.question`). The next utterance answers it when it
fits the question; otherwise `answer_question` returns None and the utterance is taken as a new
one, and the question is dropped either way.
"""

from __future__ import annotations

from dataclasses import replace

from scenechat.dialogue import replies
from scenechat.dialogue.caution import plausible_name
from scenechat.dialogue.choice import Choice
from scenechat.dialogue.context import Context
from scenechat.dialogue.questions import (
    AskName,
    ChooseReading,
    ConfirmForget,
    ConfirmReading,
    ConfirmRequest,
    ConfirmWiden,
    Perform,
    Picked,
    Question,
    Replay,
)
from scenechat.dialogue.scene_intents import forget, teach_as, widen
from scenechat.dialogue.turn import Turn
from scenechat.language import Request, bare_name

Answer = Turn | Replay | Perform
"""A turn, or what the manager is to do to make it (answer again, or carry out a reading)."""


def answer_question(
    ctx: Context, utterance: str, request: Request, question: Question
) -> Answer | None:
    """What answers `question` with `utterance`, or None: a new utterance."""
    if isinstance(question, Choice):
        return _chose(ctx, utterance, request, question)
    if isinstance(question, ChooseReading):
        return _chose_reading(ctx, utterance, request, question)
    if isinstance(question, AskName) and _bare_answer(ctx, utterance, request):
        return teach_as(ctx, utterance, bare_name(utterance))
    if request.intent not in ("yes", "no"):
        return None
    return _confirmed(ctx, utterance, question, accept=request.intent == "yes")


def _bare_answer(ctx: Context, utterance: str, request: Request) -> bool:
    """An answer to "what is it?" that is only a name ("a kitchen", "a reading desk"), not a
    new request: read alone it may resemble one ("a reading desk" is like "is this a reading
    desk?"), but as an answer it is a name when it reads as one and asks nothing."""
    if request.intent in ("unknown", "out_of_domain"):
        return True
    words = utterance.casefold().split()
    only_a_name = (
        "?" not in utterance
        and not set(words) & _REQUEST_WORDS
        and plausible_name(bare_name(utterance), things=ctx.reader.model.things)
    )
    if only_a_name:
        return True
    unsure = request.confidence < ctx.reader.settings.ask_below
    return (request.intent == "teach" and request.name is None) or unsure


_REQUEST_WORDS = frozenset(
    {"forget", "rename", "undo", "what", "how", "where", "why", "which", "show", "move", "put",
     "remove", "delete", "help", "quit", "list", "describe", "compare", "similar", "like"}
)  # fmt: skip
"""Words that make an answer a new request rather than a name."""


def _confirmed(ctx: Context, utterance: str, question: Question, *, accept: bool) -> Answer:
    """A yes or no to a question that asked for one."""
    if not accept:
        return _declined(ctx, utterance, question)
    if isinstance(question, ConfirmReading):
        return Replay(question.utterance, said=utterance)
    if isinstance(question, ConfirmForget):
        return forget(ctx, utterance, Request("forget", name=question.name))
    if isinstance(question, ConfirmWiden):
        return widen(ctx, utterance, question)
    if isinstance(question, ConfirmRequest):
        return Perform(utterance, question.request)
    return ctx.turn(utterance, "clarify", "Tell me its name: say 'this is a ...'.")


def _declined(ctx: Context, utterance: str, question: Question) -> Turn:
    if isinstance(question, ConfirmForget):
        return ctx.turn(utterance, "forget", f"All right, I keep {question.name!r}.")
    if isinstance(question, ConfirmWiden):
        return ctx.turn(utterance, "teach", f"All right, {question.name!r} stays as it was.")
    return ctx.turn(utterance, "clarify", "All right.")


FIRST = frozenset({"first", "1", "1st", "former", "the first", "the first one", "first one"})
SECOND = frozenset({"second", "2", "2nd", "latter", "the second", "the second one", "second one"})


def _chose_reading(
    ctx: Context, utterance: str, request: Request, question: ChooseReading
) -> Answer | None:
    """ "the first", "the second", a yes (the first), a no, or words that read as one of them."""
    said = " ".join(utterance.casefold().strip(" .!?").split())
    first, second = question.readings
    if said in FIRST or request.intent == "yes":
        return Perform(utterance, first)
    if said in SECOND:
        return Perform(utterance, second)
    if request.intent == "no" or said in ("neither", "none", "neither of them"):
        return ctx.turn(utterance, "clarify", "All right.")
    matching = [r for r in question.readings if r.intent == request.intent]
    if len(matching) == 1 and request.confidence >= ctx.reader.settings.ask_below:
        return Perform(utterance, matching[0])
    return None


def _chose(ctx: Context, utterance: str, request: Request, choice: Choice) -> Answer | None:
    """The original utterance answered about the object picked, or None: a new utterance."""
    if request.intent == "no":
        return ctx.turn(utterance, "clarify", "All right.")
    fitting = choice.fitting(utterance, world=ctx.world, synonyms=ctx.synonyms)
    if not fitting:
        return None
    if len(fitting) > 1:
        ctx.ask(replace(choice, offered=fitting))
        reply = f"That fits {replies.joined(list(fitting))} alike: which one?"
        return ctx.turn(utterance, "clarify", reply)
    return Replay(choice.utterance, said=utterance, picked=Picked(choice.phrase, fitting[0]))
