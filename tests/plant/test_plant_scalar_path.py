"""The closed-form scalar path (two links, two modes) against the generic N-link path.

``dataclasses.replace(arm, scalar=None)`` is the same arm without the scalar constants: every
public function then takes the generic path of ``reference.py`` (``mass_matrix_and_bias``,
``body_rows``, LU solve), so the two are compared through the public API at 200 random states
per arm. M is also
checked against the stacked body form ``Jb^T W Jb`` and ``C q'`` against ``coriolis_matrix``
(always the stacked form).

Forward dynamics: M is ill-conditioned on some arms (cond(M) up to 1.1e4 on the reference
set: joint 2 turns against link 1's tip slope). Both paths compute M entries to about 2 ulp
(checked against a 40-digit evaluation), and each ulp of M
moves q'' by up to cond(M) eps, about 2e-12 relative. So the raw relative difference of q''
is bounded by the conditioning, not by the implementation. The acceleration is therefore
compared in the inertia-force norm |M (q''_scalar - q''_generic)| <= 1e-12 |M q''| on every
arm, raw to 1e-12 wherever cond(M) <= 1e3 (all of LAB_ARM), and raw everywhere within
8 eps cond(M), the classical bound.
"""
import dataclasses

import numpy as np
import pytest

from fmus.plant import dynamics, integrators, model, reference, scalar

REF = model.REFERENCE_DE_LUCA
LAB = model.LAB_ARM
ARMS = {
    "reference": model.build(REF),
    "lab": model.build(LAB),
    "lab_gravity_damped": model.build(dataclasses.replace(LAB, gravity=1, zeta=0.03)),
    "lab_without_rotors": model.build(dataclasses.replace(LAB, J_m1=0.0, J_m2=0.0)),
    # a hub mass at the fixed base (no effect), unequal links, gravity, rotors, damping
    "chain_2x2": model.build_chain([0.45, 0.7], [0.35, 0.15], [3.0, 0.8], [0.7, 0.6],
                                   [0.02, 0.01], 0.3, 0.002, J_m=[0.05, 0.01], zeta=0.02,
                                   gravity=True, n_modes=2),
}
EPS = np.finfo(float).eps


def generic(arm):
    return dataclasses.replace(arm, scalar=None)


def states(arm, n, seed, qf_scale=0.05):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = np.concatenate([rng.uniform(-np.pi, np.pi, arm.N),
                            qf_scale * rng.normal(size=arm.nq - arm.N)])
        dq = np.concatenate([rng.normal(size=arm.N), 0.5 * rng.normal(size=arm.nq - arm.N)])
        yield q, dq, rng.normal(size=arm.N), rng.normal(size=2)


def close(a, b, rtol=1e-12):
    """max |a - b| <= rtol max |b| (relative to the largest entry)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    assert np.abs(a - b).max() <= rtol * np.abs(b).max(), (np.abs(a - b).max(), np.abs(b).max())


def test_scalar_path_exactly_for_two_links_two_modes():
    assert all(arm.scalar is not None for arm in ARMS.values())
    assert model.build(REF, n_modes=3).scalar is None
    assert model.build_chain([0.4, 0.5, 0.3], [0.3, 0.2, 0.25], [2.0, 1.5, 1.0],
                             [0.0, 0.8, 0.5], [0.1, 0.05, 0.02], 0.2, 0.001).scalar is None


@pytest.mark.parametrize("name", ARMS)
def test_scalar_path_equals_generic_path(name):
    arm = ARMS[name]
    gen = generic(arm)
    worst_cond = 0.0
    for q, dq, tau, F in states(arm, 200, 21):
        x = np.concatenate([q, dq])
        # M: against the generic link-frame form and the stacked body form
        M = model.mass_matrix(arm, q)
        Mg = model.mass_matrix(gen, q)
        _, Jb, _, _, _, _ = reference.body_rows(arm, q, dq)
        close(M, Mg)
        close(M, Jb.T @ arm.W @ Jb)
        assert np.array_equal(M, M.T)
        # C q' + G: generic link-frame form and stacked C q' + G
        h = model.bias(arm, q, dq)
        close(h, model.bias(gen, q, dq))
        close(h, model.coriolis_matrix(arm, q, dq) @ dq + model.gravity_vector(arm, q))
        # tip kinematics and the generalized tip force
        close(model.tip_position(arm, q), model.tip_position(gen, q))
        close(model.tip_velocity(arm, q, dq), model.tip_velocity(gen, q, dq))
        close(model.tip_jacobian(arm, q), model.tip_jacobian(gen, q))
        close(model.tip_jacobian_dot(arm, q, dq), model.tip_jacobian_dot(gen, q, dq))
        close(model.generalized_tip_force(arm, q, F), model.generalized_tip_force(gen, q, F))
        # energies, strain, the FMU outputs
        close(model.kinetic_energy(arm, q, dq), model.kinetic_energy(gen, q, dq))
        close(model.potential_energy(arm, q), model.potential_energy(gen, q))
        close(model.total_energy(arm, x), model.total_energy(gen, x))
        close(model.root_strain(arm, q), model.root_strain(gen, q))
        y, yg = model.outputs(arm, x), model.outputs(gen, x)
        assert set(y) == set(yg)
        for k in y:
            close(y[k], yg[k])
        # forward dynamics (see the module docstring for the norms)
        a = model.forward_dynamics(arm, q, dq, tau, F)
        ag = model.forward_dynamics(gen, q, dq, tau, F)
        close(Mg @ a, Mg @ ag)
        cond = np.linalg.cond(Mg)
        worst_cond = max(worst_cond, cond)
        if cond <= 1e3:
            close(a, ag)
        close(a, ag, rtol=8 * EPS * cond)
        close(model.forward_dynamics(arm, q, dq, tau), model.forward_dynamics(gen, q, dq, tau),
              rtol=8 * EPS * cond)
    if name.startswith("lab") and name != "lab_without_rotors":
        assert worst_cond <= 1e3          # so the raw 1e-12 check ran at every state


@pytest.mark.parametrize("name", ARMS)
def test_fmu_signal_functions_give_the_public_functions_values(name):
    """What the Plant FMU and the controller call in floats (step_list, tip_state,
    state_signals, mass_matrix_and_bias22) gives exactly the values of the public functions
    on the same arm, and those of the generic path to rounding."""
    arm = ARMS[name]
    gen = generic(arm)
    for q, dq, tau, F in states(arm, 40, 24):
        x = np.concatenate([q, dq])
        xl = x.tolist()
        mh = model.mass_matrix_and_bias22(arm, q, dq)
        assert len(mh) == 27 and mh.t2_t2 == mh[6] and mh.h_d22 == mh[26]
        assert np.array_equal(np.array(mh[:21])[dynamics.SYM6], model.mass_matrix(arm, q))
        assert np.array_equal(np.array(mh[21:]), model.bias(arm, q, dq))
        assert model.mass_matrix_and_bias22(gen, q, dq) is None
        strain, tip_rigid, energy = model.state_signals(arm, xl)
        q_rigid = np.concatenate([q[:2], np.zeros(4)])
        assert strain == tuple(model.root_strain(arm, q).tolist())
        assert tip_rigid == tuple(model.tip_position(arm, q_rigid).tolist())
        assert energy == model.total_energy(arm, x)
        strain_g, tip_rigid_g, energy_g = model.state_signals(gen, xl)
        close(strain, strain_g)
        close(tip_rigid, tip_rigid_g)
        close(energy, energy_g)
        y = model.outputs(arm, x)
        tip = model.tip_state(arm, xl)
        assert tip == (tuple(y["x_tip"].tolist()), tuple(y["v_tip"].tolist()))
        close(tip, model.tip_state(gen, xl))
        for method in ("rk4", "dop853"):
            assert (model.step_list(arm, xl, tau.tolist(), F.tolist(), 1e-3, 2, method)
                    == model.step(arm, x, tau, F, 1e-3, 2, method).tolist())


def _rk(arm, x, tau, F, h, n_sub, method):
    """The explicit Runge-Kutta scheme of step(), written out, on model.forward_dynamics."""
    A, b = integrators.tableau(method)
    hs = h / n_sub
    for _ in range(n_sub):
        k = np.zeros((len(b), x.size))
        for i in range(len(b)):
            y = x + hs * (A[i, :i] @ k[:i])
            k[i] = np.concatenate([y[arm.nq:], model.forward_dynamics(arm, y[:arm.nq],
                                                                       y[arm.nq:], tau, F)])
        x = x + hs * (b @ k)
    return x


@pytest.mark.parametrize("name", ["reference", "lab", "lab_gravity_damped"])
@pytest.mark.parametrize("method,h,n_sub", [("rk4", 1 / 3000, 1), ("rk4", 1e-3, 3),
                                            ("dop853", 1e-3, 1)])
def test_scalar_step_is_the_runge_kutta_scheme(name, method, h, n_sub):
    """step() on the scalar path is the same Runge-Kutta scheme on the same right-hand side
    (which the test above compares with the generic path): equal to rounding, relative to
    the increment of each block (q and q')."""
    arm = ARMS[name]
    for q, dq, tau, F in states(arm, 40, 22):
        x = np.concatenate([q, dq])
        x1 = model.step(arm, x, tau, F, h, n_sub, method=method)
        xr = _rk(arm, x, tau, F, h, n_sub, method)
        for blk in (slice(0, arm.nq), slice(arm.nq, None)):
            assert np.abs(x1[blk] - xr[blk]).max() <= 1e-13 * np.abs(xr[blk] - x[blk]).max()


def test_scalar_step_equals_generic_step_at_working_states():
    """At the deflections of the deburring scenarios (millimetres) one FMU communication
    step (rk4, 1/3000 s) is the same on both paths to 1e-12 of its increment."""
    arm = ARMS["lab"]
    gen = generic(arm)
    for q, dq, tau, F in states(arm, 200, 23, qf_scale=1e-3):
        x = np.concatenate([q, dq])
        x1 = model.step(arm, x, tau, F, 1 / 3000, 1, method="rk4")
        xg = model.step(gen, x, tau, F, 1 / 3000, 1, method="rk4")
        for blk in (slice(0, arm.nq), slice(arm.nq, None)):
            assert np.abs(x1[blk] - xg[blk]).max() <= 1e-12 * np.abs(xg[blk] - x[blk]).max()


def test_other_argument_shapes_keep_the_generic_semantics():
    """Lists, a scalar torque (broadcast over the joints), the default F_tip and wrong shapes
    behave as on the generic path."""
    arm = ARMS["lab"]
    gen = generic(arm)
    q = [-0.8, 1.6, 1e-3, -2e-4, 5e-4, 1e-5]
    dq = [0.3, -0.2, 0.01, 0.0, -0.02, 0.003]
    close(model.forward_dynamics(arm, q, dq, [0.5, -0.1]),
          model.forward_dynamics(gen, q, dq, [0.5, -0.1]))
    close(model.forward_dynamics(arm, q, dq, 0.5), model.forward_dynamics(gen, q, dq, 0.5))
    close(model.forward_dynamics(arm, tuple(q), dq, (0.5, 0.5), (0.0, 0.0)),
          model.forward_dynamics(gen, q, dq, 0.5))
    x = np.array(q + dq)
    close(model.step(arm, x, 0.5, [0.1, 0.0], 1e-3, 2, method="rk4"),
          model.step(gen, x, 0.5, [0.1, 0.0], 1e-3, 2, method="rk4"))
    with pytest.raises(ValueError):
        model.forward_dynamics(arm, q[:5], dq, [0.5, -0.1])
    for a in (arm, gen):       # math.cos(inf), even where t1 does not enter the dynamics
        with pytest.raises(ValueError):
            model.forward_dynamics(a, [np.inf] + q[1:], dq, [0.5, -0.1])
    assert np.isnan(model.forward_dynamics(arm, q, dq, [0.5, -0.1], [np.nan, 0.0])).all()
    assert np.isnan(model.forward_dynamics(gen, q, dq, [0.5, -0.1], [np.nan, 0.0])).all()
    with pytest.raises(ValueError):
        model.step(arm, x, [0.5, -0.1], [0.0, 0.0], 1e-3, 1, method="euler")


def test_non_positive_pivot_takes_the_lu_solve():
    """Where the scalar Cholesky factor meets a pivot <= 0 (M not numerically positive
    definite) the scalar path gives None and forward_dynamics, step and step_list solve
    with the reference LU form instead, exactly as the generic path does."""
    arm = ARMS["lab"]
    bad = dataclasses.replace(arm, scalar=dataclasses.replace(
        arm.scalar, mass=arm.scalar.mass._replace(t1_t1=-1.0)))
    gen = generic(arm)
    q, dq, tau, F = next(states(arm, 1, 25))
    assert scalar.forward_dynamics(bad.scalar, q.tolist(), dq.tolist(), tau.tolist(), *F) is None
    assert scalar.forward_dynamics(arm.scalar, q.tolist(), dq.tolist(), tau.tolist(), *F) is not None
    assert np.array_equal(model.forward_dynamics(bad, q, dq, tau, F),
                          model.forward_dynamics(gen, q, dq, tau, F))
    x = np.concatenate([q, dq])
    for method in ("rk4", "dop853"):
        xg = model.step(gen, x, tau, F, 1e-3, 2, method)
        assert np.array_equal(model.step(bad, x, tau, F, 1e-3, 2, method), xg)
        assert model.step_list(bad, x.tolist(), tau.tolist(), F.tolist(), 1e-3, 2,
                               method) == xg.tolist()
