"""Small purpose-made FMUs for the fault tests, built with pythonfmu into temporary folders
(never shipped in dist/).

``Fault`` FMUs are plain pythonfmu slaves (not our DeburrSlave base: they stand for an FMU
from another vendor, which guards nothing). Interface:

* parameters ``mode`` (Integer, one of :data:`MODES`), ``fail_at`` (s: the fault starts at the
  first step with t >= fail_at), ``k`` (gain);
* input ``u``; outputs ``y = k * x`` (state, no feedthrough), ``count`` (Integer, number of
  steps taken) and, with ``feedthrough=True``, ``z = u`` (direct feedthrough: the output of
  this variant depends on the input).

The first-order state ``x`` follows ``u`` (x' = u - x, explicit Euler on the step).

Each instance writes its life cycle (``<instance> instantiated|initialized|terminated``) to
the file named by the environment variable ``DEBURR_FAULT_LOG``, so a test sees whether the
master terminated it, independently of the master's own account (pythonfmu calls no Python
code when an instance is freed: the fmi_calls fixture sees fmi2FreeInstance in fmpy). An
instance that starts to hang (modes ``hang``, a busy loop, and ``hang_sleep``) writes
``<instance> hanging`` first: the test then knows the run hangs in that step. A hang that
nothing stops ends after :data:`HANG_LIMIT` seconds with an exception, so that a broken test
fails instead of holding the test run for ever.
"""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

#: fault modes of the Fault FMUs
MODES = {"ok": 0, "raise": 1, "discard": 2, "nan": 3, "inf": 4, "hang": 5, "init_raise": 6,
         "error": 7, "hang_sleep": 8}
#: seconds after which a hanging Fault FMU gives up (far beyond any step timeout tested)
HANG_LIMIT = 120.0

_TEMPLATE = '''"""Faulty test FMU {cls} (deburr fault tests; not shipped)."""
import math
import os
import time

from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Real, Integer
from pythonfmu.enums import Fmi2Status

MARK = {mark!r}
HANG_LIMIT = {hang_limit!r}


class {cls}(Fmi2Slave):
    """Faulty test FMU: a first-order lag whose step fails on demand."""

    author = "deburr fault tests"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = 0.0
        self.x = 0.0
        self.y = 0.0
        self.z = 0.0
        self.count = 0
        self.mode = 0
        self.fail_at = 0.0
        self.k = 1.0
        self.register_variable(Integer("mode", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed))
        self.register_variable(Real("fail_at", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("k", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Integer("count", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete))
        if {feedthrough!r}:
            self.register_variable(Real("z", causality=Fmi2Causality.output,
                                        getter=lambda: self.u))
        self._event("instantiated")

    def _event(self, what):
        path = os.environ.get("DEBURR_FAULT_LOG")
        if path and self.instance_name != "build":
            with open(path, "a") as f:
                f.write(f"{{self.instance_name}} {{what}}\\n")

    def exit_initialization_mode(self):
        if self.mode == 6:
            raise RuntimeError("injected fault in exitInitializationMode")
        self.y = self.k * self.x
        self._event("initialized")

    def do_step(self, t, h):
        if self.mode and t >= self.fail_at - 1e-12:
            if self.mode == 1:
                raise RuntimeError(f"injected fault: the model raised at t = {{t!r}}")
            if self.mode == 2:
                self.log(f"injected fault: step from t = {{t!r}} discarded", Fmi2Status.warning)
                return False
            if self.mode == 7:
                self.log(f"injected fault: error at t = {{t!r}}", Fmi2Status.error)
                return False
            if self.mode in (5, 8):
                self._event("hanging")
                deadline = time.monotonic() + HANG_LIMIT
                while time.monotonic() < deadline:
                    if self.mode == 8:
                        time.sleep(HANG_LIMIT)
                raise RuntimeError(f"injected hang at t = {{t!r}}: nothing stopped it in "
                                   f"{{HANG_LIMIT:g}} s")
        self.x += h * (self.u - self.x)
        self.y = self.k * self.x
        if self.mode == 3 and t >= self.fail_at - 1e-12:
            self.y = math.nan
        if self.mode == 4 and t >= self.fail_at - 1e-12:
            self.y = math.inf
        self.count += 1
        return True

    def terminate(self):
        self._event("terminated")


# pythonfmu 0.7.0 releases one reference to this namespace per instantiation that it does
# not own (orchestration/build/fmus.py, NAMESPACE_REFS): keep it alive.
_NAMESPACE_GUARD = [globals()] * 100_000
'''


def build_fault_fmu(dest: Path, cls: str, module: str | None = None, feedthrough: bool = False,
                    mark: str = "") -> Path:
    """Build the Fault FMU class ``cls`` (slave script module ``module``, default
    ``fault_<cls lower>``) into ``dest/<cls>.fmu``."""
    from pythonfmu.builder import FmuBuilder
    module = module or f"fault_{cls.lower()}"
    stage = dest / f"stage_{cls}_{module}"
    if stage.exists():
        shutil.rmtree(stage)
    stage.mkdir(parents=True)
    script = stage / f"{module}.py"
    script.write_text(_TEMPLATE.format(cls=cls, feedthrough=feedthrough, mark=mark,
                                   hang_limit=HANG_LIMIT))
    out = FmuBuilder.build_FMU(script, dest=dest / f"{cls}.fmu")
    for m in [m for m in sys.modules if m == module]:
        del sys.modules[m]
    return Path(out)


def build_native_fmu(dest: Path) -> Path | None:
    """``dest/NativeFault.fmu``: the hooks of ``native_fault/`` (fmus/native/role.h) on the
    product's FMI layer, built as the native roles are; its doStep returns fmi2Error from
    ``fail_at`` on. None without a C compiler (or off Linux)."""
    from orchestration.build import native
    if native.find_c_compiler() is None or not sys.platform.startswith("linux"):
        return None
    return native.build_folder(Path(__file__).with_name("native_fault"), "NativeFault", dest,
                               platforms=[native.host_platform()])


def lifecycle(log: Path) -> dict[str, list[str]]:
    """The events of each instance in a DEBURR_FAULT_LOG file (steps left out)."""
    out: dict[str, list[str]] = {}
    if not log.exists():
        return out
    for line in log.read_text().splitlines():
        name, what = line.split(" ", 1)
        out.setdefault(name, [])
        if what != "step":
            out[name].append(what)
    return out


def with_env(**kw):
    env = dict(os.environ)
    env.update({k: str(v) for k, v in kw.items()})
    return env
