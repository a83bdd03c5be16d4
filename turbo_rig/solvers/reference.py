"""Independent reference path: scipy's ODE solvers on the same compiled rhs/jac.

``integrate_scipy`` has the contract of :func:`turbo_rig.solvers.integrate.integrate` and
``flow_scipy`` that of :func:`turbo_rig.solvers.integrate.flow` (same arguments, plus the
scipy ``method``), so shooting/continuation can take either flow function. Everything here
is plain Python around ``scipy.integrate`` solver objects (``LSODA``, ``Radau``, ``BDF``,
``DOP853``, ...) stepped one step at a time; outputs at requested times come from scipy's
dense output of each step, the event root from ``scipy.optimize.brentq`` on it.
Tolerances are scipy's own (same definition as the compiled integrator).

The variational equations in ``flow_scipy`` are integrated as one augmented system
``[y, Phi, s]`` (Phi' = J Phi, s' = J s + df/dp_k with the same central difference in p_k
as the compiled code) under scipy's error control of all components. For the implicit
methods, the Newton matrix of the augmented system is approximated by its block diagonal
(J on every block; the term d(J Phi)/dy would need second derivatives): this only affects
the Newton convergence, not the accuracy of the result.
"""
import numpy as np
import scipy.integrate as si
import scipy.sparse as sp
from scipy.optimize import brentq

from .base import FlowResult
from .integrate import (DEFAULT_MAX_STEPS, FLOW_ATOL, FLOW_RTOL, Trajectory,
                        default_param_step, param_index, resolve_event)

METHODS = {'LSODA': si.LSODA, 'Radau': si.Radau, 'BDF': si.BDF, 'DOP853': si.DOP853,
           'RK45': si.RK45, 'RK23': si.RK23}
_IMPLICIT = ('LSODA', 'Radau', 'BDF')


class _Counted:
    """rhs/jac wrappers around the compiled functions, counting calls."""

    def __init__(self, system, p=None):
        self.s = system
        self.p = np.ascontiguousarray(system.p if p is None else p, dtype=float)
        self.n = int(system.n)
        self.nfev = 0
        self.njev = 0

    def f(self, t, y):
        self.nfev += 1
        out = np.empty(self.n)
        self.s.rhs(float(t), np.ascontiguousarray(y, dtype=float), self.p, out)
        return out

    def jac(self, t, y):
        self.njev += 1
        out = np.empty((self.n, self.n))
        self.s.jac(float(t), np.ascontiguousarray(y, dtype=float), self.p, out)
        return out


def _drive(solver, t_eval, g, n_out, max_steps):
    """Step ``solver`` to t_eval[-1]; outputs (first n_out components) by dense output.

    ``g(t, y)`` is the event function or None. Returns (k, Y, status, message, t_ev,
    y_ev, nsteps) with Y[:k] filled.
    """
    t_eval = np.asarray(t_eval, dtype=float)
    Y = np.full((t_eval.size, n_out), np.nan)
    k = 0
    while k < t_eval.size and t_eval[k] <= solver.t:
        Y[k] = solver.y[:n_out]
        k += 1
    g_old = g(solver.t, solver.y) if g is not None else 1.0
    if g_old <= 0.0:
        return k, Y, 1, 'A termination event occurred.', solver.t, solver.y.copy(), 0
    nsteps = 0
    while k < t_eval.size:
        if nsteps >= max_steps:
            return k, Y, -1, 'Maximum number of steps reached.', None, None, nsteps
        t_old = solver.t
        msg = solver.step()
        nsteps += 1
        if solver.status == 'failed':
            return k, Y, -1, str(msg), None, None, nsteps
        t_new = solver.t
        if t_new == t_old:
            continue
        dense = None
        if g is not None:
            g_new = g(t_new, solver.y)
            if g_new <= 0.0:
                dense = solver.dense_output()
                tev = brentq(lambda tt: g(tt, dense(tt)), t_old, t_new, xtol=1e-14,
                             rtol=4 * np.finfo(float).eps)
                while k < t_eval.size and t_eval[k] <= tev:
                    Y[k] = dense(t_eval[k])[:n_out]
                    k += 1
                return k, Y, 1, 'A termination event occurred.', tev, dense(tev), nsteps
            g_old = g_new
        while k < t_eval.size and t_eval[k] <= t_new:
            if t_eval[k] == t_new:
                Y[k] = solver.y[:n_out]
            else:
                if dense is None:
                    dense = solver.dense_output()
                Y[k] = dense(t_eval[k])[:n_out]
            k += 1
        if solver.status == 'finished' and k < t_eval.size:
            # solver reached t_bound (rounding): fill what is left from the end state
            while k < t_eval.size:
                Y[k] = solver.y[:n_out]
                k += 1
    return k, Y, 0, 'The solver successfully reached the end of the integration interval.', \
        None, None, nsteps


def _make_solver(method, fun, t0, y0, t_bound, rtol, atol, jac, h0):
    if method not in METHODS:
        raise ValueError('method must be one of %s' % sorted(METHODS))
    kw = dict(rtol=rtol, atol=atol)
    if h0 is not None:
        kw['first_step'] = h0
    if method in _IMPLICIT and jac is not None:
        kw['jac'] = jac
    return METHODS[method](fun, t0, y0, t_bound, **kw)


def integrate_scipy(system, y0, t_eval, method='LSODA', rtol=1e-6, atol=1e-8, h0=None,
                    max_steps=DEFAULT_MAX_STEPS, event=True):
    """Reference time response with a scipy solver; returns a ``Trajectory``.

    Same meaning of arguments and result as :func:`turbo_rig.solvers.integrate.integrate`
    (``method``: 'LSODA', 'Radau', 'BDF', 'DOP853', 'RK45', 'RK23'). ``nlu`` is scipy's
    count of LU decompositions (0 for explicit methods).
    """
    t_eval = np.asarray(t_eval, dtype=float)
    w = _Counted(system)
    y0 = np.asarray(y0, dtype=float)
    solver = _make_solver(method, w.f, t_eval[0], y0, t_eval[-1], rtol,
                          system.atol_vector(atol), w.jac, h0)
    ev = resolve_event(system, event)
    g = None if ev is None else (lambda t, y: ev(float(t), np.ascontiguousarray(y), w.p))
    k, Y, status, msg, tev, yev, nsteps = _drive(solver, t_eval, g, w.n, max_steps)
    return Trajectory(t=t_eval[:k].copy(), y=Y[:k], status=status, message=msg,
                      t_event=tev, y_event=yev, nsteps=nsteps, nfev=w.nfev, njev=w.njev,
                      nlu=int(getattr(solver, 'nlu', 0)), naccept=nsteps)


def flow_scipy(system, y0, t0, T, variational=False, param=None, rtol=FLOW_RTOL,
               atol=FLOW_ATOL, h0=None, max_steps=DEFAULT_MAX_STEPS, event=True,
               param_step=None, control_phi=True, method='Radau'):
    """Reference flow map (scipy), same contract as :func:`turbo_rig.solvers.integrate.flow`.

    With ``variational`` (or ``param``) the augmented system [y, Phi, s] is integrated;
    ``atol`` (scalar or per state) applies to y and to every row of Phi and s.
    ``control_phi`` is accepted for signature compatibility; scipy always controls the
    error of every component of the augmented system.
    """
    n = int(system.n)
    t0 = float(t0)
    T = float(T)
    if not T > 0.0:
        raise ValueError('T must be > 0')
    k = param_index(system, param)
    variational = bool(variational) or k >= 0
    m = (n + (1 if k >= 0 else 0)) if variational else 0
    w = _Counted(system)
    atolv = system.atol_vector(atol)
    dp = 0.0
    if k >= 0:
        dp = default_param_step(system.p[k]) if param_step is None else float(param_step)
    pp = w.p.copy()
    pm = w.p.copy()
    if k >= 0:
        pp[k] += dp
        pm[k] -= dp

    def dfdp(t, y):
        a = np.empty(n)
        b = np.empty(n)
        yc = np.ascontiguousarray(y)
        system.rhs(float(t), yc, pp, a)
        system.rhs(float(t), yc, pm, b)
        w.nfev += 2
        return (a - b) / (2 * dp)

    if variational:
        def fun(t, z):
            y = z[:n]
            Jm = w.jac(t, y)
            Zm = z[n:].reshape(n, m)
            dZ = Jm @ Zm
            if k >= 0:
                dZ[:, n] += dfdp(t, y)
            return np.concatenate([w.f(t, y), dZ.ravel()])

        def jac(t, z):
            Jm = w.jac(t, z[:n])
            return sp.block_diag([sp.csr_matrix(Jm), sp.kron(Jm, sp.eye(m), format='csr')],
                                 format='csc')
        z0 = np.zeros(n + n * m)
        z0[:n] = y0
        Z0 = np.zeros((n, m))
        Z0[:, :n] = np.eye(n)
        z0[n:] = Z0.ravel()
        atol_full = np.concatenate([atolv, np.repeat(atolv, m)])
    else:
        fun, jac = w.f, w.jac
        z0 = np.asarray(y0, dtype=float).copy()
        atol_full = np.asarray(atolv, dtype=float)
    solver = _make_solver(method, fun, t0, z0, t0 + T, rtol, atol_full, jac, h0)
    ev = resolve_event(system, event)
    g = None if ev is None else \
        (lambda t, z: ev(float(t), np.ascontiguousarray(z[:n]), w.p))
    kk, Y, status, msg, tev, zev, nsteps = _drive(solver, np.array([t0, t0 + T]), g,
                                                  z0.size, max_steps)
    res = FlowResult(y=np.full(n, np.nan), status=status, message=msg, nsteps=nsteps,
                     t_end=float(solver.t))
    if status == 1:
        res.y = np.asarray(zev[:n]).copy()
        res.t_end = float(tev)
    elif status == 0:
        z = Y[1]
        res.y = z[:n].copy()
        res.t_end = t0 + T
        if variational:
            Zm = z[n:].reshape(n, m)
            res.phi = Zm[:, :n].copy()
            if k >= 0:
                res.dy_dp = Zm[:, n].copy()
        res.f_end = system.f(res.t_end, res.y)
    res.nfev = w.nfev
    res.njev = w.njev
    return res
