"""The controller's scalar law (model.step) equals its matrix form (model.step_reference)
to 1e-12 at random states, for every switch and both edge shapes."""
from __future__ import annotations

import numpy as np
import pytest

from fmus.controller import model as C

CASES = {
    "default": {},
    "paper_gains": {"K_r": 20.0, "K_p": 200.0},
    "arc_edge": {"edge_kind": 1},
    "gravity": {"nom_gravity": 1},
    "rigid_kinematics_damped": {"deflected_kinematics": 0, "K_dn": 30.0},
    "fast_and_adaptation_off": {"fast_enabled": 0, "adaptive_enabled": 0},
    "compute_delay": {"compute_delay": 1},
}


def _random_sample(rng, d, ws):
    q_r = ws[rng.integers(len(ws))] + 0.05 * rng.normal(size=2)
    x = C.initial_state(d, d.theta0 * (1 + 0.5 * rng.normal(size=6)),
                        d.theta0 * (1 + 0.5 * rng.normal(size=6)))
    x[0] = rng.integers(1000)
    x[C.STATE_LAYOUT["tau_f"]] = rng.normal(size=2)
    if d.p.compute_delay:
        x[C.STATE_LAYOUT["tau_held"]] = rng.normal(size=6)
    u = {"q_r": q_r, "dq_r": rng.normal(size=2), "q_f": 1e-3 * rng.normal(size=4),
         "dq_f": 1e-2 * rng.normal(size=4), "lambda": 4 * rng.random(), "f_t": rng.random(),
         "r_td": 0.1 * rng.normal(), "dr_td": 0.02 * rng.normal(), "ddr_td": rng.normal()}
    return x, u


@pytest.mark.parametrize("case", list(CASES))
def test_scalar_step_equals_matrix_form(case):
    p = C.ControllerParams(**CASES[case])
    d = C.design(p)
    assert d.scalar is not None            # the scalar path is the one taken
    ws = C.workspace_configurations(p, n=11)
    rng = np.random.default_rng(sum(map(ord, case)))
    for _ in range(100):
        x, u = _random_sample(rng, d, ws)
        x_ref, out_ref = C.step_reference(x, u, d)
        x_scalar, out_scalar = C.step(x, u, d)
        np.testing.assert_allclose(x_scalar, x_ref, rtol=1e-12, atol=1e-12)
        assert out_scalar.keys() == out_ref.keys()
        for k in out_ref:
            assert np.shape(out_scalar[k]) == np.shape(out_ref[k]), k
            np.testing.assert_allclose(out_scalar[k], out_ref[k], rtol=1e-12, atol=1e-12,
                                       err_msg=k)


def test_scalar_step_refuses_a_singular_configuration():
    d = C.design()
    x = C.initial_state(d)
    u = {"q_r": np.array([0.0, 0.0]), "dq_r": np.zeros(2), "q_f": np.zeros(4),
         "dq_f": np.zeros(4), "lambda": 0.0, "f_t": 0.0, "r_td": 0.0, "dr_td": 0.0,
         "ddr_td": 0.0}
    with pytest.raises(np.linalg.LinAlgError):
        C.step(x, u, d)


def test_a_repeated_call_returns_the_same_result_in_fresh_arrays():
    d = C.design()
    rng = np.random.default_rng(3)
    x, u = _random_sample(rng, d, C.workspace_configurations(d.p, n=5))
    x1, out1 = C.step(x, u, d)
    x1[:] = 0.0                            # the caller's arrays are its own
    out1["tau"][:] = 0.0
    x2, out2 = C.step(x, u, d)
    x_ref, out_ref = C.step_reference(x, u, d)
    np.testing.assert_allclose(x2, x_ref, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(out2["tau"], out_ref["tau"], rtol=1e-12, atol=1e-12)
    u2 = dict(u, **{"lambda": u["lambda"] + 1e-9})   # other inputs: computed anew
    x3, out3 = C.step(x, u2, d)
    x3_ref, _ = C.step_reference(x, u2, d)
    np.testing.assert_allclose(x3, x3_ref, rtol=1e-12, atol=1e-12)
    assert not np.array_equal(x3, x2)


def test_flat_inputs_give_the_same_bits_as_the_mapping():
    d = C.design(C.ControllerParams(edge_kind=1))
    rng = np.random.default_rng(11)
    ws = C.workspace_configurations(d.p, n=5)
    for _ in range(20):
        x, u = _random_sample(rng, d, ws)
        flat = [v for n, size, _, _ in C.INPUTS
                for v in (np.atleast_1d(u[n]).tolist() if size else [u[n]])]
        assert C.step_flat(x, flat, d) == C.step_flat(x, u, d)


def test_step_flat_is_none_at_a_singular_configuration():
    d = C.design()
    flat = [0.0] * C.N_INPUTS               # q_r = 0: the arm stretched, J_rq_r singular
    assert C.step_flat(C.initial_state(d), flat, d) is None


def test_the_slow_point_terms_are_the_arm_models_mass_matrix_and_bias():
    from fmus.controller import scalar
    from fmus.plant import model as arm_model
    d = C.design()
    rng = np.random.default_rng(5)
    for _ in range(20):
        qs = [*rng.normal(size=2), 0.0, 0.0, 0.0, 0.0]
        dqs = [*rng.normal(size=2), 0.0, 0.0, 0.0, 0.0]
        t = scalar.slow_point_dynamics(d.arm, qs, dqs)
        M = arm_model.mass_matrix(d.arm, qs)
        assert [t.m00, t.m01, t.m11] == [M[0, 0], M[0, 1], M[1, 1]]
        assert list(t.Mf0) == M[2:, 0].tolist() and list(t.Mf1) == M[2:, 1].tolist()
        assert list(t.h) == arm_model.bias(d.arm, qs, dqs).tolist()
