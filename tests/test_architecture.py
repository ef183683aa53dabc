"""The core's import graph, read from the source (AST): no module imports itself through others,
and neither does a package of the core (``sphfw.scene``, ``sphfw.sdk``) taken as one node. An
import inside a function counts (a lazy import closes a circle as surely as one at the top);
one under ``if TYPE_CHECKING:`` does not (it never runs)."""
from __future__ import annotations

import ast
import graphlib
from pathlib import Path

import pytest

CORE = Path(__file__).resolve().parents[1] / "sphfw"


def module_name(path: Path) -> str:
    parts = path.relative_to(CORE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking_only(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def _imports(tree: ast.AST) -> list[ast.Import | ast.ImportFrom]:
    found: list[ast.Import | ast.ImportFrom] = []
    stack = [tree]
    while stack:
        node = stack.pop()
        if _type_checking_only(node):
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            found.append(node)
        stack.extend(ast.iter_child_nodes(node))
    return found


def core_imports(path: Path, modules: set[str]) -> set[str]:
    """The core modules ``path`` imports, relative imports resolved; ``from . import x`` names
    the module x where x is one."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in _imports(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        else:
            base = node.module or ""
            if node.level:
                anchor = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{anchor}.{base}" if base else anchor
            targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base for alias in node.names]
        found |= {t for t in targets if t in modules and t != name}
    return found


def graph() -> dict[str, set[str]]:
    paths = sorted(CORE.rglob("*.py"))
    modules = {module_name(p) for p in paths}
    return {module_name(p): core_imports(p, modules) for p in paths}


def unit(module: str) -> str:
    """The node a module is part of at the package level: ``sphfw.scene.build`` -> ``sphfw.scene``."""
    return ".".join(module.split(".")[:2])


def cycle(edges: dict[str, set[str]]) -> list[str]:
    try:
        graphlib.TopologicalSorter(edges).prepare()
    except graphlib.CycleError as exc:
        return list(exc.args[1])
    return []


def test_the_graph_sees_the_core() -> None:
    edges = graph()
    assert "sphfw.scene.build" in edges and "sphfw.config" in edges
    assert "sphfw.scene.build" in edges["sphfw.config"]  # validation builds the scene
    assert "sphfw.scene.geometry" in edges["sphfw.scene.walls"]  # "from . import geometry" is an edge


def test_no_core_module_imports_itself_through_others() -> None:
    assert cycle(graph()) == []


def test_no_core_package_imports_itself_through_others() -> None:
    packages: dict[str, set[str]] = {}
    for module, targets in graph().items():
        if module == "sphfw":  # the package's own lazy attributes (load_config, run) are its face, not a stage
            continue
        packages.setdefault(unit(module), set()).update(unit(t) for t in targets if unit(t) != unit(module))
    assert cycle(packages) == []


@pytest.mark.parametrize(("edges", "expected"), [
    ({"a": {"b"}, "b": {"a"}}, True), ({"a": {"b"}, "b": set()}, False)])
def test_a_cycle_is_found(edges: dict[str, set[str]], expected: bool) -> None:
    assert bool(cycle(edges)) is expected


LONG = 500
"""Lines above which a core module states in its docstring why it is one module (issue 36)."""


def test_a_long_core_module_says_why_it_is_one() -> None:
    unexplained = []
    for path in sorted(CORE.rglob("*.py")):
        lines = len(path.read_text().splitlines())
        doc = " ".join((ast.get_docstring(ast.parse(path.read_text())) or "").split())
        if lines > LONG and "One module because" not in doc:
            unexplained.append(f"{path.relative_to(CORE.parent)}: {lines} lines")
    assert not unexplained
