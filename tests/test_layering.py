"""Imports point down only: app -> sim -> solver; the solver is numpy only."""

import ast
import pathlib
import subprocess
import sys

import pytest

GAME = pathlib.Path(__file__).resolve().parents[1] / "game"

# layer -> top-level modules it must never import (directly or through others)
FORBIDDEN = {
    "game.solver": ("pygame", "pymunk", "game.sim", "game.app"),
    "game.sim": ("pygame", "game.app"),
}


def _modules_of(package: str) -> list[str]:
    root = GAME.parent
    return sorted(
        ".".join(path.relative_to(root).with_suffix("").parts).removesuffix(".__init__")
        for path in (root / package.replace(".", "/")).rglob("*.py")
        if path.name != "__main__.py"
    )


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_importing_a_layer_loads_nothing_above_it(layer):
    modules = _modules_of(layer)
    code = (
        "import importlib, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "print('\\n'.join(sorted(sys.modules)))\n"
    )
    loaded = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True, cwd=GAME.parent
    ).stdout.split()
    bad = [m for m in loaded if any(m == f or m.startswith(f + ".") for f in FORBIDDEN[layer])]
    assert not bad, f"{layer} pulled in {bad}"


def test_solver_source_imports_only_numpy_and_the_standard_library():
    allowed_third_party = {"numpy"}
    for path in (GAME / "solver").rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                assert top in allowed_third_party or top in sys.stdlib_module_names, (
                    f"{path.name} imports {name}"
                )
