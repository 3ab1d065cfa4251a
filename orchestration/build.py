"""Build the FMUs: ``deburr build`` -> ``dist/fmus/<Name>.fmu``.

Each FMU carries its own copy of the part of the ``fmus`` tree it needs, under a
package name of its own (``_deburr_plant``, ``_deburr_controller``, ...): pythonfmu FMUs
share ``sys.modules`` in one process (../shared/FACTS.md), so two FMUs must never
import a module of the same name. The slave script pythonfmu loads is a one-line
``deburr_<role>_fmu.py`` importing the slave class from that package.

pythonfmu writes no units, no UnitDefinitions and no ModelStructure/InitialUnknowns;
:func:`complete_model_description` adds them (units come from the slave's
``fmi_units``), and rewrites start values with full double precision.

Each FMU also carries the bytecode of its Python files for the interpreter that built it
(``__pycache__/*.cpython-3XX.pyc``, PEP 552 checked-hash pycs, :func:`bytecode`): a host
extracts an FMU into a fresh folder, often with ``PYTHONDONTWRITEBYTECODE`` set, so
without them every run compiled the sources again (65 ms of a run's 270 ms start-up
here). Python reads such a pyc only if its version tag matches and the source's hash is
the one recorded (an edited source is compiled again); another Python version ignores it.
"""
from __future__ import annotations

import importlib
import importlib.util
import py_compile
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from . import native as native_fmus
from .native import NATIVE_CFLAGS, find_c_compiler, fmi2_headers  # noqa: F401

ROOT = Path(__file__).resolve().parent.parent
FMUS = ROOT / "fmus"

#: role -> (model name, sub-packages of fmus/ bundled into the FMU)
ROLES: dict[str, tuple[str, tuple[str, ...]]] = {
    "plant": ("Plant", ("plant",)),
    "process": ("Process", ("process",)),
    "trajectory": ("Trajectory", ("trajectory",)),
    "controller": ("Controller", ("controller", "plant", "process")),
}

#: SI base-unit exponents of the symbols our unit strings are made of
_SYMBOLS: dict[str, dict[str, int]] = {
    "m": {"m": 1}, "s": {"s": 1}, "kg": {"kg": 1}, "rad": {"rad": 1}, "K": {"K": 1},
    "A": {"A": 1}, "mol": {"mol": 1}, "cd": {"cd": 1},
    "N": {"kg": 1, "m": 1, "s": -2}, "Hz": {"s": -1}, "J": {"kg": 1, "m": 2, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3}, "Pa": {"kg": 1, "m": -1, "s": -2},
}


def unit_exponents(unit: str) -> dict[str, int]:
    """Base-unit exponents of a unit string such as ``N.m``, ``kg/m``, ``N.s/m3``,
    ``1/(m2.s4)`` (products with '.', one '/', integer exponents after a symbol)."""
    import re
    num, _, den = unit.partition("/")
    out: dict[str, int] = {}
    for part, sign in ((num, 1), (den.strip("()"), -1)):
        for tok in filter(None, part.split(".")):
            if tok == "1":
                continue
            m = re.fullmatch(r"([A-Za-z]+?)(-?\d+)?", tok)
            if not m or m.group(1) not in _SYMBOLS:
                raise BuildError(f"unit {unit!r}: unknown symbol {tok!r}")
            e = int(m.group(2) or 1) * sign
            for b, x in _SYMBOLS[m.group(1)].items():
                out[b] = out.get(b, 0) + x * e
    return {b: x for b, x in out.items() if x}


class _Units(dict):
    def __missing__(self, unit):
        self[unit] = unit_exponents(unit)
        return self[unit]


UNITS = _Units()
DIMENSIONLESS = {"1", ""}


class BuildError(Exception):
    """The build failed; the message names what is wrong."""


#: pythonfmu 0.7.0's loader (``findClass`` in its binary) imports the slave script module
#: and then ``Py_DECREF``s the module's namespace dict, a *borrowed* reference
#: (``PyModule_GetDict``): every instantiation drops one reference it does not own
#: (measured: the namespace's reference count falls by one per instantiation; the plain
#: one-line script's namespace is at 0, freed while its module still uses it, after the
#: first). Then the second instantiation in a process, or the interpreter's teardown, uses
#: freed memory ("module has no attribute", segmentation fault). The entry script therefore
#: holds this many extra references to its own namespace. (It is not what aborts a C host
#: at exit: that is EXIT_GUARD's bug; tests/native/test_c_host.py shows both.)
NAMESPACE_REFS = 100_000


def stage(role: str, where: Path, namespace_refs: int = NAMESPACE_REFS,
          exit_guard: bool = True) -> Path:
    """Copy the code one FMU needs into ``where``; return the slave script path."""
    name, subpackages = ROLES[role]
    pkg = where / f"_deburr_{role}"
    pkg.mkdir(parents=True)
    for f in ("__init__.py", "params.py", "slavebase.py"):
        shutil.copy2(FMUS / f, pkg / f)
    for sub in subpackages:
        (pkg / sub).mkdir()
        for f in sorted((FMUS / sub).glob("*.py")):
            shutil.copy2(f, pkg / sub / f.name)
        for f in sorted((FMUS / sub).glob("*.md")):
            shutil.copy2(f, pkg / sub / f.name)
    script = where / f"deburr_{role}_fmu.py"
    script.write_text(entry_script(f"the deburr {name} FMU", f"_deburr_{role}.{role}.slave", name,
                                   namespace_refs, exit_guard))
    return script


#: pythonfmu 0.7.0's binary keeps the interpreter state in a global ``std::shared_ptr``
#: that it releases twice when the process exits: first its C++ static destructor (an
#: exit handler registered when the library is loaded), then its ELF destructor
#: ``finalizePythonInterpreter()`` assigns ``nullptr`` to the destroyed pointer and so
#: decrements the use count inside the freed block. Under a C host that block lies in
#: glibc's unsorted bin after the interpreter's teardown, the decrement corrupts its link,
#: and the next ``free`` aborts ("free(): corrupted unsorted chunks", status 134; with numpy
#: it is libgfortran's own destructor, when stdout is not a regular file). The library is
#: never unloaded before exit (it has STB_GNU_UNIQUE symbols, so dlclose keeps it), so the
#: entry script registers an exit handler, after the library's own, that calls the
#: library's exported ``finalizePythonInterpreter()`` first: it releases the state once,
#: finalizing the interpreter the library started, and leaves a null pointer behind, which
#: the two later releases leave alone. Linux only (the binaries we ship otherwise: win64).
EXIT_GUARD = """

def _finalize_first(name={name!r}):
    \"\"\"Release pythonfmu's interpreter state once, before its double release at exit
    (orchestration/build.py, EXIT_GUARD). True when the exit handler is registered.\"\"\"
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
        text += ("\n# pythonfmu 0.7.0 releases one reference to this namespace per instantiation "
                 "that\n# it does not own (orchestration/build.py, NAMESPACE_REFS): keep it alive.\n"
                 f"_NAMESPACE_GUARD = [globals()] * {namespace_refs}\n")
    if exit_guard:
        text += EXIT_GUARD.format(name=cls)
    return text


def _staged_instance(stage_dir: Path, package: str, module: str, cls: str):
    """An instance of a staged slave class (for its units and dependencies), imported from
    the staging folder and removed from ``sys.modules`` again."""
    sys.path.insert(0, str(stage_dir))
    try:
        mod = importlib.import_module(f"{package}.{module}")
        return getattr(mod, cls)(instance_name="build", resources=str(stage_dir))
    finally:
        sys.path.remove(str(stage_dir))
        for m in [m for m in sys.modules if m.startswith(package) or
                  m == f"deburr_{package[len('_deburr_'):]}_fmu"]:
            del sys.modules[m]


def build_fmu(role: str, dest: Path, namespace_refs: int = NAMESPACE_REFS,
              exit_guard: bool = True) -> Path:
    """Build one FMU into ``dest``; returns the FMU path. ``namespace_refs`` (the size of
    the entry script's namespace guard, 0: none) and ``exit_guard``: see NAMESPACE_REFS and
    EXIT_GUARD; only the tests build FMUs without them."""
    from pythonfmu.builder import FmuBuilder

    if role not in ROLES:
        raise BuildError(f"unknown FMU role {role!r}; known: {', '.join(ROLES)}")
    name = ROLES[role][0]
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"deburr_{role}_") as tmp:
        tmp = Path(tmp)
        script = stage(role, tmp / "stage", namespace_refs, exit_guard)
        docs = tmp / "doc"
        docs.mkdir()
        readme = FMUS / role / "readme.md"
        if readme.exists():
            shutil.copy2(readme, docs / "readme.md")
        fmu = FmuBuilder.build_FMU(script, dest=dest / f"{name}.fmu",
                                   project_files=[script.parent / f"_deburr_{role}"],
                                   documentation_folder=docs,
                                   canGetAndSetFMUstate=True, canSerializeFMUstate=True)
        instance = _staged_instance(script.parent, f"_deburr_{role}", f"{role}.slave", name)
    complete_model_description(Path(fmu), instance)
    return Path(fmu)


def complete_model_description(fmu: Path, instance) -> None:
    """Add units, UnitDefinitions and InitialUnknowns; full-precision start values."""
    with zipfile.ZipFile(fmu) as z:
        entries = {i.filename: z.read(i.filename) for i in z.infolist()}
    root = ET.fromstring(entries["modelDescription.xml"])
    root.set("description", (type(instance).__doc__ or "").strip().splitlines()[0])
    used = set()
    variables = root.find("ModelVariables").findall("ScalarVariable")
    for sv in variables:
        real = sv.find("Real")
        if real is None:
            continue
        unit = instance.fmi_units.get(sv.get("name"))
        if unit and unit not in DIMENSIONLESS:
            try:
                UNITS[unit]
            except BuildError as exc:
                raise BuildError(f"variable {sv.get('name')}: {exc}") from None
            real.set("unit", unit)
            used.add(unit)
        if real.get("start") is not None:
            vr = int(sv.get("valueReference"))
            real.set("start", repr(float(instance.vars[vr].getter())))
    if used:
        ud = ET.Element("UnitDefinitions")
        for u in sorted(used):
            e = ET.SubElement(ud, "Unit", name=u)
            ET.SubElement(e, "BaseUnit", {k: str(v) for k, v in UNITS[u].items()})
        children = list(root)
        pos = [i for i, c in enumerate(children) if c.tag == "CoSimulation"][0] + 1
        root.insert(pos, ud)
    structure = root.find("ModelStructure")
    inputs = [str(i) for i, sv in enumerate(variables, start=1) if sv.get("causality") == "input"]
    outputs = structure.find("Outputs")
    for u in (outputs.findall("Unknown") if outputs is not None else []):
        name = variables[int(u.get("index")) - 1].get("name")
        u.set("dependencies", " ".join(inputs) if instance.fmi_feedthrough.get(name) else "")
    for old in structure.findall("InitialUnknowns"):
        structure.remove(old)
    unknowns = []
    for i, sv in enumerate(variables, start=1):
        causality = sv.get("causality")
        initial = sv.get("initial")
        if (causality == "output" and initial in (None, "calculated", "approx")) or \
                causality == "calculatedParameter":
            unknowns.append(i)
    if unknowns:
        iu = ET.SubElement(structure, "InitialUnknowns")
        for i in unknowns:
            ET.SubElement(iu, "Unknown", index=str(i))
    ET.indent(root)
    entries["modelDescription.xml"] = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
    entries.update(bytecode(entries))
    tmp = fmu.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for n, data in entries.items():
            z.writestr(n, data)
    tmp.replace(fmu)


def bytecode(entries: dict[str, bytes]) -> dict[str, bytes]:
    """Checked-hash pycs of every ``resources/**.py`` of an FMU's entries, for this
    interpreter: archive name -> pyc bytes (see the module docstring)."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="deburr_pyc_") as tmp:
        for name, data in entries.items():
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


SYSTEM_MODULES = ("__init__.py", "master.py", "ssp.py", "recorder.py", "system_slave.py")


def build_system_fmu(dist: Path) -> Path:
    """``dist/DeburringSystem.fmu``: the SSP and our master inside one pythonfmu FMU."""
    from pythonfmu.builder import FmuBuilder
    ssp = dist / "DeburringSystem.ssp"
    if not ssp.exists():
        raise BuildError(f"{ssp} is missing: build the SSP first")
    with tempfile.TemporaryDirectory(prefix="deburr_system_") as tmp:
        tmp = Path(tmp)
        stage_dir = tmp / "stage"
        pkg = stage_dir / "_deburr_system"
        pkg.mkdir(parents=True)
        for f in SYSTEM_MODULES:
            shutil.copy2(ROOT / "orchestration" / f, pkg / f)
        shutil.copy2(ssp, stage_dir / "DeburringSystem.ssp")
        script = stage_dir / "deburr_system_fmu.py"
        script.write_text(entry_script("the deburr system FMU", "_deburr_system.system_slave",
                                       "DeburringSystem"))
        fmu = FmuBuilder.build_FMU(script, dest=dist / "DeburringSystem.fmu",
                                   project_files=[pkg, stage_dir / "DeburringSystem.ssp"])
        instance = _staged_instance(stage_dir, "_deburr_system", "system_slave", "DeburringSystem")
    complete_model_description(Path(fmu), instance)
    return Path(fmu)


def build_native_process(dest: Path, cc: list[str] | None = None) -> Path:
    """``dest/ProcessNative.fmu``, the C process FMU (orchestration/native.py)."""
    return native_fmus.build_role("process", dest, cc)


def build_native(dest: Path, roles=None) -> list[Path]:
    """The native FMUs of ``roles`` (default: all) if a C compiler is found
    (orchestration/native.py)."""
    return native_fmus.build_native(dest, roles)


def build_all(dist: Path = ROOT / "dist", roles=None, native: bool = True) -> list[Path]:
    """Build every FMU (or the given roles) into ``dist/fmus``; with ``native`` (default)
    also the native FMUs of those roles when a C compiler is found."""
    out = []
    for role in roles or ROLES:
        if not (FMUS / role / "slave.py").exists():
            raise BuildError(f"fmus/{role}/slave.py is missing")
        out.append(build_fmu(role, dist / "fmus"))
    if native:
        out += build_native(dist / "fmus", roles)
    return out
