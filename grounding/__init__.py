"""Grounding: from percepts to the scene individual the reasoner works on.

Frames are validated once, here, at the boundary (`load_frame`, `parse_frame_text`,
`parse_frame`); `ground` turns a frame into relation degrees and the scene individual (M1).
"""

from grounding.demo import DEFAULT_DEMO_SCENE, DEMO_SCENES, demo_frame
from grounding.errors import FrameError, GroundingError
from grounding.frame import (
    DEFAULT_SIZE_M,
    Frame,
    GivenRelation,
    PerceivedObject,
    load_frame,
    parse_frame,
    parse_frame_text,
)
from grounding.referring import (
    DEFAULT_SYNONYMS,
    Related,
    Resolution,
    placement,
    related_to,
    relation_degrees,
    resolve,
)
from grounding.scene import GroundedScene, RelationDegree, ground
from grounding.spatial import directional_degrees
from grounding.stream import FrameStream
from grounding.vocabulary import CONVERSES, GEOMETRIC_RELATIONS, RELATION_LABELS

__all__ = [
    "CONVERSES",
    "DEFAULT_DEMO_SCENE",
    "DEFAULT_SIZE_M",
    "DEFAULT_SYNONYMS",
    "DEMO_SCENES",
    "GEOMETRIC_RELATIONS",
    "RELATION_LABELS",
    "Frame",
    "FrameError",
    "FrameStream",
    "GivenRelation",
    "GroundedScene",
    "GroundingError",
    "PerceivedObject",
    "Related",
    "RelationDegree",
    "Resolution",
    "demo_frame",
    "directional_degrees",
    "ground",
    "load_frame",
    "parse_frame",
    "parse_frame_text",
    "placement",
    "related_to",
    "relation_degrees",
    "resolve",
]
