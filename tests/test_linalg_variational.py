"""Monodromy of the paper rotor through the sparse linear algebra of the integrator.

The variational stages use the sparse factors of ``linalg.factor_shifted_sym`` (explicit
inverse of the Schur matrix from them) and one product for dA/dt; checked against central
differences of the flow, and the Schur path against the full-matrix path (nq = 0).
"""
import os

import numpy as np
import pytest

from turbo_rig.solvers import integrate as ig
from turbo_rig.solvers import rosenbrock as rb

CFG = os.path.join(os.path.dirname(__file__), '..', 'config', 'paper_turbocharger.yaml')


@pytest.fixture(scope='module')
def rotor():
    """Paper rotor at omega_bar = 10, a state after a short transient, and its period."""
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    s = build_model(load_config(CFG)).system(omega_bar=10.0)
    T = s.period(s.p)
    y = ig.integrate(s, 1e-3 * np.sin(1.0 + np.arange(s.n)), T * np.arange(4), rtol=1e-7,
                     atol=1e-9).y[-1]
    return s, y, T


def _run(s, y, T, structure):
    n = s.n
    Z = np.zeros((n, n))
    Z[:, :] = np.eye(n)
    yout = np.full((2, n), np.nan)
    info = np.zeros(rb.NINFO)
    rb.run(rb.METHODS['rodas5p'], s.rhs, s.jac, rb.no_event, np.ascontiguousarray(s.p), y,
           np.array([0.0, T]), 1e-8, np.full(n, 1e-10), -1.0, -1.0, 10 ** 7, False, True,
           1e-12, yout, Z, -1, 0.0, info, np.full(n, np.nan), structure=structure)
    assert info[rb.I_STATUS] == 0
    return yout[1], Z, info


def test_rotor_monodromy_vs_finite_differences(rotor):
    """Columns of Phi over a quarter period equal central differences of the flow."""
    s, y, T = rotor
    Tq = 0.25 * T
    r = ig.flow(s, y, 0.0, Tq, variational=True, rtol=1e-9, atol=1e-11)
    assert r.status == 0
    scale = np.abs(r.phi).max()
    for j in [0, 5, 17, 30, 44, 55]:
        e = np.zeros(s.n)
        e[j] = 1e-6 * max(1.0, abs(y[j]))
        yp = ig.flow(s, y + e, 0.0, Tq, rtol=1e-11, atol=1e-13).y
        ym = ig.flow(s, y - e, 0.0, Tq, rtol=1e-11, atol=1e-13).y
        fd = (yp - ym) / (2 * e[j])
        assert np.max(np.abs(r.phi[:, j] - fd)) < 5e-7 * scale   # measured <= 6e-8


def test_schur_path_equals_full_matrix_path(rotor):
    """One period: the second-order Schur path and the plain (nq = 0) sparse LU agree."""
    s, y, T = rotor
    y1, Z1, info1 = _run(s, y, T, True)
    y2, Z2, info2 = _run(s, y, T, False)
    assert info1[rb.I_NQ] == s.n // 2 and info2[rb.I_NQ] == 0
    assert np.max(np.abs(y1 - y2)) < 1e-10 * np.abs(y1).max()      # measured 2e-13
    assert np.max(np.abs(Z1 - Z2)) < 1e-10 * np.abs(Z1).max()
