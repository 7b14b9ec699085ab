"""Grounding: from percepts to the scene individual the reasoner works on.

Frames are validated once, here, at the boundary (`load_frame`, `parse_frame_text`,
`parse_frame`); `ground` turns a frame into relation degrees and the scene individual (M1).
"""

from scenechat.grounding.bag_source import BagReplay, bag_frame, is_bag
from scenechat.grounding.composed_places import (
    added,
    moved_away_from,
    moved_closer_to,
    placed,
    swapped,
)
from scenechat.grounding.demo import DEFAULT_DEMO_SCENE, DEMO_SCENES, demo_frame
from scenechat.grounding.editing import STEP_M, moved, with_object, without
from scenechat.grounding.errors import (
    EditRefusedError,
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
    laid_out,
    load_frame,
    parse_frame,
    parse_frame_text,
)
from scenechat.grounding.live_source import LiveFrameSource
from scenechat.grounding.name_matching import (
    resemblance,
    spelling_similarity,
    spelt_like,
    within_edits,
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
from scenechat.grounding.phrase_words import RELATION_PHRASES, split_relation
from scenechat.grounding.referring import (
    CLOSE_DEGREES,
    DEFAULT_SYNONYMS,
    PLURAL_CUT,
    Mention,
    Resolution,
    resolve,
    resolve_phrase,
)
from scenechat.grounding.ros_messages import require_ros
from scenechat.grounding.ros_names import (
    check_namespace,
    check_node_name,
    check_topic,
    resolved_topic,
)
from scenechat.grounding.scene import GroundedScene, RelationDegree, ground
from scenechat.grounding.skip_log import Reporter
from scenechat.grounding.spatial import directional_degrees
from scenechat.grounding.stream import FrameStream
from scenechat.grounding.text_file import read_text_file
from scenechat.grounding.vocabulary import CONVERSES, GEOMETRIC_RELATIONS, RELATION_LABELS
from scenechat.grounding.zenoh_node import RMW_ZENOH, ZenohNode
from scenechat.grounding.zenoh_source import (
    DEFAULT_ENDPOINT,
    ZenohFrameSource,
    bridge_key,
    domain_id_from_env,
    open_session,
    rmw_zenoh_key,
    topic_path,
)

__all__ = [
    "BETWEEN",
    "CLOSE_DEGREES",
    "CONVERSES",
    "DEFAULT_DEMO_SCENE",
    "DEFAULT_ENDPOINT",
    "DEFAULT_SIZE_M",
    "DEFAULT_SYNONYMS",
    "DEMO_SCENES",
    "GEOMETRIC_RELATIONS",
    "PLURAL_CUT",
    "RELATION_LABELS",
    "RELATION_PHRASES",
    "RMW_ZENOH",
    "STEP_M",
    "BagReplay",
    "EditRefusedError",
    "Frame",
    "FrameError",
    "FrameStream",
    "GivenRelation",
    "GroundedScene",
    "GroundingError",
    "LiveFrameSource",
    "Mention",
    "MiddlewareError",
    "NoPerceptsYetError",
    "ObjectPhrase",
    "PerceivedObject",
    "RclpyMissingError",
    "Related",
    "RelationDegree",
    "Reporter",
    "Resolution",
    "RosExtraMissingError",
    "RosNameError",
    "ZenohFrameSource",
    "ZenohNode",
    "added",
    "bag_frame",
    "bridge_key",
    "check_namespace",
    "check_node_name",
    "check_topic",
    "demo_frame",
    "directional_degrees",
    "domain_id_from_env",
    "ground",
    "is_bag",
    "laid_out",
    "load_frame",
    "moved",
    "moved_away_from",
    "moved_closer_to",
    "open_session",
    "parse_frame",
    "parse_frame_text",
    "parse_object_phrase",
    "placed",
    "placement",
    "read_text_file",
    "related_to",
    "relation_degrees",
    "relation_holds",
    "require_ros",
    "resemblance",
    "resolve",
    "resolve_phrase",
    "resolve_region",
    "resolved_topic",
    "rmw_zenoh_key",
    "spelling_similarity",
    "spelt_like",
    "split_relation",
    "swapped",
    "topic_path",
    "with_object",
    "within_edits",
    "without",
]
