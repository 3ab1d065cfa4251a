"""The native FMUs' binaries for the other platforms, run where this machine can run them,
against the linux64 binary's results (docs/platforms.md).

* Windows x86-64: every native FMI 2.0 co-simulation FMU's win64 DLL loaded and stepped by a
  Windows build of the FMU Compliance Checker's calls (tests/native/checker.c, cross-compiled
  by zig) under wine (Debian's wine64), all runs in one wine session.
* Linux aarch64: the aarch64-linux library driven by an aarch64 build of the same checker
  under qemu's user-mode emulation (Debian's qemu-user-static), on the aarch64 glibc of
  Debian's libc6-arm64-cross.

The FMI 3.0 twins (dist/fmi3) run the same way, driven by tests/native/checker3.c (the same
calls in FMI 3.0), in the same wine session and under the same qemu, and on this machine;
each of their Float64 values is compared with the FMI 2.0 FMU's Real of that name on
linux64, so the FMI 3.0 layer is checked on each platform too.

Each FMU runs twice: at its defaults (its DefaultExperiment, no input set) and in motion (the
inputs of tests/native/test_native_hosts.py held, 1 s in 500 steps); the checker saves the
FMU state half way and steps on from it again, which must give the same values on every
platform. Every Real at the stop time is compared with the linux64 run's, bit for bit.

Where the arithmetic allows, they agree bit for bit: IEEE 754's basic operations are exactly
rounded on every platform, and tests/native/libm_probe.c checks that they give the same bits
here (+ - * /, sqrt, a * b + c rounded twice, conversions, printf and strtod). The C
library's transcendental functions are not: each C library rounds its own way, and the probe
measures on how many arguments each function differs from this machine's glibc. An FMU may
differ from linux64 only if it calls such a function, and then by at most
:data:`LIBM_RTOL` relative (a few ulps per call, grown through 300-500 steps of the model).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from binfmt import read_elf
from fmpy import read_model_description, supported_platforms
from native_host import unpack
from test_native_hosts import INPUTS, N_STEPS, STOP

from orchestration.build import native
from orchestration.build.platforms import BY_NAME, zig_command

HERE = Path(__file__).resolve().parent
#: the largest relative difference allowed to an FMU that calls a C library function whose
#: results differ on the platform (measured: at most 3e-13 under wine, docs/platforms.md)
LIBM_RTOL = 1e-10
#: the probe's operations that IEEE 754 rounds exactly, and printf/strtod's round trip
EXACT = ("add", "sub", "mul", "div", "sqrt", "muladd", "i2d", "floor", "ceil", "frexp_ldexp",
         "text")
#: Debian's libc6-arm64-cross: the aarch64 glibc qemu runs the aarch64 checker on
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")


def _wine() -> str | None:
    for exe in (shutil.which("wine64"), "/usr/lib/wine/wine64", shutil.which("wine")):
        if exe and Path(exe).exists():
            return exe
    return None


@pytest.fixture(scope="module")
def zig():
    cmd = zig_command()
    if cmd is None:
        pytest.skip("no zig (the ziglang package) to cross-compile the checker")
    return cmd


def _build_exe(zig, source: Path, platform: str, out: Path) -> Path:
    """``source`` (a test host) as an executable for ``platform``, as the FMUs are built
    (C99, no fused multiply-add)."""
    cmd = [*zig, "cc", "-target", BY_NAME[platform].zig_target, "-mcpu=baseline", "-std=c99",
           "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Werror",
           "-I", str(native.fmi2_headers()), "-I", str(native.SHARED), str(source), "-o", str(out)]
    if platform.endswith("linux"):
        cmd += ["-lm", "-ldl"]
    out.parent.mkdir(parents=True, exist_ok=True)
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=out.parent)
    assert p.returncode == 0, p.stderr
    return out


def _native_fmus(dist) -> list[Path]:
    """The native FMI 2.0 co-simulation FMUs of the build (source FMUs: their C files)."""
    out = []
    for fmu in sorted((dist / "fmus").glob("*.fmu")):
        if "c-code" in supported_platforms(str(fmu)) and \
                read_model_description(str(fmu)).coSimulation is not None:
            out.append(fmu)
    if not out:
        pytest.skip("no native FMU was built")
    return out


def _runs(fmu, folder, platform):
    """The checker's runs of one FMU for ``platform``: (tag, arguments after the program)."""
    md = read_model_description(str(fmu))
    ident = md.coSimulation.modelIdentifier
    lib = (folder / "binaries" / BY_NAME[platform].fmi2_folders[0] /
           f"{ident}{BY_NAME[platform].extension}")
    by = {t: [] for t in ("Real", "Integer", "Boolean", "String")}
    for v in md.modelVariables:
        by["Integer" if v.type == "Enumeration" else v.type].append(str(v.valueReference))
    vrs = [a for t, v in by.items() for a in (f"--{t.lower()}", ",".join(v) or "-")]
    head = [str(lib), (folder / "resources").as_uri(), md.guid]
    de = md.defaultExperiment
    out = [("defaults", [*head, repr(float(de.stopTime)), repr(float(de.stepSize)), "--state",
                         *vrs])]
    role = ident.removesuffix("Native")
    if role in INPUTS:
        vr = {v.name: v.valueReference for v in md.modelVariables}
        held = [a for k, (a0, _) in INPUTS[role].items() for a in ("--in", f"{vr[k]}={a0!r}")]
        out.append(("in motion", [*head, repr(STOP), repr(STOP / N_STEPS), "--state", *vrs,
                                  *held]))
    return out


def _fmi3_fmus(dist) -> list[Path]:
    """The FMI 3.0 co-simulation twins of the native FMUs (not the Model Exchange nor the
    clocked ones)."""
    return [f for f in sorted((dist / "fmi3").glob("*Native.fmu"))
            if (dist / "fmus" / f.name).exists()]


def _runs3(fmu, folder, platform):
    """The FMI 3.0 checker's runs of one twin, as :func:`_runs`: (tag, arguments, the names
    of the Float64 values it prints)."""
    md = read_model_description(str(fmu))
    ident = md.coSimulation.modelIdentifier
    lib = folder / "binaries" / platform / f"{ident}{BY_NAME[platform].extension}"
    floats = [v for v in md.modelVariables
              if v.type == "Float64" and v.causality != "independent"]
    vrs = ["--float64", ",".join(str(v.valueReference) for v in floats)]
    names = [v.name for v in floats]
    head = [str(lib), str(folder / "resources") + os.sep, md.guid]
    de = md.defaultExperiment
    out = [("defaults, FMI 3.0", [*head, repr(float(de.stopTime)), repr(float(de.stepSize)),
                                  "--state", *vrs], names)]
    role = ident.removesuffix("Native")
    if role in INPUTS:
        vr = {v.name: v.valueReference for v in md.modelVariables}
        held = [a for k, (a0, _) in INPUTS[role].items() for a in ("--in", f"{vr[k]}={a0!r}")]
        out.append(("in motion, FMI 3.0", [*head, repr(STOP), repr(STOP / N_STEPS), "--state",
                                           *vrs, *held], names))
    return out


def _fmi3_reference(dist, linux64) -> dict:
    """(FMU name, FMI 3.0 run tag) -> linux64's FMI 2.0 values of the twin's Float64 names,
    in the twin's order (the time first)."""
    out = {}
    for fmu in _fmi3_fmus(dist):
        md2 = read_model_description(str(dist / "fmus" / fmu.name))
        reals = [v.name for v in md2.modelVariables if v.type == "Real"]
        for tag, _, names in _runs3(fmu, Path("."), "x86_64-linux"):
            ref = linux64[fmu.stem, tag.removesuffix(", FMI 3.0")]
            out[fmu.stem, tag] = ref[:, [0] + [1 + reals.index(n) for n in names]]
    return out


def _values(stdout: str) -> np.ndarray:
    """The checker's two lines (the run, and the run on from the state saved half way) as
    doubles."""
    return np.array([[float(x) for x in line.split(",")] for line in stdout.split()])


@pytest.fixture(scope="module")
def linux64(dist, checker, unpacked):
    """(FMU name, run tag) -> the linux64 binary's values in this machine's checker."""
    out = {}
    for fmu in _native_fmus(dist):
        for tag, args in _runs(fmu, unpacked(fmu), "x86_64-linux"):
            p = subprocess.run([str(checker), *args], capture_output=True, text=True, env={},
                               timeout=600)
            assert p.returncode == 0, p.stderr[-3000:]
            out[fmu.stem, tag] = _values(p.stdout)
    return out


@pytest.fixture(scope="module")
def probe_here(zig, tmp_path_factory):
    """The probe's results on this machine (x86_64-linux, this glibc)."""
    exe = _build_exe(zig, HERE / "libm_probe.c", "x86_64-linux",
                     tmp_path_factory.mktemp("probe") / "libm_probe")
    return _probe_table(subprocess.run([str(exe)], capture_output=True, text=True,
                                       check=True).stdout)


def _probe_table(text: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for line in text.split("\n"):
        if line.strip():
            name, _, bits = line.split()
            out.setdefault(name, []).append(bits)
    return out


def _differing(probe, probe_here) -> dict[str, float]:
    """function -> the fraction of the probe's arguments on which it differs from here."""
    assert probe.keys() == probe_here.keys()
    out = {}
    for name, bits in probe.items():
        n = sum(a != b for a, b in zip(bits, probe_here[name]))
        if n:
            out[name] = n / len(bits)
    return out


def _compare(platform, results, reference, probe, probe_here, dist):
    """Each run's values on ``platform`` against linux64's: bit for bit, or, for an FMU that
    calls a C library function the probe finds differing, within LIBM_RTOL."""
    differing = _differing(probe, probe_here)
    print(f"\n{platform}: C library functions that differ from this glibc (share of "
          f"{len(probe_here['sin'])} arguments): " +
          (", ".join(f"{k} {v:.1%}" for k, v in differing.items()) or "none"))
    assert not set(differing) & set(EXACT), f"exactly rounded operations differ: {differing}"
    for (name, tag), ref in reference.items():
        y = results[name, tag]
        assert y.shape == ref.shape == (2, ref.shape[1])
        np.testing.assert_array_equal(y[1], y[0])           # the FMU state, on this platform
        same = ref.view(np.int64) == y.view(np.int64)
        if same.all():
            print(f"  {name} ({tag}): {ref.shape[1] - 1} values bit for bit")
            continue
        with zipfile.ZipFile(dist / "fmus" / f"{name}.fmu") as z:
            calls = set(read_elf(z.read(f"binaries/linux64/{name}.so")).imports)
        with np.errstate(invalid="ignore"):
            rel = np.where(same, 0.0, np.abs(y - ref) / np.maximum(np.abs(ref), np.abs(y)))
        print(f"  {name} ({tag}): {np.count_nonzero(~same[0])} of {ref.shape[1] - 1} values "
              f"differ, by at most {rel.max():.2g} relative; it calls "
              f"{', '.join(sorted(calls & set(differing)))}")
        assert calls & set(differing), f"{name} ({tag}) differs, yet calls no function that does"
        assert rel.max() <= LIBM_RTOL, f"{name} ({tag}): {rel.max():.3g}"


def _batch_arg(a: str) -> str:
    return '"' + a.replace("%", "%%") + '"'


def test_windows_dlls_under_wine(dist, zig, unpacked, linux64, probe_here, tmp_path):
    wine = _wine()
    if wine is None:
        pytest.skip("wine is not installed (Debian: wine64; .ci/run installs it)")
    _build_exe(zig, HERE / "checker.c", "x86_64-windows", tmp_path / "checker.exe")
    _build_exe(zig, HERE / "checker3.c", "x86_64-windows", tmp_path / "checker3.exe")
    _build_exe(zig, HERE / "libm_probe.c", "x86_64-windows", tmp_path / "probe.exe")
    lines, jobs = ["@echo off", "probe.exe > probe.out", "echo %ERRORLEVEL% > probe.rc"], []
    runs = [("checker.exe", fmu.stem, tag, args) for fmu in _native_fmus(dist)
            for tag, args in _runs(fmu, unpacked(fmu), "x86_64-windows")]
    runs += [("checker3.exe", fmu.stem, tag, args) for fmu in _fmi3_fmus(dist)
             for tag, args, _ in _runs3(fmu, unpack(fmu, tmp_path / "fmi3"), "x86_64-windows")]
    for exe, name, tag, args in runs:
        k = len(jobs)
        jobs.append((name, tag))
        lines += [f"{exe} {' '.join(_batch_arg(a) for a in args)} > run{k}.out "
                  f"2> run{k}.err", f"echo %ERRORLEVEL% > run{k}.rc"]
    (tmp_path / "runs.bat").write_text("\r\n".join(lines) + "\r\n")
    env = {"PATH": os.environ.get("PATH", ""), "HOME": str(tmp_path),
           "WINEPREFIX": str(tmp_path / "prefix"), "WINEDEBUG": "-all",
           "WINEDLLOVERRIDES": "mscoree,mshtml="}            # no Mono or Gecko set-up
    p = subprocess.run([wine, "cmd", "/c", "runs.bat"], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    results = {}
    for k, job in enumerate(jobs):
        err = (tmp_path / f"run{k}.err").read_text(errors="replace")
        assert (tmp_path / f"run{k}.rc").read_text().strip() == "0", f"{job}: {err[-3000:]}"
        assert "library unloaded" in err
        results[job] = _values((tmp_path / f"run{k}.out").read_text())
    assert (tmp_path / "probe.rc").read_text().strip() == "0"
    _compare("x86_64-windows (wine)", results, {**linux64, **_fmi3_reference(dist, linux64)},
             _probe_table((tmp_path / "probe.out").read_text().replace("\r", "")), probe_here,
             dist)


def test_aarch64_libraries_under_qemu(dist, zig, unpacked, linux64, probe_here, tmp_path):
    qemu = shutil.which("qemu-aarch64-static") or shutil.which("qemu-aarch64")
    if qemu is None:
        pytest.skip("qemu-user is not installed (Debian: qemu-user-static; .ci/run installs it)")
    if not (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1").exists():
        pytest.skip(f"no aarch64 glibc in {AARCH64_SYSROOT} (Debian: libc6-arm64-cross; "
                    ".ci/run installs it)")
    run = [qemu, "-L", str(AARCH64_SYSROOT)]
    checker = _build_exe(zig, HERE / "checker.c", "aarch64-linux", tmp_path / "checker")
    probe = _build_exe(zig, HERE / "libm_probe.c", "aarch64-linux", tmp_path / "probe")
    checker3 = _build_exe(zig, HERE / "checker3.c", "aarch64-linux", tmp_path / "checker3")
    runs = [(checker, fmu.stem, tag, args) for fmu in _native_fmus(dist)
            for tag, args in _runs(fmu, unpacked(fmu), "aarch64-linux")]
    runs += [(checker3, fmu.stem, tag, args) for fmu in _fmi3_fmus(dist)
             for tag, args, _ in _runs3(fmu, unpack(fmu, tmp_path / "fmi3"), "aarch64-linux")]
    results = {}
    for exe, name, tag, args in runs:
        p = subprocess.run([*run, str(exe), *args], capture_output=True, text=True,
                           env={}, timeout=600)
        assert p.returncode == 0, f"{name} ({tag}): {p.stderr[-3000:]}"
        assert "library unloaded" in p.stderr
        results[name, tag] = _values(p.stdout)
    p = subprocess.run([*run, str(probe)], capture_output=True, text=True, check=True)
    _compare("aarch64-linux (qemu)", results, {**linux64, **_fmi3_reference(dist, linux64)},
             _probe_table(p.stdout), probe_here, dist)


def test_fmi3_twins_here_give_the_fmi2_fmus_values(dist, zig, linux64, tmp_path):
    """On this machine, each FMI 3.0 twin (x86_64-linux) driven by the FMI 3.0 checker gives
    its FMI 2.0 FMU's values bit for bit: the two layers run the same model the same way."""
    checker3 = _build_exe(zig, HERE / "checker3.c", "x86_64-linux", tmp_path / "checker3")
    reference = _fmi3_reference(dist, linux64)
    assert reference
    for fmu in _fmi3_fmus(dist):
        for tag, args, _ in _runs3(fmu, unpack(fmu, tmp_path / "fmi3"), "x86_64-linux"):
            p = subprocess.run([str(checker3), *args], capture_output=True, text=True, env={},
                               timeout=600)
            assert p.returncode == 0, f"{fmu.stem} ({tag}): {p.stderr[-3000:]}"
            assert "library unloaded" in p.stderr
            y, ref = _values(p.stdout), reference[fmu.stem, tag]
            assert y.shape == ref.shape and (y.view(np.int64) == ref.view(np.int64)).all(), \
                f"{fmu.stem} ({tag})"
