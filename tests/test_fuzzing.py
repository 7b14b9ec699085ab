"""Fuzzing the three parsers a person or a pipeline feeds: nothing but our own errors escape."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import get_args

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scenechat.dialogue import DialogueManager, ScriptError, parse_script, play, understand
from scenechat.grounding import FrameError, demo_frame, parse_frame, parse_frame_text
from scenechat.language import Intent
from scenechat.memory import IN_MEMORY, SceneMemory

WORDS = st.sampled_from(
    [
        "this",
        "is",
        "a",
        "the",
        "what",
        "forget",
        "rename",
        "to",
        "undo",
        "yes",
        "no",
        "show",
        "scene",
        "2",
        "desk",
        "call",
        "look",
        "like",
        "?",
        "help",
        "quit",
        "'",
        "\x00",
        "é",
        "\n",
    ]
)
utterances = st.one_of(st.text(max_size=200), st.lists(WORDS, max_size=12).map(" ".join))

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=8),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=20,
)
frame_like = st.fixed_dictionaries(
    {
        "objects": st.lists(
            st.fixed_dictionaries(
                {
                    "id": st.text(max_size=3),
                    "types": st.dictionaries(
                        st.sampled_from(["Book", "Cup", "x"]), json_values, max_size=2
                    ),
                },
                optional={"position": json_values, "size": json_values},
            ),
            max_size=4,
        )
    },
    optional={"relations": st.lists(json_values, max_size=3)},
)


INTENTS = frozenset(get_args(Intent))


@given(utterances)
def test_any_text_is_read_as_one_of_the_intents_with_a_confidence(text: str) -> None:
    """Whatever is typed, the reader says which request it is (or that it is none) and how
    sure it is: never an intent the dialogue has no handler for, never a degree outside 0..1."""
    request = understand(text)
    assert request.intent in INTENTS
    assert 0.0 <= request.confidence <= 1.0


@settings(max_examples=60, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(st.lists(utterances, min_size=1, max_size=8))
def test_the_manager_answers_any_sequence_of_utterances(texts: list[str]) -> None:
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    for text in texts:
        turn = manager.handle(text)
        assert turn.reply
        assert not turn.internal, f"{text!r} hit a bug of ours: {turn.error}"


def refusal(parse: Callable[[], object]) -> str | None:
    """The FrameError message of a refused input, None for an accepted one; anything else fails."""
    try:
        parse()
    except FrameError as error:
        return str(error)
    return None


@given(st.text(max_size=300))
def test_frame_text_is_a_frame_or_one_frame_error(text: str) -> None:
    message = refusal(lambda: parse_frame_text(text, source="fuzz"))
    assert message is None or message.startswith("frame fuzz: ")


@given(st.one_of(json_values, frame_like))
def test_decoded_json_is_a_frame_or_one_frame_error(data: object) -> None:
    message = refusal(lambda: parse_frame(data, source="fuzz"))
    assert message is None or "\n" not in message
    text = json.dumps(data)
    assert refusal(lambda: parse_frame_text(text, source="fuzz")) == message  # same verdict


script_lines = st.one_of(
    utterances,
    st.text(max_size=40).map(lambda t: "< " + t),
    st.text(max_size=40).map(lambda t: "!percepts " + t),
    st.sampled_from(["!percepts", "!percepts {", "#", "", "!teleport now"]),
)


@settings(
    max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture], deadline=None
)
@given(st.lists(script_lines, max_size=10))
def test_any_script_plays_to_the_end(tmp_path: Path, lines: list[str]) -> None:
    text = "\n".join(lines)
    steps = list(parse_script(text))
    assert all(step.kind in {"utterance", "expect", "percepts", "directive"} for step in steps)
    script = tmp_path / "fuzz.txt"
    script.write_text(text, encoding="utf-8", errors="surrogatepass")
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))
    try:
        result = play(manager, script)
    except ScriptError:
        return  # an unreadable script file: one message, as the command line shows it
    assert result.expectations == sum(1 for s in steps if s.kind == "expect")
