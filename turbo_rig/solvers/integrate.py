"""Python API of the compiled stiff integrator: time response and flow map.

``integrate(system, y0, t_eval, ...)`` returns a :class:`Trajectory` (like scipy's
``solve_ivp`` with ``t_eval``); ``flow(system, y0, t0, T, ...)`` returns a
:class:`~turbo_rig.solvers.base.FlowResult` with y(t0+T) and optionally the monodromy
Phi = dY(t0+T)/dY(t0) and dY(t0+T)/dp_k. The methods (Rodas5P by default, Rodas4), the
error control and the variational scheme are described in
:mod:`turbo_rig.solvers.rosenbrock`; ``method='bdf'`` selects the variable-order BDF/NDF of
:mod:`turbo_rig.solvers.bdf` (time responses and flows without variational equations).

Tolerances are applied exactly as in scipy: a step is accepted when the RMS over the states
of ``err_i / (atol_i + rtol * max(|y_old_i|, |y_new_i|))`` is <= 1 (states are the system's
own, i.e. scaled, units; ``atol`` a scalar or one value per state, times the system's
``atol_scale`` where it has one, :meth:`~turbo_rig.solvers.base.System.atol_vector`).
With variational equations, the same norm over the entries of [Phi | dY/dp] (row i
scaled by ``atol_i``) must also be <= 1.

:func:`turbo_rig.solvers.reference.flow_scipy` has the same signature as :func:`flow`, so
shooting/continuation code can take either one as an argument.
"""
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from numba.core.dispatcher import Dispatcher
from numba.core.types.function_type import CompileResultWAP
from numba.core.typing.typeof import typeof_impl

from . import bdf
from . import rosenbrock as rb
from .base import FlowResult
from .signatures import EVENT_SIG, EVENT_TYPE, JAC_SIG, JAC_TYPE, RHS_SIG, RHS_TYPE

DEFAULT_MAX_STEPS = 10_000_000
DEFAULT_METHOD = 'rodas5p'
#: default tolerances of :func:`flow` (shooting needs more than plotting)
FLOW_RTOL = 1e-8
FLOW_ATOL = 1e-10


@dataclass
class Trajectory:
    """Solution sampled at requested times (system units; time as in ``t_eval``).

    ``t`` (k,), ``y`` (k, n): the requested times reached (all of them unless stopped).
    ``status``: 0 reached the end, 1 stopped by the event, -1 failure (``message`` says
    why). ``t_event``, ``y_event``: where the event function crossed zero (else None).
    Counters: ``nsteps`` (attempted steps), ``naccept``, ``nreject``, ``nfev`` (rhs calls),
    ``njev`` (Jacobian calls), ``nlu`` (LU factorisations).
    """

    t: np.ndarray
    y: np.ndarray
    status: int = 0
    message: str = ''
    t_event: Optional[float] = None
    y_event: Optional[np.ndarray] = None
    nsteps: int = 0
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    naccept: int = 0
    nreject: int = 0
    extra: dict = field(default_factory=dict)

    @property
    def success(self):
        """True unless the integration failed (an event stop counts as success)."""
        return self.status >= 0


#: the multistep method of :mod:`turbo_rig.solvers.bdf` (no variational equations)
BDF_METHOD = 'bdf'


def _tableau(method):
    try:
        return rb.METHODS[method]
    except (KeyError, TypeError):
        raise ValueError('method must be one of %s'
                         % sorted(list(rb.METHODS) + [BDF_METHOD])) from None


def _check_max_order(max_order):
    k = int(max_order)
    if not 1 <= k <= bdf.MAX_ORDER:
        raise ValueError('max_order must be in 1..%d' % bdf.MAX_ORDER)
    return k


def _check_tol(rtol):
    rtol = float(rtol)
    if not rtol > 0.0:
        raise ValueError('rtol must be > 0')
    if rtol < 100 * np.finfo(float).eps:
        raise ValueError('rtol below 100*eps is not attainable')
    return rtol


def resolve_event(system, event):
    """The event function meant by ``event``: True -> ``system.event``, False/None -> none
    (returns None), else ``event`` itself (a compiled EVENT_SIG function).
    """
    if event is True:
        return system.event
    if event is False or event is None:
        return None
    return event


class _FirstClass(CompileResultWAP):
    """A compiled function's address and numba type, both found once."""

    def __init__(self, cres, ftype):
        super().__init__(cres)
        self.ftype = ftype


@typeof_impl.register(_FirstClass)
def _typeof_first_class(val, c):
    return val.ftype


_FIRST_CLASS = {}
_FTYPES = {RHS_SIG: RHS_TYPE, JAC_SIG: JAC_TYPE, EVENT_SIG: EVENT_TYPE}


def first_class(fn, sig):
    """``fn`` (a numba dispatcher compiled for ``sig``, one of the signatures of
    :mod:`~turbo_rig.solvers.signatures`) as a first-class function object whose machine
    address and numba type are found once per process.

    Passing the dispatcher itself makes numba compile-look-up its address and build its
    type on every call of a compiled solver (0.3-1 ms for rhs, jac and event together,
    measured: the price of a whole revolution when a run is integrated in chunks).
    Anything else is returned as is.
    """
    if not isinstance(fn, Dispatcher):
        return fn
    key = (id(fn), id(sig))        # numba's Signature hash is slow; both are long-lived
    hit = _FIRST_CLASS.get(key)
    if hit is None or hit[0] is not fn:
        hit = _FIRST_CLASS[key] = (fn, _FirstClass(fn.get_compile_result(sig), _FTYPES[sig]))
    return hit[1]


def _model_fns(system):
    return first_class(system.rhs, RHS_SIG), first_class(system.jac, JAC_SIG)


def _event_fn(system, event):
    ev = resolve_event(system, event)
    return (first_class(rb.no_event, EVENT_SIG), False) if ev is None else \
        (first_class(ev, EVENT_SIG), True)


def param_index(system, param):
    """Index into ``system.p`` of ``param`` (a name from ``system.param_index`` or an int)."""
    if param is None:
        return -1
    if isinstance(param, str):
        return int(system.param_index[param])
    k = int(param)
    if not 0 <= k < system.p.size:
        raise IndexError('parameter index %d outside p (size %d)' % (k, system.p.size))
    return k


def default_param_step(pk):
    """Central-difference step for df/dp_k: eps**(1/3) * max(|p_k|, 1e-2)."""
    return np.finfo(float).eps ** (1.0 / 3.0) * max(abs(float(pk)), 1e-2)


def integrate(system, y0, t_eval, rtol=1e-6, atol=1e-8, h0=None, max_steps=DEFAULT_MAX_STEPS,
              event=True, hmax=None, land=True, event_tol=None, method=DEFAULT_METHOD,
              max_order=bdf.MAX_ORDER, state=None):
    """Integrate ``system`` from ``t_eval[0]`` and return the state at every ``t_eval``.

    Parameters
    ----------
    system : :class:`~turbo_rig.solvers.base.System` (compiled rhs/jac, data ``p``).
    y0 : (n,) initial state at ``t_eval[0]``.
    t_eval : increasing output times (system time units); the first is the start time.
    rtol, atol : relative and absolute tolerance (see the module docstring).
    h0 : first step (None: automatic). hmax : largest step (None: unbounded).
    max_steps : guard on attempted steps; reaching it returns status -1 with what was done.
    event : True uses ``system.event`` (if any), False none, or a compiled EVENT_SIG
        function. The run stops when the event value becomes <= 0: ``t_event`` is located
        on the step's continuous extension to ``event_tol`` (default
        ``1e-12 * max(1, |t|)``) and ``y_event`` is the state there.
    land : True (default) shortens steps to land exactly on every output time (exact
        stroboscopic samples); False interpolates intermediate outputs with the order-3
        continuous extension (fewer steps for dense output grids).
    method : 'rodas4' or 'rodas5p' (see :mod:`turbo_rig.solvers.rosenbrock`), or 'bdf'
        (variable-order BDF/NDF, :mod:`turbo_rig.solvers.bdf`; with ``land=False`` its
        outputs come from the BDF interpolating polynomial).
    max_order : highest BDF order (1..5; only for ``method='bdf'``).
    state : ``method='bdf'`` only: a :class:`~turbo_rig.solvers.bdf.BdfState` (from
        :func:`bdf_state`) carried from one call to the next. A call that starts at the
        end time and end state of the previous one continues it (order, step, history,
        Jacobian and LU; ``h0`` is then not used) instead of restarting at order 1:
        chunked runs then cost what one run costs. None: a cold start.
    """
    t_eval = np.ascontiguousarray(t_eval, dtype=float)
    if t_eval.ndim != 1 or t_eval.size < 1:
        raise ValueError('t_eval must be a non-empty 1-D array')
    if np.any(np.diff(t_eval) < 0.0):
        raise ValueError('t_eval must be increasing')
    n = int(system.n)
    y0 = np.ascontiguousarray(y0, dtype=float).copy()
    if y0.shape != (n,):
        raise ValueError('y0 must have shape (%d,)' % n)
    rtol = _check_tol(rtol)
    atol = system.atol_vector(atol)
    ev, use_ev = _event_fn(system, event)
    tscale = max(1.0, float(np.max(np.abs(t_eval))))
    ev_tol = 1e-12 * tscale if event_tol is None else float(event_tol)
    yout = np.full((t_eval.size, n), np.nan)
    info = np.zeros(rb.NINFO)
    y_event = np.full(n, np.nan)
    p = np.ascontiguousarray(system.p, dtype=float)
    h0 = -1.0 if h0 is None else float(h0)
    hmax = -1.0 if hmax is None else float(hmax)
    rhs, jac = _model_fns(system)
    if method == BDF_METHOD:
        bdf.run(rhs, jac, ev, p, y0, t_eval, rtol, atol, h0, hmax,
                int(max_steps), use_ev, bool(land), ev_tol, yout, info, y_event,
                max_order=_check_max_order(max_order), state=state)
        return _trajectory(t_eval, yout, info, y_event)
    if state is not None:
        raise ValueError("state (a resumable BDF state) needs method='bdf'")
    Z = np.empty((n, 0))
    rb.run(_tableau(method), rhs, jac, ev, p, y0, t_eval, rtol, atol, h0, hmax,
           int(max_steps), use_ev, bool(land), ev_tol, yout, Z, -1, 0.0, info, y_event)
    return _trajectory(t_eval, yout, info, y_event)


def bdf_state(system):
    """A fresh resumable BDF state for ``system`` (see ``state`` in :func:`integrate`)."""
    return bdf.BdfState(int(system.n))


def _status(info):
    code = int(info[rb.I_STATUS])
    return (code if code in (0, 1) else -1), rb.MESSAGES[code]


def _trajectory(t_eval, yout, info, y_event):
    k = int(info[rb.I_NOUT])
    status, msg = _status(info)
    tev = float(info[rb.I_TEVENT])
    ev = status == 1
    return Trajectory(t=t_eval[:k].copy(), y=yout[:k].copy(), status=status, message=msg,
                      t_event=tev if ev else None, y_event=y_event.copy() if ev else None,
                      nsteps=int(info[rb.I_NSTEPS]), nfev=int(info[rb.I_NFEV]),
                      njev=int(info[rb.I_NJEV]), nlu=int(info[rb.I_NLU]),
                      naccept=int(info[rb.I_NACC]), nreject=int(info[rb.I_NREJ]),
                      extra={'t_end': float(info[rb.I_TEND]),
                             'h_last': float(info[rb.I_HLAST])})


def flow(system, y0, t0, T, variational=False, param=None, rtol=FLOW_RTOL, atol=FLOW_ATOL,
         h0=None, max_steps=DEFAULT_MAX_STEPS, event=True, param_step=None, control_phi=True,
         method=DEFAULT_METHOD):
    """Flow map over [t0, t0+T]: y(t0+T), and with ``variational`` the monodromy Phi.

    Parameters
    ----------
    system, y0 : as in :func:`integrate`. t0, T : start time and duration (T > 0).
    variational : also integrate Phi' = J Phi, Phi(t0) = I (returned as ``phi``, n x n).
    param : None, a name from ``system.param_index`` or an index into ``system.p``: also
        return ``dy_dp`` = dY(t0+T)/dp_k at fixed T (implies the variational equations).
    param_step : central-difference step in p_k for df/dp_k (default
        :func:`default_param_step`).
    rtol, atol : tolerances on y and on Phi (module docstring).
    control_phi : include the error estimate of Phi in the step control (default). False
        lets y alone choose the steps (faster; Phi is then as accurate as those steps).
    event : as in :func:`integrate`; on an event ``status`` = 1, ``y`` is the state at the
        event and ``t_end`` its time (phi/dy_dp are then None).
    method : as in :func:`integrate`; 'bdf' only without variational equations (the
        variational scheme is Rosenbrock's: ValueError otherwise).

    Returns
    -------
    :class:`~turbo_rig.solvers.base.FlowResult` (``f_end`` = rhs at the end point).
    """
    n = int(system.n)
    T = float(T)
    t0 = float(t0)
    if not T > 0.0:
        raise ValueError('T must be > 0')
    y0 = np.ascontiguousarray(y0, dtype=float).copy()
    if y0.shape != (n,):
        raise ValueError('y0 must have shape (%d,)' % n)
    k = param_index(system, param)
    variational = bool(variational) or k >= 0
    if method == BDF_METHOD and variational:
        raise ValueError("variational equations (variational=True or param) need a "
                         "Rosenbrock method ('rodas5p' or 'rodas4'), not 'bdf'")
    m = (n + (1 if k >= 0 else 0)) if variational else 0
    Z = np.zeros((n, m))
    if variational:
        Z[:, :n] = np.eye(n)
    dp = 0.0
    if k >= 0:
        dp = default_param_step(system.p[k]) if param_step is None else float(param_step)
    rtol = _check_tol(rtol)
    atolv = system.atol_vector(atol)
    ev, use_ev = _event_fn(system, event)
    t_eval = np.array([t0, t0 + T])
    yout = np.full((2, n), np.nan)
    info = np.zeros(rb.NINFO)
    y_event = np.full(n, np.nan)
    p = np.ascontiguousarray(system.p, dtype=float)
    rhs, jac = _model_fns(system)
    if method == BDF_METHOD:
        bdf.run(rhs, jac, ev, p, y0, t_eval, rtol, atolv,
                -1.0 if h0 is None else float(h0), -1.0, int(max_steps), use_ev, True,
                1e-12 * max(1.0, abs(t0 + T)), yout, info, y_event)
    else:
        rb.run(_tableau(method), rhs, jac, ev, p, y0, t_eval, rtol, atolv,
               -1.0 if h0 is None else float(h0), -1.0, int(max_steps), use_ev, True,
               1e-12 * max(1.0, abs(t0 + T)), yout, Z, k, dp, info, y_event,
               control_var=bool(control_phi))
    status, msg = _status(info)
    res = FlowResult(y=yout[1].copy(), status=status, message=msg,
                     t_end=float(info[rb.I_TEND]), nsteps=int(info[rb.I_NSTEPS]),
                     nfev=int(info[rb.I_NFEV]), njev=int(info[rb.I_NJEV]))
    if status == 1:
        res.y = y_event.copy()
        res.t_end = float(info[rb.I_TEVENT])
    elif status == 0:
        if variational:
            res.phi = Z[:, :n].copy()
            if k >= 0:
                res.dy_dp = Z[:, n].copy()
        res.f_end = system.f(res.t_end, res.y)
    return res
