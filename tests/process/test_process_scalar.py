"""The process outputs in plain floats (model.outputs / model.step) equal the composition
of the documented pieces (curved_state, b1_of, normal_force, cutting_force, edge.sgn_reg, mrr,
edge.frame) bit for bit, for both edge shapes and a burr table."""
from __future__ import annotations

import numpy as np
import pytest

from fmus.process import edge as E
from fmus.process import model as pm
from fmus.process.params import ProcessParams


def _outputs_from_pieces(state, inputs, m):
    p = m.p
    x = (float(inputs[0]), float(inputs[1]))
    v = (float(inputs[2]), float(inputs[3]))
    r_n, r_t, dr_n, dr_t = pm.curved_state(m, x, v)
    contact = r_n > 0.0
    b1 = pm.b1_of(m, r_t)
    lam = pm.normal_force(p, r_n, dr_n)
    f_t = pm.cutting_force(p, b1, r_n, dr_n, dr_t)
    n, t = E.frame(m.edge, x)
    s = E.sgn_reg(dr_t, p.v_reg)
    F = -lam * n - f_t * s * t
    return {"F_tip[1]": float(F[0]), "F_tip[2]": float(F[1]), "lambda": lam, "f_t": f_t,
            "r_n": r_n, "r_t": r_t, "dr_n": dr_n, "dr_t": dr_t,
            "burr_height": pm.burr_height(m, r_t), "chamfer_depth": r_n if contact else 0.0,
            "MRR": pm.mrr(m, r_n, r_t, dr_t), "removed_volume": float(state[0]), "b1": b1,
            "in_contact": 1.0 if contact else 0.0,
            **dict(zip(pm.OUTPUT_NAMES[14:], pm.force_jacobians(m, *map(float, inputs))
                       if contact else (0.0,) * 8))}


@pytest.fixture(params=["straight", "arc", "table"])
def setup(request, tmp_path):
    if request.param == "straight":
        return pm.setup(ProcessParams(b2=3.0))
    if request.param == "arc":
        return pm.setup(ProcessParams(edge_kind=1))
    f = tmp_path / "burr.csv"
    f.write_text("r_t,h\n-0.1,0.0005\n0.0,0.002\n0.1,0.001\n")
    return pm.setup(ProcessParams(burr_table=str(f)))


def test_outputs_and_step_equal_the_pieces_exactly(setup):
    rng = np.random.default_rng(7)
    for _ in range(500):
        r_n = 2e-4 * rng.normal()                 # in and out of contact
        r_t = 0.12 * rng.uniform(-1, 1)           # inside and outside the burr profile
        x = E.point(setup.edge, r_n, r_t)
        u = [*x, *(0.02 * rng.normal(size=2))]
        if rng.random() < 0.2:
            u[2 + rng.integers(2)] *= 1e-3        # inside the sign regularization
        state = [1e-6 * rng.random()]
        ref = _outputs_from_pieces(state, u, setup)
        assert pm.outputs(state, u, setup) == ref
        h = 1.0 / 3000.0
        new, out = pm.step(state, u, 0.0, h, setup)
        ref_new = np.asarray(state, float) + h * pm.derivatives(state, u, setup)
        assert new.tolist() == ref_new.tolist()
        assert out == _outputs_from_pieces(ref_new, u, setup)


def test_a_repeated_evaluation_gives_a_fresh_dict():
    m = pm.setup()
    u = [0.8501, -0.02, 0.0001, 0.01]
    first = pm.outputs([0.0], u, m)
    first["lambda"] = -1.0                       # the caller's dict is its own
    new, again = pm.step([0.0], u, 0.0, 1e-3, m)
    assert again == _outputs_from_pieces(new, u, m)
