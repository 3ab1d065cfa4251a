"""What each FMU bundles of our code: exactly the modules its slave imports.

The closure the build derives (orchestration/bundle.py) is checked on a package tree made
here, where every kind of import and a module added later are known, and each built FMU's
resources are checked against the closure ``modulefinder`` finds independently.
"""
from __future__ import annotations

import modulefinder
import zipfile
from pathlib import Path

import pytest

from orchestration import build
from orchestration.bundle import BundleError, import_closure, stage_package

ROOT = Path(__file__).resolve().parent.parent

#: a package whose slave imports in every way a module of ours may
TREE = {
    "__init__.py": "",
    "base.py": "X = 1\n",
    "lazy.py": "Y = 2\n",
    "unused.py": "from .base import X\n",
    "a/__init__.py": "",
    "a/slave.py": ("import math\nimport numpy as np\n"
                   "from ..base import X\nfrom . import model\nfrom .model import f as g\n\n\n"
                   "def late():\n    from ..lazy import Y   # inside a function\n    return Y\n"),
    "a/model.py": "from ..b.tool import t\n\n\ndef f():\n    return t\n",
    "a/readme.md": "# a\n",
    "b/__init__.py": "from .. import base  # noqa\n",
    "b/tool.py": "t = 3\n",
    "b/unused.py": "u = 4\n",
    "b/readme.md": "# b\n",
    "c/__init__.py": "",
    "c/readme.md": "# c\n",
}
CLOSURE = {"__init__.py", "base.py", "lazy.py", "a/__init__.py", "a/slave.py", "a/model.py",
           "b/__init__.py", "b/tool.py"}


def _tree(where: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (where / name).parent.mkdir(parents=True, exist_ok=True)
        (where / name).write_text(text)
    return where


def _names(root: Path, files) -> set[str]:
    return {f.relative_to(root.resolve()).as_posix() for f in files}


def test_the_closure_follows_every_kind_of_relative_import(tmp_path):
    pkg = _tree(tmp_path / "pkg", TREE)
    assert _names(pkg, import_closure(pkg, pkg / "a" / "slave.py", "pkg")) == CLOSURE


def test_a_module_added_to_the_closure_is_bundled_with_no_edit(tmp_path):
    pkg = _tree(tmp_path / "pkg", {**TREE, "b/tool.py": "from .new import z\nt = 3\n",
                                   "b/new.py": "z = 5\n", "edge.py": "e = 6\n",
                                   "a/fast.py": "from ..edge import e\n",
                                   "a/model.py": TREE["a/model.py"] + "from . import fast\n"})
    written = stage_package(pkg, pkg / "a" / "slave.py", "pkg", tmp_path / "stage" / "_priv")
    expect = CLOSURE | {"b/new.py", "edge.py", "a/fast.py"}
    assert {p.as_posix() for p in written} == expect | {"a/readme.md", "b/readme.md"}
    staged = {p.relative_to(tmp_path / "stage" / "_priv").as_posix()
              for p in (tmp_path / "stage").rglob("*") if p.is_file()}
    assert staged == expect | {"a/readme.md", "b/readme.md"}


@pytest.mark.parametrize("line", ["from pkg.base import X\n", "import pkg.base\n"])
def test_an_absolute_import_of_the_package_is_refused_with_its_place(tmp_path, line):
    pkg = _tree(tmp_path / "pkg", {**TREE, "a/model.py": "t = 1\n" + line})
    with pytest.raises(BundleError, match=r"a/model\.py:2: .*relative import"):
        import_closure(pkg, pkg / "a" / "slave.py", "pkg")


def test_an_import_of_a_missing_module_is_refused(tmp_path):
    pkg = _tree(tmp_path / "pkg", {**TREE, "a/model.py": "from ..b.gone import t\n"})
    with pytest.raises(BundleError, match=r"a/model\.py:1: .*no module pkg\.b\.gone"):
        import_closure(pkg, pkg / "a" / "slave.py", "pkg")


def _modulefinder_closure(tmp_path: Path, module: str) -> set[str]:
    """The files of the ``fmus`` / ``orchestration`` modules that importing ``module``
    imports (module level and inside functions), found by the standard library's
    modulefinder on the source tree alone."""
    script = tmp_path / f"import_{module.replace('.', '_')}.py"
    script.write_text(f"import {module}\n")
    finder = modulefinder.ModuleFinder(path=[str(ROOT)])
    finder.run_script(str(script))
    package = module.split(".")[0]
    return {Path(m.__file__).resolve().relative_to(ROOT / package).as_posix()
            for name, m in finder.modules.items() if name.split(".")[0] == package}


def _bundled(fmu: Path, package: str) -> tuple[set[str], set[str]]:
    """The Python files and the other files of an FMU's private package."""
    prefix = f"resources/{package}/"
    with zipfile.ZipFile(fmu) as z:
        names = [n[len(prefix):] for n in z.namelist()
                 if n.startswith(prefix) and "__pycache__" not in n]
    return {n for n in names if n.endswith(".py")}, {n for n in names if not n.endswith(".py")}


@pytest.mark.parametrize("role", sorted(build.ROLES))
def test_each_fmu_bundles_exactly_the_import_closure_of_its_slave(dist, tmp_path, role):
    py, other = _bundled(dist / "fmus" / f"{build.ROLES[role]}.fmu", f"_deburr_{role}")
    closure = _modulefinder_closure(tmp_path, f"fmus.{role}.slave")
    assert py == closure
    assert f"{role}/slave.py" in py and "slavebase.py" in py and "__init__.py" in py
    subpackages = {n.rsplit("/", 1)[0] for n in closure if "/" in n}
    assert other == {f"{s}/readme.md" for s in subpackages if (ROOT / "fmus" / s / "readme.md").exists()}


def test_the_system_fmu_bundles_exactly_the_import_closure_of_its_slave(dist_system, tmp_path):
    py, other = _bundled(dist_system / "DeburringSystem.fmu", "_deburr_system")
    assert py == _modulefinder_closure(tmp_path, "orchestration.system_slave")
    assert {"system_slave.py", "master.py", "ssp.py"} <= py and other == set()
