"""Answers to the robot's own questions: yes or no, a name, an object picked.

The robot asked at most one thing (`Context.question`). The next utterance answers it when it
fits the question; otherwise `answer_question` returns None and the utterance is taken as a new
one, and the question is dropped either way.
"""

from __future__ import annotations

from dataclasses import replace

from scenechat.dialogue import replies
from scenechat.dialogue.choice import Choice
from scenechat.dialogue.context import Context
from scenechat.dialogue.questions import (
    AskName,
    ConfirmForget,
    ConfirmReading,
    ConfirmWiden,
    Question,
)
from scenechat.dialogue.request import Request
from scenechat.dialogue.scene_intents import forget, teach_as, widen
from scenechat.dialogue.turn import Turn
from scenechat.dialogue.understanding import clean_name, strip_article


def answer_question(
    ctx: Context, utterance: str, request: Request, question: Question
) -> Turn | None:
    """The turn that answers `question` with `utterance`, or None: a new utterance."""
    if isinstance(question, Choice):
        return _chose(ctx, utterance, request, question)
    if isinstance(question, AskName) and request.intent == "unknown":
        return teach_as(ctx, utterance, clean_name(strip_article(utterance)))
    if request.intent not in ("yes", "no"):
        return None
    return _confirmed(ctx, utterance, question, accept=request.intent == "yes")


def _confirmed(ctx: Context, utterance: str, question: Question, *, accept: bool) -> Turn:
    """A yes or no to a question that asked for one."""
    if not accept:
        return _declined(ctx, utterance, question)
    if isinstance(question, ConfirmReading):
        return replace(ctx.answer(question.utterance), user=utterance)
    if isinstance(question, ConfirmForget):
        return forget(ctx, utterance, Request("forget", name=question.name))
    if isinstance(question, ConfirmWiden):
        return widen(ctx, utterance, question)
    return ctx.turn(utterance, "clarify", "Tell me its name: say 'this is a ...'.")


def _declined(ctx: Context, utterance: str, question: Question) -> Turn:
    if isinstance(question, ConfirmForget):
        return ctx.turn(utterance, "forget", f"All right, I keep {question.name!r}.")
    if isinstance(question, ConfirmWiden):
        return ctx.turn(utterance, "teach", f"All right, {question.name!r} stays as it was.")
    return ctx.turn(utterance, "clarify", "All right.")


def _chose(ctx: Context, utterance: str, request: Request, choice: Choice) -> Turn | None:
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
    ctx.chosen = (choice.phrase, fitting[0])
    try:
        return replace(ctx.answer(choice.utterance), user=utterance)
    finally:
        ctx.chosen = None
