"""What one FMU carries of our code: the modules its slave imports, and nothing else.

Starting from the slave module (``fmus/<role>/slave.py``, ``orchestration/master/system_slave.py``),
:func:`import_closure` reads the imports of each module (an AST walk: at module level or
inside functions) and follows those that name a module of a package the FMU carries
(:class:`Package`), until no new one is found. :func:`stage_packages` copies that closure,
the ``__init__.py`` of every package on the way and the ``readme.md`` of every bundled
sub-package, each package under the FMU's private name for it (``_deburr_<role>``,
``_deburr_system``, ``_deburr_system_fmus``): pythonfmu FMUs share ``sys.modules`` in one
process (FACTS.md), so two FMUs never import a module of the same name. A new module is
bundled as soon as a bundled module imports it.

Inside an FMU our packages have other names, so an import that names one would find the
source tree's copy, or nothing. The closure therefore

- follows relative imports within a package; an absolute import of a module's own
  package is refused (use a relative import);
- follows an absolute import of another carried package (``from fmus.units import UNITS``
  in ``orchestration``) and :func:`stage_packages` rewrites it to the private name
  (``from _deburr_system_fmus.units import UNITS``);
- refuses, with the file and line (:class:`BundleError`), an import of one of
  :data:`OURS` that the FMU does not carry, ``import fmus.units`` without ``as`` (it binds
  the name ``fmus``), a dynamic import (``importlib.import_module``, ``__import__``) it
  cannot follow, and an import of a third-party module the FMU's host is not required to
  have (``requires``).
"""
from __future__ import annotations

import ast
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from ..errors import BuildError

#: the top-level packages of this project (pyproject.toml): inside an FMU none of them
#: exists under its own name
OURS = ("fmus", "orchestration")
#: the third-party modules a role FMU's code may import: what its host must have
#: (pythonfmu's own modules travel in every FMU's resources/)
ROLE_REQUIRES = ("numpy", "scipy", "pythonfmu")


class BundleError(BuildError):
    """A module of the package imports in a way the bundle cannot follow."""


@dataclass(frozen=True)
class Package:
    """A package of ours as one FMU carries it: its import name in the source tree, its
    folder, and its name inside the FMU."""
    name: str
    root: Path
    private: str


@dataclass(frozen=True)
class _Rewrite:
    """An absolute import of the package ``package`` in a statement spanning the given
    lines: its module names become the package's private name."""
    lines: tuple[int, int]
    package: Package
    plain: bool                      # `import x.y as z` (else `from x.y import ...`)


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


def _is_dynamic_import(node: ast.AST) -> bool:
    if not isinstance(node, ast.Call):
        return False
    f = node.func
    name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else None
    return name in ("import_module", "__import__")


def _scan(path: Path, home: Package, carried: dict[str, Package],
          requires: Sequence[str] | None) -> tuple[list[tuple[Package, Path]], list[_Rewrite]]:
    """The modules of carried packages that the module file ``path`` (of package ``home``)
    imports, as (package, file) in the order of its source, and the imports to rewrite."""
    tree = ast.parse(path.read_bytes(), filename=str(path))
    here = _package_parts(home.root, path)
    found: list[tuple[Package, Path]] = []
    rewrites: list[_Rewrite] = []

    def where(node) -> str:
        return f"{path}:{node.lineno}"

    def add(pkg: Package, parts: tuple[str, ...], node, what: str, names=()):
        f = _module_path(pkg.root, parts)
        if f is None:
            raise BundleError(f"{where(node)}: {what}: no module "
                              f"{'.'.join((pkg.name,) + parts)} in {pkg.root}")
        found.append((pkg, f))
        for alias in names:                  # `from . import model`: a sub-module
            sub = _module_path(pkg.root, parts + (alias.name,)) if alias.name != "*" else None
            if sub is not None:
                found.append((pkg, sub))

    def absolute(module: str, node, what: str) -> Package | None:
        """The carried package an absolute import of ``module`` names (None: not ours);
        refuses what the bundle cannot carry."""
        top = module.split(".")[0]
        if top == home.name:
            raise BundleError(f"{where(node)}: '{what}' names the package absolutely; inside "
                              f"an FMU it has another name: use a relative import")
        if top in carried:
            return carried[top]
        if top in OURS:
            raise BundleError(f"{where(node)}: '{what}' imports the package {top}, which this "
                              f"FMU does not carry")
        if requires is not None and top not in sys.stdlib_module_names and top not in requires:
            raise BundleError(f"{where(node)}: '{what}' imports {top}, which the FMU's host is "
                              f"not required to have (it may import {', '.join(requires)} and "
                              f"the standard library)")
        return None

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                what = f"import {alias.name}" + (f" as {alias.asname}" if alias.asname else "")
                pkg = absolute(alias.name, node, what)
                if pkg is None:
                    continue
                if alias.asname is None:
                    raise BundleError(f"{where(node)}: '{what}' binds the name {pkg.name}, which "
                                      f"does not exist inside the FMU: use 'from {alias.name} "
                                      f"import ...' or 'import {alias.name} as ...'")
                add(pkg, tuple(alias.name.split("."))[1:], node, what)
                rewrites.append(_Rewrite((node.lineno, node.end_lineno), pkg, plain=True))
        elif isinstance(node, ast.ImportFrom):
            what = f"from {'.' * node.level}{node.module or ''} import ..."
            if node.level == 0:
                pkg = absolute(node.module, node, what)
                if pkg is None:
                    continue
                add(pkg, tuple(node.module.split("."))[1:], node, what, node.names)
                rewrites.append(_Rewrite((node.lineno, node.end_lineno), pkg, plain=False))
                continue
            if node.level - 1 > len(here):
                raise BundleError(f"{where(node)}: relative import beyond the package")
            base = here[:len(here) - (node.level - 1)]
            mod = base + tuple(node.module.split(".")) if node.module else base
            add(home, mod, node, what, node.names)
        elif _is_dynamic_import(node):
            raise BundleError(f"{where(node)}: a dynamic import, which the bundle cannot follow: "
                              f"import the module by name")
    return found, rewrites


def _closure(start: Path, packages: Sequence[Package], requires: Sequence[str] | None):
    """(package name -> sorted module files, file -> its rewrites) of :func:`import_closure`."""
    packages = [Package(p.name, p.root.resolve(), p.private) for p in packages]
    carried = {p.name: p for p in packages}
    start = start.resolve()
    home = next((p for p in packages if p.root in start.parents), None)
    if home is None:
        raise BundleError(f"{start} lies in none of the packages "
                          f"{', '.join(p.name for p in packages)}")
    seen: dict[Path, Package] = {}
    rewrites: dict[Path, list[_Rewrite]] = {}
    todo = [(home, start)]
    while todo:
        pkg, f = todo.pop()
        if f in seen:
            continue
        seen[f] = pkg
        parts = _package_parts(pkg.root, f)
        for i in range(len(parts) + 1):          # importing a.b.c runs a/__init__, a/b/__init__
            init = pkg.root.joinpath(*parts[:i], "__init__.py")
            if init.is_file() and init not in seen:
                todo.append((pkg, init))
        found, rewrites[f] = _scan(f, pkg, carried, requires)
        todo.extend((p, m.resolve()) for p, m in found if m.resolve() not in seen)
    by_package = {p.name: sorted(f for f, q in seen.items() if q.name == p.name)
                  for p in packages}
    return by_package, rewrites


def import_closure(start: Path, packages: Sequence[Package],
                   requires: Sequence[str] | None = None) -> dict[str, list[Path]]:
    """Every module file of the ``packages`` that the module file ``start`` imports,
    directly or not, with ``start`` itself and the ``__init__.py`` of each package on the
    way: package name -> sorted files. ``requires``: the third-party top-level modules the
    code may import (None: any)."""
    return _closure(start, packages, requires)[0]


def _rewritten(source: str, rewrites: Iterable[_Rewrite]) -> str:
    """``source`` with the module names of each rewritten import in the private name."""
    lines = source.splitlines(keepends=True)
    for r in rewrites:
        first, last = r.lines
        text = "".join(lines[first - 1:last])
        name, private = re.escape(r.package.name), r.package.private
        if r.plain:   # each `name.x as y` of the statement (the `as` is required, see _scan)
            new = re.sub(rf"(?<![\w.]){name}(?=(\s*\.\s*\w+)*\s+as\b)", private, text)
        else:
            new = re.sub(rf"^(\s*from\s+){name}\b", rf"\g<1>{private}", text, count=1)
        if new == text:
            raise BundleError(f"cannot rewrite the import at line {first}: {text.strip()}")
        lines[first - 1:last] = [new]         # the same lines: only names changed
    return "".join(lines)


def stage_packages(start: Path, packages: Sequence[Package], dest: Path,
                   requires: Sequence[str] | None = None) -> list[Path]:
    """Copy the import closure of ``start`` (see :func:`import_closure`) and the readme.md
    of each bundled sub-package into ``dest``, each package under ``dest/<private name>``,
    absolute imports of carried packages rewritten to their private names; returns the
    paths written, relative to ``dest``."""
    closure, rewrites = _closure(start, packages, requires)
    written = []
    for p in packages:
        root = p.root.resolve()
        modules = closure[p.name]
        readmes = sorted({f.parent / "readme.md" for f in modules
                          if f.parent != root and (f.parent / "readme.md").is_file()})
        for f in modules + readmes:
            rel = Path(p.private) / f.relative_to(root)
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            written.append(rel)
            if f.suffix != ".py":
                (dest / rel).write_bytes(f.read_bytes())
                continue
            text = f.read_bytes().decode("utf-8")
            if rewrites.get(f):
                text = _rewritten(text, rewrites[f])
            left = carried_imports(text, set(OURS) | {q.name for q in packages})
            if left:            # what _scan lets through must not name our packages
                raise BundleError(f"{f}: as bundled, still imports our packages by name: "
                                  f"{'; '.join(left)}")
            (dest / rel).write_bytes(text.encode("utf-8"))
    return written


def carried_imports(source: str, names: Iterable[str] = OURS) -> list[str]:
    """The absolute imports in ``source`` that name one of the packages ``names`` (default
    :data:`OURS`), each as ``line: statement``: what no module inside an FMU may contain."""
    names = set(names)
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            modules = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            modules = [node.module]
        else:
            continue
        if any(n.split(".")[0] in names for n in modules):
            out.append(f"{node.lineno}: {ast.unparse(node)}")
    return out
