"""The import graph of each package is acyclic: every module of ``fmus`` (and of
``orchestration``) can be read, tested and bundled after the modules it imports, never
together with them. The graph is built from the source (an ast walk of every import
statement, at module level, under ``if TYPE_CHECKING`` and inside functions, relative imports
resolved), not from what an interpreter happens to load."""
from __future__ import annotations

import ast
import graphlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def modules(package: str, root: Path = ROOT) -> dict[str, Path]:
    """Every module of ``package`` (a folder of ``root``) by its dotted name (a package by its
    own name)."""
    out = {}
    for path in sorted((root / package).rglob("*.py")):
        parts = path.relative_to(root).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _base(name: str, is_package: bool, module: str | None, level: int) -> str:
    """The absolute name ``from <level dots><module> import ...`` refers to in ``name``."""
    if level == 0:
        return module or ""
    parts = name.split(".") if is_package else name.split(".")[:-1]
    if level > 1:
        parts = parts[:len(parts) - (level - 1)]
    return ".".join(parts + ([module] if module else []))


def imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The modules of ``known`` that module ``name`` (file ``path``) imports; its own
    enclosing packages (imported before it anyway) left out."""
    is_package = path.name == "__init__.py"
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = _base(name, is_package, node.module, node.level)
            for a in node.names:
                sub = f"{base}.{a.name}"
                found.add(sub if sub in known else base)
    ancestors = {".".join(name.split(".")[:i]) for i in range(1, name.count(".") + 1)}
    return {m for m in found if m in known and m != name and m not in ancestors}


def graph(package: str, root: Path = ROOT) -> dict[str, set[str]]:
    """Module -> the modules of the same package it imports."""
    mods = modules(package, root)
    return {name: imports(name, path, set(mods)) for name, path in mods.items()}


#: a package whose imports take every form the graph must resolve
TREE = {
    "pkg/__init__.py": "",
    "pkg/units.py": "import math\n",
    "pkg/a/__init__.py": "",
    "pkg/a/edge.py": "from ..units import x\n",
    "pkg/a/model.py": "from . import edge\nfrom .params import P\nfrom .. import units\n",
    "pkg/a/params.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                       "    from .model import M\n",
    "pkg/b.py": "def f():\n    from .a import model\n    import pkg.a.edge\n",
}


def test_every_form_of_import_is_an_edge(tmp_path):
    for rel, text in TREE.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    assert graph("pkg", tmp_path) == {
        "pkg": set(), "pkg.units": set(), "pkg.a": set(), "pkg.a.edge": {"pkg.units"},
        "pkg.a.model": {"pkg.a.edge", "pkg.a.params", "pkg.units"},
        "pkg.a.params": {"pkg.a.model"},                  # under TYPE_CHECKING: an edge too
        "pkg.b": {"pkg.a.model", "pkg.a.edge"}}           # inside a function
    with pytest.raises(graphlib.CycleError):
        tuple(graphlib.TopologicalSorter(graph("pkg", tmp_path)).static_order())


@pytest.mark.parametrize("package", ["fmus", "orchestration"])
def test_the_import_graph_has_no_cycle(package):
    try:
        tuple(graphlib.TopologicalSorter(graph(package)).static_order())
    except graphlib.CycleError as exc:
        pytest.fail(f"import cycle in {package}: {' -> '.join(exc.args[1])}")


def test_the_subpackages_of_orchestration_have_no_cycle():
    """One level up: ``orchestration``'s subpackages and top-level modules (``ssp``,
    ``master``, ``errors``, ...) import each other without a cycle either, so they can be
    read from the bottom up (docs/layout.md)."""
    def top(m):
        return m.split(".")[1] if m.count(".") else m
    packages: dict[str, set[str]] = {}
    for m, deps in graph("orchestration").items():
        packages.setdefault(top(m), set()).update(top(d) for d in deps if top(d) != top(m))
    try:
        tuple(graphlib.TopologicalSorter(packages).static_order())
    except graphlib.CycleError as exc:
        pytest.fail(f"cycle among orchestration's subpackages: {' -> '.join(exc.args[1])}")
