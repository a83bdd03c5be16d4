"""Compiled stiff integrator (turbo_rig.solvers.integrate) against closed forms and scipy.

Known answers: matrix exponential and the forced particular solution of linear systems,
scipy Radau at tight tolerance (Van der Pol mu=1000, Robertson), the method order from
fixed-step runs, closed-form impact time of a falling body, LAPACK for the linear algebra.
"""
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.linalg import expm

from turbo_rig.solvers import linalg
from turbo_rig.solvers import rosenbrock as rb
from turbo_rig.solvers.integrate import integrate
from turbo_rig.solvers.reference import integrate_scipy

sys.path.insert(0, os.path.dirname(__file__))
import stiff_systems as ss  # noqa: E402

METHODS = ['rodas4', 'rodas5p']


def _forced_exact(A, b, w, y0, t):
    """Closed form of y' = A y + b cos(w t): y_p = Re(Y e^{iwt}), Y = (iwI - A)^-1 b."""
    Y = np.linalg.solve(1j * w * np.eye(len(b)) - A, b)
    yp = lambda tt: np.real(Y * np.exp(1j * w * tt))  # noqa: E731
    return np.array([expm(A * tt) @ (y0 - yp(0.0)) + yp(tt) for tt in t])


@pytest.mark.parametrize('method', METHODS)
def test_linear_stiff_matches_expm(method):
    A = ss.stiff_linear_matrix()
    assert np.linalg.eigvals(A).real.min() < -9e3      # stiffness ratio ~1e5
    s = ss.linear_system(A)
    y0 = np.linspace(1.0, 2.0, 6)
    t = np.linspace(0.0, 10.0, 21)
    tr = integrate(s, y0, t, rtol=1e-9, atol=1e-12, method=method)
    assert tr.status == 0 and tr.success
    exact = np.array([expm(A * tt) @ y0 for tt in t])
    assert np.max(np.abs(tr.y - exact)) < 2e-8 * np.max(np.abs(exact))
    # an explicit method would need > 1e4 * 10 / 3 steps for stability alone
    assert tr.nsteps < 5000
    # one Jacobian per accepted step; rejected steps reuse it (same point)
    assert tr.njev <= tr.naccept + 1 and tr.nlu == tr.nsteps


@pytest.mark.parametrize('method', METHODS)
def test_forced_linear_closed_form(method):
    A = ss.stiff_linear_matrix(seed=3)
    b = np.array([1.0, -2.0, 0.5, 0.0, 3.0, 1.0])
    w = 3.0
    s = ss.linear_system(A, b, w)
    y0 = np.zeros(6)
    t = np.linspace(0.0, 6.0, 13)
    tr = integrate(s, y0, t, rtol=1e-10, atol=1e-12, method=method)
    exact = _forced_exact(A, b, w, y0, t)
    assert np.max(np.abs(tr.y - exact)) < 1e-8 * np.max(np.abs(exact))


def test_van_der_pol_stiff_vs_radau():
    s = ss.vdp_system(1000.0)
    y0 = np.array([2.0, 0.0])
    t = np.linspace(0.0, 2000.0, 41)          # past the first relaxation jump (~807)
    ref = integrate_scipy(s, y0, t, method='Radau', rtol=1e-10, atol=1e-10)
    assert ref.status == 0
    for method in METHODS:
        tr = integrate(s, y0, t, rtol=1e-9, atol=1e-9, method=method)
        assert tr.status == 0
        # x is smooth except at the relaxation jumps; compare where |x| > 1.2 (slow phase)
        slow = np.abs(ref.y[:, 0]) > 1.2
        assert slow.sum() > 20
        assert np.max(np.abs(tr.y[slow, 0] - ref.y[slow, 0])) < 1e-6
        assert tr.nsteps < 20000


def test_robertson_vs_radau():
    s = ss.robertson_system()
    y0 = np.array([1.0, 0.0, 0.0])
    t = np.concatenate([[0.0], np.logspace(-5, 5, 21)])
    ref = integrate_scipy(s, y0, t, method='Radau', rtol=1e-11, atol=1e-16)
    tr = integrate(s, y0, t, rtol=1e-8, atol=1e-14)
    assert tr.status == 0
    rel = np.abs(tr.y - ref.y) / (np.abs(ref.y) + 1e-12)
    assert np.max(rel[1:]) < 1e-5
    # mass conservation y1 + y2 + y3 = 1 is linear: kept to round-off by the method
    assert np.max(np.abs(tr.y.sum(axis=1) - 1.0)) < 1e-12


@pytest.mark.parametrize('method,order', [('rodas4', 4), ('rodas5p', 5)])
def test_convergence_order_fixed_steps(method, order):
    """Global error of fixed-step runs on the forced Duffing oscillator ~ h**order."""
    s = ss.duffing_system()
    y0 = np.array([1.0, 0.0])
    T = 10.0
    ref = integrate(s, y0, [0.0, T], rtol=1e-13, atol=1e-15, method='rodas5p').y[-1]
    errs = []
    for N in (100, 200, 400):
        h = T / N
        # tolerances so loose that every step is accepted: steps fixed at h
        tr = integrate(s, y0, [0.0, T], rtol=1.0, atol=1e3, h0=h, hmax=h, method=method)
        assert tr.naccept == N and tr.nreject == 0
        errs.append(np.max(np.abs(tr.y[-1] - ref)))
    slopes = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(slopes - order) < 0.4), slopes


@pytest.mark.parametrize('method', METHODS)
def test_error_falls_with_tolerance(method):
    s = ss.duffing_system()
    y0 = np.array([1.0, 0.0])
    t = np.linspace(0.0, 20.0, 11)
    ref = integrate(s, y0, t, rtol=1e-13, atol=1e-15, method='rodas5p').y
    errs = []
    for tol in (1e-4, 1e-6, 1e-8):
        errs.append(np.max(np.abs(integrate(s, y0, t, rtol=tol, atol=tol, method=method).y
                                  - ref)))
    assert errs[0] / errs[1] > 30 and errs[1] / errs[2] > 30, errs
    assert errs[2] < 1e-6


def test_output_times_exact_and_stroboscopic():
    A = ss.stiff_linear_matrix(seed=1)
    b = np.ones(6)
    w = 2.0
    T = 2 * np.pi / w
    s = ss.linear_system(A, b, w)
    y0 = np.zeros(6)
    t = 0.1 + T * np.arange(9)        # stroboscopic grid not aligned with t = 0
    tr = integrate(s, y0, t, rtol=1e-9, atol=1e-12)
    assert np.array_equal(tr.t, t)
    # closed form from the start time t[0]: shift the forcing phase
    Y = np.linalg.solve(1j * w * np.eye(6) - A, b)
    yp = lambda tt: np.real(Y * np.exp(1j * w * tt))  # noqa: E731
    exact = np.array([expm(A * (tt - t[0])) @ (y0 - yp(t[0])) + yp(tt) for tt in t])
    assert np.max(np.abs(tr.y - exact)) < 1e-8
    # the samples are taken at t = t0 + k T exactly: a quarter-step offset would show
    assert np.max(np.abs(tr.y[-1] - (expm(A * (t[-1] - t[0] - 1e-3)) @ (y0 - yp(t[0]))
                                     + yp(t[-1] - 1e-3)))) > 1e-5


def test_dense_output_mode():
    s = ss.duffing_system()
    y0 = np.array([1.0, 0.0])
    t = np.linspace(0.0, 10.0, 2001)
    ref = integrate(s, y0, t, rtol=1e-12, atol=1e-14)
    for method in METHODS:
        a = integrate(s, y0, t, rtol=1e-8, atol=1e-10, land=False, method=method)
        assert np.array_equal(a.t, t)
        assert np.max(np.abs(a.y - ref.y)) < 1e-7
        assert a.naccept < 1000          # far fewer steps than output times


@pytest.mark.parametrize('c', [0.0, 0.7])
def test_event_falling_body(c):
    g, x0 = 9.81, 10.0
    s = ss.fall_system(g=g, c=c)
    t_hit, v_hit = ss.fall_hit(g, x0, c)
    t = np.linspace(0.0, 5.0, 51)
    tr = integrate(s, np.array([x0, 0.0]), t, rtol=1e-10, atol=1e-12)
    assert tr.status == 1 and tr.success
    assert abs(tr.t_event - t_hit) < 1e-9
    assert abs(tr.y_event[0]) < 1e-8 and abs(tr.y_event[1] - v_hit) < 1e-8
    assert tr.t[-1] <= tr.t_event < tr.t[-1] + 0.1 + 1e-12
    assert np.array_equal(tr.t, t[t <= t_hit])
    # the reference path finds the same event
    ref = integrate_scipy(s, np.array([x0, 0.0]), t, method='DOP853', rtol=1e-12,
                          atol=1e-12)
    assert ref.status == 1 and abs(ref.t_event - t_hit) < 1e-9


def test_event_already_triggered_and_disabled():
    s = ss.fall_system(ground=20.0)     # starts below the ground: event <= 0 at t0
    tr = integrate(s, np.array([10.0, 0.0]), [0.0, 1.0])
    assert tr.status == 1 and tr.t_event == 0.0 and len(tr.t) == 1
    tr = integrate(s, np.array([10.0, 0.0]), [0.0, 1.0], event=False)
    assert tr.status == 0 and len(tr.t) == 2


def test_max_steps_guard_returns_partial_result():
    s = ss.vdp_system(1000.0)
    t = np.linspace(0.0, 3000.0, 301)
    tr = integrate(s, np.array([2.0, 0.0]), t, max_steps=100)
    assert tr.status == -1 and not tr.success
    assert 'Maximum number of steps' in tr.message
    assert tr.nsteps == 100 and 1 <= len(tr.t) < len(t)
    assert np.all(np.isfinite(tr.y))


def test_invalid_arguments():
    s = ss.duffing_system()
    with pytest.raises(ValueError):
        integrate(s, np.zeros(2), [1.0, 0.0])
    with pytest.raises(ValueError):
        integrate(s, np.zeros(3), [0.0, 1.0])
    with pytest.raises(ValueError):
        integrate(s, np.zeros(2), [0.0, 1.0], atol=0.0)
    with pytest.raises(ValueError):
        integrate(s, np.zeros(2), [0.0, 1.0], method='euler')


@pytest.mark.parametrize('nq,extra', [(0, 0), (14, 0), (12, 3)])
def test_shifted_solves_match_lapack(nq, extra):
    """E = d I - J solved through the second-order Schur path equals numpy's solve."""
    rng, n, J = ss.random_second_order_jacobian(nq, extra)
    assert linalg.second_order_split(J) == nq
    d = 37.0
    E = d * np.eye(n) - J
    m = n - nq
    S = np.empty((m, m))
    piv = np.empty(m, dtype=np.int64)
    assert linalg.factor_shifted(J, nq, d, S, piv)
    r = rng.standard_normal(n)
    x = r.copy()
    linalg.solve_shifted(J, nq, d, S, piv, x, np.empty(m))
    assert np.allclose(x, np.linalg.solve(E, r), rtol=1e-12, atol=1e-12)
    R = rng.standard_normal((n, 5))
    X = R.copy()
    linalg.solve_shifted_mat(J, nq, d, S, piv, X, np.empty((m, 5)))
    assert np.allclose(X, np.linalg.solve(E, R), rtol=1e-12, atol=1e-12)


def test_second_order_split_rejects_other_patterns():
    J = np.zeros((4, 4))
    J[0, 2] = 1.0
    J[1, 3] = 2.0          # not a unit row
    assert linalg.second_order_split(J) == 0
    assert linalg.second_order_split(np.eye(4)) == 0


def test_chain_n56_uses_schur_path_and_matches_lsoda():
    s = ss.chain_system()
    assert s.n == 56
    lam = np.linalg.eigvals(s.J(0.0, np.zeros(56)))
    assert lam.real.min() < -2000.0
    T = 2 * np.pi / 10.0
    t = T * np.arange(6)
    y0 = np.zeros(56)
    ref = integrate_scipy(s, y0, t, method='Radau', rtol=1e-10, atol=1e-12)
    info_nq = []
    for structure in (True, False):
        yout = np.full((t.size, 56), np.nan)
        info = np.zeros(rb.NINFO)
        rb.run(rb.METHODS['rodas5p'], s.rhs, s.jac, rb.no_event, s.p, y0, t, 1e-8,
               np.full(56, 1e-10), -1.0, -1.0, 10 ** 6, False, True, 1e-12, yout,
               np.empty((56, 0)), -1, 0.0, info, np.empty(56), structure=structure)
        info_nq.append(info[rb.I_NQ])
        assert info[rb.I_STATUS] == 0
        assert np.max(np.abs(yout - ref.y)) < 1e-6 * max(1.0, np.max(np.abs(ref.y)))
    assert info_nq == [28, 0]


CACHE_CHECK = r'''
import sys, numpy as np
sys.path.insert(0, sys.argv[1])
from turbo_rig.solvers import rosenbrock as rb
from turbo_rig.solvers.integrate import integrate
import stiff_systems as ss
tr = integrate(ss.duffing_system(), np.array([1.0, 0.0]), [0.0, 1.0])
st = rb.solve.stats
print(sum(st.cache_hits.values()), sum(st.cache_misses.values()), len(rb.solve.signatures),
      tr.status)
'''


def test_compiled_core_is_loaded_from_cache_in_a_new_process():
    here = os.path.dirname(os.path.abspath(__file__))
    # this process compiled (or loaded) the core already, so the cache index exists
    integrate(ss.duffing_system(), np.array([1.0, 0.0]), [0.0, 1.0])
    cache_dir = os.path.join(os.path.dirname(rb.__file__), '__pycache__')
    assert any(f.startswith('rosenbrock.solve') and f.endswith('.nbi')
               for f in os.listdir(cache_dir))
    out = subprocess.run([sys.executable, '-c', CACHE_CHECK, here], capture_output=True,
                         text=True, timeout=300, check=True).stdout.split()
    hits, misses, nsig, status = map(int, out[-4:])
    assert hits >= 1 and misses == 0 and nsig == 1 and status == 0
