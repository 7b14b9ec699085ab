"""The paper's three scenes through the reasoner alone: M1, M2, recognition and the hierarchy.

No dialogue, no files, no rerun: pure functions over numbers, as a planner or a test of your
own would call them. The scenes are those of the paper's Table 1 (B, C and D on a table, with
the fuzzy degrees its simulator gave); the numbers printed are the paper's, with its S3
misprint corrected (see README).

    .venv/bin/python examples/paper_reasoner.py
"""

from __future__ import annotations

import argparse

from scenechat.reasoner import (
    ClassTable,
    SceneIndividual,
    hierarchy_of,
    learn_class,
    ranked,
    recognition_degrees,
    scene_individual,
)

TYPES = ("Book", "Cup")


def scene(types: list[tuple[float, float]], right: dict[tuple[int, int], float]) -> SceneIndividual:
    """M1 for one relation, right(r, t), over objects with (Book, Cup) degrees."""
    n = len(types)
    degrees = [[right.get((r, t), 0.0) for t in range(n)] for r in range(n)]
    return scene_individual(
        type_names=TYPES, type_degrees=types, relation_labels=["Right"], relation_degrees=[degrees]
    )


def main() -> int:
    # right(r, t) reads "t is right of r"; objects in the order listed, (Book, Cup) degrees
    s1 = scene([(1.0, 0.0), (0.8, 0.0)], {(0, 1): 0.9})  # B, D
    s2 = scene(  # B, C, D
        [(0.7, 0.0), (0.0, 0.6), (1.0, 0.0)], {(0, 1): 0.5, (1, 2): 0.9, (0, 2): 0.3}
    )
    s3 = scene(  # B, D, C
        [(0.8, 0.0), (1.0, 0.0), (0.0, 0.7)], {(0, 1): 1.0, (0, 2): 0.2, (1, 2): 0.5}
    )
    examples = {"Scene1": s1, "Scene2": s2, "Scene3": s3}
    for name, individual in examples.items():
        print(f"{name}: " + ", ".join(f"{f} {c:.2f}" for f, c in individual.items()))
    table = ClassTable.from_classes({n: learn_class(s, fuzziness=0.5) for n, s in examples.items()})
    for name, individual in examples.items():
        found = ranked(table, recognition_degrees(table, individual))
        print(f"{name}'s example is " + ", ".join(f"{c} {d:.2f}" for c, d in found))
    for (sub, sup), degree in hierarchy_of(table).items():
        print(f"{sub} ⊑ {sup}: {degree:.4f}")
    return 0


if __name__ == "__main__":
    argparse.ArgumentParser(description=__doc__.split("\n")[0]).parse_args()  # --help
    raise SystemExit(main())
