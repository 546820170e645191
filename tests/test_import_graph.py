"""The package's import graph, every import counted (also those inside functions): no cycles, and
the layers import one way only (data -> sim -> envs -> policies -> training -> evaluation -> viz -> cli)."""

from __future__ import annotations

import ast
from pathlib import Path

import crowdnav

PACKAGE = Path(crowdnav.__file__).parent
LAYERS = ["data", "sim", "envs", "policies", "training", "evaluation", "viz", "cli"]  # a layer imports only those before it


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def external_imports(path: Path) -> set[str]:
    """The top-level names of the non-crowdnav packages a module imports, anywhere in it."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            names.add(node.module.split(".")[0])
    return names - {"crowdnav"}


def import_graph() -> dict[str, set[str]]:
    """Module -> the crowdnav modules it imports (a `from package import name` of a submodule counts
    as that submodule)."""
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        targets = set()
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets |= {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1] + ([base] if base else []))
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    targets.add(sub if sub in modules else base)
        graph[name] = {t for t in targets if t in modules and t != name}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_the_finder_sees_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle_among_crowdnavs_modules():
    assert find_cycle(import_graph()) is None


def test_layers_import_one_way():
    def layer(module: str) -> int | None:
        part = module.split(".")[1] if module.count(".") else None
        return LAYERS.index(part) if part in LAYERS else None

    wrong = [(a, b) for a, targets in import_graph().items() for b in targets
             if layer(a) is not None and layer(b) is not None and layer(b) > layer(a)]
    assert wrong == []


def test_the_simulator_imports_no_gymnasium_torch_or_matplotlib_anywhere():
    heavy = {"gymnasium", "torch", "matplotlib"}
    offending = {str(p.relative_to(PACKAGE)): sorted(external_imports(p) & heavy) for p in (PACKAGE / "sim").rglob("*.py")}
    assert {k: v for k, v in offending.items() if v} == {}
