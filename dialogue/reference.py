"""Which objects the person means, in the conversation: a phrase resolved on the table with the
objects named before it, or a question back when it does not pick them out.

Grounding gives each object a degree for the phrase (`resolve_phrase`); here the conversation
adds what only it knows: what "it" and "the other one" point back at (`Context.mentioned`),
the answer to an earlier "which one?", and the rule that the robot never acts on a guess.
A bare kind ("the book") said where two objects are that kind to at least `KIND_SURE` picks
out neither: a definite phrase presupposes one such object, so the robot asks, whatever the
difference in their type degrees (a book seen less clearly is no less a book that was meant).
"""

from __future__ import annotations

import re
from collections.abc import Collection
from dataclasses import replace

from scenechat.dialogue import replies
from scenechat.dialogue.choice import Choice
from scenechat.dialogue.context import Context, ObjectAnswer
from scenechat.dialogue.questions import ConfirmReading, Picked
from scenechat.dialogue.turn import Turn
from scenechat.grounding import ObjectPhrase, Resolution, parse_object_phrase, resolve_phrase

_AND = re.compile(r"\s+(?:and|&)\s+|\s*,\s*", re.IGNORECASE)
_ONE_OF = re.compile(r"\s*(?:just |only )?(?:one|any|either) (?:of )?(?:the|them|those)\b", re.I)
ACT_FROM = 0.5
"""A change is made only to an object that fits its phrase at least this well."""
KIND_SURE = 0.5
"""Objects of a kind to at least this are each "the book" a bare kind may mean."""
OFFERED = 3
"""How many candidates "which one do you mean?" names."""


def resolution(ctx: Context, phrase: str, *, excluding: Collection[str] = ()) -> Resolution:
    """The objects `phrase` may mean, with degrees, given what was mentioned before. A bare
    id is that object even when it is spelt like an article ("plate A", "between A and C");
    "the other book" as a landmark with nothing mentioned is any other book ("the glass
    behind the other glass"). Objects `excluding` are never meant ("put the book on D": not
    D)."""
    bare = phrase.strip().casefold().removeprefix("the ").strip(" ?.!")
    ids = {o.id.casefold(): o.id for o in ctx.world.frame.objects}
    if bare in ids:
        return Resolution(((ids[bare], 1.0),))
    parsed = parse_object_phrase(phrase)
    if not ctx.mentioned:
        parsed = _without_other(parsed)
    found = resolve_phrase(ctx.world, parsed, synonyms=ctx.synonyms, mentioned=tuple(ctx.mentioned))
    if excluding and found.candidates:
        kept = tuple(c for c in found.candidates if c[0] not in excluding)
        found = replace(found, candidates=kept) if kept else found
    return found


def _without_other(phrase: ObjectPhrase) -> ObjectPhrase:
    """Landmarks said as "the other X" read as any X: nothing was mentioned for "other" to
    set apart, and the object itself is never its own landmark."""
    landmark = phrase.landmark
    if landmark is not None and landmark.pronoun == "other":
        landmark = replace(landmark, pronoun=None)
    landmarks = tuple(
        replace(mark, pronoun=None) if mark.pronoun == "other" else mark
        for mark in phrase.landmarks
    )
    return replace(phrase, landmark=landmark, landmarks=landmarks)


def _kind_unclear(phrase: str, found: Resolution) -> bool:
    """A bare kind with two or more objects of that kind to at least `KIND_SURE`."""
    if found.plural or not _bare_kind(parse_object_phrase(phrase)):
        return False
    return sum(degree >= KIND_SURE for _, degree in found.candidates) > 1


def _order_unsaid(phrase: str) -> bool:
    """ "remove the first one": the first of what, from which side? Counted from the left
    when only asked about, never acted on unsaid; "the third book" names its row."""
    parsed = parse_object_phrase(phrase)
    unsaid = parsed.ordinal is not None and not _SIDE_SAID.search(phrase)
    return unsaid and parsed.head is None  # "the third book" is counted from the left


_SIDE_SAID = re.compile(r"\b(?:left|right|front|back|rear|top|bottom)", re.IGNORECASE)


def _bare_kind(phrase: ObjectPhrase) -> bool:
    """Only a kind was said: nothing (id, side, order, landmark, pronoun) picks one out."""
    return (
        phrase.head is not None
        and phrase.object_id is None
        and phrase.side is None
        and phrase.ordinal is None
        and phrase.relation is None
        and phrase.pronoun is None
        and not phrase.every
        and phrase.count is None
    )


def referred_object(
    ctx: Context,
    utterance: str,
    intent: str,
    phrase: str,
    found: Resolution | None = None,
    *,
    acting: bool = False,
    excluding: Collection[str] = (),
) -> tuple[str, float] | Turn:
    """The one object a phrase refers to with its degree, or the turn that asks or says why
    not (`found`: the phrase already resolved, when the caller needed that first). A change
    (`acting`) is made only to an object that fits the phrase to at least `ACT_FROM`: one that
    fits it less is asked about ("Do you mean D (0.35)?")."""
    if found is None:
        found = resolution(ctx, phrase, excluding=excluding)
    picked = ctx.question if isinstance(ctx.question, Picked) else None
    if picked is not None and picked.phrase == phrase:
        chosen = [c for c in found.candidates if c[0] == picked.object_id]
        if chosen:
            ctx.mention(chosen[0][0])
            return chosen[0]
    if not found.candidates:
        return not_found(ctx, utterance, intent, phrase, found)
    if acting and _order_unsaid(phrase) and len(ctx.world.frame.objects) > 1:
        reply = f"Counting from which side: {phrase.strip(' ?.!')!r} from the left, or the right?"
        return ctx.turn(utterance, "clarify", reply)
    unclear = found.ambiguous or _kind_unclear(phrase, found)
    weak = acting and found.candidates[0][1] < ACT_FROM
    if unclear or weak or (found.plural and len(found.candidates) > 1):
        return which(ctx, utterance, phrase, found)
    ctx.mention(found.candidates[0][0])
    best = found.candidates[0]
    runner_up = found.candidates[1] if len(found.candidates) > 1 else None
    ctx.object_answer = ObjectAnswer(phrase, best[0], best[1], runner_up)
    return best


def referred_objects(
    ctx: Context,
    utterance: str,
    intent: str,
    phrase: str,
    *,
    count: int | None = None,
    acting: bool = False,
    excluding: Collection[str] = (),
) -> tuple[tuple[str, float], ...] | Turn:
    """All the objects a phrase means ("both books", "them", "B and D"): one or more, or the
    turn that asks; `count` objects exactly when a caller needs that many."""
    parts = [p for p in _AND.split(phrase) if p.strip()]
    if len(parts) > 1:  # "B and D", "the cup and the left book": each one of its own
        return _each_of(ctx, utterance, intent, parts, acting=acting)
    found = resolution(ctx, phrase, excluding=excluding)
    if not found.candidates:
        return not_found(ctx, utterance, intent, phrase, found)
    if _ONE_OF.match(phrase):  # "one of the books": one of them, which is not said
        return (
            which(ctx, utterance, phrase, found)
            if len(found.candidates) > 1
            else found.candidates[:1]
        )
    if not found.plural:
        one = referred_object(ctx, utterance, intent, phrase, found, acting=acting)
        return one if isinstance(one, Turn) else (one,)
    meant = found.candidates
    if count is not None and len(meant) != count:
        names = replies.joined([i for i, _ in meant])
        reply = f"{phrase!r} names {len(meant)} objects here ({names}); I need {count}."
        return ctx.turn(utterance, intent, reply)
    ctx.mention(*(i for i, _ in meant))
    return meant


def _each_of(
    ctx: Context, utterance: str, intent: str, parts: list[str], *, acting: bool
) -> tuple[tuple[str, float], ...] | Turn:
    each: list[tuple[str, float]] = []
    for part in parts:
        one = referred_object(ctx, utterance, intent, part, acting=acting)
        if isinstance(one, Turn):
            return one
        each.append(one)
    ctx.mention(*(i for i, _ in each))
    return tuple(each)


def not_found(ctx: Context, utterance: str, intent: str, phrase: str, found: Resolution) -> Turn:
    """Why nothing fits: nothing of that kind here, a pronoun with nothing before it (then
    which of the objects is asked), or a word that is no known kind (with a "did you mean"
    when one is spelt close)."""
    if found.pronoun is not None:
        everything = tuple((o.id, 1.0) for o in ctx.world.frame.objects)
        if len(everything) == 1:
            reply = f"Do you mean {everything[0][0]}? Name it, as in 'move {everything[0][0]}'."
            return ctx.turn(utterance, "clarify", reply)
        if everything:
            return which(ctx, utterance, phrase, Resolution(everything))
        return ctx.turn(utterance, intent, "There is nothing on the table.")
    if found.unknown_word is None:
        return ctx.turn(utterance, intent, f"I see no {phrase} here.")
    if not found.unknown_word:
        reply = "Which object? Name it by its id or type, as in 'where is the cup?'."
        return ctx.turn(utterance, intent, reply)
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
        ctx.ask(ConfirmReading(said))
        reply += f" Did you mean {found.suggestion!r}? (yes/no)"
    return ctx.turn(utterance, intent, reply)


def which(ctx: Context, utterance: str, phrase: str, found: Resolution) -> Turn:
    """ "Which one do you mean: B (0.70) or D (1.00)?": the close candidates, named."""
    offered = found.candidates[:OFFERED]
    ctx.ask(Choice(utterance, phrase, tuple(i for i, _ in offered)))
    options = replies.alternatives([f"{i} ({replies.degree_text(d)})" for i, d in offered])
    return ctx.turn(utterance, "clarify", f"Which one do you mean: {options}?")
