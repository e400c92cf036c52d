"""The modules of game.app import each other without a cycle (scenes open each other by name), and never game.bench."""

import ast
from pathlib import Path

import game

ROOT = Path(game.__file__).parent.parent
APP = ROOT / "game" / "app"


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path) -> set[str]:
    """Every module ``path`` imports, at module level or inside functions."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
            target = ".".join(p for p in (base if node.level else "", node.module or "") if p)
            for alias in node.names:
                candidate = f"{target}.{alias.name}"
                # "from pkg import module" imports the module; "from module import name" the module
                is_module = (ROOT / Path(*candidate.split("."))).with_suffix(".py").exists() or (
                    ROOT / Path(*candidate.split(".")) / "__init__.py").exists()
                found.add(candidate if is_module else target)
    return found


def app_graph() -> dict[str, set[str]]:
    modules = {module_name(p): p for p in APP.rglob("*.py")}
    return {name: {m for m in imports(path) if m in modules and m != name} for name, path in modules.items()}


def find_cycle(graph):
    state, stack = {}, []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                cycle = visit(nxt)
                if cycle:
                    return cycle
        state[node] = "done"
        stack.pop()
        return None

    for node in sorted(graph):
        if node not in state:
            cycle = visit(node)
            if cycle:
                return cycle
    return None


def test_the_graph_is_read_from_the_sources():
    graph = app_graph()
    assert "game.app.scenes.base" in graph["game.app.scenes.play"]
    assert "game.app.scenes.play" in graph["game.app.editor.testplay"]
    assert find_cycle({"a": {"b"}, "b": {"a"}}) == ["a", "b", "a"]


def test_no_import_cycle_among_app_modules():
    cycle = find_cycle(app_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_app_does_not_import_the_benchmarks():
    for path in APP.rglob("*.py"):
        assert not [m for m in imports(path) if m == "game.bench" or m.startswith("game.bench.")], path
