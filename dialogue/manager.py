"""The dialogue manager: one utterance in, one turn out, against the percepts and the memory.

The manager is the small core every front end drives (the chat, the script runner, tests).
It never prints and never touches the recording: observers registered with `observe` see each
finished turn, and an observer that fails is reported once and then left out, so a broken
recording cannot break a conversation. The intents about the table (describe, locate, the demo
table's edits, "which one?") are in table_intents.py; those about learned scenes are here.
"""

from __future__ import annotations

import os
import sys
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import numpy as np
import numpy.typing as npt
from scenechat.dialogue import replies
from scenechat.dialogue.choice import Choice
from scenechat.dialogue.explanations import explanation, what_is_missing
from scenechat.dialogue.names import match_name
from scenechat.dialogue.pending import Pending
from scenechat.dialogue.table_intents import TableIntents
from scenechat.dialogue.turn import Edges, Match, Subsumption, Turn, TurnEvent
from scenechat.dialogue.understanding import (
    MAX_UTTERANCE_CHARS,
    Request,
    clean_name,
    strip_article,
    understand,
)
from scenechat.grounding import (
    Frame,
    GroundedScene,
    demo_frame,
    ground,
)
from scenechat.grounding.referring import DEFAULT_SYNONYMS
from scenechat.memory import SceneMemory, UnknownSceneError, checked_name
from scenechat.reasoner import (
    ClassTable,
    GeneralisationError,
    Hierarchy,
    ScenechatError,
    SceneIndividual,
    lacking_counts,
    ranked,
    recognition_degrees,
)

Observer = Callable[[TurnEvent], None]
FloatArray = npt.NDArray[np.float64]
CONFIRM_WHEN_GUESSED = frozenset({"teach", "forget", "rename", "undo", "yes", "no", "quit"})
"""Intents that change memory or end the chat: never acted on from a typo-corrected guess."""
LIST_NAMES = 20
"""A list reply names this many scenes; the JSON `scenes` key has them all."""
LIST_RELATIONS = 12
"""...and the strongest this many relations; the JSON `hierarchy` key has every pair."""


class DialogueManager(TableIntents):
    """Turns utterances into turns; holds the current percepts and the memory."""

    def __init__(
        self,
        memory: SceneMemory,
        *,
        frame: Frame | None = None,
        feed: Callable[[], Frame | None] | None = None,
        synonyms: Mapping[str, str] = DEFAULT_SYNONYMS,
    ) -> None:
        """`feed`, when given, is asked before every turn for newer percepts (a stream);
        `synonyms` maps the words people say to type names (mug -> Cup)."""
        self.synonyms = dict(synonyms)
        self.memory = memory
        self.world: GroundedScene = ground(frame if frame is not None else demo_frame())
        self._feed = feed
        self.turns = 0
        self.finished = False
        self._observers: list[Observer] = []
        self._pending: Pending | None = None  # a question the robot asked, awaiting an answer
        self._choice: Choice | None = None  # "which one do you mean?", awaiting an answer
        self._chosen: tuple[str, str] | None = None  # (phrase, object id) while it is re-answered
        self._explained: str | None = None  # the scene "why?" refers to
        self._notified_version = -1  # observers are first told everything
        self._recognised: tuple[ClassTable, GroundedScene, FloatArray] | None = None

    # -- front-end API -------------------------------------------------------------------
    def observe(self, observer: Observer) -> None:
        self._observers.append(observer)

    def set_frame(self, frame: Frame) -> None:
        """Replace the percepts (the frame is already validated)."""
        self.world = ground(frame)

    def handle(self, utterance: str) -> Turn:
        """Answer one utterance; user errors become an `error` turn, never an exception."""
        started = time.perf_counter()
        self.turns += 1
        if self._feed is not None and (newer := self._feed()) is not None:
            self.set_frame(newer)
        try:
            self.memory.refresh()  # another scenechat may have taught something meanwhile
            turn = self._answer(utterance)
        except ScenechatError as error:
            turn = self._turn(utterance, "error", f"Sorry: {error}.", error=str(error))
        except Exception as error:  # noqa: BLE001 - a bug of ours must not end the conversation
            message = f"an internal error stopped me ({type(error).__name__}: {error})"
            if os.environ.get("SCENECHAT_DEBUG") == "1":
                traceback.print_exc()
            turn = self._turn(utterance, "error", f"Sorry: {message}.", error=message)
        turn = replace(turn, ms=(time.perf_counter() - started) * 1000.0)
        self._notify(turn)
        return turn

    def report_error(self, line: str, message: str) -> Turn:
        """A turn for a failure outside an utterance (a script directive, a bad frame)."""
        self.turns += 1
        turn = self._turn(line, "error", f"Sorry: {message}.", error=message)
        self._notify(turn)
        return turn

    # -- intents -------------------------------------------------------------------------
    def _answer(self, utterance: str) -> Turn:
        if len(utterance) > MAX_UTTERANCE_CHARS:
            return self._turn(
                utterance[:80] + "...",
                "error",
                f"That is too long for me: say it in at most {MAX_UTTERANCE_CHARS} characters.",
                error=f"utterance of {len(utterance)} characters; at most {MAX_UTTERANCE_CHARS}",
            )
        request = understand(utterance)
        pending, self._pending = self._pending, None
        choice, self._choice = self._choice, None
        if choice is not None and (answered := self._chose(utterance, request, choice)):
            return answered
        if pending is not None and request.intent in ("yes", "no"):
            return self._settle(utterance, pending, accept=request.intent == "yes")
        if pending is not None and pending.kind == "name" and request.intent == "unknown":
            return self._teach_as(utterance, clean_name(strip_article(utterance)))
        if request.corrected is not None and request.intent in CONFIRM_WHEN_GUESSED:
            self._pending = Pending("utterance", request.corrected, self.world.individual)
            reply = f"Did you mean \u201c{request.corrected}\u201d? (yes/no)"
            return self._turn(utterance, "clarify", reply)
        handler = getattr(self, f"_on_{request.intent}")
        turn: Turn = handler(utterance, request)
        if request.corrected is not None:
            turn = replace(
                turn, reply=f"(I took that as \u201c{request.corrected}\u201d.) {turn.reply}"
            )
        return turn

    def _on_help(self, utterance: str, _: Request) -> Turn:
        return self._turn(utterance, "help", replies.HELP)

    def _on_quit(self, utterance: str, _: Request) -> Turn:
        self.finished = True
        return self._turn(utterance, "quit", "Goodbye. I keep what I learned.")

    def _on_unknown(self, utterance: str, _: Request) -> Turn:
        return self._turn(
            utterance,
            "unknown",
            "I did not understand that. Say 'help' to hear what I understand.",
        )

    def _on_teach(self, utterance: str, request: Request) -> Turn:
        return self._teach_as(utterance, request.name or "")

    def _teach_as(self, utterance: str, said_name: str) -> Turn:
        name = checked_name(said_name)
        individual = self.world.individual
        if not individual:
            return self._turn(
                utterance,
                "teach",
                "I see no typed objects in any relation here, so there is nothing to learn. "
                "Show me a scene with related objects first.",
                scene=individual,
            )
        existing = self._existing(name)
        if existing is not None:
            return self._reteach(utterance, existing)
        self.memory.learn(name, individual)  # returns only once committed
        also = [
            replies.graded(m.name, m.degree)
            for m in self._matches()
            if m.name != name and m.degree >= self.memory.settings.threshold
        ]
        reply = f"I learned {name!r} from {replies.features_text(list(individual.items()))}."
        if also:
            reply += f" It also counts as {replies.joined(also)}."
        return self._turn(utterance, "teach", reply, scene=individual, learned=name)

    def _reteach(self, utterance: str, name: str) -> Turn:
        """Teaching a known name: nothing to do, or a widening the person must confirm."""
        individual = self.world.individual
        degree = self._degrees().get(name, 0.0)
        if degree >= self.memory.settings.threshold:
            reply = f"I already know this as {replies.graded(name, degree)}; nothing to change."
            return self._turn(utterance, "teach", reply, scene=individual)
        try:
            widened = self.memory.widened(name, individual)
        except GeneralisationError:
            reply = (
                f"This scene shares no feature with the {name!r} I know, so I cannot widen it "
                "to cover both. Give this one another name."
            )
            return self._turn(utterance, "teach", reply, scene=individual)
        self._pending = Pending("widen", name, individual)
        reply = (
            f"This does not look like the {name!r} I know ({replies.degree_word(degree)}, "
            f"{replies.degree_text(degree)}). Shall I widen {name!r} to cover both? It would "
            f"then need {replies.class_text(widened)}"
            f"{replies.dropped_text(self.memory.scene_class(name), widened)}. Say yes or no."
        )
        return self._turn(utterance, "clarify", reply, scene=individual)

    def _settle(self, utterance: str, pending: Pending, *, accept: bool) -> Turn:
        name, example = pending.name, pending.example
        if pending.kind == "utterance":
            if not accept:
                return self._turn(utterance, "clarify", "All right.")
            return replace(self._answer(name), user=utterance)
        if pending.kind == "forget":
            return (
                self._on_forget(utterance, Request("forget", name=name))
                if accept
                else (self._turn(utterance, "forget", f"All right, I keep {name!r}."))
            )
        if pending.kind == "name":
            reply = "All right." if not accept else "Tell me its name: say 'this is a ...'."
            return self._turn(utterance, "clarify", reply)
        if not accept:
            return self._turn(utterance, "teach", f"All right, {name!r} stays as it was.")
        self.memory.widen(name, example)  # returns only once committed
        needs = replies.class_text(self.memory.scene_class(name))
        reply = f"I widened {name!r} to cover both: it now needs {needs}."
        return self._turn(utterance, "teach", reply, scene=example, learned=name)

    def _on_recognise(self, utterance: str, _: Request) -> Turn:
        individual = self.world.individual
        matches = self._matches()
        return self._turn(
            utterance,
            "recognise",
            self._recognition_reply(matches),
            scene=individual,
            matches=tuple(matches),
        )

    def _recognition_reply(self, matches: list[Match]) -> str:
        if not len(self.memory):
            self._pending = Pending("name", "", self.world.individual)
            return "I don't know any scenes yet. What is this? Tell me its name."
        if not self.world.individual:
            return "I see no typed objects in any relation here, so I cannot recognise a scene."
        threshold = self.memory.settings.threshold
        sure = [replies.graded(m.name, m.degree) for m in matches if m.degree >= threshold]
        like = [replies.graded(m.name, m.degree) for m in matches if m.degree < threshold]
        if sure:
            self._explained = matches[0].name
            reply = f"This is {replies.joined(sure)}."
            return reply + (f" It is also like {replies.joined(like)}." if like else "")
        self._pending = Pending("name", "", self.world.individual)
        if like:
            self._explained = matches[0].name
            return (
                f"I don't recognise this scene. It is most like {replies.joined(like[:3])}. "
                "What is it? Tell me its name."
            )
        return "I don't know this scene. What is it? Tell me its name."

    def _on_list(self, utterance: str, _: Request) -> Turn:
        names = self.memory.names()
        hierarchy = self.memory.hierarchy
        if not names:
            reply = "I don't know any scenes yet. Show me one and say 'this is a ...'."
        else:
            shown = list(names[:LIST_NAMES]) + (
                [f"{len(names) - LIST_NAMES} more"] if len(names) > LIST_NAMES else []
            )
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
        return self._turn(utterance, "list", reply, scenes=names, hierarchy=Edges(hierarchy))

    def _on_yes(self, utterance: str, _: Request) -> Turn:
        return self._turn(utterance, "unknown", "There is nothing for me to confirm right now.")

    _on_no = _on_yes

    def _on_undo(self, utterance: str, _: Request) -> Turn:
        undone = self.memory.undo()  # returns only once committed
        if undone is None:
            return self._turn(utterance, "undo", "There is nothing to undo.")
        reply = {
            "learn": f"I undid learning {undone.name!r}: I no longer know it.",
            "widen": f"I undid widening {undone.name!r}: it is as it was before.",
            "forget": f"I remember {undone.name!r} again.",
            "rename": f"{undone.other_name!r} is called {undone.name!r} again.",
        }[undone.kind]
        return self._turn(utterance, "undo", reply)

    def _on_rename(self, utterance: str, request: Request) -> Turn:
        name, new_name = request.name or "", checked_name(request.argument or "")
        try:
            old, new = self.memory.rename(name, new_name)
        except UnknownSceneError:
            return self._turn(utterance, "rename", self._unknown_name_reply(name))
        return self._turn(utterance, "rename", f"I renamed {old!r} to {new!r}.")

    def _on_forget(self, utterance: str, request: Request) -> Turn:
        name = request.name or ""
        try:
            stored = self.memory.forget(name)
        except UnknownSceneError:
            found = match_name(name, self.memory.names())
            guess = found.name or (found.candidates[0] if found.candidates else None)
            if guess is not None:  # forgetting is not done on a guess: ask
                self._pending = Pending("forget", guess, self.world.individual)
                reply = f"I don't know a scene called {name!r}. Did you mean {guess!r}? (yes/no)"
                return self._turn(utterance, "clarify", reply)
            return self._turn(utterance, "forget", self._unknown_name_reply(name))
        return self._turn(utterance, "forget", f"I forgot {stored!r}.")

    # -- similarity and explanations -----------------------------------------------------
    def _on_similarity(self, utterance: str, request: Request) -> Turn:
        named = self._named(utterance, "similarity", request.name or "")
        if isinstance(named, Turn):
            return named
        if request.argument:
            other = self._named(utterance, "similarity", request.argument)
            return other if isinstance(other, Turn) else self._relation(utterance, named, other)
        degree = self._degrees().get(named, 0.0)
        self._explained = named
        if degree >= self.memory.settings.threshold:
            reply = f"Yes: this is {replies.graded(named, degree)}."
        elif degree > 0.0:
            reply = (
                f"Not quite: this is {replies.degree_word(degree)} like {named!r} "
                f"({replies.degree_text(degree)}). Ask 'why?' to hear what differs."
            )
        else:
            reply = f"No: this is not like {named!r} at all (0.00). Ask 'why?' to hear why."
        return self._turn(
            utterance,
            "similarity",
            reply,
            scene=self.world.individual,
            matches=tuple(self._matches()),
        )

    def _relation(self, utterance: str, first: str, second: str) -> Turn:
        hierarchy = self.memory.hierarchy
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
        return self._turn(
            utterance,
            "similarity",
            reply,
            hierarchy=(Subsumption(first, second, down), Subsumption(second, first, up)),
        )

    def _on_explain(self, utterance: str, request: Request) -> Turn:
        if request.name:
            named = self._named(utterance, "explain", request.name)
            if isinstance(named, Turn):
                return named
        elif self._explained is not None and self._explained in self.memory.names():
            named = self._explained
        elif matches := self._matches():
            named = matches[0].name
        elif (closest := self._closest()) is not None:
            reply = f"Nothing I know fits this scene; the closest is {closest!r}. " + explanation(
                closest, self.memory.scene_class(closest), self.world.individual, 0.0
            )
            return self._turn(utterance, "explain", reply, scene=self.world.individual)
        else:
            return self._turn(
                utterance, "explain", "There is nothing to explain yet: I know no scenes."
            )
        degree = self._degrees().get(named, 0.0)
        reply = explanation(named, self.memory.scene_class(named), self.world.individual, degree)
        return self._turn(utterance, "explain", reply, scene=self.world.individual)

    def _closest(self) -> str | None:
        """The learned scene this one lacks the fewest features of (the first taught on ties)."""
        table = self.memory.table
        lacking = lacking_counts(table, self.world.individual)
        live = table.live_rows()
        if live.size == 0:
            return None
        return table.name(int(live[np.argmin(lacking[live])]))

    def _on_missing(self, utterance: str, request: Request) -> Turn:
        named = self._named(utterance, "explain", request.name or "")
        if isinstance(named, Turn):
            return named
        degree = self._degrees().get(named, 0.0)
        reply = what_is_missing(
            named,
            self.memory.scene_class(named),
            self.world.individual,
            degree,
            threshold=self.memory.settings.threshold,
        )
        return self._turn(utterance, "explain", reply, scene=self.world.individual)

    def _named(self, utterance: str, intent: str, said: str) -> str | Turn:
        """The known scene a person means, or the turn that asks or says it is unknown."""
        found = match_name(said, self.memory.names())
        if found.name is not None:
            return found.name
        if found.candidates:
            options = replies.alternatives([repr(c) for c in found.candidates])
            reply = f"I don't know a scene called {said!r}. Do you mean {options}?"
            return self._turn(utterance, "clarify", reply)
        return self._turn(utterance, intent, self._unknown_name_reply(said))

    # -- helpers -------------------------------------------------------------------------
    def _unknown_name_reply(self, name: str) -> str:
        known = self.memory.names()
        if not known:
            return f"I don't know a scene called {name!r}; I know no scenes yet."
        found = match_name(name, known)
        close = [found.name] if found.name else list(found.candidates)
        if close:
            options = replies.alternatives([repr(c) for c in close])
            return f"I don't know a scene called {name!r}. Did you mean {options}?"
        listed = replies.joined(list(known[:10])) + (" and more" if len(known) > 10 else "")
        return f"I don't know a scene called {name!r}. I know {listed}."

    def _existing(self, name: str) -> str | None:
        try:
            return self.memory.resolve(name)
        except UnknownSceneError:
            return None

    def _recognition(self) -> tuple[ClassTable, FloatArray]:
        """The current scene's degree in every row of the class table, computed once.

        World and table are immutable values replaced on every change, so the same pair (by
        identity) always has the same degrees: a turn that recognises, explains and then
        notifies its observers recognises only once.
        """
        table, world = self.memory.table, self.world
        cached = self._recognised
        if cached is None or cached[0] is not table or cached[1] is not world:
            cached = (table, world, recognition_degrees(table, world.individual))
            self._recognised = cached
        return table, cached[2]

    def _degrees(self) -> dict[str, float]:
        """The current scene's degree in every learned class, 0 included."""
        table, degrees = self._recognition()
        return {table.name(int(r)): float(degrees[r]) for r in table.live_rows()}

    def _matches(self) -> list[Match]:
        table, degrees = self._recognition()
        return [Match(name, degree) for name, degree in ranked(table, degrees)]

    def _turn(
        self,
        user: str,
        intent: str,
        reply: str,
        *,
        scene: SceneIndividual | None = None,
        matches: tuple[Match, ...] | None = None,
        learned: str | None = None,
        scenes: tuple[str, ...] | None = None,
        hierarchy: Sequence[Subsumption] | None = None,
        error: str | None = None,
    ) -> Turn:
        return Turn(
            number=self.turns,
            user=user,
            intent=intent,
            reply=reply,
            ms=0.0,
            scene=scene,
            matches=matches,
            learned=learned,
            scenes=scenes,
            hierarchy=hierarchy,
            error=error,
        )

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
            degrees=self._degrees(),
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
