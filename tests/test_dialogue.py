"""The dialogue manager: each intent, in the words a person would use."""

from __future__ import annotations

from pathlib import Path

import pytest

from scenechat.dialogue import DialogueManager, TurnEvent, play, understand
from scenechat.dialogue import manager as manager_module
from scenechat.grounding import demo_frame, load_frame, parse_frame
from scenechat.memory import IN_MEMORY, SceneMemory
from scenechat.reasoner import Shoulder


@pytest.fixture
def manager() -> DialogueManager:
    return DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))


@pytest.mark.parametrize(
    ("utterance", "intent", "name"),
    [
        ("this is a reading desk", "teach", "reading desk"),
        ("This is the Reading Desk.", "teach", "Reading Desk"),
        ("call this a breakfast table", "teach", "breakfast table"),
        ("remember this as 'kitchen'", "teach", "kitchen"),
        ("what does this look like?", "recognise", None),
        ("What is this?", "recognise", None),
        ("what do you know?", "list", None),
        ("forget the desk", "forget", "desk"),
        ("help", "help", None),
        ("quit", "quit", None),
        ("show scene 3", "edit", None),
        ("make me a sandwich", "out_of_domain", None),
    ],
)
def test_utterances_are_understood(utterance: str, intent: str, name: str | None) -> None:
    request = understand(utterance)
    assert (request.intent, request.name) == (intent, name)


def test_teaching_then_recognising(manager: DialogueManager) -> None:
    taught = manager.handle("this is a reading desk")
    assert taught.intent == "teach"
    assert taught.learned == "reading desk"
    assert "hasBookRight 1.20, hasCupRight 0.50" in taught.reply
    seen = manager.handle("what does this look like?")
    assert seen.matches is not None
    assert [(m.name, m.degree) for m in seen.matches] == [("reading desk", 1.0)]
    assert "This is reading desk (definitely, 1.00)." in seen.reply
    assert seen.scene == {"hasBookRight": 1.2, "hasCupRight": 0.5}


def test_recognising_with_nothing_learned_offers_to_learn(manager: DialogueManager) -> None:
    reply = manager.handle("what is this?").reply
    assert "I don't know any scenes yet" in reply
    assert "Tell me its name" in reply
    assert "I learned 'desk'" in manager.handle("a desk").reply  # the answer teaches it


def test_an_unrecognised_scene_names_the_closest_and_asks(manager: DialogueManager) -> None:
    manager.handle("this is a reading desk")  # S2
    manager.set_frame(demo_frame("S3"))
    reply = manager.handle("what is this?").reply
    assert reply.startswith(
        "I don't recognise this scene. It is most like reading desk (somewhat, 0.67)."
    )
    assert "What is it?" in reply


def test_teaching_a_known_name_for_a_different_scene_asks_first_and_no_keeps_it(
    manager: DialogueManager,
) -> None:
    manager.handle("this is a reading desk")  # S2
    manager.set_frame(demo_frame("S1"))
    asked = manager.handle("this is a reading desk")
    assert asked.intent == "clarify"
    assert asked.learned is None
    assert "Shall I widen 'reading desk' to cover both?" in asked.reply
    assert "hasBookRight >= 0.80 (no longer hasCupRight)" in asked.reply
    assert "stays as it was" in manager.handle("no").reply
    assert manager.memory.scene_class("reading desk")["hasCupRight"].upper == 0.5


def test_yes_widens_the_class_to_cover_both_examples_and_undo_restores_it(
    manager: DialogueManager,
) -> None:
    manager.handle("this is a reading desk")  # S2: BookRight 1.2, CupRight .5
    manager.set_frame(demo_frame("S1"))  # BookRight .8
    manager.handle("this is a reading desk")
    widened = manager.handle("yes")
    assert widened.learned == "reading desk"
    assert "it now needs hasBookRight >= 0.80" in widened.reply
    assert dict(manager.memory.scene_class("reading desk")) == {"hasBookRight": Shoulder(0.4, 0.8)}
    for scene in ("S1", "S2"):  # both examples are now recognised at 1
        manager.set_frame(demo_frame(scene))
        assert manager.handle("what is this?").reply.startswith("This is reading desk (definitely")
    assert "as it was before" in manager.handle("undo").reply
    assert manager.memory.scene_class("reading desk")["hasCupRight"].upper == 0.5


def test_an_unrelated_utterance_drops_the_pending_question(manager: DialogueManager) -> None:
    manager.handle("this is a reading desk")
    manager.set_frame(demo_frame("S1"))
    manager.handle("this is a reading desk")
    manager.handle("what do you know?")
    assert "nothing for me to confirm" in manager.handle("yes").reply
    assert "hasCupRight" in manager.memory.scene_class("reading desk")


def test_rename_and_undo(manager: DialogueManager) -> None:
    manager.handle("this is a desk")
    assert (
        "I renamed 'desk' to 'reading desk'"
        in manager.handle("rename the desk to reading desk").reply
    )
    assert manager.memory.names() == ("reading desk",)
    assert "'reading desk' is called 'desk' again" in manager.handle("undo").reply
    assert "I undid learning 'desk'" in manager.handle("undo").reply
    assert "nothing to undo" in manager.handle("undo").reply


def test_a_scene_without_features_is_not_learned(manager: DialogueManager) -> None:
    manager.set_frame(parse_frame({"objects": [], "relations": []}, source="t"))
    turn = manager.handle("this is an empty table")
    assert turn.learned is None
    assert manager.memory.names() == ()
    assert "nothing to learn" in turn.reply


def test_listing_gives_names_and_every_positive_pair(manager: DialogueManager) -> None:
    for scene, name in (("S1", "Scene1"), ("S2", "Scene2"), ("S3", "Scene3")):
        manager.set_frame(demo_frame(scene))
        manager.handle(f"this is {name}")
    turn = manager.handle("what do you know?")
    assert turn.scenes == ("Scene1", "Scene2", "Scene3")
    assert turn.hierarchy is not None
    pairs = {(s.sub, s.sup): s.degree for s in turn.hierarchy}
    assert pairs == pytest.approx(
        {
            ("Scene2", "Scene1"): 1,
            ("Scene3", "Scene1"): 1,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 2 / 3,
        }
    )


def test_forgetting_a_misspelt_name_asks_instead_of_guessing(manager: DialogueManager) -> None:
    manager.handle("this is a reading desk")
    turn = manager.handle("forget the reading dsk")
    assert "Did you mean 'reading desk'?" in turn.reply
    assert manager.memory.names() == ("reading desk",)
    assert "I forgot 'reading desk'" in manager.handle("forget the reading desk").reply
    assert manager.memory.names() == ()


def test_switching_the_demo_table(manager: DialogueManager) -> None:
    turn = manager.handle("show scene 1")
    assert turn.intent == "edit"
    assert turn.scene == {"hasBookRight": 0.8}


def test_bad_names_are_errors_that_change_nothing(manager: DialogueManager) -> None:
    turn = manager.handle("this is a " + "x" * 200)
    assert turn.intent == "error"
    assert turn.error is not None
    assert "at most 80 characters" in turn.error
    assert manager.memory.names() == ()


def test_a_huge_utterance_is_refused_politely(manager: DialogueManager) -> None:
    turn = manager.handle("this is " + "a" * 1_000_000)
    assert turn.intent == "error"
    assert manager.memory.names() == ()


def test_turns_are_numbered_and_timed(manager: DialogueManager) -> None:
    first, second = manager.handle("help"), manager.handle("what is this?")
    assert (first.number, second.number) == (1, 2)
    assert second.ms > 0.0  # how fast is the benchmarks' business, not a unit test's


def test_a_failing_observer_is_dropped_and_the_conversation_goes_on(
    manager: DialogueManager, capsys: pytest.CaptureFixture[str]
) -> None:
    seen: list[TurnEvent] = []

    def broken(_: TurnEvent) -> None:
        raise OSError("disk full")

    manager.observe(broken)
    manager.observe(seen.append)
    manager.handle("help")
    manager.handle("this is a desk")
    assert len(seen) == 2
    assert seen[1].degrees == {"desk": 1.0}
    assert capsys.readouterr().err.count("disk full") == 1


def test_quitting_ends_the_conversation(manager: DialogueManager) -> None:
    assert not manager.finished
    manager.handle("bye")
    assert manager.finished


def test_an_internal_error_becomes_an_error_turn_and_the_chat_goes_on(
    manager: DialogueManager, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*_: object) -> None:
        raise ZeroDivisionError("division by zero")

    monkeypatch.setitem(manager_module.HANDLERS, "list", broken)
    turn = manager.handle("what do you know?")
    assert turn.intent == "error"
    assert "an internal error stopped me (ZeroDivisionError: division by zero)" in turn.reply
    assert manager.handle("help").intent == "help"


def test_an_answered_question_is_recorded_as_what_the_person_said() -> None:
    """docs/interfaces.md: `user` is the utterance as received, also when it answers a question."""
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))  # the editable demo table
    manager.handle("put a cup to the right of D")
    manager.handle("put a cup to the left of B")
    assert manager.handle("where is the cup?").intent == "clarify"
    answered = manager.handle("2")
    assert (answered.user, answered.intent) == ("2", "locate")
    assert answered.reply.startswith("C2 (a cup, 1.00) is left of B")
    assert manager.handle("where is the cpu?").reply.endswith("Did you mean 'Cup'? (yes/no)")
    confirmed = manager.handle("yes")  # "where is the cup?" again: which of the two?
    assert (confirmed.user, confirmed.intent) == ("yes", "clarify")
    assert confirmed.reply == "Which one do you mean: C (1.00) or C2 (1.00)?"


def test_a_question_left_unanswered_does_not_capture_the_next_utterance() -> None:
    manager = DialogueManager(SceneMemory.open(IN_MEMORY))
    manager.handle("put a cup to the right of D")
    manager.handle("put a cup to the left of B")
    manager.handle("remove the cup")
    assert manager.handle("what do you see?").intent == "describe"
    assert manager.handle("C2").intent == "unknown"  # the question is gone: nothing is removed
    assert len(manager.world.frame.objects) == 4


def test_a_crowded_table_is_learned_in_a_sentence_not_a_page() -> None:
    frame = parse_frame(
        {
            "objects": [
                {"id": f"o{i}", "types": {f"T{i}": 1.0}, "position": [0.2 * i, 0.0, 0.0]}
                for i in range(12)
            ]
        },
        source="t",
    )
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=frame)
    reply = manager.handle("this is a long shelf").reply
    features = len(manager.world.individual)  # 12 types in a row: right, left, near each
    assert features > 16
    assert reply.endswith(f", and {features - 15} more.")
    assert reply.count("has") == 15
    assert manager.memory.scene_class("long shelf").keys() == dict(manager.world.individual).keys()


def test_why_when_nothing_fits_explains_the_closest_scene_by_what_it_lacks() -> None:
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    manager.handle("this is a breakfast table")  # needs hasBookRight >= 1.2, hasCupRight >= .5
    manager.handle("show scene 1")  # hasBookRight .8 only
    manager.handle("this is a reading desk")
    manager.set_frame(
        parse_frame(
            {"objects": [{"id": "P", "types": {"Pen": 1}, "position": [0, 0, 0]}]}, source="t"
        )
    )
    assert manager.handle("what is this?").matches == ()
    reply = manager.handle("why?").reply
    # both lack everything; reading desk lacks one feature, breakfast table two: the closest
    assert reply.startswith("Nothing I know fits this scene; the closest is 'reading desk'.")
    assert "because of hasBookRight: 'reading desk' needs hasBookRight 0.80 or more" in reply
    assert "this scene has none, which gives 0.00" in reply


def test_every_intent_has_a_handler() -> None:
    from scenechat.language.request import INTENTS  # noqa: PLC0415

    assert set(manager_module.HANDLERS) == set(INTENTS)


def test_a_frame_file_named_like_the_demo_is_not_editable(tmp_path: Path) -> None:
    """Whether percepts may be changed is where they came from, not what the file is called."""
    frame_file = tmp_path / "demo-room.json"
    frame_file.write_text(
        '{"objects": [{"id": "B", "types": {"Book": 1.0}, "position": [0, 0.4, 0]}]}'
    )
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=load_frame(frame_file))
    turn = robot.handle("put a cup to the right of B")
    assert "I can only change the demo table" in turn.reply
    assert robot.world.frame.object_ids() == ("B",)
    demo = DialogueManager(SceneMemory.open(IN_MEMORY))
    assert "I put a cup (C) right of B" in demo.handle("put a cup to the right of B").reply


def test_a_script_fails_on_an_internal_error_without_an_expectation(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*_: object) -> None:
        raise ZeroDivisionError("division by zero")

    monkeypatch.setitem(manager_module.HANDLERS, "list", broken)
    script = tmp_path / "bug.dialogue"
    script.write_text("help\nwhat do you know?\nhelp\n")
    result = play(DialogueManager(SceneMemory.open(IN_MEMORY)), script)
    assert result.expectations == 0
    assert [f.line_number for f in result.failures] == [2]
    assert "hit an internal error" in result.failures[0].message()
    assert len(result.turns) == 3  # the script still played to its end


def test_turns_say_how_they_were_understood(manager: DialogueManager) -> None:
    turn = manager.handle("rename the reading desk to study")
    assert turn.understood is not None
    assert turn.understood["confidence"] > 0.9
    assert {k: v for k, v in turn.understood.items() if k != "confidence"} == {
        "intent": "rename",
        "name": "reading desk",
        "new_name": "study",
    }
    assert turn.to_json()["understood"]["intent"] == "rename"
