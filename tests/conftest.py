"""Shared fixtures: the FMUs and system files built once per test run."""
from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

# Ctrl-C as in a terminal, also when the suite itself was started in the background: bash
# starts a background job with SIGINT ignored, Python then keeps it ignored, and every
# process a test starts inherits that (the interruption tests would wait for a stop that
# never comes). A handler is reset at exec: the processes the tests start get Python's own.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


@pytest.fixture(scope="session")
def dist(tmp_path_factory) -> Path:
    """A ``dist`` folder with the four FMUs (built by the real build)."""
    from orchestration.build import fmus as build
    d = tmp_path_factory.mktemp("dist")
    build.build_all(d)
    return d


@pytest.fixture(scope="session")
def dist_system(dist) -> Path:
    """``dist`` plus DeburringSystem.ssp and DeburringSystem.fmu."""
    from orchestration.build import systemfiles as system
    system.build_system(dist)
    return dist


@pytest.fixture(scope="session")
def plain_python(tmp_path_factory) -> Path:
    """The Python of a fresh environment with only this environment's fmpy, numpy and
    scipy: our package is not installed there."""
    import venv
    where = tmp_path_factory.mktemp("plainenv")
    venv.EnvBuilder(with_pip=True, clear=True).create(where)
    py = where / "bin" / "python"
    plain = [f"{p}=={version(p)}" for p in ("fmpy", "numpy", "scipy")]
    subprocess.run([str(py), "-m", "pip", "install", "-q", *plain], check=True, timeout=900,
                   capture_output=True)
    return py


#: the system file (in dist/) of the tests that hold, kill or interrupt runs of the cell
#: (studies, interruptions): DeburringSystem.ssp, or the one named by the environment
#: variable DEBURR_TEST_SYSTEM, e.g. DeburringSystemNative.ssp (the all-native cell, whose
#: runs are many times faster: these tests hold at any speed of a run)
CELL_SYSTEM = os.environ.get("DEBURR_TEST_SYSTEM") or "DeburringSystem.ssp"


@pytest.fixture(scope="session")
def cell_system() -> str:
    """:data:`CELL_SYSTEM` (conftest modules are not importable by name)."""
    return CELL_SYSTEM


@pytest.fixture(scope="session")
def gate_fmu(tmp_path_factory):
    """(the Gate FMU, the root of its channels' folders), built once (tests/gates.py)."""
    from gates import build_gate_fmu
    root = tmp_path_factory.mktemp("gate_channels")
    return build_gate_fmu(tmp_path_factory.mktemp("gate_fmu"), root), root


_CHANNELS = itertools.count(1)


@pytest.fixture
def gate(gate_fmu):
    """``gate()``: a new closed gate (:class:`gates.Gate`) with a channel of its own. Every
    gate of the test is opened when it ends, so that no run stays held after it (a study's
    case runners outlive a test)."""
    from gates import Gate
    made = []

    def make():
        made.append(Gate(gate_fmu[1], next(_CHANNELS)))
        return made[-1]
    yield make
    for g in made:
        g.open()


# pythonfmu 0.7.0 leaves the interpreter's teardown fragile: a faulty FMU that raised
# (its fatal path releases objects twice, tests/faults) or its binary's own state release
# at exit (orchestration/build/fmus.py, EXIT_GUARD) can abort the process *after* the last test
# ("corrupted double-linked list"), turning a green run red at random. The test process
# therefore ends without the interpreter's teardown, with pytest's own exit status, once
# everything is reported (the benchmark's child processes end the same way).
_EXIT_STATUS = []


def pytest_sessionfinish(session, exitstatus):
    _EXIT_STATUS.append(int(exitstatus))


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    if _EXIT_STATUS and not hasattr(config, "workerinput"):
        import os
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_EXIT_STATUS[-1])
