"""What one finished turn puts into the recording. Reads the event; changes nothing."""

from __future__ import annotations

from typing import Any

import numpy as np

from dialogue.turn import TurnEvent
from grounding import GroundedScene
from reasoner import SceneClass
from viz import paths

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


def log_turn(rr: Any, rec: Any, event: TurnEvent) -> None:
    """Everything of one turn, at its index on the `turn` timeline."""
    turn = event.turn
    rec.set_time(paths.TIMELINE, sequence=turn.number)
    rec.log(paths.DIALOGUE, rr.TextLog(f"you: {turn.user}", level="INFO"))
    level = "WARN" if turn.intent == "error" else "INFO"
    rec.log(paths.DIALOGUE, rr.TextLog(f"robot: {turn.reply}", level=level))
    rec.log(paths.TIMING, rr.Scalars(turn.ms))
    if event.world is not None:
        _log_world(rr, rec, event.world)
    _log_knowledge(rr, rec, event)


def _log_world(rr: Any, rec: Any, world: GroundedScene) -> None:
    objects = world.frame.objects
    centres = _display_positions(world)
    type_colour = {name: _PALETTE[i % len(_PALETTE)] for i, name in enumerate(world.type_names)}
    labels, colours = [], []
    for item in objects:
        name, degree = item.likeliest_type()
        labels.append(f"{item.id}: {name} {degree:.2f}".replace(" 0.", " ."))
        colours.append(type_colour[name])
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
    relations = world.relations()
    rec.log(
        paths.RELATIONS,
        rr.Arrows3D(
            origins=[centres[index[r.reference]] for r in relations],
            vectors=[centres[index[r.target]] - centres[index[r.reference]] for r in relations],
            labels=[f"{r.relation} {r.degree:.2f}" for r in relations],
        ),
    )
    features = "\n".join(f"- {f}: {c:.4g}" for f, c in world.individual.items())
    rec.log(paths.SCENE, rr.TextDocument(features or "(no features)", media_type="text/markdown"))


def _display_positions(world: GroundedScene) -> Any:
    """Frame positions, or a row along +x for a frame that gives relations only."""
    return np.array(
        [
            item.position_in_table_m if item.position_in_table_m is not None else (0.25 * i, 0, 0)
            for i, item in enumerate(world.frame.objects)
        ],
        dtype=float,
    ).reshape(-1, 3)


def _log_knowledge(rr: Any, rec: Any, event: TurnEvent) -> None:
    names = list(event.scene_names)
    if names:
        rec.log(paths.HIERARCHY, rr.GraphNodes(node_ids=names, labels=names))
        edges = [(sub, sup) for sub, sup in event.hierarchy]
        rec.log(paths.HIERARCHY, rr.GraphEdges(edges, graph_type="directed"))
    else:
        rec.log(paths.HIERARCHY, rr.Clear(recursive=False))
    for name, degree in event.degrees.items():
        part = rr.escape_entity_path_part(name)
        rec.log(f"{paths.RECOGNITION}/{part}", rr.Scalars(degree))
    if event.turn.learned is not None and event.changed_class is not None:
        learned = event.turn.learned
        part = rr.escape_entity_path_part(learned)
        rec.log(
            f"{paths.CLASSES}/{part}",
            rr.TextDocument(
                class_markdown(learned, event.changed_class), media_type="text/markdown"
            ),
        )


def class_markdown(name: str, scene_class: SceneClass) -> str:
    """A learned class as a person reads it: one shoulder per feature."""
    lines = [f"# {name}", "", "AND (min) of:"]
    lines += [
        f"- {feature} at least: 0 up to {s.lower:.4g}, rising to 1 at {s.upper:.4g}"
        for feature, s in scene_class.items()
    ]
    return "\n".join(lines)
