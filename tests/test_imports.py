"""The package's modules import one another without a cycle, and every import inside the package
names a module that exists. Imports inside functions count: a lazy import that closes a cycle is
still a cycle in the design, and one that names a moved module fails only when its function runs."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "wgpu_ocean"


def package_modules(package: Path) -> dict[str, tuple[Path, bool]]:
    """{dotted name: (file, is a package's __init__)} of every module of ``package``."""
    modules = {}
    for path in package.rglob("*.py"):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        modules[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return modules


def imported_names(name: str, path: Path, is_package: bool) -> set[str]:
    """The dotted names of the modules (or of names in them) that the module imports."""
    here = name if is_package else name.rpartition(".")[0]
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = ".".join(here.split(".")[: len(here.split(".")) - node.level + 1]) if node.level else ""
            module = ".".join(part for part in (base, node.module) if part)
            names.update(f"{module}.{alias.name}" for alias in node.names)
    return names


def import_graph(package: Path = PACKAGE) -> tuple[dict[str, set[str]], list[str]]:
    """(module -> the modules of ``package`` it imports, the imports that name no module of it)."""
    modules = package_modules(package)
    graph, missing = {}, []
    for name, (path, is_package) in modules.items():
        targets = set()
        for imported in imported_names(name, path, is_package):
            if imported.split(".")[0] != package.name:
                continue
            # "from .params import ParamError" names params.ParamError: the module is the longest prefix.
            module = imported if imported in modules else imported.rpartition(".")[0]
            if module not in modules:
                missing.append(f"{name} imports {imported}")
            elif module != name:
                targets.add(module)
        graph[name] = targets
    return graph, missing


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` as [a, b, ..., a], or None."""
    done, path = set(), []

    def visit(node):
        if node in path:
            return path[path.index(node):] + [node]
        if node in done:
            return None
        path.append(node)
        for target in sorted(graph.get(node, ())):
            cycle = visit(target)
            if cycle:
                return cycle
        path.pop()
        done.add(node)
        return None

    for node in sorted(graph):
        cycle = visit(node)
        if cycle:
            return cycle
    return None


def test_the_package_has_no_import_cycle():
    graph, _ = import_graph()
    assert len(graph) > 40 and "wgpu_ocean.viewer.window" in graph["wgpu_ocean.viewer"]
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_every_import_in_the_package_names_a_module():
    _, missing = import_graph()
    assert not missing, missing


def test_the_cycle_finder_finds_a_cycle_through_a_function_level_import(tmp_path):
    package = tmp_path / "wgpu_ocean"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "cli.py").write_text("from .io import write\n\ndef main():\n    from . import viewer\n")
    (package / "viewer.py").write_text("from .cli import main\n")
    (package / "io.py").write_text("from .gone import nothing\n")
    graph, missing = import_graph(package)
    assert find_cycle(graph) == ["wgpu_ocean.cli", "wgpu_ocean.viewer", "wgpu_ocean.cli"]
    assert missing == ["wgpu_ocean.io imports wgpu_ocean.gone.nothing"]
