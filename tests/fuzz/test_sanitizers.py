"""The native twins built with AddressSanitizer and UndefinedBehaviorSanitizer (gcc
``-fsanitize=address,undefined``, every report fatal: tests/fuzz/sanitized.py) from the
sources each FMU carries, with not one report:

* under the call-sequence fuzzer (its Python host with the sanitizers' runtime preloaded):
  legal and illegal sequences, freed and made-up FMU states, NULL arguments;
* under the FMU Compliance Checker's calls (tests/native/checker.c, itself built with the
  sanitizers, LeakSanitizer on): a whole simulation with the FMU state got, serialized,
  deserialized and set again; no memory left unfreed at exit."""
from __future__ import annotations

import os
import subprocess

import pytest
from fmpy import read_model_description

import sanitized
from test_fuzz import explain, fuzz

from orchestration.build import native

#: the roles with a native co-simulation twin (one not built yet is skipped)
ROLES = ("Process", "Trajectory", "Plant", "Controller", "Sensors")
#: fuzzer sequences per FMU under the sanitizers (about ten times slower than without)
SEQUENCES = 10


@pytest.fixture(scope="module")
def gcc():
    cc = sanitized.compiler()
    if cc is None or sanitized.runtime(cc) is None:
        pytest.skip("needs gcc with its AddressSanitizer runtime")
    return cc


@pytest.fixture(scope="module")
def built(dist, gcc, tmp_path_factory):
    where = tmp_path_factory.mktemp("sanitized")

    def get(role):
        fmu = dist / "fmus" / f"{role}Native.fmu"
        if not fmu.exists():
            pytest.skip(f"{fmu.name} was not built (no C compiler)")
        folder = where / fmu.stem
        if not folder.exists():
            sanitized.unpack(fmu, where, native.fmi2_headers(), gcc)
        return fmu, folder
    return get


@pytest.fixture(scope="module")
def sanitized_checker(gcc, tmp_path_factory):
    exe = tmp_path_factory.mktemp("checker_san") / "checker"
    here = os.path.dirname(__file__)
    src = os.path.join(here, "..", "native", "checker.c")
    p = subprocess.run([gcc, "-std=c99", "-O1", "-g", "-fsanitize=address,undefined",
                        "-fno-sanitize-recover=all", "-I", str(native.fmi2_headers()), src,
                        "-o", str(exe), "-ldl"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return exe


@pytest.mark.parametrize("role", ROLES)
def test_the_fuzzer_under_the_sanitizers(built, role, tmp_path):
    fmu, folder = built(role)
    env = {**os.environ, **sanitized.environment(preload=True)}
    report = fuzz(folder, SEQUENCES, tmp_path, env=env, timeout=30.0)
    assert report["sequences"] == SEQUENCES and report["calls"] > 0
    assert not report["findings"], explain(report, folder)


@pytest.mark.parametrize("role", ROLES)
def test_the_checkers_calls_under_the_sanitizers(built, sanitized_checker, role):
    fmu, folder = built(role)
    md = read_model_description(str(fmu))
    by = {t: [] for t in ("Real", "Integer", "Boolean", "String")}
    for v in md.modelVariables:
        by["Integer" if v.type == "Enumeration" else v.type].append(str(v.valueReference))
    name = md.coSimulation.modelIdentifier
    args = [str(sanitized_checker), str(folder / "binaries" / "linux64" / f"{name}.so"),
            (folder / "resources").as_uri(), md.guid, "1.0", repr(1.0 / 300.0), "--state"]
    for t, vrs in by.items():
        args += [f"--{t.lower()}", ",".join(vrs) or "-"]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600,
                       env=sanitized.environment(preload=False, leaks=True))
    assert p.returncode == 0, p.stderr[-4000:]
    assert "library unloaded" in p.stderr
    for report in ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:"):
        assert report not in p.stderr, p.stderr[-4000:]
