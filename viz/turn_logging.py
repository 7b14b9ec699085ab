"""What one finished turn puts into the recording. Reads the event; changes nothing of it."""

from __future__ import annotations

import heapq
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from scenechat.dialogue import TurnEvent
from scenechat.grounding import GroundedScene
from scenechat.reasoner import SceneClass, reduced
from scenechat.viz import palette, paths
from scenechat.viz.extent import Extent
from scenechat.viz.hierarchy_layout import degree_spots, node_positions
from scenechat.viz.world_logging import MAX_ARROWS, extent_of, log_world

__all__ = ["MAX_ARROWS", "LoggingOptions", "RecordingState", "log_turn", "recognition_series"]

MAX_GRAPH_EDGES = 5_000
"""Beyond this many pairs the graphs are not drawn (a note says so): no viewer lays them out."""
MAX_LISTED_CLASSES = 50
"""The Classes view lists this many classes in order of teaching, then says how many more."""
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

    type_colours: dict[str, palette.RGB] = field(default_factory=dict)
    series_colours: dict[str, palette.RGB] = field(default_factory=dict)
    """Each scene's colour, in series and graph nodes alike, by the order it first appeared."""
    class_documents: set[str] = field(default_factory=set)
    class_texts: dict[str, str] = field(default_factory=dict)
    """The markdown last written for each class, for the one list the Classes view shows."""
    class_list_logged: bool = False
    theta: float | None = None
    """The threshold line's value, once its name and colour are logged."""
    framed: Extent | None = None
    """What the Table view's eye frames: the extent of every table drawn so far."""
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
    speaker = "you" if turn.voice is None else f"voice {turn.voice}"
    rec.log(paths.DIALOGUE, rr.TextLog(f"{speaker}: {turn.user}", level="INFO"))
    level = "WARN" if turn.intent == "error" else "INFO"
    rec.log(paths.DIALOGUE, rr.TextLog(f"robot: {turn.reply}", level=level))
    rec.log(paths.TIMING, rr.Scalars(turn.ms))
    if event.world is not None and event.world is not state.world:
        extent = extent_of(event.world)
        if extent is not None:
            state.framed = extent if state.framed is None else state.framed.union(extent)
        log_world(
            rr,
            rec,
            event.world,
            type_colours=state.type_colours,
            arrows_above=options.arrows_above,
            framed=state.framed,
        )
        state.world = event.world
    _log_degrees(rr, rec, event, state, options)
    if event.knowledge_changed or not state.class_list_logged:
        _log_hierarchy(rr, rec, event, state)
        _log_classes(rr, rec, event, state)


def _log_degrees(
    rr: Any, rec: Any, event: TurnEvent, state: RecordingState, options: LoggingOptions
) -> None:
    """Each scene's degree in a colour of its own (logged with the series the first time it
    is plotted), and theta as a line of its own."""
    if state.theta is None:
        line = rr.SeriesLines(
            colors=palette.THRESHOLD, names=f"theta {event.threshold:.2f}", widths=1.0
        )
        rec.log(paths.RECOGNITION, line, static=True)
        state.theta = event.threshold
    rec.log(paths.RECOGNITION, rr.Scalars(event.threshold))
    for name, degree in recognition_series(
        event.degrees, state, limit=options.degree_plots
    ).items():
        entity = f"{paths.RECOGNITION}/{rr.escape_entity_path_part(name)}"
        if name not in state.series_colours:
            colour = series_colour(state, name)
            rec.log(entity, rr.SeriesLines(colors=colour, names=name, widths=2.0), static=True)
        rec.log(entity, rr.Scalars(degree))


def series_colour(state: RecordingState, name: str) -> palette.RGB:
    if name not in state.series_colours:
        state.series_colours[name] = palette.series_colour(len(state.series_colours))
    return state.series_colours[name]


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


def _log_hierarchy(rr: Any, rec: Any, event: TurnEvent, state: RecordingState) -> None:
    names = list(event.scene_names)
    if not names or len(event.hierarchy) > MAX_GRAPH_EDGES:
        rec.log(paths.HIERARCHY, rr.Clear(recursive=True))
        if names:
            note = (
                f"{len(event.hierarchy)} hierarchy pairs: too many to draw; see `scenechat review`"
            )
            rec.log(paths.DIALOGUE, rr.TextLog(note, level="DEBUG"))
            # the count without the edges, so that reading the recording back does not take
            # the last graph drawn for the hierarchy of now
            rec.log(
                paths.HIERARCHY,
                rr.GraphEdges([], graph_type="directed"),
                rr.AnyValues(edge_count=len(event.hierarchy)),
            )
        return
    edges = list(event.hierarchy.edges())
    rec.log(
        paths.HIERARCHY,
        rr.GraphNodes(node_ids=names, labels=names),
        rr.GraphEdges([(a, b) for a, b, _ in edges], graph_type="directed"),
        _edge_values(rr, [d for _, _, d in edges]),
    )
    pairs = {(a, b): d for a, b, d in edges}
    positions = node_positions(names, pairs, theta=event.threshold)
    colours = [series_colour(state, name) for name in names]
    for entity, shown in ((paths.FULL_HIERARCHY, pairs), (paths.REDUCED_HIERARCHY, reduced(pairs))):
        _log_drawn_graph(
            rr, rec, entity, names=names, colours=colours, positions=positions, edges=shown
        )


def _edge_values(rr: Any, degrees: list[float]) -> Any:
    """The edges' degrees, in edge order (rerun refuses an empty list: the count says 0)."""
    if degrees:
        return rr.AnyValues(edge_count=len(degrees), edge_degrees=degrees)
    return rr.AnyValues(edge_count=0)


def _log_drawn_graph(
    rr: Any,
    rec: Any,
    entity: str,
    *,
    names: list[str],
    colours: list[palette.RGB],
    positions: Mapping[str, tuple[float, float]],
    edges: Mapping[tuple[str, str], float],
) -> None:
    """Scene names as nodes where the layout put them, sub -> sup edges between them, and each
    edge's degree as a label beside the edge where it fits (a node of its own, `sub ⊑ sup`, in
    grey, with no edge: the graph view has no edge labels)."""
    strongest = sorted(edges.items(), key=lambda item: (-item[1], item[0]))
    texts = [(sub, sup, f"{degree:.2f}") for (sub, sup), degree in strongest]
    spots = degree_spots(positions, texts)
    placed = [(t, spot) for t, spot in zip(texts, spots, strict=True) if spot is not None]
    rec.log(
        entity,
        rr.GraphNodes(
            node_ids=names + [f"{sub} ⊑ {sup}" for (sub, sup, _), _ in placed],
            labels=names + [text for (_, _, text), _ in placed],
            positions=[positions[name] for name in names] + [spot for _, spot in placed],
            colors=colours + [palette.THRESHOLD] * len(placed),
        ),
        rr.GraphEdges([pair for pair, _ in strongest], graph_type="directed"),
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
    for gone in set(state.class_texts) - present:
        del state.class_texts[gone]
    if event.class_of is not None:
        for name in sorted(changed & present):
            text = class_markdown(name, event.class_of(name))
            state.class_texts[name] = text
            rec.log(
                f"{paths.CLASSES}/{rr.escape_entity_path_part(name)}",
                rr.TextDocument(text, media_type="text/markdown"),
            )
    state.class_documents = present
    rec.log(paths.CLASSES, rr.TextDocument(class_list(event, state), media_type="text/markdown"))
    state.class_list_logged = True


def class_list(event: TurnEvent, state: RecordingState) -> str:
    """Every learned class at this turn, in order of teaching, as the one document the Classes
    view shows (a text view shows exactly one document)."""
    names = event.scene_names
    if not names:
        return "No scenes learned yet."
    parts = []
    for name in names[:MAX_LISTED_CLASSES]:
        if name not in state.class_texts and event.class_of is not None:
            state.class_texts[name] = class_markdown(name, event.class_of(name))
        parts.append(state.class_texts.get(name, f"# {name}"))
    if len(names) > MAX_LISTED_CLASSES:
        more = len(names) - MAX_LISTED_CLASSES
        parts.append(f"(and {more:,} more: `scenechat review` lists them all)")
    return "\n\n".join(parts)


def class_markdown(name: str, scene_class: SceneClass) -> str:
    """A learned class as a person reads it: one shoulder per feature."""
    lines = [f"# {name}", "", "AND (min) of:"]
    lines += [
        f"- {feature} at least: 0 up to {s.lower:.4g}, rising to 1 at {s.upper:.4g}"
        for feature, s in scene_class.items()
    ]
    return "\n".join(lines)
