"""M1 (sigma counts) and grounding against the number of objects and relation kinds.

"numpy pass" reads the relation data once (the max over targets of every relation matrix): no
implementation of equation (2) can do less than look at every relation degree.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import numpy as np

from bench.timing import median_ms, print_table
from grounding import ground, parse_frame
from reasoner import sigma_counts

TYPES = 10


def random_percepts(objects: int, relations: int, *, seed: int) -> tuple[Any, Any]:
    """Each object of one to three types; dense relation degrees in [0, 1]."""
    rng = np.random.default_rng(seed)
    types = np.zeros((objects, TYPES))
    for i in range(objects):
        chosen = rng.choice(TYPES, size=int(rng.integers(1, 4)), replace=False)
        types[i, chosen] = rng.uniform(0.1, 1.0, size=len(chosen))
    return types, rng.uniform(0.0, 1.0, size=(relations, objects, objects))


def geometry_frame(objects: int, *, seed: int) -> Any:
    rng = np.random.default_rng(seed)
    return parse_frame(
        {
            "objects": [
                {
                    "id": f"o{i}",
                    "types": {f"Type{int(t)}": float(rng.uniform(0.1, 1.0))},
                    "position": [float(v) for v in rng.uniform(-1.0, 1.0, size=3)],
                }
                for i, t in enumerate(rng.integers(0, TYPES, size=objects))
            ]
        },
        source="bench",
    )


def _read_once(relations: Any) -> Any:
    return relations.max(axis=2).sum()


def run(sizes: list[int], relation_kinds: list[int]) -> list[dict[str, Any]]:
    results: list[dict[str, Any]] = []
    for objects in sizes:
        for kinds in relation_kinds:
            types, relations = random_percepts(objects, kinds, seed=objects + kinds)
            repeats = 20 if objects <= 100 else 5
            m1 = median_ms(partial(sigma_counts, types, relations), repeats=repeats)
            baseline = median_ms(partial(_read_once, relations), repeats=repeats)
            results.append(
                {
                    "objects": objects,
                    "relations": kinds,
                    "m1_ms": m1,
                    "numpy_pass_ms": baseline,
                    "ratio": m1 / baseline,
                }
            )
        frame = geometry_frame(objects, seed=objects)
        results.append(
            {
                "objects": objects,
                "relations": "geometry",
                "m1_ms": median_ms(partial(ground, frame), repeats=5),
                "numpy_pass_ms": None,
                "ratio": None,
            }
        )
    print_table(
        "M1 (equation 2) against objects and relation kinds (median ms); 'geometry' = relations"
        " from positions plus M1",
        ["objects", "relations", "M1", "numpy pass", "ratio"],
        [
            [r["objects"], r["relations"], r["m1_ms"], r["numpy_pass_ms"] or "", r["ratio"] or ""]
            for r in results
        ],
    )
    return results
