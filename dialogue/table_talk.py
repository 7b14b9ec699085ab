"""What the robot says about the table in front of it: describe and locate, in words.

Pure functions of the grounded scene, so the wording can be read and tested apart from the
dialogue's state. Long answers are cut at a few items with "and N more": a table of a thousand
objects gets a sentence, not a page.
"""

from __future__ import annotations

from collections.abc import Sequence

from scenechat.dialogue import replies
from scenechat.grounding import GroundedScene, PerceivedObject, Related, placement, related_to

DESCRIBE_OBJECTS = 12
"""Objects named in a description before "and N more"."""
DESCRIBE_RELATIONS = 8
"""Relations said in a description or a location before "and N more"."""
LOCATED_TOGETHER = 4
"""Objects located in one reply to a plural ("where are the cups?"), three relations each."""


def description(world: GroundedScene) -> str:
    """`I see 2 objects: B (a book, 1.00) and D (a book, 0.80). D is right of B (0.90).`"""
    objects = world.frame.objects
    if not objects:
        return "I see nothing on the table."
    things = replies.cut([f"{o.id} ({typed(o)})" for o in objects], DESCRIBE_OBJECTS)
    plural = "s" if len(objects) != 1 else ""
    said = [
        f"{r.target} is {replies.place_words(r.relation)} {r.reference} "
        f"({replies.degree_text(r.degree)})."
        for r in world.statements(limit=DESCRIBE_RELATIONS)
    ]
    return " ".join([f"I see {len(objects)} object{plural}: {replies.joined(things)}.", *said])


def location(
    world: GroundedScene,
    object_id: str,
    *,
    degree: float,
    phrase: str,
    limit: int = DESCRIBE_RELATIONS,
) -> str:
    """`C (a cup, 0.60) is left of D (0.90) and right of B (0.50).`

    `degree` is how well the object fits `phrase`; it is said when a landmark in the phrase
    ("the book left of the cup") makes it fit less than its type does.
    """
    item = object_of(world, object_id)
    type_degree = item.likeliest_type()[1]
    fits = ""
    if degree < type_degree and replies.degree_text(degree) != replies.degree_text(type_degree):
        fits = f"; {phrase.strip(' ?.!')!r} to {replies.degree_text(degree)}"
    named = f"{object_id} ({typed(item)}{fits})"
    where = placement(world, object_id)
    if not where:
        return f"{named} is on the table, apart from the rest."
    said = [
        f"{replies.place_words(r.relation)} {r.reference} ({replies.degree_text(r.degree)})"
        for r in where
    ]
    return f"{named} is {replies.joined(replies.cut(said, limit, more='{} more relations'))}."


MEASURED = {"size", "height", "width", "length", "thickness"}
"""What the robot can say of one object from its box; the rest it cannot perceive."""
UNSEEN = {
    "colour": "its colour", "contents": "what is in it", "condition": "what state it is in",
    "owner": "whose it is", "weight": "its weight", "material": "what it is made of",
}  # fmt: skip


def attribute(
    world: GroundedScene, object_id: str, about: str, *, degree: float, phrase: str
) -> str:
    """ "how tall is the vase?": `A (a vase, 0.90) is 30 cm tall.` What the robot measures it
    says; what it cannot perceive (a colour, what is inside) it says it cannot, and then what
    it does know, so the answer is never a guess."""
    item = object_of(world, object_id)
    width, depth, height = (round(100.0 * v) for v in item.size_m)
    named = f"{object_id} ({typed(item)})"
    measured = {
        "size": f"{width} cm wide, {depth} cm deep and {height} cm tall",
        "height": f"{height} cm tall",
        "width": f"{width} cm wide",
        "length": f"{max(width, depth)} cm long",
        "thickness": f"{min(width, depth, height)} cm thick",
    }
    if about in measured:
        return f"{named} is {measured[about]}."
    if about == "kind":
        kinds = sorted(item.types, key=lambda t: -t[1])
        listed = [f"a {name.lower()} ({replies.degree_text(d)})" for name, d in kinds]
        return f"{object_id} is {replies.joined(listed)}, as far as I can tell."
    unseen = UNSEEN.get(about, "that")
    known = location(world, object_id, degree=degree, phrase=phrase)
    return f"I cannot see {unseen}: I perceive only types, sizes and places. {known}"


def locations(world: GroundedScene, found: Sequence[tuple[str, float]], *, phrase: str) -> str:
    """Where each of several objects is ("where are the cups?"), the strongest relations each."""
    said = [
        location(world, object_id, degree=degree, phrase=phrase, limit=3)
        for object_id, degree in found[:LOCATED_TOGETHER]
    ]
    if len(found) > LOCATED_TOGETHER:
        said.append(f"And {len(found) - LOCATED_TOGETHER} more.")
    return " ".join(said)


def related(
    world: GroundedScene,
    relation: str,
    landmarks: Sequence[tuple[str, float]],
    *,
    said: str,
) -> str:
    """`Left of C: B at 0.50 (a book, 0.70).`, or for several landmarks (a plural) each object
    with the one it is related to: `Near the books (B and D): C at 0.80 (a cup, 1.00; near D).`"""
    phrase = replies.place_words(relation)
    many = len(landmarks) > 1
    place = f"{said} ({replies.joined(replies.cut([i for i, _ in landmarks], DESCRIBE_OBJECTS))})"
    place = place if many else said
    found = related_to(world, relation, landmarks)
    if not found:
        return f"Nothing is {phrase} {place}."
    listed = [_related_text(world, r, f"; {phrase} {r.landmark}" if many else "") for r in found]
    return (
        f"{phrase.capitalize()} {place}: {replies.joined(replies.cut(listed, DESCRIBE_RELATIONS))}."
    )


def typed(item: PerceivedObject) -> str:
    """`a book, 0.80`: the object's likeliest type and its degree."""
    type_name, degree = item.likeliest_type()
    article = "an" if type_name[:1].lower() in "aeiou" else "a"
    return f"{article} {type_name.lower()}, {replies.degree_text(degree)}"


def _related_text(world: GroundedScene, found: Related, landmark: str) -> str:
    item = object_of(world, found.object_id)
    return f"{found.object_id} at {replies.degree_text(found.degree)} ({typed(item)}{landmark})"


def object_of(world: GroundedScene, object_id: str) -> PerceivedObject:
    return next(o for o in world.frame.objects if o.id == object_id)
