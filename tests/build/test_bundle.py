"""What each FMU bundles of our code: exactly the modules its slave imports.

The closure the build derives (orchestration/build/bundle.py) is checked on a package tree made
here, where every kind of import and a module added later are known, and each built FMU's
resources are checked against the closure ``modulefinder`` finds independently.
"""
from __future__ import annotations

import modulefinder
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from orchestration.build import fmus as build
from orchestration.build.bundle import (BundleError, Package, carried_imports, import_closure,
                                        stage_packages)

ROOT = Path(__file__).resolve().parents[2]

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


def _closure(pkg: Path, **kw) -> list[Path]:
    return import_closure(pkg / "a" / "slave.py", [Package("pkg", pkg, "_priv")], **kw)["pkg"]


def test_the_closure_follows_every_kind_of_relative_import(tmp_path):
    pkg = _tree(tmp_path / "pkg", TREE)
    assert _names(pkg, _closure(pkg)) == CLOSURE


def test_a_module_added_to_the_closure_is_bundled_with_no_edit(tmp_path):
    pkg = _tree(tmp_path / "pkg", {**TREE, "b/tool.py": "from .new import z\nt = 3\n",
                                   "b/new.py": "z = 5\n", "edge.py": "e = 6\n",
                                   "a/scalar.py": "from ..edge import e\n",
                                   "a/model.py": TREE["a/model.py"] + "from . import scalar\n"})
    written = stage_packages(pkg / "a" / "slave.py", [Package("pkg", pkg, "_priv")],
                             tmp_path / "stage")
    expect = CLOSURE | {"b/new.py", "edge.py", "a/scalar.py"}
    assert {p.as_posix() for p in written} == {f"_priv/{n}" for n in
                                               expect | {"a/readme.md", "b/readme.md"}}
    staged = {p.relative_to(tmp_path / "stage" / "_priv").as_posix()
              for p in (tmp_path / "stage").rglob("*") if p.is_file()}
    assert staged == expect | {"a/readme.md", "b/readme.md"}


@pytest.mark.parametrize("line", ["from pkg.base import X\n", "import pkg.base\n"])
def test_an_absolute_import_of_the_package_is_refused_with_its_place(tmp_path, line):
    pkg = _tree(tmp_path / "pkg", {**TREE, "a/model.py": "t = 1\n" + line})
    with pytest.raises(BundleError, match=r"a/model\.py:2: .*relative import"):
        _closure(pkg)


#: a second package that ``pkg`` imports absolutely, in every form the bundle rewrites
LIB = {"__init__.py": "", "units.py": "U = 7\n", "rec/__init__.py": "", "rec/params.py": "P = 8\n",
       "rec/readme.md": "# rec\n", "rec/other.py": "O = 9\n"}
CROSS = ("from lib.units import U\nimport lib.rec.params as lp\n\n\n"
         "def late():\n    from lib import rec   # inside a function\n"
         "    from lib.rec import (other,\n                         params)\n"
         "    return U + lp.P + other.O + params.P + len(rec.__name__)\n")


def _two(tmp_path, slave=CROSS, lib=LIB) -> tuple[Path, list[Package]]:
    pkg = _tree(tmp_path / "pkg", {**TREE, "a/slave.py": TREE["a/slave.py"] + slave})
    _tree(tmp_path / "lib", lib)
    return pkg, [Package("pkg", pkg, "_priv"), Package("lib", tmp_path / "lib", "_priv_lib")]


def test_an_absolute_import_of_another_carried_package_is_followed_and_rewritten(tmp_path):
    pkg, packages = _two(tmp_path)
    got = import_closure(pkg / "a" / "slave.py", packages)
    assert _names(pkg, got["pkg"]) == CLOSURE
    assert _names(tmp_path / "lib", got["lib"]) == {"__init__.py", "units.py", "rec/__init__.py",
                                                    "rec/params.py", "rec/other.py"}
    stage = tmp_path / "stage"
    written = stage_packages(pkg / "a" / "slave.py", packages, stage)
    assert Path("_priv_lib/rec/readme.md") in written
    text = (stage / "_priv" / "a" / "slave.py").read_text()
    assert carried_imports(text, ["lib"]) == [] != carried_imports(CROSS, ["lib"])
    assert "from _priv_lib.units import U\nimport _priv_lib.rec.params as lp\n" in text
    assert "from _priv_lib import rec" in text and "from _priv_lib.rec import (other," in text
    assert text.count("\n") == (pkg / "a" / "slave.py").read_text().count("\n")
    # the staged packages run with neither source tree importable
    p = subprocess.run([sys.executable, "-I", "-c", "import sys; sys.path.insert(0, sys.argv[1]); "
                        "from _priv.a.slave import late; print(late())", str(stage)],
                       cwd=tmp_path / "stage", capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == str(7 + 8 + 9 + 8 + len("_priv_lib.rec")), p


@pytest.mark.parametrize("line, what", [
    ("import lib.units\n", r"'import lib\.units' binds the name lib"),
    ("from orchestration.ssp.ssd import read_ssp\n", r"imports the package orchestration, which "
                                                   r"this FMU does not carry"),
    ("import importlib\nm = importlib.import_module('lib.units')\n", "a dynamic import"),
    ("m = __import__('lib')\n", "a dynamic import"),
    ("import matplotlib.pyplot as plt\n", r"imports matplotlib, which the FMU's host is not "
                                           r"required to have"),
])
def test_an_import_the_bundle_cannot_carry_is_refused_with_its_place(tmp_path, line, what):
    pkg, packages = _two(tmp_path, slave="")
    (pkg / "a" / "model.py").write_text("t = 1\n\n\ndef f():\n    " + line.replace("\n", "\n    "))
    with pytest.raises(BundleError, match=rf"a/model\.py:\d+: .*{what}"):
        import_closure(pkg / "a" / "slave.py", packages, requires=("numpy",))


def test_an_import_of_a_missing_module_is_refused(tmp_path):
    pkg = _tree(tmp_path / "pkg", {**TREE, "a/model.py": "from ..b.gone import t\n"})
    with pytest.raises(BundleError, match=r"a/model\.py:1: .*no module pkg\.b\.gone"):
        _closure(pkg)


def _modulefinder_closure(tmp_path: Path, module: str, package: str | None = None) -> set[str]:
    """The files of the modules of ``package`` (default: ``module``'s own, ``fmus`` or
    ``orchestration``) that importing ``module`` imports (module level and inside
    functions), found by the standard library's modulefinder on the source tree alone."""
    script = tmp_path / f"import_{module.replace('.', '_')}.py"
    script.write_text(f"import {module}\n")
    finder = modulefinder.ModuleFinder(path=[str(ROOT)])
    finder.run_script(str(script))
    package = package or module.split(".")[0]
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
    assert py == _modulefinder_closure(tmp_path, "orchestration.master.system_slave")
    assert {"master/system_slave.py", "master/master.py", "ssp/ssd.py", "ssp/wiring.py"} <= py and other == set()
    py, other = _bundled(dist_system / "DeburringSystem.fmu", "_deburr_system_fmus")
    closure = _modulefinder_closure(tmp_path, "orchestration.master.system_slave", "fmus")
    assert py == closure
    assert {"units.py", "params.py", "controller/params.py", "trajectory/params.py",
            "process/params.py"} <= py
    subpackages = {n.rsplit("/", 1)[0] for n in closure if "/" in n}
    assert other == {f"{s}/readme.md" for s in subpackages if (ROOT / "fmus" / s / "readme.md").exists()}


def _fmus_built(dist_system) -> list[Path]:
    return sorted(dist_system.glob("DeburringSystem.fmu")) + [
        dist_system / "fmus" / f"{n}.fmu" for n in build.ROLES.values()]


def test_no_module_inside_an_fmu_imports_our_packages_by_name(dist_system):
    """Every Python file an FMU carries (but pythonfmu's own): no absolute import of fmus or
    orchestration, which do not exist inside the FMU under those names."""
    for fmu in _fmus_built(dist_system):
        with zipfile.ZipFile(fmu) as z:
            sources = {n: z.read(n).decode() for n in z.namelist() if n.endswith(".py")
                       and n.startswith("resources/") and not n.startswith("resources/pythonfmu/")}
        assert len(sources) > 5, fmu
        for name, text in sources.items():
            assert carried_imports(text) == [], f"{fmu.name}: {name}"
