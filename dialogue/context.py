"""What an intent handler may use: the world, the memory, a way to ask, and the turn's shape.

Handlers are plain functions over a `Context`; they never see the manager. The context holds
the conversation's state (the question waiting for an answer, the scene "why?" is about) and
the current scene's degrees, computed once per world and class table.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from scenechat.dialogue.questions import Question
from scenechat.dialogue.turn import Match, Subsumption, Turn
from scenechat.grounding import Frame, GroundedScene, Mention, ground
from scenechat.language import Reader, Request
from scenechat.memory import SceneMemory
from scenechat.reasoner import ClassTable, SceneIndividual, ranked, recognition_degrees

FloatArray = npt.NDArray[np.float64]
MAX_MENTIONED = 8
"""How many recently named objects pronouns may point back at."""
MAX_UNDO = 50
"""How many changes (edits of the demo table, changes to memory) "undo" keeps in order."""


@dataclass(frozen=True, slots=True)
class ObjectAnswer:
    """The object the last answer was about, how well it fits the words said for it, and the
    next best: what "how sure are you?" rests on after a question about the table."""

    phrase: str
    object_id: str
    degree: float
    runner_up: tuple[str, float] | None = None


class Context:
    """One conversation's state, shared by the handlers of its turns."""

    def __init__(
        self,
        memory: SceneMemory,
        *,
        world: GroundedScene,
        synonyms: Mapping[str, str],
        reader: Reader,
    ) -> None:
        self.memory = memory
        self.reader = reader
        """How utterances are read: its settings say how sure is sure enough."""
        self.world = world
        self.synonyms = dict(synonyms)
        self.number = 0
        self.question: Question | None = None
        """What the robot asked and waits to have answered (at most one thing)."""
        self.topic: str | None = None
        """The learned scene the last answer was about: what "why?" explains."""
        self.object_answer: ObjectAnswer | None = None
        """The object the last answer was about, when it was about one rather than a scene."""
        self.mentioned: list[Mention] = []
        """Object ids the conversation named, most recent first: what "it", "that one" and
        "the other book" point back at."""
        self.last_question: Request | None = None
        """The last question about objects answered: what "and the other one?" asks again."""
        self.just_taught: str | None = None
        """The name the previous turn taught, while "no, call it X" can still correct it."""
        self._recognised: tuple[ClassTable, GroundedScene, FloatArray] | None = None
        self._changes: list[Frame | None] = []
        """What "undo" takes back, last first: the table before an edit of it, or None for a
        change to memory (memory.undo() knows what that was)."""
        self._seen_version = memory.changes_here  # this conversation's, not other robots'
        self._first_version = memory.changes_here

    def set_frame(self, frame: Frame) -> None:
        """New percepts (already validated): edits made before are no longer undone."""
        self.world = ground(frame)
        self._changes = [c for c in self._changes if c is None]

    def edit_frame(self, frame: Frame) -> None:
        """The demo table as an edit left it, kept so that "undo" can put it back."""
        self._note_memory_changes()
        self._changes.append(self.world.frame)
        del self._changes[:-MAX_UNDO]
        self.world = ground(frame)

    def undo_edit(self) -> bool:
        """Put the table back as it was before the last edit, if that edit is the last change
        (else the change to memory is: the caller undoes it and says `memory_undone`)."""
        self._note_memory_changes()
        if not self._changes or self._changes[-1] is None:
            return False
        before = self._changes.pop()
        assert before is not None  # checked above; for the type checker
        self.world = ground(before)
        return True

    def memory_undone(self) -> None:
        """The last change to memory was taken back (that is not a change to take back)."""
        if self._changes and self._changes[-1] is None:
            self._changes.pop()
        self._seen_version = self.memory.changes_here

    def _note_memory_changes(self) -> None:
        changed = self.memory.changes_here - self._seen_version
        self._changes.extend([None] * max(0, min(changed, MAX_UNDO)))
        del self._changes[:-MAX_UNDO]
        self._seen_version = self.memory.changes_here

    def mention(self, *object_ids: str) -> None:
        """Objects this turn named or answered about: one id, or the ids of a plural together
        ("them" after "where are the books?"), the most recent first."""
        ids = tuple(dict.fromkeys(object_ids))
        if not ids:
            return
        said: Mention = ids[0] if len(ids) == 1 else ids
        self.mentioned = [said, *(m for m in self.mentioned if m != said)][:MAX_MENTIONED]

    def changed_here(self) -> bool:
        """Whether this conversation changed the table or the memory (what "undo" may take
        back without asking: a change made before it began is asked about first)."""
        return bool(self._changes) or self.memory.changes_here != self._first_version

    def ask(self, question: Question) -> None:
        self.question = question

    @property
    def individual(self) -> SceneIndividual:
        return self.world.individual

    def degrees(self) -> dict[str, float]:
        """The current scene's degree in every learned class, 0 included."""
        table, degrees = self._recognition()
        return {table.name(int(r)): float(degrees[r]) for r in table.live_rows()}

    def matches(self) -> list[Match]:
        """The learned scenes with degree > 0, best first."""
        table, degrees = self._recognition()
        return [Match(name, degree) for name, degree in ranked(table, degrees)]

    def _recognition(self) -> tuple[ClassTable, FloatArray]:
        """The degrees in every row of the class table, computed once per (table, world).

        Both are immutable values replaced on every change, so the same pair (by identity)
        always has the same degrees: a turn that recognises, explains and then notifies its
        observers recognises only once.
        """
        table, world = self.memory.table, self.world
        cached = self._recognised
        if cached is None or cached[0] is not table or cached[1] is not world:
            cached = (table, world, recognition_degrees(table, world.individual))
            self._recognised = cached
        return table, cached[2]

    def turn(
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
        objects: Sequence[str] | None = None,
    ) -> Turn:
        """This turn's answer, in the shape the JSON output prints."""
        return Turn(
            number=self.number,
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
            objects=tuple(objects) if objects is not None else None,
        )
