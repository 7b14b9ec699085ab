"""What an utterance asks for: an intent and its slots, as the manager's handlers receive them.

Slots carry the person's own words for names and objects (articles and fillers dropped,
typos kept: resolving "reading dsk" to a learned scene is the handler's job, not the reader's),
and the relation vocabulary's words for places (`right_of`, ...).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, get_args

from scenechat.grounding import ObjectPhrase

Intent = Literal[
    "teach",
    "recognise",
    "similarity",
    "explain",
    "describe",
    "locate",
    "list",
    "forget",
    "rename",
    "undo",
    "edit",
    "help",
    "quit",
    "correct",
    "deny",
    "confidence",
    "check",
    "yes",
    "no",
    "out_of_domain",
    "unknown",
]
INTENTS: tuple[Intent, ...] = get_args(Intent)

EditAction = Literal["show", "put", "move", "remove", "swap"]
"""What an `edit` does to the demo table: show one of the paper's scenes, put a new object,
move one (in a direction, or to a place by others), take one away, swap two."""

SLOT_NAMES = (
    "name",
    "other",
    "new_name",
    "object",
    "relation",
    "landmark",
    "action",
    "scene_number",
    "direction",
    "distance_cm",
    "region",
)


@dataclass(frozen=True, slots=True)
class Request:
    """An intent with its slots, how sure the reading is, and how the words were read.

    `corrected` is the utterance as the robot read it after fixing typos in its key words
    ("whta is this" -> "what is this"), so the reply can say how it was taken. `missing` marks
    "what would make this a NAME?", an explanation of what the scene lacks.
    """

    intent: Intent
    name: str | None = None
    other: str | None = None
    new_name: str | None = None
    object: str | None = None
    relation: str | None = None
    landmark: str | None = None
    action: EditAction | None = None
    scene_number: int | None = None
    direction: str | None = None
    distance_cm: float | None = None
    region: str | None = None
    """A side of the table ("what is on the left side of the table?"): left, right, front,
    back or middle."""
    attribute: str | None = None
    """What one object is asked about ("how tall is the vase?"): size, height, width, length,
    thickness, weight, colour, contents, condition, owner, kind or material. Such a question is
    `out_of_domain` for the language, with `object` and `attribute` kept for the dialogue's
    answer; not a slot of the interface, but said back in `understood`."""
    object_phrase: ObjectPhrase | None = None
    """`object` read as a phrase: its kind, id, side, order, landmark, pronoun."""
    landmark_phrase: ObjectPhrase | None = None
    missing: bool = False
    confidence: float = 1.0
    corrected: str | None = None
    closest: str | None = None
    """For an `unknown` utterance: the phrasing of the likeliest thing it can do."""

    def slots(self) -> dict[str, Any]:
        """The slots that were filled, by their INTERFACES names."""
        values = {slot: getattr(self, slot) for slot in SLOT_NAMES}
        return {slot: value for slot, value in values.items() if value is not None}

    def understood(self) -> dict[str, Any]:
        """The JSON turn's `understood`: intent, confidence and the filled slots."""
        about = {"attribute": self.attribute} if self.attribute else {}
        return {"intent": self.intent, "confidence": self.confidence, **self.slots(), **about}
