"""From what a person typed to the words the reader compares, without losing what they typed.

People write "What's left of the Book??", "thsi is a reading nook", "could you please forget
the cafe". The reader compares a plain form: lower case, contractions spelt out, American
spellings made British, typos in the language's own words fixed. Every plain word remembers
the span of the typed text it came from, so a slot (a scene name, an object phrase) is always
cut from what the person typed: correcting "thsi" to "this" never turns "nook" into "look".
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from scenechat.grounding import spelling_similarity

_TOKEN = re.compile(r"\d+(?:\.\d+)?(?=[^\W\d_])|[^\W_]+(?:['\u2019.-][^\W_]+)*", re.UNICODE)
"""Words, with a number written against its unit ("10cm") taken as two words."""

CONTRACTIONS: Mapping[str, str] = {
    "what's": "what is",
    "whats": "what is",
    "where's": "where is",
    "wheres": "where is",
    "who's": "who is",
    "how's": "how is",
    "it's": "it is",
    "its": "it is",
    "that's": "that is",
    "thats": "that is",
    "this's": "this is",
    "there's": "there is",
    "here's": "here is",
    "let's": "let us",
    "lets": "let us",
    "don't": "do not",
    "dont": "do not",
    "doesn't": "does not",
    "doesnt": "does not",
    "didn't": "did not",
    "isn't": "is not",
    "isnt": "is not",
    "aren't": "are not",
    "wasn't": "was not",
    "can't": "can not",
    "cant": "can not",
    "cannot": "can not",
    "won't": "will not",
    "wouldn't": "would not",
    "shouldn't": "should not",
    "i'm": "i am",
    "im": "i am",
    "i'd": "i would",
    "i've": "i have",
    "i'll": "i will",
    "you're": "you are",
    "you've": "you have",
    "we're": "we are",
    "they're": "they are",
    "what're": "what are",
    "where're": "where are",
    "wanna": "want to",
    "gonna": "going to",
    "gimme": "give me",
    "pls": "please",
    "plz": "please",
    "u": "you",
    "ur": "your",
    "thx": "thanks",
}
"""Typed forms -> their words; only whole typed words are expanded."""

SPELLINGS: Mapping[str, str] = {
    "recognize": "recognise",
    "recognizes": "recognises",
    "recognized": "recognised",
    "recognizing": "recognising",
    "recognition": "recognition",
    "center": "centre",
    "centers": "centres",
    "color": "colour",
    "colors": "colours",
    "meter": "m",
    "meters": "m",
    "metre": "m",
    "metres": "m",
    "centimeter": "cm",
    "centimeters": "cm",
    "centimetre": "cm",
    "centimetres": "cm",
    "cms": "cm",
    "behavior": "behaviour",
    "analyze": "analyse",
    "memorize": "memorise",
    "memorise": "memorise",
    "favorite": "favourite",
    "learnt": "learned",
    "toward": "towards",
    "backward": "backwards",
    "forwards": "forward",
    "okay": "ok",
    "alright": "all right",
    "nevermind": "never mind",
    "goodbye": "good bye",
}
"""One spelling for each word the language knows in two (the reader's is British); units
by their symbols."""

SHORT_WORD = 4
"""Words this long or shorter are corrected only for a slip (see `is_slip`)."""
SUBSTITUTED_FROM = 3
"""A word longer than this may have one letter hit on a neighbouring key ("wjat"); a shorter
one is too easily another word ("buy", "but")."""
SHORT_TYPO_SCORE = 0.6
"""How close a short word must be to be looked at as a slip at all ("teh" and "the": 0.67)."""
TYPO_SCORE = 0.75
"""A word this close to a word of the language (1 - edits / length, a swap of two letters one
edit) is taken as that word."""


@dataclass(frozen=True, slots=True)
class Word:
    """One plain word and where it came from in the typed text."""

    text: str
    start: int
    end: int
    typed: str
    """The typed word it came from (several plain words share one typed contraction)."""
    corrected: bool = False
    """A typo fixed ("thsi" -> "this"); spelling out "let's" or "recognize" is not one."""


@dataclass(frozen=True, slots=True)
class Wording:
    """An utterance as typed and as the reader compares it."""

    typed: str
    words: tuple[Word, ...]

    @property
    def plain(self) -> str:
        return " ".join(w.text for w in self.words)

    def span(self, first: int, last: int) -> str:
        """The typed text of plain words first..last (inclusive), as the person typed it."""
        return self.typed[self.words[first].start : self.words[last].end]


HEARD_AS: Mapping[str, tuple[str, frozenset[str]]] = {
    "seen": ("scene", frozenset({"this", "that", "the", "a", "my", "our", "your", "which",
                                 "demo", "new", "whole", "current", "every", "each", "one"})),
    "seem": ("scene", frozenset({"this", "that", "the", "a", "demo"})),
    "won": ("one", frozenset({"scene", "table", "number", "show", "demo", "s"})),
    "too": ("two", frozenset({"scene", "table", "number", "show", "demo", "s"})),
    "tree": ("three", frozenset({"scene", "table", "number", "show", "demo"})),
}  # fmt: skip
"""What a speech recogniser writes for a word it heard, and the words after which it is that
word: "this seen is my desk" is "this scene", "show scene won" is "scene one"; elsewhere
("have you seen", "I won") the word is itself."""


DISFLUENCIES = frozenset({"um", "umm", "uh", "uhh", "uhm", "er", "erm", "ehm", "hmm", "mm", "mmm"})
"""Sounds a speaker makes while thinking: never a word of a request, nor of a name."""


def _fluent(words: list[Word]) -> list[Word]:
    """The words without disfluencies: fillers ("um", "uh", "you know", "like" before "you
    know"), and a word said twice in a row ("what what is this", "my um my night stand")."""
    kept = [w for w in words if w.text not in DISFLUENCIES]
    texts = [w.text for w in kept]
    dropped: set[int] = set()
    for k in range(len(texts) - 1):
        asked = k > 0 and texts[k - 1] in _ASKING
        if texts[k] == "you" and texts[k + 1] == "know" and not asked:
            dropped |= {k, k + 1}  # "you know" as a filler, not "do you know"
            if k > 0 and texts[k - 1] == "like":
                dropped.add(k - 1)
    out: list[Word] = []
    for k, word in enumerate(kept):
        if k in dropped:
            continue
        if out and out[-1].text == word.text and word.text.isalpha():
            out[-1] = word  # the second of a word said twice: where the rest goes on
            continue
        out.append(word)
    return out


_ASKING = frozenset({"do", "did", "does", "would", "if", "not", "will", "can", "could"})


def _heard(words: list[Word]) -> list[Word]:
    """Words a speech recogniser mistook for their homophones, put right by the word before."""
    for k in range(1, len(words)):
        heard = HEARD_AS.get(words[k].text)
        if heard is not None and words[k - 1].text in heard[1]:
            words[k] = Word(heard[0], words[k].start, words[k].end, words[k].typed)
    return words


def words_of(
    typed: str,
    *,
    language: frozenset[str],
    keep: Iterable[str] = (),
    fix: bool = True,
    english: frozenset[str] = frozenset(),
    ordered: tuple[str, ...] = (),
) -> Wording:
    """The plain words of `typed`: each typed word lowered, spelt out, typo-fixed against the
    words of the `language` (never a word in `keep`, names and objects people use, nor one
    of `english`: one real word is never turned into another), homophones heard put right.
    `ordered` is the language in a fixed order (`in_order`), when the caller keeps it."""
    kept = keep if isinstance(keep, frozenset) else frozenset(keep)
    choices: tuple[str, ...] | None = ordered or None
    words: list[Word] = []
    for match in _TOKEN.finditer(typed.replace("\u2019", "'")):
        raw = match.group().casefold()
        bare = raw.strip("'.-")
        spelt = CONTRACTIONS.get(bare, bare)
        for part in spelt.split(" "):
            word = SPELLINGS.get(part, part)
            fixed = word
            known = word in language or word in kept or word in english
            if fix and " " not in spelt and not known:
                if choices is None:
                    choices = in_order(language)
                fixed = _fixed(word, choices)
            words.extend(
                Word(piece, match.start(), match.end(), match.group(), fixed != word)
                for piece in fixed.split(" ")
            )
    return Wording(typed, tuple(_heard(_fluent(words))))


def _fixed(word: str, language: tuple[str, ...]) -> str:
    """`word`, or the word of the language it is a typo of."""
    if len(word) < 3 or word.isdigit() or not word.isalpha():
        return word
    cutoff = TYPO_SCORE if len(word) > SHORT_WORD else SHORT_TYPO_SCORE
    found = spelling_similarity(word, language, least=cutoff)
    fits = [(score, candidate) for candidate, score in found if _typo_of(word, candidate)]
    fits.sort(key=lambda fit: (-fit[0], not _reordered(word, fit[1]), fit[1]))
    return fits[0][1] if fits else word


def _typo_of(word: str, candidate: str) -> bool:
    if len(candidate) < 3:
        return False  # "cup" is not a slip of "up", nor "one" of "on"
    return is_slip(word, candidate) or (len(word) > SHORT_WORD and not _other_key(word, candidate))


def in_order(language: frozenset[str]) -> tuple[str, ...]:
    """The language's words in one order: which of two equally close words a typo is read
    as must not depend on how a set happened to be laid out in this process."""
    return tuple(sorted(language))


_KEY_ROWS = ("qwertyuiop", "asdfghjkl", "zxcvbnm")
_KEY_AT = {
    key: (row, column + 0.5 * row)
    for row, keys in enumerate(_KEY_ROWS)
    for column, key in enumerate(keys)
}


def _next_keys(first: str, second: str) -> bool:
    """Whether two letters sit side by side on a QWERTY keyboard (a finger slips to them)."""
    if first not in _KEY_AT or second not in _KEY_AT:
        return False
    (row, column), (other_row, other_column) = _KEY_AT[first], _KEY_AT[second]
    return abs(row - other_row) <= 1 and abs(column - other_column) <= 1


def _other_key(word: str, candidate: str) -> bool:
    """Whether `candidate` differs from `word` in one letter only, one that is not next to it
    on the keyboard: a different word ("water", "later"), not a typo of it ("wjat", "what")."""
    if len(word) != len(candidate):
        return False
    differ = [(a, b) for a, b in zip(word, candidate, strict=True) if a != b]
    return len(differ) == 1 and not _next_keys(*differ[0])


def is_slip(word: str, candidate: str) -> bool:
    """A short word is corrected only for a slip of the fingers, not a different word: two
    letters swapped ("thsi", "teh"), one left out ("ths") or typed twice ("whyy"), or a key
    next to the right one ("wjat"); "left" is never "lift", "water" never "later"."""
    if _reordered(word, candidate):
        return True
    return (
        len(word) > SUBSTITUTED_FROM
        and len(word) == len(candidate)
        and _one_key_off(word, candidate)
    )


def _reordered(word: str, candidate: str) -> bool:
    """The same letters in another order, or one letter more or fewer."""
    if sorted(word) == sorted(candidate):
        return True
    longer, shorter = (candidate, word) if len(candidate) > len(word) else (word, candidate)
    return len(longer) == len(shorter) + 1 and any(
        longer[:i] + longer[i + 1 :] == shorter for i in range(len(longer))
    )


def _one_key_off(word: str, candidate: str) -> bool:
    differ = [(a, b) for a, b in zip(word, candidate, strict=True) if a != b]
    return len(differ) == 1 and _next_keys(*differ[0])
