"""What the viewer will show, read back from the file: the blueprint's views and what each one
resolves to, the series colours, the Table view's eye, the labels; and the hierarchy layout.

The screenshot test (test_viewer_screenshot.py) looks at the picture; these read the data that
decides it, so that a view that would error or mislead fails here without a browser.
"""

from __future__ import annotations

import math
from itertools import combinations
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rerun.chunk import RrdReader

from scenechat.viz import paths
from scenechat.viz.hierarchy_layout import degree_spots, label_box, node_positions
from scenechat.viz.recording_contents import entity_paths, entity_rows
from tests.helpers import EXAMPLES, recorded, scenechat


@pytest.fixture(scope="module")
def tour(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return recorded(EXAMPLES / "tour.txt", tmp_path_factory.mktemp("tour"))


def blueprints(recording: Path) -> list[dict[str, dict[str, Any]]]:
    """Every blueprint in the file, as {view name: its fields (class, origin, query, eye)}."""
    reader = RrdReader(str(recording))
    found = []
    for store in reader.blueprints():
        entities: dict[str, dict[str, Any]] = {}
        for chunk in reader.stream(store=store).to_chunks():
            batch = chunk.to_record_batch()
            entity = batch.schema.metadata.get(b"rerun:entity_path", b"").decode()
            for name in (n for n in batch.schema.names if ":" in n):
                entities.setdefault(entity, {})[name] = batch.column(name).to_pylist()[-1][0]
        views = {}
        for entity, own in entities.items():
            if "ViewBlueprint:class_identifier" not in own:
                continue
            fields = {
                **own,
                **entities.get(f"{entity}/ViewContents", {}),
                **entities.get(f"{entity}/EyeControls3D", {}),
            }
            views[str(fields["ViewBlueprint:display_name"])] = fields
        found.append(views)
    return found


def matches(query: str, origin: str, entity: str) -> bool:
    """Whether a view's contents query takes `entity`: rerun's `+ path`, `- path`, `$origin`
    and `/**` (the path and everything under it); the last rule that matches decides."""
    taken = False
    for line in query.replace("$origin", origin).split("\n"):
        rule = line.strip()
        if not rule:
            continue
        include = not rule.startswith("-")
        path = rule.lstrip("+- ").strip()
        if path.endswith("/**"):
            base = path[:-3] or "/"
            hit = entity == base or entity.startswith(base.rstrip("/") + "/")
        else:
            hit = entity == path
        if hit:
            taken = include
    return taken


def test_every_blueprint_has_the_six_views_on_their_origins(tour: Path) -> None:
    for views in blueprints(tour):
        assert {
            n: (v["ViewBlueprint:class_identifier"], v["ViewBlueprint:space_origin"])
            for n, v in views.items()
        } == {
            "Table": ("3D", "/world"),
            "Scene hierarchy": ("Graph", "/hierarchy/reduced"),
            "Every subsumption": ("Graph", "/hierarchy/full"),
            "Recognition degrees": ("TimeSeries", "/recognition"),
            "Dialogue": ("TextLog", "/dialogue"),
            "Classes": ("TextDocument", "/classes"),
        }


def test_every_text_document_view_shows_exactly_one_document_at_every_turn(tour: Path) -> None:
    """A text document view given several documents shows the viewer's error panel ("Can only
    show one text document at a time"): at every turn of the tour, with 0 to 5 scenes learned,
    each text view's query must take exactly one live document (written, not cleared since)."""
    documents: dict[str, list[tuple[int, bool]]] = {}
    for entity in entity_paths(tour):
        written = entity_rows(tour, entity, ("TextDocument:text",))
        if written:
            cleared = entity_rows(tour, entity, ("Clear:is_recursive",))
            documents[entity] = sorted(
                [(r.turn, True) for r in written] + [(r.turn, False) for r in cleared]
            )
    last = max(turn for events in documents.values() for turn, _ in events)
    for views in blueprints(tour):
        for name, view in views.items():
            if view["ViewBlueprint:class_identifier"] != "TextDocument":
                continue
            query, origin = view["ViewContents:query"], view["ViewBlueprint:space_origin"]
            for turn in range(1, last + 1):
                live = [
                    entity
                    for entity, events in documents.items()
                    if matches(query, origin, entity)
                    and [alive for t, alive in events if t <= turn][-1:] == [True]
                ]
                assert len(live) == 1, (name, turn, live)


def test_the_classes_document_lists_every_scene_known_at_the_turn(tour: Path) -> None:
    rows = entity_rows(tour, paths.CLASSES, ("TextDocument:text",))
    last = rows[-1].values["TextDocument:text"][0]
    # the tour ends knowing reading desk, breakfast table, library (study renamed) and pen tray
    headings = [line for line in last.splitlines() if line.startswith("# ")]
    assert headings == ["# reading desk", "# breakfast table", "# library", "# pen tray"]
    assert rows[0].turn == 1
    assert rows[0].values["TextDocument:text"][0] == "No scenes learned yet."


def static_series(recording: Path) -> dict[str, tuple[int, str]]:
    """Entity -> (colour as 0xRRGGBBAA, name) of every series' static SeriesLines."""
    reader = RrdReader(str(recording))
    found = {}
    for chunk in reader.stream().filter(content="/recognition/**", is_static=True).to_chunks():
        batch = chunk.to_record_batch()
        if "SeriesLines:colors" in batch.schema.names:
            entity = batch.schema.metadata[b"rerun:entity_path"].decode()
            colour = batch.column("SeriesLines:colors").to_pylist()[-1][0]
            name = batch.column("SeriesLines:names").to_pylist()[-1][0]
            found[entity] = (colour, name)
    return found


def test_each_scene_series_has_a_colour_of_its_own_and_its_name(tour: Path) -> None:
    series = static_series(tour)
    scenes = {e: v for e, v in series.items() if e != paths.RECOGNITION}
    assert sorted(name for _, name in scenes.values()) == [
        "breakfast table",
        "library",
        "pen tray",
        "reading desk",
        "study",
    ]
    colours = [colour for colour, _ in scenes.values()]
    assert len(set(colours)) == len(colours)
    assert scenes["/recognition/reading\\ desk"][0] == 0x1F77B4FF  # the first taught: blue
    assert scenes["/recognition/breakfast\\ table"][0] == 0xFF7F0EFF  # the second: orange


def test_theta_is_drawn_as_a_line_at_every_turn(tour: Path) -> None:
    assert static_series(tour)[paths.RECOGNITION][1] == "theta 0.97"
    rows = entity_rows(tour, paths.RECOGNITION, ("Scalars:scalars",))
    assert [row.turn for row in rows] == list(range(1, 37))
    assert {row.values["Scalars:scalars"][0] for row in rows} == {0.97}


def test_the_table_view_looks_from_the_robots_side_at_every_box(tour: Path) -> None:
    """The eye stands on the robot's side (-y) above the table and looks down at 55 degrees;
    the blueprint that frames most (the viewer shows the last sent, which frames every table
    drawn so far) sees every box corner of the session within 18 degrees of its axis: inside
    the view (about 35 degrees wide), and none under 8, so the table is not a speck."""
    eyes = []
    for views in blueprints(tour):
        eye = views["Table"]
        position, target = eye["EyeControls3D:position"], eye["EyeControls3D:look_target"]
        assert position[1] < target[1]
        assert position[2] > target[2]
        run = math.hypot(position[0] - target[0], position[1] - target[1])
        assert math.degrees(math.atan2(position[2] - target[2], run)) == pytest.approx(55, abs=1)
        eyes.append((math.dist(position, target), position, target))
    _, position, target = max(eyes)
    axis = [t - p for t, p in zip(target, position, strict=True)]
    widest = 0.0
    for row in entity_rows(tour, paths.OBJECTS, ("Boxes3D:centers", "Boxes3D:half_sizes")):
        for centre, half in zip(
            row.values["Boxes3D:centers"], row.values["Boxes3D:half_sizes"], strict=True
        ):
            for signs in ((sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)):
                corner = [c + s * h for c, s, h in zip(centre, signs, half, strict=True)]
                ray = [c - p for c, p in zip(corner, position, strict=True)]
                cosine = sum(a * b for a, b in zip(axis, ray, strict=True)) / (
                    math.hypot(*axis) * math.hypot(*ray)
                )
                widest = max(widest, math.degrees(math.acos(min(1.0, cosine))))
    assert 8 < widest < 18


def test_only_the_strongest_few_relations_are_labelled_and_arrows_are_coloured_by_kind(
    tmp_path: Path,
) -> None:
    """Five books in a row, 30 cm apart: ten right_of pairs and the near ones. At most six
    labels, each among the strongest six (those that find a free spot); every arrow is kept
    (labels in the data, hidden in the view)."""
    frame = tmp_path / "row.json"
    objects = ", ".join(
        f'{{"id": "B{i}", "types": {{"Book": 1}}, "position": [{0.3 * i:.1f}, 0.4, 0.02]}}'
        for i in range(5)
    )
    frame.write_text(f'{{"objects": [{objects}]}}')
    path = tmp_path / "row.rrd"
    result = scenechat(
        "--percepts", str(frame), "--memory", ":memory:", "--record", str(path), stdin="hi\n"
    )
    assert result.returncode == 0, result.stderr
    arrows = entity_rows(path, paths.RELATIONS, ("Arrows3D:labels", "Arrows3D:colors"))[0].values
    labels = entity_rows(path, paths.RELATION_LABELS, ("Points3D:labels",))[0].values
    shown = labels["Points3D:labels"]
    assert 3 <= len(shown) <= 6
    assert len(arrows["Arrows3D:labels"]) > 6
    unlabelled = [float(label.split()[-1]) for label in arrows["Arrows3D:labels"][6:]]
    assert min(float(text.split()[-1]) for text in shown) >= max(unlabelled)
    kinds: dict[str, set[int]] = {}
    for label, colour in zip(arrows["Arrows3D:labels"], arrows["Arrows3D:colors"], strict=True):
        kinds.setdefault(label.split()[0], set()).add(colour)
    assert all(len(colours) == 1 for colours in kinds.values())
    assert kinds["right_of"] != kinds["near"]
    names = entity_rows(path, paths.OBJECT_LABELS, ("Points3D:labels",))[0].values
    assert names["Points3D:labels"] == [f"B{i}: Book 1.00" for i in range(5)]


def test_the_paper_hierarchy_puts_the_general_scene_on_top() -> None:
    """Scene2 and Scene3 are both kinds of Scene1 at 1: Scene1 alone in the top row."""
    pairs = {
        ("Scene2", "Scene1"): 1.0,
        ("Scene3", "Scene1"): 1.0,
        ("Scene2", "Scene3"): 3 / 7,
        ("Scene3", "Scene2"): 2 / 3,
    }
    positions = node_positions(["Scene1", "Scene2", "Scene3"], pairs, theta=0.97)
    assert positions["Scene1"][1] < positions["Scene2"][1]
    assert positions["Scene1"][1] < positions["Scene3"][1]
    spots = degree_spots(positions, [(a, b, f"{d:.2f}") for (a, b), d in pairs.items()])
    assert None not in spots  # all four degrees find a place


@st.composite
def hierarchies(draw: st.DrawFn) -> tuple[list[str], dict[tuple[str, str], float]]:
    count = draw(st.integers(min_value=1, max_value=20))
    words = st.text(alphabet="abcdefghij klmnop", min_size=1, max_size=18)
    names = draw(st.lists(words, min_size=count, max_size=count, unique=True))
    pairs = draw(
        st.dictionaries(
            st.tuples(st.sampled_from(names), st.sampled_from(names)).filter(
                lambda p: p[0] != p[1]
            ),
            st.sampled_from((1.0, 0.67, 0.43, 0.25)),
            max_size=60,
        )
    )
    return names, pairs


@settings(max_examples=60, deadline=None)
@given(hierarchies())
def test_no_two_hierarchy_labels_overlap(
    hierarchy: tuple[list[str], dict[tuple[str, str], float]],
) -> None:
    """Up to 20 scenes and 60 edges: no scene name's box and no placed degree label's box
    overlap another (boxes sized for the viewer's text: see hierarchy_layout)."""
    names, pairs = hierarchy
    positions = node_positions(names, pairs, theta=0.97)
    edges = [(a, b, f"{d:.2f}") for (a, b), d in sorted(pairs.items(), key=lambda p: -p[1])]
    spots = degree_spots(positions, edges)
    boxes = [label_box(name, at) for name, at in positions.items()]
    boxes += [
        label_box(text, spot) for (_, _, text), spot in zip(edges, spots, strict=True) if spot
    ]
    for one, other in combinations(boxes, 2):
        assert not one.overlaps(other), (one, other)
