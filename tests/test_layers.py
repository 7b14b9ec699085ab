"""The house: one import name, layers whose imports run one way, modules of one concept each."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LAYERS = ("reasoner", "grounding", "memory", "language", "dialogue", "viz", "scenechat")
MAY_IMPORT = {
    "reasoner": set(),
    "grounding": {"reasoner"},
    "memory": {"reasoner"},
    "language": {"reasoner", "grounding"},
    "dialogue": {"reasoner", "grounding", "memory", "language"},
    "viz": {"reasoner", "grounding", "memory", "language", "dialogue"},
    "scenechat": {"reasoner", "grounding", "memory", "language", "dialogue", "viz"},
}
"""reasoner <- grounding, memory; grounding <- language <- dialogue <- viz <- scenechat: nothing
runs back (the language knows nothing of the memory or the manager)."""


def modules(layer: str) -> list[Path]:
    return sorted((ROOT / layer).rglob("*.py"))


def imported_layers(path: Path) -> set[str]:
    """The scenechat layers a module imports, at any depth of the file (lazy imports too)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        for name in names:
            parts = name.split(".")
            if parts[0] in LAYERS[:-1]:
                found.add(parts[0])  # a bare top-level name: the old layout, never allowed
            elif parts[0] == "scenechat":
                found.add(parts[1] if len(parts) > 1 and parts[1] in LAYERS else "scenechat")
    return found


@pytest.mark.parametrize("layer", LAYERS)
def test_each_layer_imports_only_the_layers_before_it(layer: str) -> None:
    wrong = {
        str(path.relative_to(ROOT)): sorted(imported_layers(path) - MAY_IMPORT[layer] - {layer})
        for path in modules(layer)
    }
    assert {path: names for path, names in wrong.items() if names} == {}


def test_no_layer_uses_a_bare_top_level_import_name() -> None:
    for layer in LAYERS:
        for path in modules(layer):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                    assert node.module.split(".")[0] not in LAYERS[:-1], (path, node.module)


def test_only_viz_imports_rerun() -> None:
    for layer in LAYERS:
        for path in modules(layer):
            text = path.read_text(encoding="utf-8")
            uses_rerun = "import rerun" in text or "from rerun" in text
            assert not uses_rerun or layer == "viz", path


def test_outside_a_layer_only_its_public_surface_is_imported() -> None:
    """A layer's `__init__` says what it offers; the other layers import only that, so a
    module inside a layer can be renamed or split without breaking its users."""
    reached = [
        f"{path.relative_to(ROOT)}: {module}"
        for layer in LAYERS
        for path in modules(layer)
        for module in _scenechat_imports(path)
        if module.count(".") >= 2 and module.split(".")[1] not in (layer, "scenechat")
    ]
    assert reached == []


def _scenechat_imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = [n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module]
    found += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    return [m for m in found if m.startswith("scenechat.")]


MACHINE_PATH = re.compile(r"(?<![\w.])/(?:root|home/[a-z_][\w-]*|Users/\w+|work|mnt/data)/")
"""Where a development machine keeps things: a path of one in a tracked file works nowhere else."""


def test_no_tracked_file_names_a_machines_path() -> None:
    tracked = (
        subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
        .stdout.decode()
        .split("\0")
    )
    named = []
    for name in filter(None, tracked):
        try:
            text = (ROOT / name).read_text(encoding="utf-8")
        except (UnicodeDecodeError, FileNotFoundError, IsADirectoryError):
            continue  # binary (weights, pictures, SQLite files) or deleted in the work tree
        named += [f"{name}: {m.group()}" for m in MACHINE_PATH.finditer(text)]
    assert named == []


def test_no_sqlite_side_file_is_tracked() -> None:
    """A -wal or -shm file belongs to a database while it is open, never in the repository."""
    tracked = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    assert [n for n in tracked if n.endswith(("-wal", "-shm", "-journal"))] == []


def test_a_wheel_installs_only_the_import_name_scenechat(tmp_path: Path) -> None:
    built = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--quiet",
            "--wheel-dir",
            str(tmp_path),
            str(ROOT),
        ],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
        cwd=tmp_path,
    )
    assert built.returncode == 0, built.stderr
    (wheel,) = tmp_path.glob("scenechat-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    top = {name.split("/")[0] for name in names if not name.split("/")[0].endswith(".dist-info")}
    assert top == {"scenechat"}
    for layer in ("reasoner", "grounding", "memory", "language", "dialogue", "viz"):
        assert f"scenechat/{layer}/__init__.py" in names
    assert "scenechat/grounding/demo_tables/S1.json" in names
    for shipped in ("language.toml", "outline.json", "reader.toml", "english_words.txt"):
        assert f"scenechat/language/{shipped}" in names
    assert any(n.startswith("scenechat/language/trained/intent-neighbours-") for n in names)
    assert "scenechat/py.typed" in names
