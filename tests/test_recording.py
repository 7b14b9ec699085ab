"""The session recording: written by the real command, read back with rerun's own reader."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rerun.chunk import RrdReader

from scenechat.dialogue import DialogueManager
from scenechat.grounding import demo_frame
from scenechat.memory import IN_MEMORY, SceneMemory
from scenechat.viz import paths, turn_logging
from scenechat.viz.recorder import open_recorder
from scenechat.viz.recording_contents import entity_rows, transcript
from tests.helpers import (
    EXAMPLES,
    SCENECHAT,
    read_until,
    recorded,
    say,
    scenechat,
    start_scenechat,
)


@pytest.fixture(scope="module")
def paper_recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return recorded(EXAMPLES / "paper.txt", tmp_path_factory.mktemp("rec"))


def test_the_recording_has_the_interfaces_layout(paper_recording: Path) -> None:
    reader = RrdReader(str(paper_recording))
    assert [r.application_id for r in reader.recordings()] == ["scenechat"]
    assert len(reader.blueprints()) == 1
    entities = set(reader.store().schema().entity_paths())
    assert {
        "/dialogue",
        "/world/objects",
        "/world/relations",
        "/hierarchy",
        "/recognition/Scene1",
        "/recognition/Scene2",
        "/recognition/Scene3",
    } <= entities


def test_the_dialogue_log_holds_every_utterance_and_reply_in_turn_order(
    paper_recording: Path,
) -> None:
    lines = transcript(paper_recording)
    assert lines[0] == (1, "INFO", "you: what does this look like?")
    assert lines[1][2].startswith("robot: I don't know any scenes yet")
    assert (2, "INFO", "you: this is Scene1") in lines
    assert [turn for turn, _, _ in lines] == sorted(turn for turn, _, _ in lines)
    assert len(lines) == 2 * 10


def test_objects_are_labelled_with_id_and_type_and_relations_with_word_and_degree(
    paper_recording: Path,
) -> None:
    objects = entity_rows(paper_recording, paths.OBJECTS, ("Boxes3D:labels",))
    assert objects[0].values["Boxes3D:labels"] == ["B: Book 1.00", "D: Book .80"]
    relations = entity_rows(paper_recording, paths.RELATIONS, ("Arrows3D:labels",))
    assert relations[0].values["Arrows3D:labels"] == ["right_of 0.90"]


def test_each_learned_scene_has_its_degree_at_every_turn(paper_recording: Path) -> None:
    scene3 = entity_rows(paper_recording, "/recognition/Scene3", ("Scalars:scalars",))
    by_turn = {row.turn: row.values["Scalars:scalars"][0] for row in scene3}
    assert sorted(by_turn) == [6, 7, 8, 9, 10]  # from the turn it was learned on
    assert by_turn[7] == 0.0  # S1 shown
    assert by_turn[8] == pytest.approx(3 / 7)  # S2 shown
    assert by_turn[9] == 1.0  # S3 shown


def test_the_hierarchy_graph_ends_with_every_positive_pair(paper_recording: Path) -> None:
    nodes = entity_rows(paper_recording, paths.HIERARCHY, ("GraphNodes:node_ids",))
    assert nodes[-1].values["GraphNodes:node_ids"] == ["Scene1", "Scene2", "Scene3"]
    edges = entity_rows(paper_recording, paths.HIERARCHY, ("GraphEdges:edges",))
    assert {(e["first"], e["second"]) for e in edges[-1].values["GraphEdges:edges"]} == {
        ("Scene2", "Scene1"),
        ("Scene3", "Scene1"),
        ("Scene2", "Scene3"),
        ("Scene3", "Scene2"),
    }


def test_rerun_verifies_the_recording(paper_recording: Path) -> None:
    rerun = Path(sys.executable).with_name("rerun")
    result = subprocess.run(
        [str(rerun), "rrd", "verify", str(paper_recording)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr


def test_review_tells_the_session(paper_recording: Path) -> None:
    result = scenechat("review", str(paper_recording))
    assert result.returncode == 0, result.stderr
    assert "[2] you: this is Scene1" in result.stdout
    assert "# Scene2" in result.stdout
    assert "Scene3 ⊑ Scene2: 0.6667" in result.stdout
    assert "Turn timings (ms)" in result.stdout


def test_an_unwritable_recording_warns_once_and_the_conversation_goes_on(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = scenechat(
        "--memory",
        ":memory:",
        "--record",
        str(blocker / "session.rrd"),
        stdin="this is a desk\nwhat is this?\n",
    )
    assert result.returncode == 0
    assert "This is desk (definitely, 1.00)." in result.stdout
    assert result.stderr.count("recording to") == 1
    assert "the conversation goes on without it" in result.stderr


@pytest.mark.filterwarnings("ignore:RRD file has no footer")  # what a killed session leaves
def test_a_killed_session_leaves_every_finished_turn_readable(tmp_path: Path) -> None:
    path = tmp_path / "killed.rrd"
    process = start_scenechat("--memory", ":memory:", "--record", str(path))
    say(process, "this is a desk\nwhat is this?\n")
    read_until(process, "This is desk")
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    texts = [text for _, _, text in transcript(path)]
    assert texts[:4] == [
        "you: this is a desk",
        "robot: I learned 'desk' from hasBookRight 0.80.",
        "you: what is this?",
        "robot: This is desk (definitely, 1.00).",
    ]


def test_the_recorder_works_under_rerun_strict_mode(tmp_path: Path) -> None:
    path = tmp_path / "strict.rrd"
    recorder = open_recorder(path, strict=True)
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    manager.observe(recorder)
    for utterance in (
        "this is a desk",
        "show scene 3",
        "what is this?",
        "forget desk",
        "what do you know?",
    ):
        manager.handle(utterance)
    recorder.close()
    assert recorder.failed is None
    assert len(transcript(path)) == 10


def blueprint_views(recording: Path) -> dict[str, tuple[str, str]]:
    """View name -> (view class, origin), read from the blueprint stored in the file."""
    reader = RrdReader(str(recording))
    views: dict[str, dict[str, object]] = {}
    for chunk in reader.stream(store=reader.blueprints()[0]).to_chunks():
        batch = chunk.to_record_batch()
        entity = batch.schema.metadata.get(b"rerun:entity_path", b"").decode()
        if entity.startswith("/view/") and "ViewBlueprint:class_identifier" in batch.schema.names:
            views[entity] = {
                n: batch.column(n).to_pylist()[-1][0] for n in batch.schema.names if ":" in n
            }
    return {
        str(v["ViewBlueprint:display_name"]): (
            str(v["ViewBlueprint:class_identifier"]),
            str(v["ViewBlueprint:space_origin"]),
        )
        for v in views.values()
    }


def test_the_default_blueprint_shows_world_hierarchy_dialogue_and_degrees(
    paper_recording: Path,
) -> None:
    views = blueprint_views(paper_recording)
    assert views["Table"] == ("3D", "/world")
    assert views["Scene hierarchy"] == ("Graph", "/hierarchy/reduced")
    assert views["Every subsumption"] == ("Graph", "/hierarchy/full")
    assert views["Dialogue"] == ("TextLog", "/dialogue")
    assert views["Recognition degrees"] == ("TimeSeries", "/recognition")


def test_hierarchy_edges_carry_their_degrees(paper_recording: Path) -> None:
    rows = entity_rows(paper_recording, paths.HIERARCHY, ("GraphEdges:edges", "edge_degrees"))
    last = rows[-1].values
    degrees = {
        (e["first"], e["second"]): d
        for e, d in zip(last["GraphEdges:edges"], last["edge_degrees"], strict=True)
    }
    assert degrees == pytest.approx(
        {
            ("Scene2", "Scene1"): 1,
            ("Scene3", "Scene1"): 1,
            ("Scene2", "Scene3"): 3 / 7,
            ("Scene3", "Scene2"): 2 / 3,
        }
    )


def test_the_reduced_view_labels_its_edges_with_degrees(paper_recording: Path) -> None:
    rows = entity_rows(
        paper_recording, paths.REDUCED_HIERARCHY, ("GraphNodes:node_ids", "GraphNodes:labels")
    )
    nodes = dict(
        zip(
            rows[-1].values["GraphNodes:node_ids"],
            rows[-1].values["GraphNodes:labels"],
            strict=True,
        )
    )
    assert nodes["Scene3 ⊑ Scene2"] == "0.67"
    assert nodes["Scene2 ⊑ Scene3"] == "0.43"
    assert nodes["Scene1"] == "Scene1"


def test_the_world_is_drawn_only_when_the_percepts_change(paper_recording: Path) -> None:
    """paper.txt sets the percepts 6 times; 10 turns follow them."""
    turns = [row.turn for row in entity_rows(paper_recording, paths.OBJECTS, ("Boxes3D:labels",))]
    assert turns == [1, 3, 5, 7, 8, 9]


def test_class_documents_follow_forget_and_rename(tmp_path: Path) -> None:
    script = tmp_path / "changes.txt"
    script.write_text("this is a desk\nrename desk to study\nforget study\nundo\n")
    path = tmp_path / "changes.rrd"
    assert (
        scenechat("run", str(script), "--memory", ":memory:", "--record", str(path)).returncode == 0
    )
    desk = entity_rows(path, "/classes/desk", ("TextDocument:text",))
    assert [row.turn for row in desk] == [1]
    assert desk[0].values["TextDocument:text"][0].startswith("# desk")
    cleared = entity_rows(path, "/classes/desk", ("Clear:is_recursive",))
    assert [row.turn for row in cleared] == [2]
    study = entity_rows(path, "/classes/study", ("TextDocument:text",))
    assert [row.turn for row in study] == [2, 4]  # renamed, then back after undoing the forget


def test_arrows_are_drawn_above_the_display_threshold(tmp_path: Path) -> None:
    frame = tmp_path / "frame.json"
    frame.write_text(
        '{"objects": [{"id": "A", "types": {"Book": 1}, "position": [0, 0, 0]},'
        ' {"id": "B", "types": {"Cup": 1}, "position": [0.3, 0, 0]}],'
        ' "relations": [{"relation": "right_of", "reference": "A", "target": "B", "degree": 0.9},'
        ' {"relation": "near", "reference": "A", "target": "B", "degree": 0.05}]}'
    )
    labels = {}
    for threshold in ("0.1", "0"):
        path = tmp_path / f"arrows-{threshold}.rrd"
        result = scenechat(
            "--percepts",
            str(frame),
            "--memory",
            ":memory:",
            "--record",
            str(path),
            "--arrows-above",
            threshold,
            stdin="what is this?\n",
        )
        assert result.returncode == 0, result.stderr
        labels[threshold] = entity_rows(path, paths.RELATIONS, ("Arrows3D:labels",))[0].values[
            "Arrows3D:labels"
        ]
    assert labels["0.1"] == ["right_of 0.90"]
    assert labels["0"] == ["right_of 0.90", "near 0.05"]


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def listening_addresses(port: int) -> set[str]:
    """Local addresses with a socket listening on `port` (IPv4), from /proc/net/tcp."""
    found = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        address, hex_port = local.split(":")
        if state == "0A" and int(hex_port, 16) == port:
            found.add(socket.inet_ntoa(bytes.fromhex(address)[::-1]))
    return found


def wait_for_listening(port: int, *, until: bool, timeout_s: float = 30.0) -> None:
    """Wait until something listens on `port` (until=True) or nothing does (until=False)."""
    deadline = time.monotonic() + timeout_s
    while bool(listening_addresses(port)) != until and time.monotonic() < deadline:
        time.sleep(0.2)


def test_review_web_serves_the_viewer_on_loopback_only(paper_recording: Path) -> None:
    port = free_port()
    process = subprocess.Popen(
        [str(SCENECHAT), "review", str(paper_recording), "--web", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        wait_for_listening(port, until=True)
        assert listening_addresses(port) == {"127.0.0.1"}
        assert listening_addresses(port + 1) == {"127.0.0.1"}
    finally:
        process.terminate()
        process.wait(timeout=30)
    wait_for_listening(port, until=False)
    assert listening_addresses(port) == set()  # the viewer stopped with scenechat


def test_chat_connect_streams_to_a_running_viewer_server() -> None:
    port = free_port()
    rerun = Path(sys.executable).with_name("rerun")
    server = subprocess.Popen(
        [str(rerun), "--serve-grpc", "--bind", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        wait_for_listening(port, until=True)
        result = scenechat(
            "chat",
            "--memory",
            ":memory:",
            "--connect",
            f"rerun+http://127.0.0.1:{port}/proxy",
            stdin="this is a desk\nwhat is this?\n",
        )
        assert result.returncode == 0
        assert "This is desk (definitely, 1.00)." in result.stdout
        assert "recording to" not in result.stderr
    finally:
        server.send_signal(signal.SIGINT)  # rerun's servers stop on Ctrl-C
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


def test_a_recorded_tour_passes_verifies_and_reviews(tmp_path: Path) -> None:
    path = tmp_path / "tour.rrd"
    result = scenechat(
        "run", str(EXAMPLES / "tour.txt"), "--memory", ":memory:", "--record", str(path)
    )
    assert result.returncode == 0, result.stderr
    assert re.search(r"tour.txt: \d+ turns, (\d+) of \1 expectations held", result.stderr)
    assert {"Table", "Scene hierarchy", "Dialogue", "Recognition degrees"} <= set(
        blueprint_views(path)
    )
    rerun = Path(sys.executable).with_name("rerun")
    assert (
        subprocess.run(
            [str(rerun), "rrd", "verify", str(path)], capture_output=True, check=False
        ).returncode
        == 0
    )
    review = scenechat("review", str(path)).stdout
    assert re.search(r"\[\d+\] you: quit\n", review)
    assert "library ⊑ breakfast table: 0.6667" in review
    at_the_end = review.split("Scene classes at the end, as recorded (4)")[1].split("history")[0]
    assert "# library" in at_the_end
    assert "# study" not in at_the_end  # renamed: gone from what the robot knows
    assert re.search(r"turn (\d+): study gone .*\n  turn \1: library defined", review)


def test_a_huge_memory_logs_the_best_matching_scenes_and_a_zero_for_those_that_drop_out() -> None:
    state = turn_logging.RecordingState()

    def series(degrees: dict[str, float]) -> dict[str, float]:
        return turn_logging.recognition_series(degrees, state, limit=2)

    assert series({"a": 0.1, "b": 0.9, "c": 0.5}) == {"b": 0.9, "c": 0.5}
    assert series({"a": 0.8, "b": 0.9, "c": 0.0}) == {"a": 0.8, "b": 0.9, "c": 0.0}
    assert series({"a": 0.3}) == {"a": 0.3}  # fewer than the cap: all of them


def test_degree_plots_bounds_the_recognition_scalars(tmp_path: Path) -> None:
    path = tmp_path / "few.rrd"
    result = scenechat(
        "run",
        str(EXAMPLES / "paper.txt"),
        "--memory",
        ":memory:",
        "--record",
        str(path),
        "--degree-plots",
        "1",
    )
    assert result.returncode == 0, result.stderr
    rows = {
        scene: [
            row.turn for row in entity_rows(path, f"/recognition/{scene}", ("Scalars:scalars",))
        ]
        for scene in ("Scene1", "Scene2", "Scene3")
    }
    # Scene1 (learned at turn 2) is at 1 on every one of the paper's scenes, first of any tie:
    # it alone is the best-matching from then on, so the others are never plotted
    assert rows == {"Scene1": list(range(2, 11)), "Scene2": [], "Scene3": []}
    bad = scenechat("--degree-plots", "-1", "--memory", ":memory:", "--no-record", stdin="")
    assert bad.returncode == 2
    assert "expected a whole number >= 0, got '-1'" in bad.stderr


def test_each_relation_is_drawn_once_not_again_as_its_converse(tmp_path: Path) -> None:
    frame = tmp_path / "frame.json"  # B 30 cm right of A: right_of 1, near (0.30 - 0.20) / 0.25
    frame.write_text(
        '{"objects": [{"id": "A", "types": {"Book": 1}, "position": [0, 0.4, 0]},'
        ' {"id": "B", "types": {"Book": 1}, "position": [0.3, 0.4, 0]}]}'
    )
    path = tmp_path / "once.rrd"
    result = scenechat(
        "--percepts", str(frame), "--memory", ":memory:", "--record", str(path), stdin="hi\n"
    )
    assert result.returncode == 0, result.stderr
    row = entity_rows(path, paths.RELATIONS, ("Arrows3D:labels",))[0]
    assert row.values["Arrows3D:labels"] == ["right_of 1.00", "near 0.40"]  # no left_of back


def test_review_counts_a_hierarchy_too_large_to_draw_rather_than_show_an_old_one(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Past the drawing limit the graph is cleared; `review` must say how many pairs there
    are, not print the last graph that was drawn (it printed turn 2's one pair)."""
    monkeypatch.setattr(turn_logging, "MAX_GRAPH_EDGES", 2)
    path = tmp_path / "grown.rrd"
    recorder = open_recorder(path, strict=True)
    manager = DialogueManager(SceneMemory.open(IN_MEMORY), frame=demo_frame("S2"))
    manager.observe(recorder)
    for utterance in ("this is a desk", "this is a study", "this is a nook"):
        manager.handle(utterance)  # three scenes of one example: each subsumes each other one
    recorder.close()
    assert recorder.failed is None
    pairs = len(manager.memory.hierarchy)
    assert pairs == 6  # 3 x 2 ordered pairs, each to 1
    review = scenechat("review", str(path)).stdout
    final = review.split("Final hierarchy (sub ⊑ sup: degree)")[1].split("\n\n")[0]
    assert f"{pairs} pairs: too many to record them" in final
    assert "⊑" not in final  # no pair of an older, smaller hierarchy
