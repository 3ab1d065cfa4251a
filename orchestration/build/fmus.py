"""Build the FMUs: ``deburr build`` -> ``dist/fmus/<Name>.fmu``.

Each FMU carries the modules its slave imports (``orchestration/build/bundle.py``) under a
package name of its own (``_deburr_plant``, ``_deburr_controller``, ...); the slave
script pythonfmu loads is a one-line ``deburr_<role>_fmu.py`` importing the slave class
from that package, with two guards against pythonfmu's binary (docs/pythonfmu.md).

:func:`write_fmu` lays the FMU out as pythonfmu's builder does (the script and our
package in ``resources/``, pythonfmu's runtime modules beside them, ``slavemodule.txt``,
its binaries named after the model), takes the modelDescription from the slave's own
``to_xml`` (``fmus/modeldescription.py``: units, structure, full-precision starts), and
writes the archive reproducibly (``orchestration/reproducible.py``): the same sources give
the same bytes, and the guid is their fingerprint.

Each FMU also carries the bytecode of its Python files for the interpreter that built it
(``__pycache__/*.cpython-3XX.pyc``, PEP 552 checked-hash pycs, :func:`bytecode`): a host
extracts an FMU into a fresh folder, often with ``PYTHONDONTWRITEBYTECODE`` set, and would
otherwise compile the sources at every run. Python reads such a pyc only if its version
tag matches and the source's hash is the one recorded; another Python version ignores it.
"""
from __future__ import annotations

import contextlib
import importlib
import importlib.util
import inspect
import py_compile
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import pythonfmu
from pythonfmu import Fmi2Slave

from fmus.modeldescription import describe
# the units table and the C process FMU's build are importable from here too
from fmus.units import UnitError

from ..errors import BuildError
from ..reproducible import fmu_guid, iso_time, set_guid, source_epoch, write_zip
from . import native as native_fmus
from .platforms import python_platforms_readme
from .bundle import ROLE_REQUIRES, Package, stage_packages

ROOT = Path(__file__).resolve().parents[2]
FMUS = ROOT / "fmus"

#: role (the sub-package of fmus/ whose slave.py is the FMU) -> model name
ROLES: dict[str, str] = {"plant": "Plant", "process": "Process",
                         "trajectory": "Trajectory", "controller": "Controller",
                         "sensors": "Sensors"}

#: what the system FMU carries of our packages, under its own names
SYSTEM_PACKAGES = (Package("orchestration", ROOT / "orchestration", "_deburr_system"),
                   Package("fmus", FMUS, "_deburr_system_fmus"))
#: the third-party modules the system FMU's code may import (its master runs on fmpy)
SYSTEM_REQUIRES = ROLE_REQUIRES + ("fmpy",)

#: the capabilities the role FMUs declare (their slaves save and restore their state)
STATE_OPTIONS = {"canGetAndSetFMUstate": True, "canSerializeFMUstate": True}

#: The entry script keeps this many references to its own namespace: pythonfmu's findClass
#: releases one it does not own per instantiation (PythonFMU#228; tests/native/test_c_host.py).
NAMESPACE_REFS = 100_000

#: An exit handler that releases pythonfmu's interpreter state once before its binary's double
#: release at exit (PythonFMU#228, "free(): corrupted unsorted chunks"; tests/native/test_c_host.py).
EXIT_GUARD = """

def _finalize_first(name={name!r}):
    \"\"\"Release pythonfmu's interpreter state once, before its double release at exit
    (docs/pythonfmu.md). True when the exit handler is registered.\"\"\"
    import ctypes, os, sys
    if not sys.platform.startswith("linux"):
        return False
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    so = os.path.join(here, "binaries", "linux64", name + ".so")
    try:   # the library that runs this FMU (RTLD_NOLOAD: only if it is loaded)
        lib = ctypes.CDLL(so, mode=os.RTLD_NOLOAD | os.RTLD_NOW)
        fn = ctypes.cast(lib.finalizePythonInterpreter, ctypes.c_void_p)
        atexit = ctypes.CDLL(None)["__cxa_atexit"]
        atexit.argtypes = (ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p)
        return atexit(fn, None, None) == 0
    except (OSError, AttributeError):
        return False


# pythonfmu runs this script again at each instantiation (with fresh locals): register once
_EXIT_GUARD = globals().get("_EXIT_GUARD") or _finalize_first()
"""


def entry_script(what: str, module: str, cls: str, namespace_refs: int = NAMESPACE_REFS,
                 exit_guard: bool = True) -> str:
    """The pythonfmu slave script: the import of the slave class, the namespace guard (see
    NAMESPACE_REFS; ``namespace_refs = 0``: none) and the exit guard (see EXIT_GUARD).
    Without the guards it is the plain script (the tests build it to show their effect)."""
    text = (f'"""pythonfmu entry point of {what}."""\n'
            f"from {module} import {cls}  # noqa: F401\n")
    if namespace_refs:
        text += ("\n# pythonfmu releases one reference to this namespace per instantiation that "
                 "it\n# does not own (PythonFMU#228, docs/pythonfmu.md): keep it alive.\n"
                 f"_NAMESPACE_GUARD = [globals()] * {namespace_refs}\n")
    if exit_guard:
        text += EXIT_GUARD.format(name=cls)
    return text


def stage(role: str, where: Path, namespace_refs: int = NAMESPACE_REFS,
          exit_guard: bool = True) -> Path:
    """Stage what the FMU of ``role`` carries in its resources/ into ``where``: the import
    closure of ``fmus/<role>/slave.py`` as package ``_deburr_<role>`` and the slave script;
    returns the script's path."""
    if role not in ROLES:
        raise BuildError(f"unknown FMU role {role!r}; known: {', '.join(ROLES)}")
    start = FMUS / role / "slave.py"
    if not start.exists():
        raise BuildError(f"fmus/{role}/slave.py is missing")
    name = ROLES[role]
    stage_packages(start, [Package("fmus", FMUS, f"_deburr_{role}")], where, ROLE_REQUIRES)
    script = where / f"deburr_{role}_fmu.py"
    script.write_text(entry_script(f"the deburr {name} FMU", f"_deburr_{role}.{role}.slave", name,
                                   namespace_refs, exit_guard))
    return script


@contextlib.contextmanager
def _staged_slave(script: Path):
    """An instance of the slave class of a staged slave script (pythonfmu's rule: the
    Fmi2Slave subclass of the script with the longest inheritance), imported from the
    staging folder, whose modules leave ``sys.modules`` again on exit."""
    stage_dir = script.parent
    ours = {script.stem} | {p.name for p in stage_dir.iterdir() if p.is_dir()}
    sys.path.insert(0, str(stage_dir))
    try:
        importlib.invalidate_caches()
        module = importlib.import_module(script.stem)
        classes = [c for _, c in inspect.getmembers(module, inspect.isclass)
                   if issubclass(c, Fmi2Slave) and not inspect.isabstract(c)]
        if not classes:
            raise BuildError(f"{script}: no Fmi2Slave class")
        cls = max(classes, key=lambda c: len(inspect.getmro(c)))
        yield cls(instance_name="build", resources=str(stage_dir))
    finally:
        sys.path.remove(str(stage_dir))
        for m in [m for m in sys.modules if m.split(".")[0] in ours]:
            del sys.modules[m]


def _pythonfmu_runtime(model: str) -> dict[str, bytes]:
    """What pythonfmu's builder adds to every FMU besides the model: its own modules (the
    FMU imports them from resources/) and its binaries named after the model, by archive
    name."""
    here = Path(pythonfmu.__file__).parent
    out = {f"resources/pythonfmu/{f.name}": f.read_bytes() for f in here.glob("*.py")}
    binaries = here / "resources" / "binaries"
    for f in binaries.rglob("*"):
        if f.suffix in (".so", ".dll", ".dylib"):
            rel = f.relative_to(binaries)
            out[f"binaries/{rel.parent.as_posix()}/{model}{f.suffix}"] = f.read_bytes()
    return out


def write_fmu(script: Path, dest: Path, documentation: Path | None = None,
              options: dict | None = None, complete=None) -> Path:
    """Write the FMU of the staged slave script ``script`` to ``dest`` (a .fmu path).

    ``resources/`` gets everything in the script's folder; ``documentation``: a readme.md
    for ``documentation/``; ``options``: the CoSimulation capabilities pythonfmu's
    ``to_xml`` takes (e.g. :data:`STATE_OPTIONS`); ``complete(root, slave)``: completes the
    modelDescription of a slave whose ``to_xml`` is pythonfmu's own (the system FMU's)."""
    try:
        with _staged_slave(script) as instance:
            root = instance.to_xml(options or {})
            if complete is not None:
                complete(root, instance)
    except UnitError as exc:
        raise BuildError(f"{script.name}: {exc}") from None
    epoch = source_epoch()
    root.set("guid", "")
    root.set("generationDateAndTime", iso_time(epoch))
    entries = {f"resources/{f.relative_to(script.parent).as_posix()}": f.read_bytes()
               for f in script.parent.rglob("*") if f.is_file() and "__pycache__" not in f.parts}
    entries["resources/slavemodule.txt"] = script.stem.encode()
    entries.update(_pythonfmu_runtime(root.get("modelName")))
    if documentation is not None and documentation.exists():
        entries["documentation/readme.md"] = documentation.read_bytes()
    entries["documentation/platforms.md"] = python_platforms_readme(
        root.get("modelName"), {n.split("/")[1] for n in entries if n.startswith("binaries/")})
    entries.update(bytecode(entries))
    ET.indent(root)
    entries["modelDescription.xml"] = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    entries["modelDescription.xml"] = set_guid(entries["modelDescription.xml"], fmu_guid(entries))
    return write_zip(dest, entries, epoch)


def bytecode(entries: dict[str, bytes]) -> dict[str, bytes]:
    """Checked-hash pycs of every ``resources/**.py`` of an FMU's entries, for this
    interpreter: archive name -> pyc bytes (see the module docstring)."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="deburr_pyc_") as tmp:
        for name, data in sorted(entries.items()):
            if not (name.startswith("resources/") and name.endswith(".py")):
                continue
            src = Path(tmp) / name
            src.parent.mkdir(parents=True, exist_ok=True)
            src.write_bytes(data)
            pyc = Path(importlib.util.cache_from_source(str(src)))
            py_compile.compile(str(src), cfile=str(pyc), dfile=name, doraise=True,
                               invalidation_mode=py_compile.PycInvalidationMode.CHECKED_HASH)
            out[pyc.relative_to(tmp).as_posix()] = pyc.read_bytes()
    return out


def build_fmu(role: str, dest: Path, namespace_refs: int = NAMESPACE_REFS,
              exit_guard: bool = True) -> Path:
    """Build the FMU of ``role`` into the folder ``dest``; returns its path.
    ``namespace_refs`` (the size of the entry script's namespace guard, 0: none) and
    ``exit_guard``: see NAMESPACE_REFS and EXIT_GUARD; only the tests build without them."""
    with tempfile.TemporaryDirectory(prefix=f"deburr_{role}_") as tmp:
        script = stage(role, Path(tmp) / "stage", namespace_refs, exit_guard)
        return write_fmu(script, dest / f"{ROLES[role]}.fmu", FMUS / role / "readme.md",
                         STATE_OPTIONS)


def _bounds(root: ET.Element, slave) -> None:
    """The ``min`` / ``max`` of each Real the slave bounds (``fmi_bounds``: name -> (min,
    max), None for no bound)."""
    for sv in root.find("ModelVariables").findall("ScalarVariable"):
        lo, hi = slave.fmi_bounds.get(sv.get("name"), (None, None))
        real = sv.find("Real")
        for attr, v in (("min", lo), ("max", hi)):
            if real is not None and v is not None:
                real.set(attr, repr(float(v)))


def build_system_fmu(dist: Path, ssp: Path | None = None, out: Path | None = None) -> Path:
    """``dist/DeburringSystem.fmu``: the SSP and our master inside one pythonfmu FMU, with
    the import closure of ``orchestration/master/system_slave.py`` as its packages
    :data:`SYSTEM_PACKAGES` (orchestration/build/bundle.py: the modules of fmus it reaches, the
    parameter records, the start pose's kinematics, become ``_deburr_system_fmus``). ``ssp``
    (default ``dist/DeburringSystem.ssp``): another system to carry (``deburr system -o
    X.fmu``), into ``out``."""
    ssp = ssp or dist / "DeburringSystem.ssp"
    if not ssp.exists():
        raise BuildError(f"{ssp} is missing: build the SSP first")
    with tempfile.TemporaryDirectory(prefix="deburr_system_") as tmp:
        stage_dir = Path(tmp) / "stage"
        stage_packages(ROOT / "orchestration" / "master" / "system_slave.py", SYSTEM_PACKAGES, stage_dir,
                       SYSTEM_REQUIRES)
        (stage_dir / "DeburringSystem.ssp").write_bytes(ssp.read_bytes())
        script = stage_dir / "deburr_system_fmu.py"
        script.write_text(entry_script("the deburr system FMU", "_deburr_system.master.system_slave",
                                       "DeburringSystem"))
        return write_fmu(script, out or dist / "DeburringSystem.fmu",
                         complete=lambda root, slave: _bounds(describe(root, slave), slave))


def build_native_process(dest: Path, cc: list[str] | None = None) -> Path:
    """``dest/ProcessNative.fmu``, the C process FMU (orchestration/build/native.py)."""
    return native_fmus.build_role("process", dest, cc)


def build_native(dest: Path, roles=None, platforms: list[str] | None = None) -> list[Path]:
    """The native FMUs of ``roles`` (default: all), with a binary for each of ``platforms``
    (default: every one) that a compiler here builds (orchestration/build/native.py)."""
    return native_fmus.build_native(dest, roles, platforms)


def build_all(dist: Path = ROOT / "dist", roles=None, native: bool = True,
              platforms: list[str] | None = None) -> list[Path]:
    """Build every FMU (or the given roles) into ``dist/fmus``; with ``native`` (default)
    also the native FMUs of those roles, with their FMI 3.0 twins (``dist/fmi3``) and Model
    Exchange FMUs (orchestration/build/native.py build_twins), each with a binary for each
    of ``platforms`` (default: every one of orchestration/build/platforms.py) that a
    compiler here builds; for every role, the compiled stepping loop too
    (orchestration/build/loop.py)."""
    out = [build_fmu(role, dist / "fmus") for role in roles or ROLES]
    if native:
        out += build_native(dist / "fmus", roles, platforms)
        out += native_fmus.build_twins(dist, roles, platforms)
    if roles is None:
        from .loop import build_loop
        out += build_loop()
    return out
