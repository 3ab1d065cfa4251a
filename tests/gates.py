"""A gate: a small test FMU that holds a run at a given simulated time until the test lets it
pass, so that a test acts on a run (kills its process, interrupts it, lets a timeout run out)
while the run is known to be inside a step, whatever the speed of the machine.

The Gate FMU (pythonfmu, built into a temporary folder, never shipped) has no input, one
output ``passed`` (Integer: 1 once it has let the run pass) and three parameters:

* ``channel`` (Integer): its folder is ``<root>/<channel>``, ``root`` being fixed when the FMU
  is built. A parameter rather than an environment variable, so that the runs of a study,
  in processes started by Dask workers, find the folder of the test that started them;
* ``at`` (s): at its first step with t >= at it holds the run;
* ``limit`` (s, default :data:`HOLD_LIMIT`): how long it holds a run at most.

A run passes if the folder holds a file ``open`` or if it takes a ticket (deletes one file
``ticket-*``: each ticket lets one run pass). Otherwise the gate holds it: it creates the file
``held-<pid>-*`` in its folder (``pid``: the process running the FMU, e.g. a study's case
runner) and polls every 10 ms until the run may pass. Each run that passed leaves a file
``passed-<pid>-*`` (a held one: its ``held-`` file renamed). A gate left closed for
``limit`` seconds refuses the step (fmi2Discard) with a message saying so: a broken test fails
loudly instead of holding a run for ever.

:class:`Gate` is the test's side; :func:`gated_system` adds a gate to a system file.
"""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

#: seconds a gate holds a run at most by default (far beyond any test's action on a held run)
HOLD_LIMIT = 120.0
#: name of the gate's slave module: unique, as every FMU module in a process must be
MODULE = "deburr_test_gate"

_TEMPLATE = '''"""Gate test FMU (deburr tests; not shipped): holds the run at t >= at."""
import os
import tempfile
import time

from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Real, Integer
from pythonfmu.enums import Fmi2Status

ROOT = {root!r}
HOLD_LIMIT = {limit!r}


class Gate(Fmi2Slave):
    """Holds the run at its first step with t >= at until its folder is opened."""

    author = "deburr tests"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.channel = 0
        self.at = 0.0
        self.limit = HOLD_LIMIT
        self.passed = 0
        self.register_variable(Integer("channel", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed))
        self.register_variable(Real("at", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("limit", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Integer("passed", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete))

    def _may_pass(self, folder):
        if os.path.exists(os.path.join(folder, "open")):
            return True
        for name in sorted(os.listdir(folder)):
            if name.startswith("ticket-"):
                try:
                    os.unlink(os.path.join(folder, name))   # one process wins each ticket
                    return True
                except FileNotFoundError:
                    continue
        return False

    def do_step(self, t, h):
        if self.passed or t < self.at - 1e-12:
            return True
        folder = os.path.join(ROOT, str(self.channel))
        if self._may_pass(folder):
            os.close(tempfile.mkstemp(prefix=f"passed-{{os.getpid()}}-", dir=folder)[0])
        else:
            fd, held = tempfile.mkstemp(prefix=f"held-{{os.getpid()}}-", dir=folder)
            os.close(fd)
            deadline = time.monotonic() + self.limit
            while not self._may_pass(folder):
                if time.monotonic() > deadline:
                    self.log(f"gate {{self.channel}} held the run at t = {{t!r}} s for "
                             f"{{self.limit:g}} s: the test never released it",
                             Fmi2Status.error)
                    return False
                time.sleep(0.01)
            os.replace(held, os.path.join(folder, "passed-" + os.path.basename(held)[5:]))
        self.passed = 1
        return True


# pythonfmu 0.7.0 releases one reference to this namespace per instantiation that it does
# not own (orchestration/build/fmus.py, NAMESPACE_REFS): keep it alive.
_NAMESPACE_GUARD = [globals()] * 100_000
'''


def build_gate_fmu(dest: Path, root: Path) -> Path:
    """Build the Gate FMU into ``dest/Gate.fmu``, its channels' folders under ``root``."""
    from pythonfmu.builder import FmuBuilder
    stage = dest / "stage_gate"
    if stage.exists():
        shutil.rmtree(stage)
    stage.mkdir(parents=True)
    script = stage / f"{MODULE}.py"
    script.write_text(_TEMPLATE.format(root=str(root), limit=HOLD_LIMIT))
    out = FmuBuilder.build_FMU(script, dest=dest / "Gate.fmu")
    sys.modules.pop(MODULE, None)
    return Path(out)


class Gate:
    """The test's side of one gate channel: its folder, the runs held there, releasing them."""

    def __init__(self, root: Path, channel: int):
        self.channel = channel
        self.folder = Path(root) / str(channel)
        self.folder.mkdir(parents=True)

    def params(self, at: float, limit: float = HOLD_LIMIT) -> dict:
        """The Gate component's parameter values: hold at the first step with t >= ``at``,
        for ``limit`` seconds at most."""
        return {"channel": self.channel, "at": float(at), "limit": float(limit)}

    def held(self) -> list[int]:
        """The processes whose run the gate holds now (one pid per run held)."""
        return [int(p.name.split("-")[1]) for p in sorted(self.folder.glob("held-*"))]

    def passed(self) -> int:
        """How many runs the gate has let pass."""
        return len(list(self.folder.glob("passed-*")))

    def wait_held(self, n: int = 1, proc=None, limit: float = HOLD_LIMIT) -> list[int]:
        """Wait until the gate holds ``n`` runs; their pids. ``proc``: the process running
        them (a Popen), which must not end meanwhile."""
        deadline = time.monotonic() + limit
        while time.monotonic() < deadline:
            pids = self.held()
            if len(pids) >= n:
                return pids
            if proc is not None and proc.poll() is not None:
                raise AssertionError(f"the run ended before the gate held it: "
                                     f"{proc.communicate()}")
            time.sleep(0.01)
        raise AssertionError(f"gate {self.channel} held {len(self.held())} of {n} runs "
                             f"after {limit:g} s")

    def tickets(self, n: int) -> None:
        """Let ``n`` more runs pass, one each."""
        for _ in range(n):
            fd, _ = tempfile.mkstemp(prefix="ticket-", dir=self.folder)
            os.close(fd)

    def open(self) -> None:
        """Let every run pass, those held and those to come."""
        (self.folder / "open").touch()


def gated_system(ssp: Path, out: Path, gate_fmu: Path, params: dict, work: Path) -> Path:
    """``out``: the system file ``ssp`` with a component ``Gate`` (the Gate FMU with the
    parameter values ``params``, see :meth:`Gate.params`) added; it has no inputs and nothing
    reads its output, so the other components run as in ``ssp``. ``work``: a scratch folder."""
    from orchestration.ssp import ssd as S
    spec = S.read_ssp(ssp, work)
    fmus = {c.name: spec.path / c.source for c in spec.components}
    spec.components.append(S.ComponentSpec(name="Gate", source="resources/Gate.fmu",
                                           parameters=dict(params)))
    fmus["Gate"] = gate_fmu
    return S.write_ssp(spec, fmus, out)
