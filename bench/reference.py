"""scenechat against the reference reasoner, fuzzy-dl-owl2 (fuzzyDL's Python port, with CBC).

Both get the same knowledge base: the paper's three scenes plus random ones, learned as classes
(phi = 0.5), with every example as an individual. Each (example, class) pair is asked of both:
fuzzyDL answers `min-instance?` one query at a time through its MILP solver; scenechat answers
all classes for an example in one pass. Reported: time per query for each, the ratio, and the
number of pairs on which they agree (within 1e-3: fuzzyDL answers to 4 decimals). Where they
differ, the pair is asked of fuzzyDL again in a knowledge base holding only that example and
that class, and the class features the example lacks are listed. Every disagreement seen so far
is such a pair: with no filler for a feature, `some feature atLeast...` is 0, so the class's
g-and is 0 (scenechat's answer), yet fuzzy-dl-owl2 with CBC now and then answers a positive
degree there, a different one from run to run and sometimes also when asked alone.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from bench import workload
from bench.timing import median_ms, print_table
from scenechat.memory import IN_MEMORY, SceneMemory
from scenechat.memory.fuzzydl_export import example_name, scene_identifiers, write_knowledge_base
from scenechat.reasoner import SceneIndividual, recognition_degrees

CONFIG = (
    "[DEFAULT]\ndebugPrint = False\nepsilon = 0.001\nmaxIndividuals = -1\n"
    "owlAnnotationLabel = fuzzyLabel\nmilpProvider = pulp\n"
)
PAPER = (
    {"hasBookRight": 0.8},
    {"hasBookRight": 1.2, "hasCupRight": 0.5},
    {"hasBookRight": 1.0, "hasCupRight": 0.7},
)


def _memory(scenes: int) -> SceneMemory:
    memory = SceneMemory.open(IN_MEMORY)
    examples = [SceneIndividual.of(p) for p in PAPER] + [
        SceneIndividual.of(dict(list(s.items())[:8]))  # fuzzyDL's cost grows fast with features
        for s in workload.scenes(max(0, scenes - len(PAPER)), kind="typical", seed=7)
    ]
    memory.learn_many((f"Scene{i + 1}", e) for i, e in enumerate(examples))
    return memory


def run(*, scenes: int) -> dict[str, Any]:
    from fuzzy_dl_owl2.fuzzydl.parser import DLParserFast  # noqa: PLC0415 - optional, slow import

    memory = _memory(scenes)
    concepts = scene_identifiers(memory)
    pairs = [
        (example_name(concepts[name], 1), concepts[other], name, other)
        for name in memory.names()
        for other in memory.names()
    ]
    ours = {
        name: dict(
            zip(
                memory.table.names,
                recognition_degrees(memory.table, memory.examples(name)[0]),
                strict=True,
            )
        )
        for name in memory.names()
    }
    our_ms = np.mean(
        [
            median_ms(partial(recognition_degrees, memory.table, memory.examples(n)[0]), repeats=50)
            for n in memory.names()
        ]
    ) / len(memory)
    with tempfile.TemporaryDirectory() as folder, _cwd(Path(folder)):
        Path("CONFIG.ini").write_text(CONFIG)
        path = Path("memory.fdl")
        write_knowledge_base(memory, path)
        path.write_text(
            path.read_text() + "".join(f"(min-instance? {i} {c})\n" for i, c, _, _ in pairs)
        )
        with contextlib.redirect_stdout(io.StringIO()):
            started = time.perf_counter()
            kb, queries = DLParserFast.get_kb(str(path))
            kb.solve_kb()
            load_ms = (time.perf_counter() - started) * 1000
            answers, times = [], []
            for query in queries:
                t0 = time.perf_counter()
                answers.append(float(query.solve(kb).get_solution()))
                times.append((time.perf_counter() - t0) * 1000)
        differing = [
            (n, o, a)
            for a, (_, _, n, o) in zip(answers, pairs, strict=True)
            if abs(a - ours[n][o]) > 1e-3
        ]
        reasked = [
            (n, o, a, _ask_alone(memory, n, o, parser=DLParserFast)) for n, o, a in differing
        ]
    result: dict[str, Any] = {
        "scenes": len(memory),
        "queries": len(pairs),
        "fuzzydl_load_ms": load_ms,
        "fuzzydl_query_ms": float(np.median(times)),
        "scenechat_query_ms": float(our_ms),
        "ratio": float(np.median(times)) / float(our_ms),
        "agree_in_full_kb": len(pairs) - len(differing),
        "agree_when_reasked_alone": len(pairs)
        - sum(1 for n, o, _, alone in reasked if abs(alone - ours[n][o]) > 1e-3),
        "disagreements": [
            {
                "example_of": n,
                "class": o,
                "fuzzydl_full_kb": a,
                "fuzzydl_alone": alone,
                "scenechat": ours[n][o],
                "example_lacks": sorted(set(memory.scene_class(o)) - set(memory.examples(n)[0])),
            }
            for n, o, a, alone in reasked
        ],
    }
    print_table(
        "fuzzy-dl-owl2 (CBC) against scenechat on the same knowledge base (median ms per query)",
        [
            "scenes",
            "queries",
            "fuzzyDL load",
            "fuzzyDL query",
            "scenechat query",
            "ratio",
            "agree (full KB)",
            "agree (re-asked alone)",
        ],
        [
            [
                result[k]
                for k in (
                    "scenes",
                    "queries",
                    "fuzzydl_load_ms",
                    "fuzzydl_query_ms",
                    "scenechat_query_ms",
                    "ratio",
                    "agree_in_full_kb",
                    "agree_when_reasked_alone",
                )
            ]
        ],
    )
    disagreements: list[dict[str, Any]] = result["disagreements"]
    for d in disagreements:
        lacks = ", ".join(d["example_lacks"]) or "nothing"
        print(
            f"  {d['example_of']}'s example in {d['class']}: fuzzyDL {d['fuzzydl_full_kb']:.4f} in"
            f" the full KB, {d['fuzzydl_alone']:.4f} alone; scenechat {d['scenechat']:.4f}"
            f" (the example lacks {lacks})"
        )
    return result


def _ask_alone(memory: SceneMemory, name: str, other: str, *, parser: Any) -> float:
    """fuzzyDL's answer in a knowledge base holding only that example and that class."""
    alone = SceneMemory.open(IN_MEMORY)
    alone.learn_many(
        [(name, memory.examples(name)[0])]
        + ([] if other == name else [(other, memory.examples(other)[0])])
    )
    concepts = scene_identifiers(alone)
    path = Path("alone.fdl")
    write_knowledge_base(alone, path)
    path.write_text(
        path.read_text() + f"(min-instance? {example_name(concepts[name], 1)} {concepts[other]})\n"
    )
    with contextlib.redirect_stdout(io.StringIO()):
        kb, queries = parser.get_kb(str(path))
        kb.solve_kb()
        return float(queries[0].solve(kb).get_solution())


@contextlib.contextmanager
def _cwd(folder: Path) -> Any:
    """fuzzy-dl-owl2 reads CONFIG.ini from the working directory."""
    previous = Path.cwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(previous)
