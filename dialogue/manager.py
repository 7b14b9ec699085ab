"""The dialogue manager: one utterance in, one turn out, against the percepts and the memory.

The manager is the small core every front end drives (the chat, the script runner, serve,
tests). It reads the utterance, settles the question it was waiting on, and hands the request
to the intent's handler from `HANDLERS`, a table the type checker sees whole. It never prints
and never touches the recording: observers registered with `observe` see each finished turn,
and an observer that fails is reported once and then left out, so a broken recording cannot
break a conversation.
"""

from __future__ import annotations

import os
import re
import sys
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Final

from scenechat.dialogue import (
    comparison_intents,
    correction_intents,
    edit_intents,
    replies,
    scene_intents,
    table_intents,
)
from scenechat.dialogue.answers import answer_question
from scenechat.dialogue.caution import should_ask
from scenechat.dialogue.context import Context
from scenechat.dialogue.correction_intents import as_correction
from scenechat.dialogue.ellipsis import CARRIED, elided
from scenechat.dialogue.paraphrase import what_it_would_do
from scenechat.dialogue.questions import (
    ChooseReading,
    ConfirmReading,
    ConfirmRequest,
    Perform,
    Picked,
    Replay,
)
from scenechat.dialogue.turn import Turn, TurnEvent
from scenechat.grounding import DEFAULT_SYNONYMS, Frame, GroundedScene, demo_frame, ground
from scenechat.language import (
    MAX_UTTERANCE_CHARS,
    MEMORY_CHANGING,
    Intent,
    Reader,
    Reading,
    Request,
    complete,
    default_reader,
)
from scenechat.memory import SceneMemory
from scenechat.reasoner import Hierarchy, ScenechatError

Observer = Callable[[TurnEvent], None]
Handler = Callable[[Context, str, Request], Turn]
CONFIRM_WHEN_GUESSED = frozenset({"teach", "forget", "rename", "undo", "yes", "no", "quit"})
"""Intents that change memory or end the chat: never acted on from a typo-corrected guess."""
NEEDS_NO_PERCEPTS = frozenset(
    {"help", "quit", "unknown", "out_of_domain", "list", "yes", "no", "undo", "rename", "forget"}
)
"""Intents answered from the memory alone: they never wait for a live source's first frame."""


def _help(ctx: Context, utterance: str, _: Request) -> Turn:
    return ctx.turn(utterance, "help", ctx.reader.model.description.help_text())


def _quit(ctx: Context, utterance: str, _: Request) -> Turn:
    return ctx.turn(utterance, "quit", replies.GOODBYE)


def _nothing_asked(ctx: Context, utterance: str, _: Request) -> Turn:
    return ctx.turn(utterance, "unknown", "There is nothing for me to confirm right now.")


def _out_of_domain(ctx: Context, utterance: str, request: Request) -> Turn:
    if request.object and request.attribute:  # "how tall is the vase?", "what colour is it?"
        return table_intents.attribute(ctx, utterance, request)
    return ctx.turn(utterance, "unknown", replies.OUT_OF_DOMAIN)


def _unknown(ctx: Context, utterance: str, request: Request) -> Turn:
    return ctx.turn(utterance, "unknown", _not_understood(request))


HANDLERS: Final[Mapping[Intent, Handler]] = {
    "teach": scene_intents.teach,
    "recognise": scene_intents.recognise,
    "list": scene_intents.list_scenes,
    "forget": scene_intents.forget,
    "rename": scene_intents.rename,
    "undo": scene_intents.undo,
    "similarity": comparison_intents.similarity,
    "explain": comparison_intents.explain,
    "describe": table_intents.describe,
    "locate": table_intents.locate,
    "check": table_intents.check,
    "edit": edit_intents.edit,
    "correct": correction_intents.correct,
    "deny": correction_intents.deny,
    "confidence": correction_intents.confidence,
    "help": _help,
    "quit": _quit,
    "yes": _nothing_asked,
    "no": _nothing_asked,
    "out_of_domain": _out_of_domain,
    "unknown": _unknown,
}
"""Each intent's handler; a test checks that every intent has one."""


def _unclear(ctx: Context, utterance: str, reading: Reading) -> Turn | None:
    """The question to ask instead of acting on a reading that is not clear, or None.

    Below `ask_below`, or with a runner-up within `close_readings`, the robot asks which was
    meant; a reading that would change the memory is confirmed below `confirm_below` and
    whenever its key words were typo-corrected."""
    request, other = reading.request, reading.runner_up
    if request.intent == "unknown" or not complete(request):
        return None  # the handler says what it needs ("a scene needs a name")
    settings = ctx.reader.settings
    close = other is not None and request.confidence - other.confidence < settings.close_readings
    if other is not None and (close or request.confidence < settings.ask_below):
        ctx.ask(ChooseReading((request, other)))
        reply = f"Do you want me to {what_it_would_do(request)}, or to {what_it_would_do(other)}?"
        return ctx.turn(utterance, "clarify", reply)
    if request.confidence < settings.ask_below:
        return ctx.turn(utterance, "unknown", _not_understood(request))
    if request.intent in CONFIRM_WHEN_GUESSED and request.corrected is not None:
        ctx.ask(ConfirmReading(request.corrected))
        return ctx.turn(
            utterance, "clarify", f"Did you mean \u201c{request.corrected}\u201d? (yes/no)"
        )
    on_table = frozenset(t.casefold() for t in _things(ctx.world, ctx.synonyms))
    things = ctx.reader.model.things | on_table
    if (
        should_ask(
            utterance, request, things=things, on_table=on_table, from_clause=reading.from_clause
        )
        or (request.intent == "undo" and not ctx.changed_here())
        or (request.intent in MEMORY_CHANGING and request.confidence < settings.confirm_below)
    ):  # a correction said as one ("no, call it X") is sure; one only guessed at is asked
        ctx.ask(ConfirmRequest(request))
        return ctx.turn(utterance, "clarify", f"Shall I {what_it_would_do(request)}? (yes/no)")
    return None


def _not_understood(request: Request) -> str:
    if request.closest is None:
        return replies.NOT_UNDERSTOOD
    return f"I did not understand that. Did you mean: {request.closest}? Say 'help' for more."


_TERMINAL_CODES = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")


def _unreadable(utterance: str) -> str | None:
    """Why an utterance cannot be read as words at all, or None."""
    if any("\ud800" <= ch <= "\udfff" for ch in utterance):
        return "that is not valid UTF-8 text; type it again"
    if any(not ch.isprintable() and ch not in "\t\n\r" for ch in utterance):
        return "that has control characters in it; type it again without them"
    return None


def _things(world: GroundedScene, synonyms: Mapping[str, str]) -> list[str]:
    """The words for what is on the table: ids, type names (and plurals), synonyms."""
    types = {t.casefold() for t in world.type_names}
    words = [o.id for o in world.frame.objects]
    words += [*types, *(t + "s" for t in types)]
    return words + [word for word, type_name in synonyms.items() if type_name.casefold() in types]


class DialogueManager:
    """Turns utterances into turns; holds the conversation's context."""

    def __init__(
        self,
        memory: SceneMemory,
        *,
        frame: Frame | None = None,
        feed: Callable[[], Frame | None] | None = None,
        synonyms: Mapping[str, str] = DEFAULT_SYNONYMS,
        first_frame: Callable[[], Frame] | None = None,
        reader: Reader | None = None,
        voice: str | None = None,
    ) -> None:
        """`feed`, when given, is asked before every turn for newer percepts (a stream);
        `synonyms` maps the words people say to type names (mug -> Cup); `first_frame`, for a
        live source that has sent nothing yet, waits for its first frame before an utterance
        that needs percepts (or raises a ScenechatError that becomes the turn's error);
        `reader` reads the utterances (the package's one by default); `voice` names whose
        conversation this is, on every turn (one manager per voice shares the memory)."""
        self._first_frame = first_frame
        world = ground(frame if frame is not None else demo_frame())
        self.context = Context(
            memory,
            world=world,
            synonyms=synonyms,
            reader=reader or default_reader(),
        )
        self.memory = memory
        self.finished = False
        self._feed = feed
        self.voice = voice
        self._observers: list[Observer] = []
        self._notified_version = -1  # observers are first told everything

    # -- front-end API -------------------------------------------------------------------
    @property
    def world(self) -> GroundedScene:
        return self.context.world

    @property
    def turns(self) -> int:
        return self.context.number

    @property
    def synonyms(self) -> Mapping[str, str]:
        return self.context.synonyms

    def observe(self, observer: Observer) -> None:
        self._observers.append(observer)

    def set_frame(self, frame: Frame) -> None:
        """Replace the percepts (the frame is already validated)."""
        self.context.set_frame(frame)

    def handle(self, utterance: str) -> Turn:
        """Answer one utterance; user errors become an `error` turn, never an exception."""
        started = time.perf_counter()
        self.context.number += 1
        if self._feed is not None and (newer := self._feed()) is not None:
            self.set_frame(newer)
            self._first_frame = None
        try:
            self.memory.refresh()  # another scenechat may have taught something meanwhile
            turn = self._answer(utterance)
        except ScenechatError as error:
            turn = self.context.turn(utterance, "error", f"Sorry: {error}.", error=str(error))
        except Exception as error:  # noqa: BLE001 - a bug of ours must not end the conversation
            turn = self._internal_error(utterance, error)
        self.finished = self.finished or turn.intent == "quit"
        turn = replace(turn, ms=(time.perf_counter() - started) * 1000.0, voice=self.voice)
        self._notify(turn)
        return turn

    def report_error(self, line: str, message: str) -> Turn:
        """A turn for a failure outside an utterance (a script directive, a bad frame)."""
        self.context.number += 1
        turn = self.context.turn(line, "error", f"Sorry: {message}.", error=message)
        self._notify(turn)
        return turn

    # -- one utterance -------------------------------------------------------------------
    def _answer(self, utterance: str) -> Turn:
        ctx = self.context
        if len(utterance) > MAX_UTTERANCE_CHARS:
            return ctx.turn(
                utterance[:80] + "...",
                "error",
                f"That is too long for me: say it in at most {MAX_UTTERANCE_CHARS} characters.",
                error=f"utterance of {len(utterance)} characters; at most {MAX_UTTERANCE_CHARS}",
            )
        words = _TERMINAL_CODES.sub("", utterance)  # colours pasted from a terminal
        if (refusal := _unreadable(words)) is not None:
            return ctx.turn(utterance, "error", f"Sorry: {refusal}.", error=refusal)
        things = _things(ctx.world, ctx.synonyms)
        reading = ctx.reader.read(words, names=self.memory.names(), things=things)
        turn = self._answered(utterance, reading)
        if turn.understood is not None:  # a replayed reading says how it was understood
            return turn
        return replace(turn, understood=reading.request.understood())

    def _answered(self, utterance: str, reading: Reading) -> Turn:
        """The turn, and what it taught: "no, call it X" may correct that on the next turn."""
        ctx = self.context
        version, table = self.memory.version, ctx.world.frame
        turn = self._answered_now(utterance, reading)
        if turn.intent in ("teach", "correct") and turn.learned is not None:
            ctx.just_taught = turn.learned
        elif self.memory.version != version or ctx.world.frame is not table:
            ctx.just_taught = None  # something else changed since: nothing to correct now
        return turn

    def _remember_question(self, request: Request, turn: Turn) -> None:
        """A question about objects that was answered: what "and the other one?" repeats."""
        if request.intent in CARRIED and turn.intent == request.intent:
            self.context.last_question = request
        elif request.intent == "out_of_domain" and turn.intent == "describe":
            self.context.last_question = replace(request, intent="describe")  # "what colour ..."

    def _answered_now(self, utterance: str, reading: Reading) -> Turn:
        ctx = self.context
        request = original = reading.request
        unsure = request.confidence < ctx.reader.settings.confirm_below or not complete(request)
        nothing_named = request.object is None and request.name is None
        if ctx.reader.refused(reading) or unsure or request.intent in CARRIED or nothing_named:
            again = elided(utterance, ctx.last_question)  # "and the right one?"
            if again is not None and ctx.question is None:  # "and the other one?"
                reading = Reading(again, said=utterance)
        reading = as_correction(ctx, utterance, reading)
        request = reading.request
        question = ctx.question
        ctx.question = question if isinstance(question, Picked) else None  # kept for its replay
        if question is not None and not isinstance(question, Picked):
            answered = answer_question(ctx, utterance, request, question)
            if isinstance(answered, Replay):
                return self._replayed(answered)
            if isinstance(answered, Perform):
                return self._perform(answered.said, answered.request)
            if answered is not None:
                return answered
        if (asked := _unclear(ctx, utterance, reading)) is not None:
            return asked
        self._wait_for_percepts(request)
        turn = HANDLERS[request.intent](ctx, utterance, request)
        self._remember_question(request, turn)
        if request.corrected is not None and turn.intent != "unknown":  # not for a refusal
            reply = f"(I took that as \u201c{request.corrected}\u201d.) {turn.reply}"
            turn = replace(turn, reply=reply)
        if turn.understood is None and request is not original:  # "and the other one?"
            turn = replace(turn, understood=request.understood())
        return turn

    def _replayed(self, replay: Replay) -> Turn:
        """An earlier utterance answered again, with the object picked for it (if any) as the
        pending question while it is."""
        self.context.question = replay.picked
        try:
            return replace(self._answer(replay.utterance), user=replay.said)
        finally:
            if isinstance(self.context.question, Picked):
                self.context.question = None

    def _perform(self, utterance: str, request: Request) -> Turn:
        """A reading the person chose or confirmed, carried out as read."""
        self._wait_for_percepts(request)
        turn = HANDLERS[request.intent](self.context, utterance, request)
        return replace(turn, understood={**request.understood(), "confidence": 1.0})

    def _wait_for_percepts(self, request: Request) -> None:
        """Before the first request that needs them, the live source's first frame."""
        if self._first_frame is not None and request.intent not in NEEDS_NO_PERCEPTS:
            self.set_frame(self._first_frame())
            self._first_frame = None

    def _internal_error(self, utterance: str, error: Exception) -> Turn:
        message = f"an internal error stopped me ({type(error).__name__}: {error})"
        if os.environ.get("SCENECHAT_DEBUG") == "1":
            traceback.print_exc()
        turn = self.context.turn(utterance, "error", f"Sorry: {message}.", error=message)
        return replace(turn, internal=True)

    def _notify(self, turn: Turn) -> None:
        if not self._observers:
            return
        changed = self._notified_version != self.memory.version
        self._notified_version = self.memory.version
        event = TurnEvent(
            turn=turn,
            world=self.world,
            scene_names=self.memory.names(),
            hierarchy=self.memory.hierarchy if changed else Hierarchy(),
            degrees=self.context.degrees(),
            knowledge_changed=changed,
            class_of=self.memory.scene_class,
            threshold=self.memory.settings.threshold,
        )
        for observer in list(self._observers):
            try:
                observer(event)
            except Exception as error:  # noqa: BLE001 - an observer must never end a conversation
                self._observers.remove(observer)
                print(f"scenechat: an observer failed and was turned off: {error}", file=sys.stderr)
