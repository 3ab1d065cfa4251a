"""What one FMU carries of our code: the modules its slave imports, and nothing else.

Starting from the slave module (``fmus/<role>/slave.py``), :func:`import_closure` reads
the imports of each module (an AST walk: relative imports, and absolute imports of the
package itself, at module level or inside functions) and follows those that name a module
of the package, until no new one is found. :func:`stage_package` copies that closure,
the ``__init__.py`` of every package on the way and the ``readme.md`` of every bundled
sub-package, under the FMU's private package name (``_deburr_<role>``): pythonfmu FMUs
share ``sys.modules`` in one process (FACTS.md), so two FMUs never import a module of the
same name. A new module is bundled as soon as a bundled module imports it.

Inside an FMU the package has another name, so an absolute import of the package
(``from fmus.params import ...``) would find the source tree's copy, or nothing: the
closure refuses it with the file and line (:class:`BundleError`).
"""
from __future__ import annotations

import ast
import shutil
from pathlib import Path

from .builderror import BuildError


class BundleError(BuildError):
    """A module of the package imports in a way the bundle cannot follow."""


def _module_path(root: Path, parts: tuple[str, ...]) -> Path | None:
    """The file of module ``parts`` (relative to the package folder ``root``), or None."""
    if not parts:
        return root / "__init__.py"
    base = root.joinpath(*parts)
    for f in (base.with_suffix(".py"), base / "__init__.py"):
        if f.is_file():
            return f
    return None


def _package_parts(root: Path, path: Path) -> tuple[str, ...]:
    """The package a module file belongs to, as parts relative to ``root``."""
    rel = path.relative_to(root)
    return tuple(rel.parts[:-1])


def imported_modules(root: Path, path: Path, package: str) -> list[Path]:
    """The files of the modules of the package (folder ``root``, import name ``package``)
    that the module file ``path`` imports, in the order of its source."""
    tree = ast.parse(path.read_bytes(), filename=str(path))
    here = _package_parts(root, path)
    out: list[Path] = []

    def add(parts: tuple[str, ...], line: int, what: str):
        f = _module_path(root, parts)
        if f is None:
            raise BundleError(f"{path}:{line}: {what}: no module "
                              f"{'.'.join((package,) + parts)} in {root}")
        out.append(f)

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == package:
                    raise BundleError(f"{path}:{node.lineno}: 'import {alias.name}' names the "
                                      f"package absolutely; inside an FMU it has another name: "
                                      f"use a relative import")
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                if (node.module or "").split(".")[0] == package:
                    raise BundleError(f"{path}:{node.lineno}: 'from {node.module} import ...' "
                                      f"names the package absolutely; inside an FMU it has "
                                      f"another name: use a relative import")
                continue
            if node.level - 1 > len(here):
                raise BundleError(f"{path}:{node.lineno}: relative import beyond the package")
            base = here[:len(here) - (node.level - 1)]
            mod = base + tuple(node.module.split(".")) if node.module else base
            what = f"from {'.' * node.level}{node.module or ''} import ..."
            add(mod, node.lineno, what)
            for alias in node.names:             # `from . import model`: a sub-module
                sub = _module_path(root, mod + (alias.name,)) if alias.name != "*" else None
                if sub is not None:
                    out.append(sub)
    return out


def import_closure(root: Path, start: Path, package: str) -> list[Path]:
    """Every module file of the package ``root`` that ``start`` imports, directly or not,
    with ``start`` itself and the ``__init__.py`` of each package on the way; sorted."""
    seen: set[Path] = set()
    todo = [start.resolve()]
    root = root.resolve()
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        parts = _package_parts(root, f)
        for i in range(len(parts) + 1):          # importing a.b.c runs a/__init__, a/b/__init__
            init = root.joinpath(*parts[:i], "__init__.py")
            if init.is_file() and init not in seen:
                todo.append(init)
        todo.extend(m for m in imported_modules(root, f, package) if m not in seen)
    return sorted(seen)


def stage_package(root: Path, start: Path, package: str, dest: Path) -> list[Path]:
    """Copy the import closure of ``start`` (see :func:`import_closure`) and the readme.md
    of each bundled sub-package into ``dest`` (the private package folder); returns the
    paths written, relative to ``dest``."""
    modules = import_closure(root, start, package)
    readmes = sorted({f.parent / "readme.md" for f in modules
                      if f.parent != root.resolve() and (f.parent / "readme.md").is_file()})
    written = []
    for f in modules + readmes:
        rel = f.relative_to(root.resolve())
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(f, dest / rel)
        written.append(rel)
    return written
