"""The table intents: describe, locate, the demo table's edits, and "which one do you mean?".

A part of the dialogue manager kept apart because it talks about the percepts rather than the
memory: it reads `world` and may replace it (the demo table is the paper's simulator, in
words), and it never touches learned scenes. `DialogueManager` provides the state and `_turn`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import replace

from scenechat.dialogue import replies, table_talk
from scenechat.dialogue.choice import Choice
from scenechat.dialogue.pending import Pending
from scenechat.dialogue.turn import Turn
from scenechat.dialogue.understanding import Request, strip_article
from scenechat.grounding import Frame, GroundedScene, Resolution, demo_frame, resolve
from scenechat.grounding.editing import STEP_M, moved, with_object, with_placed, without
from scenechat.grounding.errors import EditRefusedError
from scenechat.grounding.referring import relation_named


class TableIntents:
    """Intent handlers about the table, mixed into `DialogueManager`."""

    world: GroundedScene
    synonyms: dict[str, str]
    _pending: Pending | None
    _choice: Choice | None
    _chosen: tuple[str, str] | None  # (phrase, object id) while a question is re-answered

    # the manager's methods these handlers call
    set_frame: Callable[[Frame], None]
    _answer: Callable[[str], Turn]
    _turn: Callable[..., Turn]

    def _on_edit(self, utterance: str, request: Request) -> Turn:
        scene = request.argument or ""
        self.set_frame(demo_frame(scene))
        return self._turn(
            utterance,
            "edit",
            f"The demo table now shows the paper's scene {scene}: "
            f"{replies.features_text(list(self.world.individual.items())) or 'no features'}.",
            scene=self.world.individual,
        )

    def _chose(self, utterance: str, request: Request, choice: Choice) -> Turn | None:
        """The original question answered about the object picked, or None: a new utterance."""
        if request.intent == "no":
            return self._turn(utterance, "clarify", "All right.")
        fitting = choice.fitting(utterance, world=self.world, synonyms=self.synonyms)
        if not fitting:
            return None
        if len(fitting) > 1:
            self._choice = replace(choice, offered=fitting)
            reply = f"That fits {replies.joined(list(fitting))} alike: which one?"
            return self._turn(utterance, "clarify", reply)
        self._chosen = (choice.phrase, fitting[0])
        try:
            return replace(self._answer(choice.utterance), user=utterance)
        finally:
            self._chosen = None

    # -- describe and locate ----------------------------------------------------
    def _on_describe(self, utterance: str, _: Request) -> Turn:
        reply = table_talk.description(self.world)
        return self._turn(utterance, "describe", reply, scene=self.world.individual)

    def _referred(
        self, utterance: str, intent: str, phrase: str, found: Resolution | None = None
    ) -> tuple[str, float] | Turn:
        """The object a phrase refers to with its degree, or the turn that asks or says why not
        (`found`: the phrase already resolved, when the caller needed that first)."""
        if found is None:
            found = resolve(self.world, phrase, synonyms=self.synonyms)
        if self._chosen is not None and self._chosen[0] == phrase:
            chosen = [c for c in found.candidates if c[0] == self._chosen[1]]
            if chosen:
                return chosen[0]
        if not found.candidates:
            return self._not_found(utterance, intent, phrase, found)
        if found.ambiguous:
            return self._which(utterance, phrase, found)
        return found.candidates[0]

    def _not_found(self, utterance: str, intent: str, phrase: str, found: Resolution) -> Turn:
        if found.unknown_word is None:
            return self._turn(utterance, intent, f"I see no {strip_article(phrase)} here.")
        if not found.unknown_word:
            reply = "Which object? Name it by its id or type, as in 'where is the cup?'."
            return self._turn(utterance, intent, reply)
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
            self._pending = Pending("utterance", said, self.world.individual)
            reply += f" Did you mean {found.suggestion!r}? (yes/no)"
        return self._turn(utterance, intent, reply)

    def _on_locate(self, utterance: str, request: Request) -> Turn:
        phrase = request.name or ""
        found = resolve(self.world, phrase, synonyms=self.synonyms)
        if found.plural and len(found.candidates) > 1:  # all of them, not one to choose
            if request.argument:  # "what is near the books?": near any of them
                reply = table_talk.related(
                    self.world, request.argument, found.candidates, said=phrase
                )
            else:  # "where are the cups?"
                reply = table_talk.locations(self.world, found.candidates, phrase=phrase)
            return self._turn(utterance, "locate", reply)
        referred = self._referred(utterance, "locate", phrase, found)
        if isinstance(referred, Turn):
            return referred
        object_id, degree = referred
        if request.argument:
            reply = table_talk.related(self.world, request.argument, [referred], said=object_id)
        else:
            reply = table_talk.location(self.world, object_id, degree=degree, phrase=phrase)
        return self._turn(utterance, "locate", reply)

    # -- the demo table as a simulator ---------------------------------------------------
    def _editable(self) -> bool:
        return self.world.frame.source.startswith(("demo", "the demo table"))

    def _not_editable(self, utterance: str) -> Turn:
        return self._turn(
            utterance,
            "edit",
            "I can only change the demo table; these percepts come from "
            f"{self.world.frame.source}.",
        )

    def _on_put(self, utterance: str, request: Request) -> Turn:
        if not self._editable():
            return self._not_editable(utterance)
        word = request.name or ""
        type_name = self.synonyms.get(word.casefold(), word.rstrip("s").capitalize())
        relation = landmark = None
        if request.argument and request.landmark:
            relation = relation_named(request.argument)
            referred = self._referred(utterance, "edit", request.landmark)
            if isinstance(referred, Turn):
                return referred
            landmark = referred[0]
        try:
            frame, new = with_object(
                self.world.frame, type_name, relation=relation, landmark=landmark
            )
        except EditRefusedError as refused:
            return self._turn(utterance, "edit", f"I cannot put a {type_name.lower()}: {refused}.")
        self.set_frame(frame)
        where = f" {relation.replace('_', ' ')} {landmark}" if landmark and relation else ""
        return self._edited(utterance, f"I put a {type_name.lower()} ({new}){where}.")

    def _edit_target(self, utterance: str, phrase: str) -> str | Turn:
        """The demo-table object a move or removal is about, or the turn that says why not."""
        if not self._editable():
            return self._not_editable(utterance)
        referred = self._referred(utterance, "edit", phrase)
        return referred if isinstance(referred, Turn) else referred[0]

    def _on_move(self, utterance: str, request: Request) -> Turn:
        object_id = self._edit_target(utterance, request.name or "")
        if isinstance(object_id, Turn):
            return object_id
        direction = {"backwards": "back"}.get(request.argument or "", request.argument or "left")
        distance = int(request.landmark) / 100 if request.landmark else STEP_M
        try:
            move = moved(self.world.frame, object_id, direction, distance_m=distance)
        except EditRefusedError as refused:
            return self._turn(utterance, "edit", str(refused))
        self.set_frame(move.frame)
        done = f"I moved {object_id} {direction} by {move.distance_m * 100:.0f} cm"
        if move.blocked_by is not None:  # stopped short rather than into another box
            done += f" (not {distance * 100:.0f}: {move.blocked_by} is in the way)"
        return self._edited(utterance, done + ".")

    def _on_move_to(self, utterance: str, request: Request) -> Turn:
        object_id = self._edit_target(utterance, request.name or "")
        if isinstance(object_id, Turn):
            return object_id
        words = (request.argument or "near").casefold()
        relation = relation_named(words)
        referred = self._referred(utterance, "edit", request.landmark or "")
        if isinstance(referred, Turn):
            return referred
        landmark = referred[0]
        if landmark == object_id:
            return self._turn(utterance, "edit", f"I cannot put {object_id} {words} itself.")
        try:
            frame = with_placed(self.world.frame, object_id, relation=relation, landmark=landmark)
        except EditRefusedError as refused:
            return self._turn(utterance, "edit", f"I cannot move {object_id}: {refused}.")
        self.set_frame(frame)
        return self._edited(
            utterance, f"I moved {object_id} {relation.replace('_', ' ')} {landmark}."
        )

    def _on_remove(self, utterance: str, request: Request) -> Turn:
        object_id = self._edit_target(utterance, request.name or "")
        if isinstance(object_id, Turn):
            return object_id
        self.set_frame(without(self.world.frame, object_id))
        return self._edited(utterance, f"I took {object_id} away.")

    def _edited(self, utterance: str, done: str) -> Turn:
        features = replies.features_text(list(self.world.individual.items())) or "no features"
        return self._turn(
            utterance,
            "edit",
            f"{done} The table now gives {features}.",
            scene=self.world.individual,
        )

    def _which(self, utterance: str, phrase: str, found: Resolution) -> Turn:
        offered = found.candidates[:3]
        self._choice = Choice(utterance, phrase, tuple(i for i, _ in offered))
        options = replies.alternatives([f"{i} ({replies.degree_text(d)})" for i, d in offered])
        return self._turn(utterance, "clarify", f"Which one do you mean: {options}?")
