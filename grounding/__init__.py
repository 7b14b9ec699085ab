"""Grounding: from percepts to the scene individual the reasoner works on.

Frames are validated once, here, at the boundary (`load_frame`, `parse_frame_text`,
`parse_frame`); `ground` turns a frame into relation degrees and the scene individual (M1).
"""

from scenechat.grounding.demo import DEFAULT_DEMO_SCENE, DEMO_SCENES, demo_frame
from scenechat.grounding.errors import (
    FrameError,
    GroundingError,
    MiddlewareError,
    NoPerceptsYetError,
    RclpyMissingError,
    RosExtraMissingError,
    RosNameError,
)
from scenechat.grounding.frame import (
    DEFAULT_SIZE_M,
    Frame,
    GivenRelation,
    PerceivedObject,
    load_frame,
    parse_frame,
    parse_frame_text,
)
from scenechat.grounding.object_degrees import (
    BETWEEN,
    Related,
    placement,
    related_to,
    relation_degrees,
    relation_holds,
    resolve_region,
)
from scenechat.grounding.object_phrase import ObjectPhrase, parse_object_phrase
from scenechat.grounding.phrase_words import RELATION_PHRASES, relation_named, split_relation
from scenechat.grounding.referring import (
    CLOSE_DEGREES,
    DEFAULT_SYNONYMS,
    PLURAL_CUT,
    Mention,
    Resolution,
    resolve,
    resolve_phrase,
)
from scenechat.grounding.scene import GroundedScene, RelationDegree, ground
from scenechat.grounding.spatial import directional_degrees
from scenechat.grounding.stream import FrameStream
from scenechat.grounding.vocabulary import CONVERSES, GEOMETRIC_RELATIONS, RELATION_LABELS

__all__ = [
    "BETWEEN",
    "CLOSE_DEGREES",
    "CONVERSES",
    "DEFAULT_DEMO_SCENE",
    "DEFAULT_SIZE_M",
    "DEFAULT_SYNONYMS",
    "DEMO_SCENES",
    "GEOMETRIC_RELATIONS",
    "PLURAL_CUT",
    "RELATION_LABELS",
    "RELATION_PHRASES",
    "Frame",
    "FrameError",
    "FrameStream",
    "GivenRelation",
    "GroundedScene",
    "GroundingError",
    "Mention",
    "MiddlewareError",
    "NoPerceptsYetError",
    "ObjectPhrase",
    "PerceivedObject",
    "RclpyMissingError",
    "Related",
    "RelationDegree",
    "Resolution",
    "RosExtraMissingError",
    "RosNameError",
    "demo_frame",
    "directional_degrees",
    "ground",
    "load_frame",
    "parse_frame",
    "parse_frame_text",
    "parse_object_phrase",
    "placement",
    "related_to",
    "relation_degrees",
    "relation_holds",
    "relation_named",
    "resolve",
    "resolve_phrase",
    "resolve_region",
    "split_relation",
]
