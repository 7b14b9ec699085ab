"""The workloads of the scale benchmarks: random scenes over 10 types x 7 relations.

- typical: each scene has 1 to 50 features drawn from the 70 of the vocabulary;
- worst: every scene has the same 50 features, so no class can be pruned.
Counts are uniform in [0.1, 5): what sigma counts of tabletop scenes look like.
"""

from __future__ import annotations

import numpy as np

from scenechat.reasoner import SceneIndividual, feature_name

TYPES = tuple(f"Type{i}" for i in range(10))
RELATIONS = ("Right", "Left", "Front", "Behind", "Above", "Below", "Near")
VOCABULARY = tuple(feature_name(t, r) for t in TYPES for r in RELATIONS)
MAX_FEATURES = 50


def scenes(count: int, *, kind: str, seed: int) -> list[SceneIndividual]:
    rng = np.random.default_rng(seed)
    fixed = np.random.default_rng(0).choice(len(VOCABULARY), size=MAX_FEATURES, replace=False)
    result = []
    for _ in range(count):
        if kind == "worst":
            chosen = fixed
        else:
            size = int(rng.integers(1, MAX_FEATURES + 1))
            chosen = rng.choice(len(VOCABULARY), size=size, replace=False)
        counts = rng.uniform(0.1, 5.0, size=len(chosen))
        result.append(
            SceneIndividual.of(
                {VOCABULARY[j]: float(c) for j, c in zip(chosen, counts, strict=True)}
            )
        )
    return result
