"""Single-link oracles for the clamped-mass modes and the assumed-mode discretization.

Every reference value is computed here, independently of the model: the textbook
frequency equations are solved with brentq, and a Hermite finite-element beam is built
from its element matrices.
"""
import math

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

from fmus.plant import model


def _roots(f, n, lam_max=40.0, npts=400001):
    g = np.linspace(1e-6, lam_max, npts)
    v = f(g)
    idx = np.nonzero(np.sign(v[:-1]) != np.sign(v[1:]))[0][:n]
    assert len(idx) == n
    return np.array([brentq(f, g[k], g[k + 1], xtol=1e-15, rtol=1e-15) for k in idx])


def _tip_body_equation(mbar, jbar):
    """Clamped beam with tip mass M and rotary inertia J (e.g. Blevins; Laura et al. 1974):
    1 + c ch + (M b/rho)(c sh - s ch) - (J b^3/rho)(ch s + sh c) + (M J b^4/rho^2)(1 - c ch),
    written with lam = b l, mbar = M/(rho l), jbar = J/(rho l^3), divided by cosh."""
    def f(lam):
        c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
        return (1 + c * ch + mbar * lam * (c * sh - s * ch) - jbar * lam ** 3 * (ch * s + sh * c)
                + mbar * jbar * lam ** 4 * (1 - c * ch)) / ch
    return f


def _fe_beam(l, rho, EI, M_tip, J_tip, ne=120):
    """Clamped Hermite-cubic beam with a lumped tip mass and inertia: omega (rad/s)."""
    h = l / ne
    n = 2 * (ne + 1)
    K = np.zeros((n, n))
    Mm = np.zeros((n, n))
    ke = EI / h ** 3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                 [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    me = rho * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    for e in range(ne):
        i = 2 * e
        K[i:i + 4, i:i + 4] += ke
        Mm[i:i + 4, i:i + 4] += me
    Mm[-2, -2] += M_tip
    Mm[-1, -1] += J_tip
    return np.sqrt(eigh(K[2:, 2:], Mm[2:, 2:], eigvals_only=True))


def test_clamped_free_beta_l():
    md = model.clamped_mass_modes(0.7, 0.3, 2.0, 0.0, 0.0, 4)
    assert md.lam[:2] == pytest.approx([1.8751, 4.6941], abs=5e-5)
    exact = _roots(lambda x: (1 + np.cos(x) * np.cosh(x)) / np.cosh(x), 4)
    np.testing.assert_allclose(md.lam, exact, rtol=1e-12)
    np.testing.assert_allclose(md.omega, exact ** 2 / 0.7 ** 2 * np.sqrt(2.0 / 0.3), rtol=1e-12)


@pytest.mark.parametrize("M_tip,J_tip", [(0.1, 0.0005), (1.2, 0.2), (0.5, 0.05), (2.0, 0.0),
                                         (0.0, 0.01)])
def test_clamped_with_tip_mass_and_inertia(M_tip, J_tip):
    l, rho, EI = 0.5, 0.2, 1.0
    md = model.clamped_mass_modes(l, rho, EI, M_tip, J_tip, 4)
    exact = _roots(_tip_body_equation(M_tip / (rho * l), J_tip / (rho * l ** 3)), 4)
    np.testing.assert_allclose(md.lam, exact, rtol=1e-11)
    # an independent discretization agrees as well (FE error ~ (h/l)^4)
    np.testing.assert_allclose(md.omega[:3], _fe_beam(l, rho, EI, M_tip, J_tip)[:3], rtol=1e-6)


def test_modes_satisfy_the_boundary_conditions_and_are_orthonormal():
    l, rho, EI, Mt, Jt = 0.6, 1.35, 287.0, 2.0, 0.3
    md = model.clamped_mass_modes(l, rho, EI, Mt, Jt, 6)
    w2 = md.omega ** 2
    scale = md.beta ** 3 * np.abs(md.C1)
    np.testing.assert_allclose(md.eval(0.0), 0, atol=1e-12)
    np.testing.assert_allclose(md.eval(0.0, 1), 0, atol=1e-10)
    np.testing.assert_allclose((EI * md.eval(l, 3) + w2 * Mt * md.eval(l)) / (EI * scale), 0,
                               atol=1e-10)
    np.testing.assert_allclose((EI * md.eval(l, 2) - w2 * Jt * md.eval(l, 1)) / (EI * scale), 0,
                               atol=1e-10)
    x, w = np.polynomial.legendre.leggauss(200)
    x = 0.5 * l * (x + 1)
    w = 0.5 * l * w
    ph = md.eval(x)
    G = rho * (ph.T * w) @ ph + Mt * np.outer(md.eval(l), md.eval(l)) \
        + Jt * np.outer(md.eval(l, 1), md.eval(l, 1))
    np.testing.assert_allclose(G, np.eye(6), atol=1e-12)
    d2 = md.eval(x, 2)
    np.testing.assert_allclose(EI * (d2.T * w) @ d2 / w2[:, None], np.eye(6), atol=1e-10)


def _pinned_hub_equation(jh, mbar, jbar):
    """Beam pinned at a hub of inertia J_h (root: y = 0, EI y'' + w^2 J_h y' = 0), tip body
    (EI y''' + w^2 M y = 0, EI y'' - w^2 J y' = 0); y = A1 ch + A2 sh + A3 c + A4 s.
    Determinant of the 4x4 boundary matrix (dimensionless, lam = b l)."""
    def det(lam):
        c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
        mu, nu, nh = mbar * lam, jbar * lam ** 3, jh * lam ** 3
        B = np.array([
            [1.0, 0.0, 1.0, 0.0],
            [1.0, nh, -1.0, nh],
            [sh + mu * ch, ch + mu * sh, s + mu * c, -c + mu * s],
            [ch - nu * sh, sh - nu * ch, -c + nu * s, -s - nu * c]])
        return np.linalg.det(B) / ch ** 2
    return np.vectorize(det)


def test_pinned_link_with_hub_inertia():
    """Coupled rigid + flexible single link, linearized at rest: the eigenfrequencies of
    K against M(0) are a Ritz approximation of the pinned-beam-with-hub problem: upper
    bounds that decrease with n_e and converge to the exact roots."""
    l, rho, EI, Jh, Mp, Jp = 0.5, 0.2, 1.0, 0.1, 0.1, 0.0005
    exact_lam = _roots(_pinned_hub_equation(Jh / (rho * l ** 3), Mp / (rho * l), Jp / (rho * l ** 3)),
                       3, lam_max=12.0, npts=120001)
    exact = exact_lam ** 2 / l ** 2 * np.sqrt(EI / rho)
    prev = None
    for n_e in (2, 3, 4, 6):
        arm = model.build_chain([l], [rho], [EI], [0.0], [Jh], Mp, Jp, n_modes=n_e)
        w2 = eigh(arm.K, model.mass_matrix(arm, np.zeros(arm.nq)), eigvals_only=True)
        assert abs(w2[0]) < 1e-9 * w2[1]           # the rigid rotation
        w = np.sqrt(w2[1:])
        assert np.all(w[:min(3, n_e)] >= exact[:min(3, n_e)] * (1 - 1e-12))
        if prev is not None:
            assert w[0] <= prev * (1 + 1e-13)
        prev = w[0]
    assert w[0] == pytest.approx(exact[0], rel=1e-9)
    np.testing.assert_allclose(w[:3], exact, rtol=1e-8)


def test_reference_frequencies():
    """Regression of the reference set's clamped-mass frequencies (Hz), rounded. (These are
    the values usually quoted for De Luca & Siciliano's example; the paper itself was not
    available here to check them.)"""
    f = model.mode_frequencies(model.build(model.REFERENCE_DE_LUCA))
    np.testing.assert_allclose(f, [0.48, 1.80, 2.18, 15.91], atol=0.006)


@pytest.mark.parametrize("mbar, jbar", [(math.inf, 0.0), (1e300, math.inf), (math.nan, 1.0)])
def test_no_roots_where_the_tip_body_is_out_of_range_is_an_error(mbar, jbar):
    """A tip body lowers every root of the free cantilever, whose n-th lies below n pi: with
    none found there the search stops with a ValueError (it would run on for ever)."""
    with pytest.raises(ValueError, match="has no 2 roots below b l = 6.28"):
        model.clamped_mass_roots(2, mbar, jbar)
    # the roots are below n pi whatever the (finite) tip body
    for mb, jb in [(0.0, 0.0), (100.0, 0.0), (0.0, 100.0), (1e6, 1e6)]:
        assert np.all(model.clamped_mass_roots(4, mb, jb) < np.arange(1, 5) * math.pi)
