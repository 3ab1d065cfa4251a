"""Each native FMU is a source FMU: drop its binary, let fmpy build one from ``sources/``
(fmpy.build.build_platform_binary: CMake, with the SourceFiles of the modelDescription, as a
tool on another platform does), and the rebuilt FMU gives what the Python FMU of its role
gives, bit for bit."""
from __future__ import annotations

import shutil
import zipfile

import numpy as np
import pytest

from native_drive import run, straight_table
from trajectory_drive import T, drive, random_table, random_times


def _rebuilt(fmu, where):
    """A copy of ``fmu`` whose binary fmpy compiled from its sources/."""
    from fmpy.build import build_platform_binary
    d = where / "unzipped"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(d)
    shutil.rmtree(d / "binaries")
    (where / "build").mkdir()
    build_platform_binary(d, build_dir=where / "build")
    assert (d / "binaries" / "linux64" / f"{fmu.stem}.so").exists()
    out = where / f"{fmu.stem}.fmu"
    with zipfile.ZipFile(out, "w") as z:
        for f in sorted(d.rglob("*")):
            if f.is_file():
                z.write(f, f.relative_to(d).as_posix())
    return out


@pytest.fixture
def needs_cmake():
    if shutil.which("cmake") is None:
        pytest.skip("no cmake")


def test_process_sources_compile_into_the_same_model(dist, needs_cmake, tmp_path):
    native = dist / "fmus" / "ProcessNative.fmu"
    if not native.exists():
        pytest.skip("ProcessNative.fmu was not built (no C compiler)")
    rebuilt = _rebuilt(native, tmp_path)
    u = straight_table(n=200)
    names_py, y_py = run(dist / "fmus" / "Process.fmu", u, 1e-3)
    names_src, y_src = run(rebuilt, u, 1e-3)
    assert names_py == names_src
    np.testing.assert_array_equal(y_src, y_py)
    assert y_src[:, names_src.index("removed_volume")][-1] > 0


def test_trajectory_sources_compile_into_the_same_model(dist, needs_cmake, tmp_path):
    native = dist / "fmus" / "TrajectoryNative.fmu"
    if not native.exists():
        pytest.skip("TrajectoryNative.fmu was not built (no C compiler)")
    rebuilt = _rebuilt(native, tmp_path)
    rng = np.random.default_rng(3)
    u = random_table(rng, 301)
    times = random_times(rng, 0.0, 300, T)
    params = {"pe_amp": 1e-4}
    np.testing.assert_array_equal(drive(rebuilt, u, times, params),
                                  drive(dist / "fmus" / "Trajectory.fmu", u, times, params))


def test_sensors_sources_compile_into_the_same_model(dist, needs_cmake, tmp_path):
    """The rebuilt SensorsNative gives the built one's outputs bit for bit (noise, samples and
    its calibration: tests/native/test_sensors_native.py compares that with the Python FMU)."""
    import sensors_native_drive as sd
    native = dist / "fmus" / "SensorsNative.fmu"
    if not native.exists():
        pytest.skip("SensorsNative.fmu was not built (no C compiler)")
    rebuilt = _rebuilt(native, tmp_path)
    rng = np.random.default_rng(5)
    u, steps = sd.random_table(rng, 200), sd.random_steps(rng, 200)
    a = sd.drive(sd.FmuDrive(rebuilt), u, steps, {"seed": 4})
    b = sd.drive(sd.FmuDrive(native), u, steps, {"seed": 4})
    assert np.isfinite(a).all() and (sd.bits(a) == sd.bits(b)).all()
