"""Percept frames: what is accepted, and one clear message for everything that is not."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from scenechat.grounding import (
    DEFAULT_SIZE_M,
    FrameError,
    load_frame,
    parse_frame,
    parse_frame_text,
)
from tests.helpers import EXAMPLES

GOOD_OBJECT = {"id": "B", "types": {"Book": 1.0}, "position": [0.0, 0.4, 0.02]}


def test_the_interfaces_example_frame_is_accepted_with_the_default_size() -> None:
    frame = parse_frame(
        {
            "objects": [
                {
                    "id": "B",
                    "types": {"Book": 1.0},
                    "position": [0, 0.4, 0.02],
                    "size": [0.15, 0.22, 0.04],
                },
                {"id": "D", "types": {"Book": 0.8, "Cup": 0.1}, "position": [0.3, 0.42, 0.02]},
            ],
            "relations": [{"relation": "right_of", "reference": "B", "target": "D", "degree": 0.9}],
        },
        source="example",
    )
    assert frame.object_ids() == ("B", "D")
    assert frame.objects[1].size_m == DEFAULT_SIZE_M
    assert frame.objects[1].type_degree("Cup") == 0.1
    assert frame.relations is not None
    assert frame.relations[0].degree == 0.9


def test_positions_may_be_omitted_when_relations_are_given() -> None:
    frame = parse_frame(
        {"objects": [{"id": "B", "types": {"Book": 1}}], "relations": []}, source="t"
    )
    assert frame.objects[0].position_in_table_m is None


@pytest.mark.parametrize(
    ("frame", "field", "expected"),
    [
        ([1], "", "a JSON object with 'objects'"),
        ({"objects": "B"}, "objects", "a list of objects"),
        ({"objects": [GOOD_OBJECT], "extra": 1}, "extra", "only the keys"),
        (
            {"objects": [{"id": "", "types": {"Book": 1}, "position": [0, 0, 0]}]},
            "objects[0].id",
            "a non-empty string",
        ),
        (
            {"objects": [{"id": 3, "types": {"Book": 1}, "position": [0, 0, 0]}]},
            "objects[0].id",
            "a non-empty string",
        ),
        (
            {"objects": [{"id": "B", "types": {}, "position": [0, 0, 0]}]},
            "objects[0].types",
            "an object of type names to degrees, with at least one",
        ),
        (
            {"objects": [{"id": "B", "types": {"Book": 1.3}, "position": [0, 0, 0]}]},
            "objects[0].types.Book",
            "a degree in [0, 1]",
        ),
        (
            {"objects": [{"id": "B", "types": {"Book": -0.1}, "position": [0, 0, 0]}]},
            "objects[0].types.Book",
            "a degree in [0, 1]",
        ),
        (
            {"objects": [{"id": "B", "types": {"Book": "1"}, "position": [0, 0, 0]}]},
            "objects[0].types.Book",
            "a degree in [0, 1]",
        ),
        (
            {"objects": [{"id": "B", "types": {"Book": True}, "position": [0, 0, 0]}]},
            "objects[0].types.Book",
            "a degree in [0, 1]",
        ),
        (
            {"objects": [{"id": "B", "types": {"book": 1}, "position": [0, 0, 0]}]},
            "objects[0].types.book",
            "a capitalised type name",
        ),
        ({"objects": [{"id": "B", "types": {"Book": 1}}]}, "objects[0].position", "three numbers"),
        (
            {"objects": [{"id": "B", "types": {"Book": 1}, "position": [0, 0]}]},
            "objects[0].position",
            "three numbers",
        ),
        (
            {"objects": [{"id": "B", "types": {"Book": 1}, "position": [0, 0, 10**400]}]},
            "objects[0].position",
            "three numbers",
        ),
        (
            {"objects": [{**GOOD_OBJECT, "size": [0.1, 0, 0.1]}]},
            "objects[0].size",
            "three positive numbers",
        ),
        ({"objects": [{**GOOD_OBJECT, "colour": "red"}]}, "objects[0].colour", "only the keys"),
        (
            {"objects": [GOOD_OBJECT, GOOD_OBJECT]},
            "objects[1].id",
            "an id not used by another object",
        ),
        ({"objects": [GOOD_OBJECT], "relations": {}}, "relations", "a list of relations"),
        (
            {
                "objects": [GOOD_OBJECT],
                "relations": [{"relation": "on_top", "reference": "B", "target": "B", "degree": 1}],
            },
            "relations[0].relation",
            "one of right_of",
        ),
        (
            {
                "objects": [GOOD_OBJECT],
                "relations": [
                    {"relation": "right_of", "reference": "X", "target": "B", "degree": 1}
                ],
            },
            "relations[0].reference",
            "the id of an object in this frame",
        ),
        (
            {
                "objects": [GOOD_OBJECT],
                "relations": [
                    {"relation": "right_of", "reference": "B", "target": "B", "degree": 1}
                ],
            },
            "relations[0].target",
            "an object other than the reference",
        ),
    ],
)
def test_a_malformed_frame_names_the_field_and_what_was_expected(
    frame: object, field: str, expected: str
) -> None:
    with pytest.raises(FrameError) as caught:
        parse_frame(frame, source="bad.json")
    message = str(caught.value)
    assert message.startswith(f"frame bad.json: {field}: " if field else "frame bad.json: ")
    assert f"expected {expected}" in message
    assert "\n" not in message


def test_a_relation_stated_twice_is_refused() -> None:
    relation = {"relation": "right_of", "reference": "B", "target": "D", "degree": 0.5}
    objects = [GOOD_OBJECT, {**GOOD_OBJECT, "id": "D"}]
    with pytest.raises(FrameError, match=r"relations\[1\]: expected each relation stated once"):
        parse_frame({"objects": objects, "relations": [relation, relation]}, source="t")


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("", "is empty"),
        ("   \n", "is empty"),
        ('{"objects": [', "not valid JSON"),
        (
            '{"objects": [{"id": "B", "types": {"Book": NaN}, "position": [0,0,0]}]}',
            "NaN is not a number",
        ),
        (
            '{"objects": [{"id": "B", "types": {"Book": 1}, "position": [Infinity,0,0]}]}',
            "Infinity is not a number",
        ),
    ],
)
def test_bad_json_text_gets_one_message(text: str, fragment: str) -> None:
    with pytest.raises(FrameError, match=fragment):
        parse_frame_text(text, source="t")


def test_frame_files_that_cannot_be_read_get_one_message(tmp_path: Path) -> None:
    with pytest.raises(FrameError, match="no such file"):
        load_frame(tmp_path / "missing.json")
    with pytest.raises(FrameError, match="is a directory"):
        load_frame(tmp_path)
    latin1 = tmp_path / "latin1.json"
    latin1.write_bytes(b'{"objects": [{"id": "\xe9"}]}')
    with pytest.raises(FrameError, match="not UTF-8"):
        load_frame(latin1)


def test_frame_errors_are_value_errors() -> None:
    with pytest.raises(ValueError, match="expected"):
        parse_frame({}, source="t")


def test_example_frames_equal_the_embedded_demo_tables() -> None:
    demo = Path(__file__).resolve().parent.parent / "grounding" / "demo_tables"
    for name in ("S1", "S2", "S3"):
        example = json.loads((EXAMPLES / "frames" / f"{name.lower()}.json").read_text())
        assert example == json.loads((demo / f"{name}.json").read_text())
