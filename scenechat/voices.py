"""Speech as ROS4HRI (REP 155) sends it: one conversation per voice, over one memory and table.

A recogniser publishes each tracked voice's speech on `/humans/voices/<id>/speech`
(hri_msgs/LiveSpeech) and the ids on `/humans/voices/tracked` (hri_msgs/IdsList). A voice
seen for the first time is subscribed to; its `final` results (never the `incremental` ones,
which are still changing) are queued for serve's loop in arrival order with the voice's id.

Each voice gets its own DialogueManager: what the robot asked one voice is answered by that
voice only, "it" means what that voice last spoke of. They share the memory (one robot
learns), the percepts (one feed; each conversation takes the newest frame), and the turn count,
so the turns of all voices are numbered as one sequence in the recording. A `final` below the
confidence threshold is answered with a request to say it again and reaches no conversation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from scenechat.dialogue import DialogueManager, Turn
from scenechat.grounding import RosNameError, check_topic

TRACKED_TOPIC = "/humans/voices/tracked"
DEFAULT_MIN_CONFIDENCE = 0.5


def speech_topic(voice: str) -> str:
    return f"/humans/voices/{voice}/speech"


@dataclass(frozen=True, slots=True)
class Heard:
    """Something said: on the utterance topic (voice None) or by a ROS4HRI voice."""

    text: str
    voice: str | None = None
    confidence: float = 1.0


class SpeechLink(Protocol):
    def ids_in(self, topic: str, on_ids: Callable[[list[str]], None]) -> None: ...
    def speech_in(self, topic: str, on_speech: Callable[[Any], None]) -> None: ...


class Voices:
    """The conversations of serve: the utterance topic's (the first manager) and each voice's."""

    def __init__(
        self,
        first: DialogueManager,
        *,
        conversation: Callable[[str], DialogueManager],
        min_confidence: float = DEFAULT_MIN_CONFIDENCE,
        report: Callable[[str], None],
    ) -> None:
        """`conversation(voice)` makes a new voice's manager (over the shared memory)."""
        self.first = first
        self.min_confidence = min_confidence
        self.conversations: dict[str, DialogueManager] = {}
        self._conversation = conversation
        self._report = report
        self._listened: set[str] = set()
        self._link: SpeechLink | None = None
        self._deliver: Callable[[Heard], None] | None = None

    def listen(self, link: SpeechLink, deliver: Callable[[Heard], None]) -> None:
        self._link, self._deliver = link, deliver
        link.ids_in(TRACKED_TOPIC, self._on_tracked)

    def answer(self, heard: Heard) -> Turn:
        """The turn for what was heard, in the speaker's own conversation."""
        if heard.voice is None:
            return self._turn(self.first, heard.text)
        manager = self.conversations.get(heard.voice)
        if manager is None:
            manager = self.conversations[heard.voice] = self._conversation(heard.voice)
        if heard.confidence < self.min_confidence:
            return self._say_again(manager, heard)
        return self._turn(manager, heard.text)

    def _turn(self, manager: DialogueManager, text: str) -> Turn:
        manager.context.number = self._turns()  # one numbering over all voices
        table = manager.world.frame
        turn = manager.handle(text)
        manager.finished = False  # "quit" from a topic is answered, but serve goes on
        edited = manager.world.frame
        if edited is not table and edited.editable:  # the demo table is everyone's table
            for other in self._all():
                if other is not manager:
                    other.set_frame(edited)
        return turn

    def _say_again(self, manager: DialogueManager, heard: Heard) -> Turn:
        """The robot asks (`clarify`), and no conversation hears what it was not sure of; the
        recogniser's confidence is in `understood`."""
        return Turn(
            number=self._turns(),
            user=heard.text,
            intent="clarify",
            reply="Sorry, I did not catch that. Could you say it again?",
            ms=0.0,
            understood={"intent": "unknown", "confidence": heard.confidence},
            voice=manager.voice,
        )

    def _turns(self) -> int:
        return max(m.context.number for m in self._all())

    def _all(self) -> list[DialogueManager]:
        return [self.first, *self.conversations.values()]

    # -- the transport's threads ------------------------------------------------------------
    def _on_tracked(self, ids: list[str]) -> None:
        for voice in ids:
            if voice in self._listened or self._link is None:
                continue
            self._listened.add(voice)
            try:
                topic = check_topic(speech_topic(voice), option="a tracked voice's speech topic")
            except RosNameError as error:
                self._report(f"{error}; that voice is not heard")
                continue
            self._link.speech_in(topic, self._hearing(voice))

    def _hearing(self, voice: str) -> Callable[[Any], None]:
        def on_speech(message: Any) -> None:  # hri_msgs/LiveSpeech
            text = str(message.final).strip()
            if not text or self._deliver is None:
                return  # an incremental result: still being heard
            self._deliver(Heard(text=text, voice=voice, confidence=float(message.confidence)))

        return on_speech
