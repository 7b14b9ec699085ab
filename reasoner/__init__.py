"""The fuzzy scene model of Buoncompagni, Mastrogiovanni and Saffiotti, computed exactly.

Pure functions and small frozen values over numbers: no I/O, no clock, no language. The public
surface is what this module exports; everything else is implementation.

- M1: `scene_individual` / `sigma_counts` (the paper's equation 2) -> `SceneIndividual`
- M2: `learn_class` (increasing shoulders, fuzziness phi) or `SceneClass.of` (explicit shoulders)
- recognition: `ClassTable`, `recognition_degrees`, `ranked` (min t-norm; threshold theta)
- hierarchy: `subsumption_degree`, `Hierarchy`, `extended`, `hierarchy_of` (Lukasiewicz, closed
  form)
"""

from scenechat.reasoner.class_table import ClassTable, lacking_counts, ranked, recognition_degrees
from scenechat.reasoner.errors import (
    EmptySceneError,
    FuzzinessError,
    GeneralisationError,
    IndividualError,
    ReasonerError,
    ScenechatError,
    ShoulderError,
    ThresholdError,
)
from scenechat.reasoner.hierarchy import (
    Hierarchy,
    chain_degree,
    extended,
    hierarchy_of,
    pairs_with,
    reduced,
)
from scenechat.reasoner.individual import SceneIndividual, feature_name
from scenechat.reasoner.scene_class import (
    DEFAULT_FUZZINESS,
    SceneClass,
    check_fuzziness,
    check_threshold,
    generalised_class,
    learn_class,
)
from scenechat.reasoner.shoulder import Shoulder, shoulder_values
from scenechat.reasoner.sigma_count import scene_individual, sigma_counts
from scenechat.reasoner.subsumption import shoulder_gap, subsumption_degree, subsumptions_of

DEFAULT_THRESHOLD = 0.97
"""theta: the paper counts a scene as recognised from this degree on."""

__all__ = [
    "DEFAULT_FUZZINESS",
    "DEFAULT_THRESHOLD",
    "ClassTable",
    "EmptySceneError",
    "FuzzinessError",
    "GeneralisationError",
    "Hierarchy",
    "IndividualError",
    "ReasonerError",
    "SceneClass",
    "SceneIndividual",
    "ScenechatError",
    "Shoulder",
    "ShoulderError",
    "ThresholdError",
    "chain_degree",
    "check_fuzziness",
    "check_threshold",
    "extended",
    "feature_name",
    "generalised_class",
    "hierarchy_of",
    "lacking_counts",
    "learn_class",
    "pairs_with",
    "ranked",
    "recognition_degrees",
    "reduced",
    "scene_individual",
    "shoulder_gap",
    "shoulder_values",
    "sigma_counts",
    "subsumption_degree",
    "subsumptions_of",
]
