"""`scenechat export --fuzzydl PATH`: the memory as a fuzzyDL knowledge base.

Other tools (fuzzyDL itself, its Python port fuzzy-dl-owl2) can then reason over what the robot
learned. The knowledge base uses Zadeh logic, a functional datatype role with a range per
feature, one `right-shoulder` concept per class feature, a `g-and` (min) concept per scene,
and every taught example as an individual with its counts. A feature an example lacks is
asserted as 0: under fuzzyDL's open world an unasserted value would be left free (and the
reasoner then gives the concept's other restrictions alone), while scenechat's semantics, like
fuzzy_sit's, reads a missing feature as a count of 0. A `min-instance?` query of an example
against a class gives the degree scenechat computes for it.

Scene names become identifiers (`reading desk` -> `reading_desk`); a comment at the top of
the file maps them back.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

from scenechat.memory.errors import ExportError
from scenechat.memory.scene_memory import SceneMemory

RANGE_FLOOR = 100.0
"""Datatype ranges run from 0 to at least this (fuzzyDL needs a bounded range)."""


def identifier(name: str, taken: set[str]) -> str:
    """A fuzzyDL identifier for `name`, unique among `taken` (which it joins)."""
    base = re.sub(r"[^A-Za-z0-9_]", "_", name.strip()) or "scene"
    if not base[0].isalpha():
        base = "S_" + base
    candidate, k = base, 2
    while candidate in taken:
        candidate, k = f"{base}_{k}", k + 1
    taken.add(candidate)
    return candidate


def example_name(concept: str, k: int) -> str:
    """The individual of the k-th example (from 1) taught for the scene `concept`."""
    return f"example_{concept}_{k}"


def scene_identifiers(memory: SceneMemory) -> dict[str, str]:
    """Scene name -> its concept's identifier in the export."""
    taken: set[str] = set()
    return {name: identifier(name, taken) for name in memory.names()}


def knowledge_base(memory: SceneMemory) -> str:
    return "\n".join(_lines(memory)) + "\n"


def write_knowledge_base(memory: SceneMemory, path: Path) -> int:
    """Write the export; returns the number of scenes written."""
    try:
        path.write_text(knowledge_base(memory), encoding="utf-8")
    except OSError as error:
        raise ExportError(f"cannot write {path} ({error.strerror})") from None
    return len(memory)


def _lines(memory: SceneMemory) -> Iterator[str]:
    scenes = list(scene_identifiers(memory).items())
    classes = {name: memory.scene_class(name) for name, _ in scenes}
    examples = {name: memory.examples(name) for name, _ in scenes}
    yield "# scenechat memory exported as a fuzzyDL knowledge base"
    for name, concept in scenes:
        yield f"#   {concept} = {name!r}"
    yield "(define-fuzzy-logic zadeh)"
    top = RANGE_FLOOR
    features: set[str] = set()
    for name, _ in scenes:
        features |= set(classes[name])
        for example in examples[name]:
            features |= set(example)
            top = max(top, 2 * max(example.values(), default=0.0))
    for feature in sorted(features):
        yield f"(functional {feature})"
        yield f"(range {feature} *real* 0 {top:g})"
    for name, concept in scenes:
        parts = []
        for feature, shoulder in classes[name].items():
            yield (
                f"(define-fuzzy-concept atLeast_{concept}_{feature} right-shoulder(0, {top:g}, "
                f"{shoulder.lower!r}, {shoulder.upper!r}))"
            )
            parts.append(f"(some {feature} atLeast_{concept}_{feature})")
        yield f"(define-concept {concept} (g-and {' '.join(parts)}))"
    for name, concept in scenes:
        for k, example in enumerate(examples[name], start=1):
            for feature in sorted(features):  # absent means 0: said, so no reasoner guesses
                count = example.get(feature, 0.0)
                yield f"(instance {example_name(concept, k)} (= {feature} {count!r}))"
