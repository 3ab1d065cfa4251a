"""FMUs in a plain C host (tests/native/host.c: dlopen, fmi2Instantiate, set inputs,
fmi2DoStep, get outputs, free, dlclose, exit).

* ProcessNative runs there with no Python at all (empty environment, no libpython mapped)
  and gives what the Python Process FMU gives in fmpy.
* Our Python FMUs run there with libpython preloaded (LD_PRELOAD), PYTHONHOME set to its
  Python and PYTHONPATH to the site-packages with numpy and scipy, and the host exits
  with status 0.
* Without the guards they do not: pythonfmu 0.7.0 releases its interpreter state twice
  at process exit, which aborts the host ("free(): corrupted unsorted chunks"). The plain
  pythonfmu script aborts; the namespace guard alone (NAMESPACE_REFS) does not help; the
  exit guard (EXIT_GUARD, orchestration/build/fmus.py) removes the abort.
* The namespace over-release, measured in a Python host: the namespace's reference count
  falls by one per instantiation (plain script: 0 after the first).
"""
from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description
from native_drive import INPUTS, rel_diff, run
from native_host import run_host, unpack

from orchestration.build import fmus as build

H = 1e-3
N = 300
#: inputs a + b t: the tool enters the straight edge (x1 crosses L = 0.85 m at t = 0.2 s)
#: while moving along it across burr sections 1 and 2 (x2 from -0.11 m at 0.1 m/s), stamped
#: with its time t_x = t
RAMP = {"x_tip[1]": (0.8498, 1e-3), "x_tip[2]": (-0.11, 0.1), "v_tip[1]": (1e-3, 0.0),
        "v_tip[2]": (0.1, 0.0), "t_x": (0.0, 1.0)}


def _vrs(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def _csv(text):
    return np.array([[float(x) for x in line.split(",")] for line in text.splitlines()])


def test_native_fmu_runs_in_a_plain_c_host_without_python(c_host, native_fmu, python_fmu,
                                                          unpacked):
    md = read_model_description(str(native_fmu))
    vr = _vrs(md)
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    p = run_host(c_host, unpacked(native_fmu), md, N, H, env={},
                 inputs={vr[k]: ab for k, ab in RAMP.items()}, outputs=[vr[o] for o in outs],
                 extra=["--no-python"])
    assert p.returncode == 0, p.stderr
    assert "library unloaded" in p.stderr
    y = _csv(p.stdout)
    np.testing.assert_array_equal(y[:, 0], np.arange(N + 1) * H)
    # the same inputs through the Python process FMU in fmpy
    t = np.arange(N) * H
    u = np.c_[[RAMP[k][0] + RAMP[k][1] * t for k in INPUTS]].T
    names, y_py = run(python_fmu, u, H)
    assert names == outs
    r = rel_diff(y[:N, 1:], y_py[1::2])
    print(f"C host vs fmpy + Python FMU: max relative difference {r:.3g}")
    assert r <= 1e-12
    assert y[:, 1 + outs.index("in_contact")].max() == 1.0
    np.testing.assert_array_equal(y[:N, 1 + outs.index("t_s")], t)      # the stamp passed on


def _python_run(c_host, fmu, unpacked, env, steps=30, h=1.0 / 300):
    md = read_model_description(str(fmu))
    vr = _vrs(md)
    inputs = {}
    if md.coSimulation.modelIdentifier == "Controller":
        # a regular arm configuration: the plant's initial joint angles
        inputs = {vr["q_r[1]"]: (-0.8411, 0.0), vr["q_r[2]"]: (1.6821, 0.0)}
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output"][:4]
    return run_host(c_host, unpacked(fmu), md, steps, h, env=env, inputs=inputs, outputs=outs)


@pytest.mark.parametrize("name", ["Plant", "Process", "Trajectory", "Controller"])
def test_python_fmus_run_in_the_c_host_with_libpython_preloaded(c_host, dist, unpacked,
                                                                libpython, name):
    p = _python_run(c_host, dist / "fmus" / f"{name}.fmu", unpacked, libpython)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "library unloaded" in p.stderr
    y = _csv(p.stdout)
    assert y.shape[0] == 31 and np.all(np.isfinite(y))


def test_python_fmu_without_libpython_fails_to_load(c_host, dist, unpacked):
    """What FACTS.md says: without libpython preloaded, the binary cannot be loaded."""
    p = _python_run(c_host, dist / "fmus" / "Process.fmu", unpacked, env={})
    assert p.returncode == 3 and "undefined symbol" in p.stderr, p.stderr


@pytest.fixture(scope="module")
def guard_builds(tmp_path_factory):
    """Process.fmu built four ways: the plain pythonfmu script, each guard alone, both."""
    d = tmp_path_factory.mktemp("guards")
    out = {}
    for tag, refs, exit_guard in (("plain", 0, False), ("namespace", build.NAMESPACE_REFS, False),
                                  ("exit", 0, True), ("both", build.NAMESPACE_REFS, True)):
        out[tag] = build.build_fmu("process", d / tag, namespace_refs=refs, exit_guard=exit_guard)
    return out


def test_the_exit_guard_removes_the_abort(c_host, guard_builds, libpython, tmp_path):
    """Run each build from unpack folders of several path lengths (the heap layout, and so
    whether glibc notices the corruption, depends on them): the plain script and the
    namespace guard alone abort the host in some layouts; with the exit guard it exits 0
    in all of them."""
    rc = {}
    for tag, fmu in guard_builds.items():
        rc[tag] = []
        for n in range(6):
            p = _python_run(c_host, fmu, lambda f: unpack(f, tmp_path / ("d" * (1 + 7 * n)) / tag),
                            libpython, steps=10)
            rc[tag].append(p.returncode)
            if p.returncode != 0:
                assert p.returncode in (-6, 134) and "corrupted" in p.stderr, p.stderr[-2000:]
                assert "library unloaded" in p.stderr       # after the last FMI call: at exit
    print(rc)
    assert rc["both"] == [0] * 6 and rc["exit"] == [0] * 6, rc
    if not any(rc["plain"]):
        pytest.xfail(f"glibc noticed the double release in no layout on this machine: {rc}")
    assert any(rc["namespace"]), rc     # the namespace guard alone does not remove it


GDB = """set pagination off
set confirm off
set breakpoint pending on
set startup-with-shell off
{environment}
break finalizePythonInterpreter
commands
silent
printf "release by finalizePythonInterpreter: pointer %p\\n", *(void**)&'(anonymous namespace)::pyState'
continue
end
break std::shared_ptr<pythonfmu::PyState>::~shared_ptr
commands
silent
printf "release by ~shared_ptr: pointer %p\\n", *(void**)$rdi
continue
end
run
quit
"""


def test_pythonfmu_releases_its_state_twice_at_exit(c_host, guard_builds, libpython, tmp_path):
    """The cause, seen in a debugger: at exit the plain build's global shared_ptr is
    destroyed (its C++ static destructor), then the ELF destructor finalizePythonInterpreter
    releases the same, now dangling, pointer again. With the exit guard, our exit handler
    calls finalizePythonInterpreter first, and the two later releases find a null pointer."""
    import re
    import shutil
    if shutil.which("gdb") is None or sys.maxsize <= 2 ** 32:
        pytest.skip("needs gdb on x86_64")
    script = tmp_path / "gdb.cmd"
    script.write_text(GDB.format(environment="\n".join(f"set environment {k} {v}"
                                                      for k, v in libpython.items())))
    seen = {}
    for tag in ("plain", "both"):
        fmu = guard_builds[tag]
        md = read_model_description(str(fmu))
        d = unpack(fmu, tmp_path / tag)
        p = subprocess.run(["gdb", "-q", "-batch", "-x", str(script), "--args", str(c_host),
                            str(d / "binaries" / "linux64" / "Process.so"),
                            (d / "resources").as_uri(), md.guid, "3", "0.001"],
                           capture_output=True, text=True, timeout=300,
                           env={"HOME": str(tmp_path), "PATH": "/usr/bin:/bin"})
        seen[tag] = re.findall(r"release by (\S+): pointer (\S+)", p.stdout)
    print(seen)
    if not seen["plain"]:
        pytest.skip(f"gdb could not break in the pythonfmu binary: {p.stdout[-1000:]}")
    null = ("(nil)", "0x0")
    (w1, p1), (w2, p2) = seen["plain"]
    assert (w1, w2) == ("~shared_ptr", "finalizePythonInterpreter")
    assert p1 == p2 and p1 not in null                       # the same object, twice
    assert [w for w, _ in seen["both"]] == ["finalizePythonInterpreter", "~shared_ptr",
                                            "finalizePythonInterpreter"]
    assert seen["both"][0][1] not in null and all(q in null for _, q in seen["both"][1:])


MEASURE = """
import ctypes, os, sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu = sys.argv[1]
md = read_model_description(fmu)
d = extract(fmu)
sys.path.insert(0, os.path.join(d, "resources"))
import deburr_process_fmu                      # the module pythonfmu will find imported
ns = deburr_process_fmu.__dict__               # our reference keeps it alive whatever happens


def others():                                  # references beyond ours
    return ctypes.c_ssize_t.from_address(id(ns)).value - 1


print(others(), flush=True)
for k in range(3):
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="Process", instanceName=f"i{k}")
    s.instantiate()
    print(others(), flush=True)
os._exit(0)                                    # no teardown: the count is wrong by design
"""


def test_the_namespace_over_release_measured(guard_builds, tmp_path):
    """In a Python host (fmpy): each instantiation drops one reference to the slave
    script's namespace that pythonfmu does not own. The plain script's namespace has one
    reference (its module's) and none after the first instantiation: freed while in use,
    were the test not holding it. The guard's 100000 keep it alive."""
    script = tmp_path / "measure.py"
    script.write_text(MEASURE)
    counts = {}
    for tag in ("plain", "both"):
        p = subprocess.run([sys.executable, str(script), str(guard_builds[tag])],
                           capture_output=True, text=True, timeout=300)
        if tag == "both":
            assert p.returncode == 0, p.stderr[-2000:]
        counts[tag] = [int(x) for x in p.stdout.split()]
    print(counts)
    plain, both = counts["plain"], counts["both"]
    assert plain[:2] == [1, 0]
    assert both == [both[0] - k for k in range(4)] and both[0] > build.NAMESPACE_REFS


#: what a C host may print after its last FMI call when pythonfmu's finalization at exit
#: crashes it: glibc's abort message (the test below)
_TEARDOWN = re.compile(r"(free\(\)|malloc\(\)|double free|corrupted)[^\n]*\n?")


def test_the_system_fmu_passes_the_checkers_calls_without_our_package(
        checker, dist_system, unpacked, libpython, plain_python, paper_python_run):
    """DeburringSystem.fmu under the FMU Compliance Checker's calls (tests/native/checker.c)
    over its default experiment at its step (``fmuCheck -h 0.0033333333333333335``; at the
    checker's default step, 12 s / 500, the FMU refuses the first step: not a multiple of
    T), logging on, libpython preloaded and PYTHONPATH to the plain environment's
    site-packages (fmpy, numpy, scipy; not our package): every call returns fmi2OK, nothing
    is logged as an error or worse, the library is closed, and the outputs at 12 s are the
    master's on the paper scenario bit for bit.

    At exit, after the library is closed, the host then crashes in most runs (SIGSEGV or
    glibc's abort, in a free() during Py_Finalize): pythonfmu 0.7.0 finalizes the
    interpreter from its own thread (PyState::Worker in pythonfmu-export/src/pythonfmu/
    PyState.hpp), the fragile teardown PythonFMU#228 reports; the exit guard removes the
    double release of its state (docs/pythonfmu.md) but not this. Measured: 13 of 16 runs;
    none of 16 with PYTHONMALLOC=malloc. The checks themselves are what is asserted."""
    from orchestration.master.system_slave import OUTPUTS
    fmu = dist_system / "DeburringSystem.fmu"
    md = read_model_description(str(fmu))
    by = {t: [] for t in ("Real", "Integer", "Boolean", "String")}
    for v in md.modelVariables:
        by[v.type].append(v)
    purelib = subprocess.run([str(plain_python), "-I", "-c",
                              "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    env = {**libpython, "PYTHONPATH": purelib}
    folder = unpacked(fmu)
    stop, h = float(md.defaultExperiment.stopTime), float(md.defaultExperiment.stepSize)
    args = [str(checker), str(folder / "binaries" / "linux64" / "DeburringSystem.so"),
            (folder / "resources").as_uri(), md.guid, repr(stop), repr(h)]
    for t, vs in by.items():
        args += [f"--{t.lower()}", ",".join(str(v.valueReference) for v in vs) or "-"]
    p = subprocess.run(args, capture_output=True, text=True, env=env, cwd=folder, timeout=600)
    checks, unloaded, after = p.stderr.partition("checker: library unloaded\n")
    assert unloaded, f"exit {p.returncode}: {p.stderr[-3000:]}"    # every call: fmi2OK
    assert not re.search(r"\((3|4)\): ", checks), checks[-3000:]
    assert p.returncode in (0, -11, -6), p.stderr[-3000:]
    assert _TEARDOWN.sub("", after).strip() == "", after    # a crash, if any, at exit only
    values = [float(x) for x in p.stdout.split(",")]
    assert values[0] == stop == 12.0
    got = dict(zip((v.name for v in by["Real"]), values[1:]))
    _, ref = paper_python_run
    for name, (comp, var) in OUTPUTS.items():
        assert got[name] == ref[f"{comp}.{var}"][-1], name
