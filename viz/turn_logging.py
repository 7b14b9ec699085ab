"""What one finished turn puts into the recording. Reads the event; changes nothing of it."""

from __future__ import annotations

import heapq
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from scenechat.dialogue.turn import TurnEvent
from scenechat.grounding import GroundedScene
from scenechat.grounding.frame import laid_out
from scenechat.reasoner import SceneClass, reduced
from scenechat.viz import paths

_PALETTE = (
    (66, 133, 244),
    (219, 68, 55),
    (244, 180, 0),
    (15, 157, 88),
    (171, 71, 188),
    (0, 172, 193),
    (255, 112, 67),
    (158, 157, 36),
)

MAX_ARROWS = 2_000
"""Relations drawn per frame, strongest first, each once (no converse arrow back): a table of
200 objects has 70,000 above 0.1, which no one reads and which cost 200 ms a frame."""
MAX_GRAPH_EDGES = 5_000
"""Beyond this many pairs the graphs are not drawn (a note says so): no viewer lays them out."""
MAX_FIRST_DOCUMENTS = 500
"""A session opened on a larger memory writes class documents only for classes it changes."""
MAX_RECOGNITION_SERIES = 100
"""Up to this many learned scenes (`--degree-plots`), each has its degree logged at every turn.
A larger memory logs the best-matching this many (and a 0 for any that dropped out since the
last turn): no plot shows more, and each scalar costs the turn about 30 microseconds, the file
about a kilobyte and the process an index entry rerun keeps until the end (every turn is
flushed, so each scene's scalar is a chunk of its own)."""


@dataclass
class RecordingState:
    """What the recording already shows, so each turn logs only what changed."""

    type_colours: dict[str, tuple[int, int, int]] = field(default_factory=dict)
    class_documents: set[str] = field(default_factory=set)
    world: GroundedScene | None = None
    """The percepts last drawn: the viewer keeps showing them until new ones come."""
    recognition_series: set[str] = field(default_factory=set)
    """The scenes whose degree was logged at the last turn."""


@dataclass(frozen=True)
class LoggingOptions:
    arrows_above: float = 0.1
    """Relations of at most this degree are not drawn as arrows."""
    degree_plots: int = MAX_RECOGNITION_SERIES
    """At most this many scenes' degrees per turn: the best-matching."""


def log_turn(
    rr: Any, rec: Any, event: TurnEvent, state: RecordingState, options: LoggingOptions
) -> None:
    """Everything of one turn, at its index on the `turn` timeline."""
    turn = event.turn
    rec.set_time(paths.TIMELINE, sequence=turn.number)
    rec.log(paths.DIALOGUE, rr.TextLog(f"you: {turn.user}", level="INFO"))
    level = "WARN" if turn.intent == "error" else "INFO"
    rec.log(paths.DIALOGUE, rr.TextLog(f"robot: {turn.reply}", level=level))
    rec.log(paths.TIMING, rr.Scalars(turn.ms))
    if event.world is not None and event.world is not state.world:
        _log_world(rr, rec, event.world, state, options)
        state.world = event.world
    for name, degree in recognition_series(
        event.degrees, state, limit=options.degree_plots
    ).items():
        rec.log(f"{paths.RECOGNITION}/{rr.escape_entity_path_part(name)}", rr.Scalars(degree))
    if event.knowledge_changed:
        _log_hierarchy(rr, rec, event)
        _log_classes(rr, rec, event, state)


def recognition_series(
    degrees: Mapping[str, float], state: RecordingState, *, limit: int
) -> dict[str, float]:
    """Every scene's degree, or for a memory beyond `limit` scenes the best ones."""
    if len(degrees) <= limit:
        shown = dict(degrees)
    else:
        best = heapq.nlargest(limit, degrees.items(), key=lambda item: item[1])
        shown = dict(best)
        shown.update((name, 0.0) for name in state.recognition_series - shown.keys())
    state.recognition_series = {name for name, degree in shown.items() if degree > 0.0}
    return shown


def _log_world(
    rr: Any, rec: Any, world: GroundedScene, state: RecordingState, options: LoggingOptions
) -> None:
    objects = world.frame.objects
    centres = _display_positions(world)
    labels, colours = [], []
    for item in objects:
        name, degree = item.likeliest_type()
        labels.append(f"{item.id}: {name} {_short(degree)}")
        colours.append(_colour(state, name))
    rec.log(
        paths.OBJECTS,
        rr.Boxes3D(
            centers=centres,
            half_sizes=[[s / 2 for s in item.size_m] for item in objects],
            labels=labels,
            colors=colours,
        ),
    )
    index = {item.id: i for i, item in enumerate(objects)}
    strongest = world.statements(limit=MAX_ARROWS)
    shown = [r for r in strongest if r.degree > options.arrows_above]
    rec.log(
        paths.RELATIONS,
        rr.Arrows3D(
            origins=[centres[index[r.reference]] for r in shown],
            vectors=[centres[index[r.target]] - centres[index[r.reference]] for r in shown],
            labels=[f"{r.relation} {r.degree:.2f}" for r in shown],
        ),
    )
    features = "\n".join(f"- {f}: {c:.4g}" for f, c in world.individual.items())
    if len(shown) == MAX_ARROWS:
        features += f"\n\n(arrows: the {MAX_ARROWS} strongest relations)"
    rec.log(paths.SCENE, rr.TextDocument(features or "(no features)", media_type="text/markdown"))


def _short(degree: float) -> str:
    """`.80` and `1.00`: the label form of a degree."""
    text = f"{degree:.2f}"
    return text[1:] if text.startswith("0.") else text


def _colour(state: RecordingState, type_name: str) -> tuple[int, int, int]:
    if type_name not in state.type_colours:
        state.type_colours[type_name] = _PALETTE[len(state.type_colours) % len(_PALETTE)]
    return state.type_colours[type_name]


def _display_positions(world: GroundedScene) -> Any:
    """Frame positions, or a row along +x for a frame that gives relations only."""
    return np.array(
        [item.position_in_table_m for item in laid_out(world.frame)], dtype=float
    ).reshape(-1, 3)


def _log_hierarchy(rr: Any, rec: Any, event: TurnEvent) -> None:
    names = list(event.scene_names)
    if not names or len(event.hierarchy) > MAX_GRAPH_EDGES:
        rec.log(paths.HIERARCHY, rr.Clear(recursive=True))
        if names:
            note = (
                f"{len(event.hierarchy)} hierarchy pairs: too many to draw; see `scenechat review`"
            )
            rec.log(paths.DIALOGUE, rr.TextLog(note, level="DEBUG"))
        return
    edges = list(event.hierarchy.edges())
    rec.log(
        paths.HIERARCHY,
        rr.GraphNodes(node_ids=names, labels=names),
        rr.GraphEdges([(a, b) for a, b, _ in edges], graph_type="directed"),
        _edge_values(rr, [d for _, _, d in edges]),
    )
    pairs = {(a, b): d for a, b, d in edges}
    _log_labelled_graph(rr, rec, paths.FULL_HIERARCHY, names, pairs.items())
    _log_labelled_graph(rr, rec, paths.REDUCED_HIERARCHY, names, reduced(pairs).items())


def _edge_values(rr: Any, degrees: list[float]) -> Any:
    """The edges' degrees, in edge order (rerun refuses an empty list: the count says 0)."""
    if degrees:
        return rr.AnyValues(edge_count=len(degrees), edge_degrees=degrees)
    return rr.AnyValues(edge_count=0)


def _log_labelled_graph(
    rr: Any,
    rec: Any,
    entity: str,
    names: list[str],
    edges: Iterable[tuple[tuple[str, str], float]],
) -> None:
    """Each edge through a small node labelled with its degree: a graph with edge labels."""
    middles, links = [], []
    for (sub, sup), degree in edges:
        middle = f"{sub} ⊑ {sup}"
        middles.append((middle, f"{degree:.2f}"))
        links += [(sub, middle), (middle, sup)]
    rec.log(
        entity,
        rr.GraphNodes(
            node_ids=names + [m for m, _ in middles],
            labels=names + [label for _, label in middles],
            radii=[8.0] * len(names) + [2.0] * len(middles),
        ),
        rr.GraphEdges(links, graph_type="directed"),
    )


def _log_classes(rr: Any, rec: Any, event: TurnEvent, state: RecordingState) -> None:
    """Class definitions: new or changed ones written, gone ones cleared."""
    present = set(event.scene_names)
    for gone in state.class_documents - present:
        rec.log(f"{paths.CLASSES}/{rr.escape_entity_path_part(gone)}", rr.Clear(recursive=False))
    changed = present - state.class_documents
    if not state.class_documents and len(changed) > MAX_FIRST_DOCUMENTS:
        changed = set()
    if event.turn.learned is not None:
        changed.add(event.turn.learned)
    if event.class_of is not None:
        for name in sorted(changed & present):
            rec.log(
                f"{paths.CLASSES}/{rr.escape_entity_path_part(name)}",
                rr.TextDocument(
                    class_markdown(name, event.class_of(name)), media_type="text/markdown"
                ),
            )
    state.class_documents = present


def class_markdown(name: str, scene_class: SceneClass) -> str:
    """A learned class as a person reads it: one shoulder per feature."""
    lines = [f"# {name}", "", "AND (min) of:"]
    lines += [
        f"- {feature} at least: 0 up to {s.lower:.4g}, rising to 1 at {s.upper:.4g}"
        for feature, s in scene_class.items()
    ]
    return "\n".join(lines)
