"""Sparse scheduled LU of the shifted matrix (linalg.factor_shifted_sym and its solves)."""
import os
import sys

import numpy as np
import pytest

from turbo_rig.solvers import linalg

sys.path.insert(0, os.path.dirname(__file__))
import stiff_systems as ss  # noqa: E402


def _second_order(K, C):
    """J = [[0, I], [K, C]] for an nq-DOF mechanical system."""
    nq = K.shape[0]
    n = nq + C.shape[0]
    J = np.zeros((n, n))
    J[:nq, nq:2 * nq] = np.eye(nq)
    J[nq:, :nq] = K
    J[nq:, nq:] = C
    return J


def _band_border(rng, m, bw, border, scale=50.0):
    """Random m x m band (half-width bw) with ``border`` dense last rows/columns."""
    A = np.zeros((m, m))
    for i in range(m):
        for j in range(max(0, i - bw), min(m, i + bw + 1)):
            A[i, j] = rng.standard_normal() * scale
    A[m - border:, :] = rng.standard_normal((border, m)) * scale
    A[:, m - border:] = rng.standard_normal((m, border)) * scale
    return A


def _check(J, d, nrep=1, rhs_cols=5, rtol=1e-11):
    """factor_shifted_sym + both solves against numpy on E = d I - J; returns iw."""
    n = J.shape[0]
    nq = linalg.second_order_split(J)
    m = n - nq
    iw, fw = linalg.sym_workspace(n)
    S = np.empty((m, m))
    piv = np.empty(m, dtype=np.int64)
    E = d * np.eye(n) - J
    rng = np.random.default_rng(7)
    for _ in range(nrep):
        assert linalg.factor_shifted_sym(J, nq, d, S, piv, iw, fw)
        r = rng.standard_normal(n)
        x = r.copy()
        linalg.solve_shifted_sym(J, nq, d, S, piv, iw, x, np.empty(m))
        ref = np.linalg.solve(E, r)
        assert np.allclose(x, ref, rtol=rtol, atol=rtol * np.abs(ref).max())
        R = rng.standard_normal((n, rhs_cols))
        X = R.copy()
        linalg.solve_shifted_mat_sym(J, nq, d, S, piv, iw, X, np.empty((m, rhs_cols)))
        REF = np.linalg.solve(E, R)
        assert np.allclose(X, REF, rtol=rtol, atol=rtol * np.abs(REF).max())
    return iw


@pytest.mark.parametrize('nq,extra', [(0, 0), (14, 0), (12, 3)])
def test_random_dense(nq, extra):
    """Dense random J (first-order and second-order form): equal to numpy's solve."""
    J = ss.random_second_order_jacobian(nq, extra)[2]
    iw = _check(J, 37.0, nrep=3)
    st = linalg.sym_stats(iw)
    assert st['dense']                       # dense pattern: dense fallback path
    assert st['analyses'] == 1


@pytest.mark.parametrize('seed', range(4))
def test_random_band_border(seed):
    """Band + border K and C (the rotor's structure), repeated factorisations."""
    rng = np.random.default_rng(seed)
    nq = 28
    K = _band_border(rng, nq, 3, 4, scale=1e4)
    C = _band_border(rng, nq, 3, 4, scale=50.0)
    J = _second_order(K, C)
    iw = _check(J, 1750.0, nrep=3)
    st = linalg.sym_stats(iw)
    assert not st['dense'] and st['analyses'] == 1
    assert st['factor_ops'] < 28 ** 3 / 6


def test_first_order_sparse():
    """nq = 0 (no second-order form): sparse LU of E itself."""
    rng = np.random.default_rng(3)
    J = _band_border(rng, 40, 2, 3)
    assert linalg.second_order_split(J) == 0
    iw = _check(J, 20.0, nrep=2)
    assert not linalg.sym_stats(iw)['dense']


def test_pivoting_required_falls_back():
    """A zero diagonal in the stored order fails the threshold test: partial pivoting."""
    m = 30
    A = np.zeros((m, m))
    for i in range(m - 1):                    # tridiagonal with tiny diagonal
        A[i, i + 1] = 1.0 + i
        A[i + 1, i] = -2.0 - i
    J = -A.copy()                             # E = d I + A with d tiny
    iw = _check(J, 1e-9, nrep=5, rtol=1e-9)
    st = linalg.sym_stats(iw)
    # two failed attempts, then the next calls go dense directly (still correct)
    assert st['fallbacks'] == linalg.FALL_RUN and not st['sparse_factors']
    # a well-shifted matrix with the same pattern goes back to the sparse factors
    _check_same_ws(J, 100.0, iw)


def _check_same_ws(J, d, iw):
    n = J.shape[0]
    S = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    fw = np.zeros(linalg.sym_fwork_size(n))
    iw[:] = 0
    assert linalg.factor_shifted_sym(J, 0, d, S, piv, iw, fw)
    assert linalg.sym_stats(iw)['sparse_factors']
    r = np.arange(n, dtype=float)
    x = r.copy()
    linalg.solve_shifted_sym(J, 0, d, S, piv, iw, x, np.empty(n))
    assert np.allclose(x, np.linalg.solve(d * np.eye(n) - J, r), rtol=1e-12, atol=1e-12)


def test_near_singular():
    """Ill-conditioned E (d next to an eigenvalue): residual at the level of LAPACK's."""
    rng = np.random.default_rng(11)
    n = 40
    A = _band_border(rng, n, 2, 3, scale=1.0)
    J = A + A.T                               # symmetric: real eigenvalues
    lam = np.linalg.eigvalsh(J)
    d = lam[n // 2] * (1 + 1e-10)
    E = d * np.eye(n) - J
    assert np.linalg.cond(E) > 1e8
    iw, fw = linalg.sym_workspace(n)
    S = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    assert linalg.factor_shifted_sym(J, 0, d, S, piv, iw, fw)
    r = rng.standard_normal(n)
    x = r.copy()
    linalg.solve_shifted_sym(J, 0, d, S, piv, iw, x, np.empty(n))
    ref = np.linalg.solve(E, r)
    res = np.linalg.norm(E @ x - r) / (np.linalg.norm(E, 1) * np.linalg.norm(x))
    res_ref = np.linalg.norm(E @ ref - r) / (np.linalg.norm(E, 1) * np.linalg.norm(ref))
    assert res < 100 * max(res_ref, 1e-16)


def test_singular_returns_false():
    """An exactly singular E is reported (zero pivot column)."""
    n = 12
    J = np.zeros((n, n))
    for i in range(n - 1):
        J[i, i + 1] = 1.0
    d = 0.0                                   # E = -J: strictly upper, singular
    iw, fw = linalg.sym_workspace(n)
    S = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    assert not linalg.factor_shifted_sym(J, 0, d, S, piv, iw, fw)


def test_pattern_change_reanalyses():
    """A nonzero outside the stored pattern is detected exactly and re-analysed."""
    rng = np.random.default_rng(5)
    nq = 16
    K = _band_border(rng, nq, 1, 2, scale=100.0)
    C = _band_border(rng, nq, 1, 2, scale=10.0)
    J = _second_order(K, C)
    iw = _check(J, 300.0)
    assert linalg.sym_stats(iw)['analyses'] == 1
    J2 = J.copy()
    J2[nq + 3, nq + 11] = 7.0                 # new coupling
    J2[nq + 9, 0] = -3.0
    n = J.shape[0]
    S = np.empty((nq, nq))
    piv = np.empty(nq, dtype=np.int64)
    iw2, fw2 = linalg.sym_workspace(n)
    assert linalg.factor_shifted_sym(J, nq, 300.0, S, piv, iw2, fw2)
    assert linalg.factor_shifted_sym(J2, nq, 300.0, S, piv, iw2, fw2)
    assert linalg.sym_stats(iw2)['analyses'] == 2
    r = rng.standard_normal(n)
    x = r.copy()
    linalg.solve_shifted_sym(J2, nq, 300.0, S, piv, iw2, x, np.empty(nq))
    assert np.allclose(x, np.linalg.solve(300.0 * np.eye(n) - J2, r), rtol=1e-12,
                       atol=1e-14)
    # the union pattern still covers the old matrix: no further analysis
    assert linalg.factor_shifted_sym(J, nq, 300.0, S, piv, iw2, fw2)
    assert linalg.sym_stats(iw2)['analyses'] == 2


def test_nonfinite_propagates():
    """NaN in J propagates into the solution (never silently dropped)."""
    rng = np.random.default_rng(2)
    nq = 10
    J = _second_order(_band_border(rng, nq, 1, 1), _band_border(rng, nq, 1, 1))
    n = 2 * nq
    iw, fw = linalg.sym_workspace(n)
    S = np.empty((nq, nq))
    piv = np.empty(nq, dtype=np.int64)
    linalg.factor_shifted_sym(J, nq, 50.0, S, piv, iw, fw)
    for pos in [(nq + 2, nq + 2), (nq + 4, 0), (nq + 1, nq + 8)]:
        Jn = J.copy()
        Jn[pos] = np.nan
        linalg.factor_shifted_sym(Jn, nq, 50.0, S, piv, iw, fw)
        x = np.ones(n)
        linalg.solve_shifted_sym(Jn, nq, 50.0, S, piv, iw, x, np.empty(nq))
        assert not np.all(np.isfinite(x))


def test_rotor_jacobian(paper_jacobian):
    """The paper rotor's Jacobian: sparse path taken, equal to numpy, few operations."""
    J = paper_jacobian
    n = J.shape[0]
    nq = linalg.second_order_split(J)
    assert nq == n // 2
    for h in [2e-4, 1e-3, 2.7e-3, 5e-3]:
        iw = _check(J, 1.0 / (h * 0.2119), nrep=2, rhs_cols=n + 1, rtol=1e-10)
        st = linalg.sym_stats(iw)
        assert not st['dense']
        assert st['factor_ops'] < 1000


@pytest.fixture(scope='module')
def paper_jacobian():
    """J of the paper rotor at omega_bar = 10 on a state after a transient."""
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    from turbo_rig.solvers.integrate import integrate
    import os
    cfg = os.path.join(os.path.dirname(__file__), '..', 'config', 'paper_turbocharger.yaml')
    s = build_model(load_config(cfg)).system(omega_bar=10.0)
    n = s.n
    T = s.period(s.p)
    y = integrate(s, 1e-3 * np.sin(1.0 + np.arange(n)), T * np.arange(6), rtol=1e-7,
                  atol=1e-9).y[-1]
    J = np.empty((n, n))
    s.jac(0.0, y, s.p, J)
    return J
