"""The fuzzyDL export, read back by the reference reasoner (fuzzy-dl-owl2 with CBC).

Every taught example is queried against every class with `min-instance?`; fuzzyDL's degree
must equal scenechat's within the solver's precision (it answers to 4 decimals).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from scenechat.memory import IN_MEMORY, SceneMemory
from scenechat.memory.fuzzydl_export import example_name, scene_identifiers, write_knowledge_base
from scenechat.reasoner import ClassTable, SceneIndividual, recognition_degrees
from tests.helpers import scenechat

CONFIG = """[DEFAULT]
debugPrint = False
epsilon = 0.001
maxIndividuals = -1
owlAnnotationLabel = fuzzyLabel
milpProvider = pulp
"""


def taught_memory() -> SceneMemory:
    memory = SceneMemory.open(IN_MEMORY)
    memory.learn("Scene1", SceneIndividual.of({"hasBookRight": 0.8}))
    memory.learn("Scene2", SceneIndividual.of({"hasBookRight": 1.2, "hasCupRight": 0.5}))
    memory.learn("reading desk", SceneIndividual.of({"hasBookRight": 1.0, "hasCupRight": 0.7}))
    memory.widen("reading desk", SceneIndividual.of({"hasBookRight": 0.9, "hasCupLeft": 2.0}))
    memory.learn("kitchen", SceneIndividual.of({"hasCupLeft": 2.5, "hasPlateNear": 0.3}))
    return memory


@pytest.mark.filterwarnings("ignore::DeprecationWarning:pulp")  # PuLP 4 notices to fuzzy-dl-owl2
def test_fuzzydl_gives_scenechats_degrees_for_every_taught_example(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from fuzzy_dl_owl2.fuzzydl.parser import DLParserFast as parser  # noqa: N813, PLC0415

    monkeypatch.chdir(tmp_path)
    (tmp_path / "CONFIG.ini").write_text(CONFIG)
    memory = taught_memory()
    path = tmp_path / "memory.fdl"
    write_knowledge_base(memory, path)
    concepts = scene_identifiers(memory)
    table = ClassTable.from_classes({n: memory.scene_class(n) for n in memory.names()})
    expected: dict[tuple[str, str], float] = {}
    queries = []
    for name in memory.names():
        for k, example in enumerate(memory.examples(name), start=1):
            degrees = recognition_degrees(table, example)
            for scene, degree in zip(table.names, degrees, strict=True):
                individual = example_name(concepts[name], k)
                expected[(individual, concepts[scene])] = float(degree)
                queries.append(f"(min-instance? {individual} {concepts[scene]})")
    path.write_text(path.read_text() + "\n".join(queries) + "\n")
    kb, parsed = parser.get_kb(str(path))
    kb.solve_kb()
    answers = {}
    for query, (pair, _) in zip(parsed, expected.items(), strict=True):
        result = query.solve(kb)
        assert result.is_consistent_kb()
        answers[pair] = float(result.get_solution())
    assert answers == pytest.approx(expected, abs=1e-3)
    assert 0.0 < min(d for d in expected.values() if d > 0) < 1.0  # not only 0s and 1s


def test_export_from_the_command_line(tmp_path: Path) -> None:
    memory = tmp_path / "memory.sqlite"
    taught = SceneMemory.open(memory)
    taught.learn("reading desk", SceneIndividual.of({"hasBookRight": 0.8}))
    taught.close()
    target = tmp_path / "out.fdl"
    result = scenechat("export", "--fuzzydl", str(target), "--memory", str(memory))
    assert result.returncode == 0, result.stderr
    text = target.read_text()
    concept = "(some hasBookRight atLeast_reading_desk_hasBookRight)"
    assert f"(define-concept reading_desk (g-and {concept}))" in text
    assert "right-shoulder(0, 100, 0.4, 0.8)" in text
    assert "(instance example_reading_desk_1 (= hasBookRight 0.8))" in text
    missing = scenechat(
        "export", "--fuzzydl", str(target), "--memory", str(tmp_path / "none.sqlite")
    )
    assert missing.returncode == 2
    assert "no such file" in missing.stderr
