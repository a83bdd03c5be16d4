"""Python-level solver interfaces: a compiled system and the result of one flow map.

``System`` bundles the compiled functions of :mod:`turbo_rig.solvers.signatures` with the
data vector ``p``. Integrators, shooting, continuation and Floquet analysis take a ``System``
(or a ``Flow`` built from one) and never look inside ``p`` except for a named parameter
index used for sensitivities and continuation.
"""
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np


@dataclass
class System:
    """A compiled first-order system ``dy/dt = rhs(t, y, p)``.

    Attributes
    ----------
    rhs, jac : numba functions with ``RHS_SIG`` / ``JAC_SIG``.
    p : float64 data vector passed to every call.
    n : state dimension.
    event : optional numba function with ``EVENT_SIG`` (stop when it reaches <= 0).
    param_index : name -> index into ``p`` for parameters that can be continued or
        differentiated (e.g. ``{'speed': 17}``).
    period : optional ``callable(p) -> T`` giving the forcing period (None: autonomous).
    scales : optional per-state scale used to report physical values (info only).
    names : optional state names.
    atol_scale : optional per-state factor the integrators apply to ``atol`` (None: 1);
        see :meth:`atol_vector`.
    """

    rhs: Callable
    jac: Callable
    p: np.ndarray
    n: int
    event: Optional[Callable] = None
    param_index: dict = field(default_factory=dict)
    period: Optional[Callable] = None
    scales: Optional[np.ndarray] = None
    names: Optional[list] = None
    atol_scale: Optional[np.ndarray] = None

    def atol_vector(self, atol):
        """``atol`` (scalar or per state) broadcast to the n states, times ``atol_scale``;
        raises ValueError unless every entry is > 0.
        """
        a = np.broadcast_to(np.asarray(atol, dtype=float), (self.n,)).copy()
        if self.atol_scale is not None:
            a *= self.atol_scale
        if not np.all(a > 0.0):
            raise ValueError('atol must be > 0')
        return np.ascontiguousarray(a)

    def f(self, t, y, p=None):
        """Evaluate the right-hand side from Python (allocates)."""
        out = np.empty(self.n)
        self.rhs(float(t), np.ascontiguousarray(y, dtype=float),
                 self.p if p is None else p, out)
        return out

    def J(self, t, y, p=None):
        """Evaluate the Jacobian from Python (allocates)."""
        out = np.empty((self.n, self.n))
        self.jac(float(t), np.ascontiguousarray(y, dtype=float),
                 self.p if p is None else p, out)
        return out

    def with_param(self, name_or_index, value):
        """Return a copy of this system with ``p[index] = value``."""
        k = self.param_index[name_or_index] if isinstance(name_or_index, str) \
            else int(name_or_index)
        p = self.p.copy()
        p[k] = value
        return System(self.rhs, self.jac, p, self.n, self.event, dict(self.param_index),
                      self.period, self.scales, self.names, self.atol_scale)


@dataclass
class FlowResult:
    """State after integrating from ``t0`` over ``T`` (the flow map and its derivatives).

    ``y``: state at ``t0 + T``. ``phi``: dY(t0+T)/dY(t0) (monodromy when T is the period),
    or None. ``dy_dp``: dY(t0+T)/dp_k at fixed T, or None. ``f_end``: rhs at the end point
    (needed for dT/dp terms). ``status``: 0 ok, 1 stopped by the event (e.g. film contact),
    -1 failure. ``t_end``: time actually reached.
    """

    y: np.ndarray
    phi: Optional[np.ndarray] = None
    dy_dp: Optional[np.ndarray] = None
    f_end: Optional[np.ndarray] = None
    status: int = 0
    message: str = ''
    t_end: float = float('nan')
    nsteps: int = 0
    nfev: int = 0
    njev: int = 0
