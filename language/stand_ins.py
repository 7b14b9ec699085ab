"""Stand-in words: learned scene names, object words and numbers as what they are.

Learned names, object words and numbers become stand-in words on both sides of the intent
model (its examples and each utterance), so "delete the breakfast table" (a scene the robot
knows) and "delete the red mug" (an object) look like what they are, whatever the names.
"""

from __future__ import annotations

from scenechat.language.description import FREE_SLOTS, Example
from scenechat.language.name_index import Names
from scenechat.language.slot_spans import ARTICLES
from scenechat.language.wording import Wording, words_of

SCENE, THING, NUMBER = "xscene", "xthing", "xnumber"


def delexicalised(
    wording: Wording,
    known: Names,
    things: frozenset[str],
    *,
    names_at: frozenset[int] = frozenset(),
) -> str:
    """The plain words with learned names, object words and numbers as stand-in words; the words
    at `names_at` (a name a template found, maybe new) as one name stand-in."""
    words = [w.text for w in wording.words]
    out, i = [], 0
    while i < len(words):
        if i in names_at:
            out.append(SCENE)
            while i in names_at:
                i += 1
            continue
        length = known.longest_at(words, i)
        if length:
            out.append(SCENE)
            i += length
            continue
        word = words[i]
        thing = word in things and word not in NOT_THINGS
        out.append(NUMBER if _is_number(word) else THING if thing else word)
        i += 1
    return " ".join(out)


NOT_THINGS = ARTICLES | frozenset(
    [
        "i",
        "it",
        "is",
        "on",
        "in",
        "to",
        "of",
        "by",
        "at",
        "me",
        "my",
        "us",
        "we",
        "as",
        "or",
        "and",
        "be",
        "so",
        "do",
        "no",
        "ok",
    ]
)
"""Words never taken for an object, whatever an object is called: "put a cup on A" has an
object called "A", yet "a" is still an article."""


def _is_number(word: str) -> bool:
    return word.replace(".", "", 1).isdigit()


def training_texts(example: Example, *, things: frozenset[str]) -> list[str]:
    """An example as the model sees it: as written, and with its names as stand-in words."""
    plain = words_of(example.text, language=frozenset(), fix=False)
    raw = " ".join(
        NUMBER if _is_number(w.text) else THING if w.text in things else w.text for w in plain.words
    )
    marked = example.marked
    for slot, value in example.slots:
        if slot in FREE_SLOTS - {"object", "landmark"}:
            marked = marked.replace(f"[{value}]({slot})", SCENE, 1)
        elif slot in ("object", "landmark") and len(value.split()) == 1:
            marked = marked.replace(f"[{value}]({slot})", THING, 1)
    delexical = words_of(_unmarked(marked), language=frozenset(), fix=False)
    placed = " ".join(
        NUMBER if _is_number(w.text) else THING if w.text in things else w.text
        for w in delexical.words
    )
    return [raw] if placed == raw else [raw, placed]


def _unmarked(marked: str) -> str:
    from scenechat.language.description import example  # noqa: PLC0415 - the one parser of marks

    return example(marked).text
