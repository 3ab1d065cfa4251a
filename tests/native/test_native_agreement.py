"""Standalone, driven by the same input table, the C and the Python process FMUs give the
same outputs to 1e-12 relative (measured: bit for bit): the straight edge through
contact and every burr section, the arc edge, other burr sections, the burr CSV table;
the stamp t_s is the input t_x in both."""
from __future__ import annotations

import numpy as np
import pytest

from native_drive import (CONTOUR, arc_table, contour_table, rel_diff, run, straight_table,
                          write_table)

H = 1e-3
RTOL = 1e-12


def _compare(python_fmu, native_fmu, u, **kw):
    names_p, yp = run(python_fmu, u, H, **kw)
    names_n, yn = run(native_fmu, u, H, **kw)
    assert names_p == names_n
    r = rel_diff(yp, yn)
    print(f"max relative difference over {yp.size} values: {r:.3g}")
    assert r <= RTOL
    return names_p, yp


def _col(names, y, name):
    return y[:, names.index(name)]


def test_straight_edge_through_contact_and_every_burr_section(python_fmu, native_fmu):
    u = straight_table()
    names, y = _compare(python_fmu, native_fmu, u)
    contact = _col(names, y, "in_contact")
    assert 0.2 < contact.mean() < 0.9                       # in and out of contact
    heights = set(np.round(_col(names, y, "burr_height")[contact > 0] * 1e4, 6))
    assert {0.0, 5.0, 10.0, 20.0, 8.0} <= heights            # no burr, sections 1..4
    assert _col(names, y, "removed_volume")[-1] > 0
    assert np.any(np.abs(_col(names, y, "dr_t")) < 1e-3)     # the regularized sign too
    # t_s is t_x: at initialization (row 0's), at each step's start and after it
    np.testing.assert_array_equal(_col(names, y, "t_s"), np.r_[u[0, 4], np.repeat(u[:, 4], 2)])
    assert u[-1, 4] > 0.3


def test_arc_edge(python_fmu, native_fmu):
    params = {"edge_kind": 1, "c1": 1.05, "c2": 0.0, "R": 0.2}
    names, y = _compare(python_fmu, native_fmu, arc_table(), params=params)
    assert 0.2 < _col(names, y, "in_contact").mean() < 0.9
    # the arc's r_t is the arc length: it sweeps the same range as on the straight edge
    assert _col(names, y, "r_t").min() < -0.11 and _col(names, y, "r_t").max() > 0.11


def test_contour_edge_and_burr_profile(python_fmu, native_fmu):
    """A contour (lines, an outside and an inside fillet) with the burr profile as a table
    in the String parameter: bit for bit, through both fillets and beyond both ends."""
    strings = {"edge": CONTOUR, "burr_profile": "-0.1 0.0; 0.0 1e-3; 0.2 2.5e-3; 0.4 0.0"}
    names, y = _compare(python_fmu, native_fmu, contour_table(), params={"edge_kind": 2},
                        strings=strings)
    assert 0.2 < _col(names, y, "in_contact").mean() < 0.9
    r_t = _col(names, y, "r_t")
    assert r_t.min() < 0.0 and r_t.max() > 0.13 + 0.025 * np.pi + 0.08
    assert len(np.unique(_col(names, y, "burr_height"))) > 50


def test_other_sections_and_parameters(python_fmu, native_fmu):
    params = {"n_sections": 2, "burr_start": -0.05, "section_end_1": 0.01,
              "section_end_2": 0.05, "burr_height_1": 1.5e-3, "burr_height_2": 0.3e-3,
              "k_e": 3e4, "c_e": 50.0, "b2": 5.0, "b3": 0.2, "v_reg": 2e-3}
    _compare(python_fmu, native_fmu, straight_table(), params=params)


def test_burr_table(python_fmu, native_fmu, tmp_path):
    table = write_table(tmp_path / "burr.csv",
                        [(-0.1, 0.0), (-0.05, 1e-3), (-0.02, 1e-3), (0.0, 2.5e-3), (0.06, 0.4e-3),
                         (0.1, 0.0)])
    names, y = _compare(python_fmu, native_fmu, straight_table(), strings={"burr_table": table})
    h = _col(names, y, "burr_height")
    assert len(np.unique(h)) > 50                            # interpolated, not sections


@pytest.mark.parametrize("bad, name", [
    ({"k_e": -1.0}, "k_e"), ({"R": 0.0}, "R"), ({"n_sections": 2.5}, "n_sections"),
    ({"edge_kind": 3.0}, "edge_kind"), ({"section_end_2": -0.05}, "section_end_2"),
    ({"v_reg": float("nan")}, "v_reg"),
])
def test_invalid_parameter_is_refused_naming_it(python_fmu, native_fmu, bad, name):
    """Both FMUs refuse the value at initialization with a logged error naming the
    parameter; the native one's message is the Python one's (apart from the FMU name)."""
    msgs = {}
    for fmu in (python_fmu, native_fmu):
        msgs[fmu.stem] = _init_error(fmu, reals=bad)
    for m in msgs.values():
        assert f"parameter {name} " in m, msgs
    assert msgs["Process"].split("invalid parameters: ")[1] == \
        msgs["ProcessNative"].split("invalid parameters: ")[1]


@pytest.mark.parametrize("content, what", [
    (None, "no such file"), ("r_t,h\n0.0,1e-3\n", "needs at least 2 rows"),
    ("0.0,1e-3\n0.1,2e-3,3\n", "has 3 columns"), ("0.0,1e-3\nx,y\n", "is not numeric"),
    ("0.1,1e-3\n0.0,2e-3\n", "strictly increasing"), ("0.0,1e-3\n0.1,-2e-3\n", ">= 0"),
    ("0.0,1e-3\n0.1,inf\n", "finite"),
])
def test_bad_burr_table_is_refused(python_fmu, native_fmu, tmp_path, content, what):
    path = tmp_path / "t.csv"
    if content is not None:
        path.write_text(content)
    msgs = {fmu.stem: _init_error(fmu, strings={"burr_table": str(path)})
            for fmu in (python_fmu, native_fmu)}
    for m in msgs.values():
        assert "burr_table" in m and what in m, msgs
    assert msgs["Process"].split("invalid parameters: ")[1] == \
        msgs["ProcessNative"].split("invalid parameters: ")[1]


@pytest.mark.parametrize("table, what", [
    ("", "starts with the side"), ("left; line 0 0 1 x", "'x' is not a number"),
    ("right; line 0.85 -0.1 0.85 0.05; line 0.85 0.05 0.95 0.05", "a corner of -90 deg"),
    ("left; line 0 0 1 0; line 1.1 0 2 0; arc 0 0 0.1 0 7",
     "starts 0.1 m from where segment 1 ends"),
])
def test_bad_contour_is_refused_with_the_same_words(python_fmu, native_fmu, table, what):
    msgs = {fmu.stem: _init_error(fmu, reals={"edge_kind": 2.0}, strings={"edge": table})
            for fmu in (python_fmu, native_fmu)}
    for m in msgs.values():
        assert "parameter edge" in m and what in m, msgs
    assert msgs["Process"].split("invalid parameters: ")[1] == \
        msgs["ProcessNative"].split("invalid parameters: ")[1]


def _init_error(fmu, reals=None, strings=None) -> str:
    """The first error an FMU logs when its initialization fails. The Python FMU logs it
    and gives NaN outputs (our slaves never raise into pythonfmu, fmus/slavebase.py); the
    C one logs it and returns fmi2Error (which fmpy raises)."""
    from fmpy import extract, read_model_description
    from native_drive import slave
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = slave(fmu, extract(str(fmu)), "bad")
    s.setupExperiment(startTime=0.0)
    if reals:
        s.setReal([vr[k] for k in reals], list(reals.values()))
    if strings:
        s.setString([vr[k] for k in strings], list(strings.values()))
    s.enterInitializationMode()
    for call in (lambda: s.getReal([vr["lambda"]]), s.exitInitializationMode):
        try:
            call()
        except Exception:  # noqa: BLE001 - the native FMU's fmi2Error
            pass
    errors = [msg for inst, status, msg in s.log.messages if inst == "bad" and status >= 3]
    assert errors, s.log.messages
    s.freeInstance()
    return errors[0]


@pytest.mark.parametrize("edge", ["straight", "arc", "table"])
def test_the_force_jacobians_are_equal_bit_for_bit(python_fmu, native_fmu, tmp_path, edge):
    """dF_dx[1..4], dF_dv[1..4] of the C process are the Python ones, bit for bit, through
    contact, every burr section (a table's slopes) and the sign regularization."""
    kw = {"arc": {"params": {"edge_kind": 1, "b2": 2.0}},
          "straight": {"params": {"b2": 2.0}},
          "table": {"strings": {"burr_table": write_table(
              tmp_path / "burr.csv", [(-0.1, 0.0), (-0.05, 1e-3), (0.0, 2.5e-3), (0.1, 0.0)])}}
          }[edge]
    u = arc_table() if edge == "arc" else straight_table()
    names_p, yp = run(python_fmu, u, H, **kw)
    names_n, yn = run(native_fmu, u, H, **kw)
    cols = [names_p.index(f"dF_d{w}[{i}]") for w in "xv" for i in range(1, 5)]
    assert [names_n[j] for j in cols] == [names_p[j] for j in cols]
    np.testing.assert_array_equal(yn[:, cols], yp[:, cols])
    assert np.count_nonzero(yp[:, cols[0]]) > 50               # in contact, pushing in
