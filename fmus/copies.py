"""How many copies of an FMU's binary a process holds, and the warning when it holds many.

A host that extracts an FMU afresh for each run (``fmpy.simulate_fmu("X.fmu")`` in a loop)
loads its binary from a new folder each time; pythonfmu's binary is never unloaded, so the
copies add up until the process exits (docs/pythonfmu.md: many runs in one process).
"""
from __future__ import annotations

import os
import sys
import types
import warnings

from pythonfmu.enums import Fmi2Status

#: this many copies of one FMU's binary in a process: a host extracts the FMU afresh per run
MANY_COPIES = 20
#: the sys.modules entry holding the models reported already: once per process, though each
#: FMU imports this module under a package name of its own, and a host may import it again
_REGISTRY = "_deburr_copies_reported"


def _reported() -> set:
    """The model names whose many copies were reported in this process."""
    registry = sys.modules.get(_REGISTRY)
    if registry is None:
        registry = sys.modules[_REGISTRY] = types.ModuleType(_REGISTRY, _reported.__doc__)
        registry.models = set()
    return registry.models


def loaded_copies(model_name: str) -> int:
    """How many copies of ``binaries/linux64/<model_name>.so`` this process has mapped, one
    per folder an FMU of that name was extracted to (``/proc/self/maps``; 0 elsewhere)."""
    suffix = f"/binaries/linux64/{model_name}.so"
    paths = set()
    try:
        with open("/proc/self/maps") as f:
            for line in f:       # address perms offset device inode path [(deleted)]
                line = line.rstrip("\n").removesuffix(" (deleted)")
                if line.endswith(suffix):
                    paths.add(line.split(None, 5)[5])
    except OSError:
        return 0
    return len(paths)


def copies_warning(model_name: str) -> str | None:
    """Once per process and model, when it holds :data:`MANY_COPIES` or more copies of the
    model's binary: the warning that says so and the way around (docs/pythonfmu.md)."""
    if model_name in _reported():
        return None
    n = loaded_copies(model_name)
    if n < MANY_COPIES:
        return None
    _reported().add(model_name)
    return (f"{n} copies of {model_name}.so are loaded in this process, one per folder "
            f"{model_name}.fmu was extracted to; pythonfmu's binary is never unloaded, so "
            "each fresh extraction keeps its memory maps until the process exits (the kernel "
            "allows about 65,000). To run the FMU many times in one process, extract it once "
            f"and simulate the folder: fmpy.simulate_fmu(fmpy.extract('{model_name}.fmu'), ...) "
            "(docs/pythonfmu.md: many runs in one process)")


def report_many_copies(slave) -> None:
    """Say :func:`copies_warning` of the slave's model (once) through the FMI logger, which
    pythonfmu passes on only with debug logging on, and as a Python ``RuntimeWarning``,
    which a Python host (the FMU runs in its interpreter) shows without it. Only for a
    slave run by its FMU's binary (not one a build instantiates from its sources)."""
    name = type(slave).__name__
    if not (slave.resources and os.path.exists(os.path.join(
            os.path.dirname(slave.resources), "binaries", "linux64", f"{name}.so"))):
        return
    warning = copies_warning(name)
    if warning:
        slave.log(f"{name} '{slave.instance_name}': {warning}", Fmi2Status.warning)
        warnings.warn(warning, RuntimeWarning, stacklevel=2)
