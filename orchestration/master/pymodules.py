"""The Python modules pythonfmu FMUs bring, and the check that no two of them collide:
all FMUs in one process share ``sys.modules``, so two different modules of the same name
would make the second FMU run the first one's code (or fail)."""
from __future__ import annotations

import zipfile
from pathlib import Path

#: Python modules brought by the pythonfmu FMUs instantiated in this process so far:
#: module name -> (fingerprint, "component (FMU file)")
_LOADED: dict[str, tuple[tuple, str]] = {}


def py_modules(path: Path) -> dict[str, tuple]:
    """Top-level Python modules a pythonfmu FMU puts on ``sys.path`` (its resources/
    folder): module name -> fingerprint (names, sizes and CRCs of the module's files).
    Empty for an FMU that is not a pythonfmu one."""
    with zipfile.ZipFile(path) as z:
        infos = z.infolist()
    if not any(i.filename == "resources/slavemodule.txt" for i in infos):
        return {}
    mods: dict[str, list] = {}
    for i in infos:
        n = i.filename
        if not n.startswith("resources/") or n.startswith("resources/pythonfmu/"):
            continue
        rest = n[len("resources/"):]
        top = rest.split("/")[0]
        if "__pycache__" in rest.split("/"):
            # bytecode of the .py files, whose own fingerprints cover it; not compared, as
            # marshal's output for the same source can differ between builds (CPython
            # gh-78274: references flagged by refcount)
            continue
        if rest.endswith(".py") or "/" in rest:
            mod = top[:-3] if top.endswith(".py") and "/" not in rest else top
            mods.setdefault(mod, []).append((rest, i.file_size, i.CRC))
    return {m: tuple(sorted(v)) for m, v in mods.items()}


def collisions(components: dict[str, Path]) -> list[str]:
    """Problems of the FMUs ``components`` (component name -> FMU file): two bringing
    different Python modules of the same name, within the system or against the modules
    FMUs already loaded into this process. The same module (same files) twice is fine: it
    is the same code."""
    seen, problems = {}, []
    for name, path in components.items():
        for mod, fp in py_modules(path).items():
            where = f"{name} ({path.name})"
            if mod in seen and seen[mod][0] != fp:
                problems.append(f"components {seen[mod][1]} and {where} both bring a Python "
                                f"module named {mod!r} with different code: in one process the "
                                "second would run the first's code")
            elif mod in _LOADED and _LOADED[mod][0] != fp:
                problems.append(f"component {where} brings a Python module named {mod!r} that "
                                f"differs from the one {_LOADED[mod][1]} already loaded into "
                                "this process: it would run the earlier code")
            seen.setdefault(mod, (fp, where))
    return problems


def loaded(name: str, path: Path) -> None:
    """Note that component ``name`` (FMU file ``path``) is instantiated in this process."""
    for mod, fp in py_modules(path).items():
        _LOADED.setdefault(mod, (fp, f"{name} ({path.name})"))
