"""Clamped-mass assumed modes of one link: the frequency equation, its roots and the
normalized mode shapes (readme, "Mode shapes: clamped-mass modes").

:func:`clamped_mass_modes` gives the shapes ``phi`` of unit generalized mass (so the modal
stiffness is ``omega_j^2`` [1/s^2]) for a link clamped at its joint with a rigid body at
its tip; :func:`clamped_mass_roots` the roots ``b l`` of :func:`frequency_function`.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
from scipy.optimize import brentq

from ..params import plain


def frequency_function(lam, mbar: float, jbar: float):
    """Frequency equation of a clamped beam with a tip body, divided by cosh(lam).

    ``lam = b l``, ``mbar = M_tip / (rho l)``, ``jbar = J_tip / (rho l^3)``. Its roots are
    the eigenvalues b l. It is ``f / cosh`` with
    ``f = 1 + c ch + mbar lam (c sh - s ch) - jbar lam^3 (s ch + c sh)
    + mbar jbar lam^4 (1 - c ch)`` (expanded determinant of the two tip conditions,
    derived in the readme), bounded for large lam."""
    lam = np.asarray(lam, dtype=float)
    c, s = np.cos(lam), np.sin(lam)
    th = np.tanh(lam)
    ich = 1.0 / np.cosh(lam)
    mu = mbar * lam
    nu = jbar * lam ** 3
    return ich + c + mu * (c * th - s) - nu * (s + c * th) + mu * nu * (ich - c)


def clamped_mass_roots(n: int, mbar: float, jbar: float, dlam: float = 2e-3) -> np.ndarray:
    """The first ``n`` roots b l of :func:`frequency_function`, by bracketing on a grid of
    step ``dlam`` and brentq (xtol 1e-15). ``ValueError`` where there are not ``n`` below
    ``n pi``: a tip body lowers every root of the free cantilever, whose n-th lies below
    n pi, so only a tip body or link out of the model's range (not finite mbar, jbar) gets
    there; the search then stops instead of running on."""
    roots: list[float] = []
    lo = 1e-9
    lam_max = n * math.pi
    while len(roots) < n:
        if lo >= lam_max:
            raise ValueError(f"its frequency equation has no {n} roots below b l = "
                             f"{plain(lam_max)} (tip body M/(rho l) = {plain(mbar)}, "
                             f"J/(rho l^3) = {plain(jbar)})")
        grid = np.arange(lo, lo + 20.0 + 1e-12, dlam)
        f = frequency_function(grid, mbar, jbar)
        idx = np.nonzero(np.sign(f[:-1]) * np.sign(f[1:]) <= 0)[0]
        for k in idx:
            a, b = grid[k], grid[k + 1]
            if f[k] == 0.0:
                r = a
            else:
                r = brentq(frequency_function, a, b, args=(mbar, jbar), xtol=1e-15,
                           rtol=4 * np.finfo(float).eps, maxiter=200)
            if not roots or r - roots[-1] > 1e-9:
                roots.append(r)
            if len(roots) == n:
                break
        lo = grid[-1]
    return np.array(roots)


@dataclasses.dataclass(frozen=True)
class Modes:
    """Clamped-mass mode shapes of one link (unit generalized mass).

    ``phi_j(x) = S_j/2 e^{b_j x} + D_j/2 e^{-b_j x} - C1_j cos b_j x - C2_j sin b_j x``,
    the numerically stable form of ``C1 (cosh - cos) + C2 (sinh - sin)`` with
    ``S = C1 + C2``, ``D = C1 - C2`` computed without cancellation."""

    l: float
    rho: float
    EI: float
    M_tip: float
    J_tip: float
    lam: np.ndarray    # b_j l
    beta: np.ndarray   # b_j (1/m)
    omega: np.ndarray  # clamped-mass natural frequencies (rad/s)
    C1: np.ndarray
    C2: np.ndarray
    S: np.ndarray
    D: np.ndarray

    def eval(self, x, der: int = 0) -> np.ndarray:
        """``phi_j^(der)(x)`` for all modes: array of shape ``x.shape + (n_e,)``."""
        x = np.asarray(x, dtype=float)[..., None]
        b = self.beta
        bx = b * x
        # exp(b x) is large only where S is correspondingly small (S ~ e^{-b l})
        E = 0.5 * self.S * np.exp(bx)
        e = 0.5 * self.D * np.exp(-bx)
        c, s = np.cos(bx), np.sin(bx)
        if der == 0:
            v = E + e - self.C1 * c - self.C2 * s
        elif der == 1:
            v = E - e + self.C1 * s - self.C2 * c
        elif der == 2:
            v = E + e + self.C1 * c + self.C2 * s
        elif der == 3:
            v = E - e - self.C1 * s + self.C2 * c
        else:
            raise ValueError("der must be 0..3")
        return v * b ** der


def gauss_legendre(n: int, l: float):
    """Gauss-Legendre points and weights of order n on [0, l]."""
    xg, wg = _legendre(n)
    return 0.5 * l * (xg + 1.0), 0.5 * l * wg


@functools.lru_cache(maxsize=None)
def _legendre(n: int):
    """numpy's Gauss-Legendre points and weights of order n on [-1, 1], computed once per
    process (an eigenvalue problem of order n: every arm model built asks for them)."""
    xg, wg = np.polynomial.legendre.leggauss(n)
    xg.setflags(write=False)
    wg.setflags(write=False)
    return xg, wg


def n_gauss(lam_max: float) -> int:
    """Quadrature order that integrates products of the modes up to ``b l = lam_max``
    to rounding."""
    return int(60 + 6 * math.ceil(lam_max))


def clamped_mass_modes(l: float, rho: float, EI: float, M_tip: float, J_tip: float,
                       n: int) -> Modes:
    """The first ``n`` clamped-mass modes of a uniform Euler-Bernoulli link, normalized to
    unit generalized mass ``int rho phi^2 + M_tip phi(l)^2 + J_tip phi'(l)^2 = 1``."""
    mbar = M_tip / (rho * l)
    jbar = J_tip / (rho * l ** 3)
    lam = clamped_mass_roots(n, mbar, jbar)
    beta = lam / l
    mu = mbar * lam
    # coefficients from the shear condition, scaled by 2 e^{-lam}: C1 = B', C2 = -A'
    e1 = np.exp(-lam)
    e2 = e1 * e1
    c, s = np.cos(lam), np.sin(lam)
    Bp = (1 + e2) + 2 * c * e1 + mu * (1 - e2 - 2 * s * e1)
    Ap = (1 - e2) - 2 * s * e1 + mu * (1 + e2 - 2 * c * e1)
    C1, C2 = Bp, -Ap
    S = 2 * e2 + 2 * (c + s) * e1 + mu * (-2 * e2 + 2 * (c - s) * e1)   # = C1 + C2
    D = C1 - C2
    md = Modes(l, rho, EI, M_tip, J_tip, lam, beta, np.zeros(n), C1, C2, S, D)
    xg, wg = gauss_legendre(n_gauss(lam[-1]), l)
    ph = md.eval(xg)
    m = rho * (wg @ ph ** 2) + M_tip * md.eval(l) ** 2 + J_tip * md.eval(l, 1) ** 2
    k = 1.0 / np.sqrt(m)
    omega = np.sqrt(EI / rho) * beta ** 2
    return Modes(l, rho, EI, M_tip, J_tip, lam, beta, omega, C1 * k, C2 * k, S * k, D * k)
