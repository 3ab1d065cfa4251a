"""The all-native cell in libcosim (the Open Simulation Platform's master, through
libcosimpy): the paper scenario's SSP with the C twin of every role against the same SSP
with the Python FMUs, in the same host with the same algorithm (libcosim's fixed-step,
Jacobi-type), over the scenario's 12 s.

* At round(1e9/300) ns, every FMU every step: every output of every component within 1e-9
  of its largest magnitude of the Python SSP's (measured: 4.4e-11, in Controller.f_mt), and
  the same summary figures to the digits `deburr simulate` prints, so the native SSP meets
  exactly the scenario's criteria the Python SSP meets there.
* At a tenth of that step (Jacobi coupling: the trajectory's inputs a step old, their age
  from their stamp t_s, fmus/trajectory/readme.md): the native SSP meets every one of the
  paper's figures.
* The shipped native cell, DeburringSystemNative.ssp (the stamps and the force Jacobian), all
  in C at round(1e9/300) ns: every one of the paper's figures."""
from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest
from cell_figures import RTOL, columns_rel, figures, printed

from orchestration.build import systemfiles as system
from orchestration.hosts import libcosim as interop
from orchestration.scenario import expect
from orchestration.scenario.scenario import load
from orchestration.ssp import cell
from orchestration.ssp import ssd as S
from orchestration.ssp.wiring import read_model

pytest.importorskip("libcosimpy")

T = 1.0 / 300.0
STOP = 12.0


def _columns(dist) -> list[tuple[str, str]]:
    """Every output of every component (the two implementations declare the same)."""
    out = []
    for c, f in cell.COMPONENTS.items():
        info = read_model(dist / "fmus" / f)
        out += [(c, v.name) for v in info.vars.values() if v.causality == "output"]
    return out


def _cell(dist, tmp: Path, components: dict[str, str], divisor: int):
    """The paper scenario as an SSP whose every component communicates every T / divisor,
    Trajectory.input_age = that step when it is below T and the trajectory is not stamped
    (a stamped one takes the age from t_s); its scenario."""
    sc = load(cell.PAPER_SCENARIO)
    h = round(1e9 * T / divisor) * 1e-9
    if divisor > 1 and not sc.parameters["Trajectory"].get("stamped", 0):
        sc.parameters["Trajectory"]["input_age"] = h
    spec = system.spec_from_scenario(sc)
    for c in spec.components:
        c.step_divisor = divisor
    fmus = {c: dist / "fmus" / f for c, f in components.items()}
    for f in fmus.values():
        if not f.exists():
            pytest.skip(f"{f.name} was not built (no C compiler)")
    spec.connectors, spec.units = system._connectors(fmus)
    name = "native" if components == cell.NATIVE_COMPONENTS else "python"
    return sc, S.write_ssp(spec, fmus, tmp / f"{name}_{divisor}.ssp"), h


def _run(dist, tmp, components, divisor):
    sc, path, h = _cell(dist, tmp, components, divisor)
    return sc, interop.run_libcosim(path, STOP, h, _columns(dist), record_every=divisor)


@pytest.fixture(scope="module")
def at_T(dist, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("libcosim_T")
    return {name: _run(dist, tmp, comps, 1) for name, comps in
            (("native", cell.NATIVE_COMPONENTS), ("python", cell.COMPONENTS))}


def test_native_equals_python_in_libcosim(at_T):
    (_, c), (_, py) = at_T["native"], at_T["python"]
    assert c.dtype.names == py.dtype.names and len(c) == len(py) == round(STOP / T)
    np.testing.assert_array_equal(c["time"], py["time"])
    rel = columns_rel(c, py)
    worst = max(rel, key=rel.get)
    print(f"libcosim, native vs Python: worst column {worst}, {rel[worst]:.3g}")
    assert rel[worst] <= RTOL, worst
    assert np.ptp(py["Process.r_t"]) > 0.05                  # it cuts along the edge


def test_native_meets_in_libcosim_what_python_meets(at_T):
    (sc, c), (_, py) = at_T["native"], at_T["python"]
    assert printed(sc, c) == printed(sc, py)


def test_native_at_a_tenth_of_T_in_libcosim_gives_the_paper_figures(dist, tmp_path):
    sc, c = _run(dist, tmp_path, cell.NATIVE_COMPONENTS, 10)
    outcomes = expect.check(sc, {"full": {**figures(sc, c), "status": "ok"}})
    print("\n".join(printed(sc, c)))
    assert len(outcomes) == 6 and all(o.ok for o in outcomes), [o.line() for o in outcomes]


def test_the_native_cell_at_round_1e9_over_300_ns_gives_the_paper_figures(dist_system,
                                                                          tmp_path):
    """DeburringSystemNative.ssp as shipped (every FMU at T, Plant.force_jacobian = 1 and
    Trajectory.stamped = 1 with the stamps and the force Jacobians connected), the C twin of
    every role, in libcosim at step_size = round(1e9/300) ns: every one of the paper's
    figures over the 12 s (docs/hosts.md's run)."""
    import hostruns
    path = dist_system / "DeburringSystemNative.ssp"
    if not path.exists():
        pytest.skip("DeburringSystemNative.ssp was not built (no C compiler)")
    spec = S.read_ssp(path, tmp_path / "ssp")
    assert {c.step_divisor for c in spec.components} == {1}
    assert set(cell.JACOBIAN_CONNECTIONS) <= set(spec.connections)
    fmus = {c: dist_system / "fmus" / f for c, f in cell.NATIVE_COMPONENTS.items()}
    with zipfile.ZipFile(path) as z:                       # the C twins are what it packs
        assert all(z.read(c.source) == fmus[c.name].read_bytes() for c in spec.components)
    c = hostruns.run(dist_system, "libcosim", "DeburringSystemNative.ssp")
    assert not isinstance(c, hostruns.Refused), str(c)
    assert c["time"][-1] == pytest.approx(STOP)
    sc = load(cell.PAPER_SCENARIO)
    outcomes = expect.check(sc, {"full": {**figures(sc, c), "status": "ok"}})
    print("\n".join(printed(sc, c)))
    assert len(outcomes) == 6 and all(o.ok for o in outcomes), [o.line() for o in outcomes]
