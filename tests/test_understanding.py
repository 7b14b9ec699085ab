"""Understanding people in their own words: one description of the language, slots intact,
questions when unsure, and held-out accuracy that does not fall."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scenechat.dialogue import DialogueManager
from scenechat.dialogue.manager import HANDLERS
from scenechat.grounding import demo_frame
from scenechat.language import default_reader
from scenechat.language.evaluation import corpus, evaluate_lines, learned_names
from scenechat.language.reader import read
from scenechat.language.request import INTENTS, Request
from scenechat.language.slot_grounding import cut_to_things, name_after_lead_in, names_a_thing
from scenechat.language.understanding import refused
from scenechat.memory import IN_MEMORY, SceneMemory

DESCRIPTION = default_reader().model.description
CONFIRM_BELOW = default_reader().settings.confirm_below

README = Path(__file__).resolve().parent.parent / "README.md"
SCENES = ["reading desk", "breakfast table", "tea corner", "library", "study corner"]
THINGS = ["b", "c", "d", "book", "books", "cup", "cups", "mug"]


def test_the_readme_table_is_the_language_description() -> None:
    text = README.read_text(encoding="utf-8")
    found = re.search(
        r"<!-- generated from language/language.toml.*?-->\n(.*?)\n<!-- end", text, re.S
    )
    assert found is not None, "the README lost its generated table"
    assert found.group(1) == DESCRIPTION.readme_table()


def test_help_and_completion_come_from_the_same_forms() -> None:
    said = DESCRIPTION.help_text()
    for form in DESCRIPTION.forms:
        for phrase in form.say:
            assert phrase in said
    scene_phrases, table_phrases = DESCRIPTION.completions()
    assert "this is a " in scene_phrases
    assert "where is the " in table_phrases


def test_every_intent_has_examples_and_every_example_reads_as_its_own_intent() -> None:
    intents = {form.intent for form in DESCRIPTION.forms if form.examples}
    assert intents == set(INTENTS) - {"unknown"}
    misread = [
        (ex.text, form.intent, got.intent)
        for form in DESCRIPTION.forms
        for ex in form.examples
        if form.intent != "out_of_domain"
        and (got := read(ex.text, names=SCENES, things=THINGS).request).intent
        not in (form.intent, "unknown")
    ]
    assert len(misread) / sum(len(f.examples) for f in DESCRIPTION.forms) < 0.03, misread[:20]


@pytest.mark.parametrize(
    ("said", "intent", "slots"),
    [
        ("thsi is a reading nook", "teach", {"name": "reading nook"}),  # not "look"
        ("name this scene the library", "teach", {"name": "library"}),  # not "scene"
        ("let's call this the tea corner", "teach", {"name": "tea corner"}),
        ("please remember this as the night stand", "teach", {"name": "night stand"}),
        ("do you recognise this?", "recognise", {}),
        ("what kind of scene is this?", "recognise", {}),
        ("list the scenes", "list", {}),
        ("show me what you know", "list", {}),
        ("how well does this match the breakfast table?", "similarity",
         {"name": "breakfast table"}),
        ("erase the study corner", "forget", {"name": "study corner"}),
        ("scratch that", "undo", {}),
        ("delete the breakfast table", "forget", {"name": "breakfast table"}),  # a scene
        ("delete the cup", "edit", {"action": "remove", "object": "cup"}),  # an object
        ("So, what is left of the book?", "locate", {"relation": "left_of", "landmark": "book"}),
        ("put the cup on top of D", "edit", {"action": "move", "object": "cup",
                                             "relation": "above", "landmark": "D"}),
        ("put a cup on the book", "edit", {"action": "put", "object": "cup",
                                           "relation": "above", "landmark": "book"}),
        ("move the cup left by 30 cm", "edit", {"action": "move", "object": "cup",
                                                "direction": "left", "distance_cm": 30.0}),
        ("tell me a joke", "out_of_domain", {}),
        ("open the door", "out_of_domain", {}),
        # a name phrase that ends in a learned name is about that scene
        ("does this look at all like the library?", "similarity", {"name": "library"}),
        # two names side by side: cut after the learned one
        ("from now on call the study corner homework nook", "rename",
         {"name": "study corner", "new_name": "homework nook"}),
        ("call the tea corner the tea nook from now on", "rename",
         {"name": "tea corner", "new_name": "tea nook"}),
        ("teach me some french", "out_of_domain", {}),  # no scene is named "me some french"
        ("where is the stapler?", "locate", {"object": "stapler"}),  # a thing on a table
        ("where did the red mug end up", "locate", {"object": "red mug"}),
        # learned names found however the question was put, in the order said
        ("so how much does the breakfast table have in common with the tea corner, roughly",
         "similarity", {"name": "breakfast table", "other": "tea corner"}),
        ("the tea corner was a mistake, please get rid of it", "forget", {"name": "tea corner"}),
        ("why did you go with library", "explain", {"name": "library"}),
        # the table in front of the robot is not a second scene
        ("how close is the table to the library", "similarity", {"name": "library"}),
        ("is the current layout anything like the study corner", "similarity",
         {"name": "study corner"}),
        ("this should be saved as sewing nook", "teach", {"name": "sewing nook"}),
        # an edit may end in words its template does not have
        ("move C right again", "edit", {"action": "move", "object": "C", "direction": "right"}),
        ("take C off again", "edit", {"action": "remove", "object": "C"}),
        ("nudge the mug back a little bit", "edit", {"action": "move", "object": "mug",
                                                     "direction": "back"}),
        # a rename no template has, of the one learned name said, to the name after "called"
        ("I'd rather the reading desk were called the book nook", "rename",
         {"name": "reading desk", "new_name": "book nook"}),
        ("this whole thing here is what I'd call my garden bench", "teach",
         {"name": "garden bench"}),
    ],
)  # fmt: skip
def test_slots_come_through_intact(said: str, intent: str, slots: dict[str, object]) -> None:
    request = read(said, names=SCENES, things=THINGS).request
    assert (request.intent, request.slots()) == (intent, slots)


def test_out_of_domain_gets_what_it_can_do_and_changes_nothing() -> None:
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    turn = robot.handle("tell me a joke")
    assert "not something I can do" in turn.reply
    assert "this is a" in turn.reply  # says what it can do
    assert robot.memory.names() == ()


def test_places_and_things_off_the_table_are_not_looked_for() -> None:
    """Asking where Rome is is not a question about the table; where the kettle is, is."""
    assert refused(read("where is Rome", names=SCENES, things=THINGS))
    assert not refused(read("where is the kettle", names=SCENES, things=THINGS))


@pytest.mark.parametrize(
    ("phrase", "names_one"),
    [("cup", True), ("red mug", True), ("bok", True), ("B2", True), ("the red one", True),
     ("Rome", False), ("the eiffel tower", False), ("bathroom", False)],
)  # fmt: skip
def test_a_phrase_names_a_thing_by_kind_id_misspelling_or_stand_in(
    phrase: str, names_one: bool
) -> None:
    things = frozenset({"book", "cup", "mug", "b", "c"})
    assert names_a_thing(phrase.casefold(), things=things) is names_one


@pytest.mark.parametrize(
    ("phrase", "cut"),
    [("you shift the plate", "plate"), ("c2 back", "c2"), ("notebook been put", "notebook"),
     ("i'd like a bowl", "bowl"), ("book left of the cup", "book left of the cup"),
     ("red one", "red one"), ("Rome", "Rome"), ("book nook", "book nook")],
)  # fmt: skip
def test_an_object_phrase_is_cut_to_the_words_that_name_things(phrase: str, cut: str) -> None:
    """Only words of the language go after the thing: "nook" is not one, so a "book nook" is
    not a book (removing book B for "get rid of the book nook" was the bug)."""
    things = frozenset({"plate", "notebook", "bowl", "book", "cup"})
    language = frozenset({"back", "been", "put", "you", "shift", "like", "left", "of", "the"})
    assert cut_to_things(phrase, things, language) == cut


@pytest.mark.parametrize(
    ("name", "plain"),
    [("known as cup parade", "cup parade"), ("it as a maths corner", "maths corner"),
     ("tea as usual", "tea as usual"), ("as", "as"),
     ("what I'd call my reading corner", "reading corner"),
     ("name tag corner", "name tag corner")],
)  # fmt: skip
def test_words_saying_how_a_scene_is_named_are_not_its_name(name: str, plain: str) -> None:
    """ "known" and "it" are words of the language, "tea" is not: "tea as usual" is a name;
    "call" and "name" lead in only after such words ("name tag corner" is a name)."""
    language = frozenset({"known", "it", "as", "what", "i", "would", "call", "name", "tag"})
    assert name_after_lead_in(name, language) == plain


def test_an_edit_without_an_action_changes_nothing_on_the_table() -> None:
    """Reading "the book" as an edit with no action used to show scene S1 (the default)."""
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    before = robot.world.frame
    turn = HANDLERS["edit"](robot.context, "the book", Request("edit", object="book"))
    assert robot.world.frame == before
    assert "What should I do on the table?" in turn.reply
    turn = robot.handle("the book")
    assert robot.world.frame == before


def test_a_clear_request_whose_slots_were_not_found_asks_rather_than_does_another_thing() -> None:
    """ "slide c back a bit" is plainly a table edit even with no template for it: the robot
    asks what to do on the table, never reads it as a barely likely undo or goodbye."""
    for said in ("slide c back a bit", "show me example 2"):
        reading = read(said, names=SCENES, things=THINGS)
        assert reading.request.intent == "edit", said
        assert not refused(reading)


@pytest.mark.parametrize("said", ["how similar is this to", "forget the"])
def test_a_scene_request_naming_no_scene_asks_which_one(said: str) -> None:
    """No name heard is not a scene called "similar is this to": the robot lists what it
    knows for the person to pick from."""
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    robot.handle("this is a reading desk")
    robot.handle("this is a tea corner")
    reply = robot.handle(said).reply
    assert reply == "Which scene do you mean: 'reading desk' or 'tea corner'?"
    assert robot.memory.names() == ("reading desk", "tea corner")


def test_a_refusal_does_not_say_how_its_typos_were_read() -> None:
    """The note "(I took that as ...)" helps only when the robot then does something."""
    robot = DialogueManager(SceneMemory.open(IN_MEMORY))
    refused_turn = robot.handle("waht is the weather like today")
    assert "not something I can do" in refused_turn.reply
    assert "I took that as" not in refused_turn.reply
    assert robot.handle("waht is this").reply.startswith(
        "(I took that as \u201cwhat is this\u201d.)"
    )


def test_not_understood_names_the_closest_thing_it_can_do() -> None:
    robot = DialogueManager(SceneMemory.open(IN_MEMORY))
    reply = robot.handle("zzkx qwop").reply
    assert reply.startswith("I did not understand that.")


def test_a_reading_that_is_not_clear_asks_before_it_changes_memory() -> None:
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    robot.handle("this is a breakfast table")
    turn = robot.handle("i don't need the breakfast table anymore, delete it")
    if turn.intent == "forget":  # read clearly enough to act: then it must have been sure
        assert turn.understood is not None
        assert turn.understood["confidence"] >= CONFIRM_BELOW
    else:
        assert turn.intent == "clarify"
        assert robot.memory.names() == ("breakfast table",)


WORDS = st.sampled_from(
    [
        "this",
        "is",
        "a",
        "the",
        "forget",
        "delete",
        "rename",
        "to",
        "call",
        "it",
        "remember",
        "as",
        "undo",
        "scratch",
        "that",
        "why",
        "not",
        "tea",
        "corner",
        "breakfast",
        "table",
        "cup",
        "book",
        "what",
        "where",
        "left",
        "of",
        "near",
        "put",
        "move",
        "remove",
        "please",
        "hmm",
        "ok",
        "so",
        "yes",
        "no",
        "maybe",
        "kitchen",
        "desk",
    ]
)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.lists(WORDS, min_size=1, max_size=9).map(" ".join), min_size=1, max_size=5))
def test_memory_never_changes_on_an_unclear_reading_without_a_question(lines: list[str]) -> None:
    robot = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    robot.handle("this is a tea corner")
    asked = False
    for line in lines:
        before = robot.memory.version
        turn = robot.handle(line)
        assert not turn.internal
        if robot.memory.version != before and not asked:
            assert turn.understood is not None
            assert turn.understood["confidence"] >= CONFIRM_BELOW, (line, turn.understood)
        asked = robot.context.question is not None  # it asked something (a name, yes or no)


HELD_OUT_FLOOR = {
    "test": {"intent_accuracy": 0.985, "slot_exact_match": 0.97},
    "test2": {"intent_accuracy": 0.97, "slot_exact_match": 0.965},
    "test3": {"intent_accuracy": 0.97, "slot_exact_match": 0.95},
    "test4": {"intent_accuracy": 0.95, "slot_exact_match": 0.92},
}
HELD_OUT_CEILING = {
    "test": {"out_of_domain_acted_on": 0.02},
    "test2": {"out_of_domain_acted_on": 0.02},
    "test3": {"out_of_domain_acted_on": 0.02},
    "test4": {"out_of_domain_acted_on": 0.02},
}
"""The figures measured (bench/results: test 0.994 / 0.981 / 0.000, test2 0.979 / 0.975 /
0.011, test3 0.981 / 0.962 / 0.000, its first and only measurement), less a rounding margin of
a few lines: the language may get better, never worse, without this test being moved on
purpose. test2 has been read while working since; test and test3 have not. test4 (speaking
styles, written in session 6) was first scored on the finished reader of that session: 0.956 /
0.928 / 0.000; its floor is below that by a rounding margin."""


@pytest.mark.parametrize("corpus_name", ["test", "test2", "test3", "test4"])
def test_accuracy_on_the_corpora_written_apart_does_not_fall(corpus_name: str) -> None:
    reader = default_reader()
    figures = evaluate_lines(
        reader, corpus(corpus_name), names=learned_names(corpus_name)
    ).summary()
    for key, floor in HELD_OUT_FLOOR[corpus_name].items():
        assert figures[key] >= floor, (key, figures[key])
    for key, ceiling in HELD_OUT_CEILING[corpus_name].items():
        assert figures[key] <= ceiling, (key, figures[key])


_READ_LINES = """
import json
from scenechat.language import read
lines = ["happy new year", "wehre is teh cup", "thsi is a reading nook", "forgt the cafe"]
requests = [read(t, names=["cafe"]).request for t in lines]
print(json.dumps([(r.intent, r.slots()) for r in requests]))
"""


def test_a_reading_does_not_depend_on_the_process_hash_seed() -> None:
    """Typos read as one of two equally close words ("year": "yea" or "hear") used to depend
    on how a set was laid out, so the same line could be read two ways on two runs."""
    outputs = {
        subprocess.run(
            [sys.executable, "-c", _READ_LINES],
            capture_output=True,
            text=True,
            check=True,
            timeout=120,
            env={**os.environ, "PYTHONHASHSEED": seed},
        ).stdout
        for seed in ("0", "1", "3", "7")
    }
    assert len(outputs) == 1, outputs


def test_english_words_the_robot_has_no_use_for_are_not_typos_of_its_own() -> None:
    """ "were" is not a slip of "where", nor "year" of "yea": words written in the examples of
    what it cannot do are words; a swap like "teh" is still a typo."""
    assert read("so the reading desk were called the book nook").request.corrected is None
    assert read("happy new year").request.corrected is None
    assert read("wehre is teh cup", things=THINGS).request.corrected == "where is the cup"


def test_the_benchmark_counts_out_of_domain_lines_refused_and_acted_on() -> None:
    """Two lines labelled out of domain: one the robot turns away, one it would act on (a
    plain 'what do you see', labelled so on purpose): half refused, half acted on."""
    lines = [
        {"text": "tell me a joke", "intent": "out_of_domain", "slots": {}},
        {"text": "what do you see", "intent": "out_of_domain", "slots": {}},
        {"text": "what do you see", "intent": "describe", "slots": {}},
    ]
    figures = evaluate_lines(default_reader(), lines, names=[]).summary()
    assert figures["out_of_domain_refused"] == 0.5
    assert figures["out_of_domain_acted_on"] == 0.5
    assert figures["intent_accuracy"] == pytest.approx(2 / 3)


_COMPILED_FOR_ONE = """
from scenechat.language import default_reader
reader = default_reader()
assert reader.read("forget the cafe", names=["cafe"]).request.name == "cafe"
templates = reader.model.templates
compiled = len(templates._patterns)
known = sum(len(t.ordered) for t in templates.by_intent.values())
templates.compile_all()
print(compiled, known, len(templates._patterns))
"""


def test_an_utterance_compiles_only_the_templates_it_could_match() -> None:
    """Compiling all 8,000 templates took a second before the first answer; one utterance
    needs a few of them, and the warm-up compiles the rest without making anyone wait."""
    out = subprocess.run(
        [sys.executable, "-c", _COMPILED_FOR_ONE],
        capture_output=True, text=True, check=True, timeout=120,
    ).stdout  # fmt: skip
    compiled, known, after_all = (int(n) for n in out.split())
    assert 0 < compiled < known / 20
    assert after_all >= known - 10  # a few templates of two forms share one expression
