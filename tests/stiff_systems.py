"""Compiled test systems with known answers for the integrator tests and benchmark.

Each builder returns a :class:`turbo_rig.solvers.base.System`; the rhs/jac are numba
functions with the explicit signatures of :mod:`turbo_rig.solvers.signatures`.
"""
import numpy as np
from numba import njit
from scipy.optimize import brentq

from turbo_rig.solvers.base import System
from turbo_rig.solvers.signatures import EVENT_SIG, JAC_SIG, RHS_SIG


# --- linear forced system y' = A y + b cos(w t) ------------------------------------------
# p = [n, w, A (n*n, row-major), b (n)]

@njit(RHS_SIG, cache=True)
def linear_rhs(t, y, p, out):
    n = y.size
    w = p[1]
    c = np.cos(w * t)
    for i in range(n):
        s = p[2 + n * n + i] * c
        for j in range(n):
            s += p[2 + i * n + j] * y[j]
        out[i] = s


@njit(JAC_SIG, cache=True)
def linear_jac(t, y, p, J):
    n = y.size
    for i in range(n):
        for j in range(n):
            J[i, j] = p[2 + i * n + j]


def linear_system(A, b=None, w=1.0):
    """y' = A y + b cos(w t). ``param_index``: 'w' (forcing frequency)."""
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    b = np.zeros(n) if b is None else np.asarray(b, dtype=float)
    p = np.concatenate([[n, w], A.ravel(), b])
    return System(linear_rhs, linear_jac, p, n, param_index={'w': 1},
                  period=lambda p: 2 * np.pi / p[1])


def stiff_linear_matrix(n=6, seed=0, stiff=(-1e4, -3e3)):
    """A = S D S^-1 with well-conditioned S, eigenvalues spanning [-1e4, -0.1] plus one
    lightly damped oscillation pair (-0.05 +- 2i).
    """
    rng = np.random.default_rng(seed)
    S = np.eye(n) + 0.3 * rng.standard_normal((n, n))
    D = np.zeros((n, n))
    lam = np.linspace(-0.1, -50.0, n - 4)
    D[:n - 4, :n - 4] = np.diag(lam)
    D[n - 4, n - 4] = stiff[0]
    D[n - 3, n - 3] = stiff[1]
    D[n - 2:, n - 2:] = [[-0.05, 2.0], [-2.0, -0.05]]
    return S @ D @ np.linalg.inv(S)


# --- Van der Pol x'' - mu (1 - x^2) x' + x = 0 (period ~ (3 - 2 ln 2) mu); p = [mu] -------

@njit(RHS_SIG, cache=True)
def vdp_rhs(t, y, p, out):
    mu = p[0]
    out[0] = y[1]
    out[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0]


@njit(JAC_SIG, cache=True)
def vdp_jac(t, y, p, J):
    mu = p[0]
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -2.0 * mu * y[0] * y[1] - 1.0
    J[1, 1] = mu * (1.0 - y[0] * y[0])


def vdp_system(mu=1000.0):
    return System(vdp_rhs, vdp_jac, np.array([mu]), 2, param_index={'mu': 0})


# --- Robertson chemical kinetics; p = [k1, k2, k3] ----------------------------------------

@njit(RHS_SIG, cache=True)
def robertson_rhs(t, y, p, out):
    k1, k2, k3 = p[0], p[1], p[2]
    out[0] = -k1 * y[0] + k3 * y[1] * y[2]
    out[1] = k1 * y[0] - k3 * y[1] * y[2] - k2 * y[1] * y[1]
    out[2] = k2 * y[1] * y[1]


@njit(JAC_SIG, cache=True)
def robertson_jac(t, y, p, J):
    k1, k2, k3 = p[0], p[1], p[2]
    J[0, 0] = -k1
    J[0, 1] = k3 * y[2]
    J[0, 2] = k3 * y[1]
    J[1, 0] = k1
    J[1, 1] = -k3 * y[2] - 2.0 * k2 * y[1]
    J[1, 2] = -k3 * y[1]
    J[2, 0] = 0.0
    J[2, 1] = 2.0 * k2 * y[1]
    J[2, 2] = 0.0


def robertson_system():
    return System(robertson_rhs, robertson_jac, np.array([0.04, 3e7, 1e4]), 3)


# --- falling body with linear drag, stops at the ground; p = [g, c, ground] ---------------
# x' = v, v' = -g - c v. Event: x - ground.

@njit(RHS_SIG, cache=True)
def fall_rhs(t, y, p, out):
    out[0] = y[1]
    out[1] = -p[0] - p[1] * y[1]


@njit(JAC_SIG, cache=True)
def fall_jac(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = 0.0
    J[1, 1] = -p[1]


@njit(EVENT_SIG, cache=True)
def fall_event(t, y, p):
    return y[0] - p[2]


def fall_system(g=9.81, c=0.0, ground=0.0):
    return System(fall_rhs, fall_jac, np.array([g, c, ground]), 2, event=fall_event,
                  param_index={'g': 0, 'c': 1})


def fall_hit(g, x0, c):
    """Closed-form time and speed at which the body dropped from x0 > 0 reaches x = 0."""
    if c == 0.0:
        t_hit = np.sqrt(2 * x0 / g)
        return t_hit, -g * t_hit
    x = lambda tt: x0 - g / c * tt + g / c ** 2 * (1 - np.exp(-c * tt))  # noqa: E731
    t_hit = brentq(x, 0.1, 10.0, xtol=1e-15)
    return t_hit, -g / c * (1 - np.exp(-c * t_hit))


def random_second_order_jacobian(nq, extra):
    """(rng, n, J): a random n x n Jacobian (scale 50) with the first-order form of a
    mechanical system (rows 0..nq-1 = [0 I]) when nq > 0, dense with n = 20 otherwise;
    the generator is seeded with nq + extra and returned for further draws.
    """
    rng = np.random.default_rng(nq + extra)
    n = 2 * nq + extra if nq else 20
    J = rng.standard_normal((n, n)) * 50
    if nq:
        J[:nq, :] = 0.0
        J[:nq, nq:2 * nq] = np.eye(nq)
    return rng, n, J


# --- damped Mathieu equation x'' + 2 z x' + (a - 2 q cos 2t) x = 0; p = [a, q, z] ----------

@njit(RHS_SIG, cache=True)
def mathieu_rhs(t, y, p, out):
    out[0] = y[1]
    out[1] = -2.0 * p[2] * y[1] - (p[0] - 2.0 * p[1] * np.cos(2.0 * t)) * y[0]


@njit(JAC_SIG, cache=True)
def mathieu_jac(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -(p[0] - 2.0 * p[1] * np.cos(2.0 * t))
    J[1, 1] = -2.0 * p[2]


def mathieu_system(a=1.0, q=0.2, z=0.01):
    return System(mathieu_rhs, mathieu_jac, np.array([a, q, z]), 2,
                  param_index={'a': 0, 'q': 1, 'z': 2}, period=lambda p: np.pi)


# --- forced Duffing oscillator x'' + d x' + k x + b x^3 = F cos(w t); p = [d, k, b, F, w] --

@njit(RHS_SIG, cache=True)
def duffing_rhs(t, y, p, out):
    out[0] = y[1]
    out[1] = -p[0] * y[1] - p[1] * y[0] - p[2] * y[0] ** 3 + p[3] * np.cos(p[4] * t)


@njit(JAC_SIG, cache=True)
def duffing_jac(t, y, p, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[1, 0] = -p[1] - 3.0 * p[2] * y[0] ** 2
    J[1, 1] = -p[0]


def duffing_system(d=0.2, k=1.0, b=1.0, F=0.5, w=1.2):
    return System(duffing_rhs, duffing_jac, np.array([d, k, b, F, w]), 2,
                  param_index={'d': 0, 'k': 1, 'b': 2, 'F': 3, 'w': 4},
                  period=lambda p: 2 * np.pi / p[4])


# --- stiff nonlinear chain: N masses, springs with a cubic term, a few very stiff dampers,
# unbalance-like forcing on mass 0. n = 2N states [x, v].
# p = [N, w, F, k, kc, c, cs, ms, ...]: masses 1 except the 'ring' masses ms; stiff
# dampers cs between selected masses (indices 3, 4 and N-4, N-3 are light with stiff
# dampers to ground), like the floating rings between two strongly damped films.

@njit(RHS_SIG, cache=True)
def chain_rhs(t, y, p, out):
    N = int(p[0])
    w = p[1]
    F = p[2]
    k = p[3]
    kc = p[4]
    c = p[5]
    for i in range(N):
        out[i] = y[N + i]
    for i in range(N):
        x = y[i]
        v = y[N + i]
        m = p[8 + i]
        cg = p[8 + N + i]        # damper to ground
        f = -cg * v - k * 0.1 * x
        if i > 0:
            d = x - y[i - 1]
            dv = v - y[N + i - 1]
            f -= k * d + kc * d * d * d + c * dv
        if i < N - 1:
            d = x - y[i + 1]
            dv = v - y[N + i + 1]
            f -= k * d + kc * d * d * d + c * dv
        if i == 0:
            f += F * np.cos(w * t)
        if i == N // 2:
            f += F * np.sin(w * t)
        out[N + i] = f / m


@njit(JAC_SIG, cache=True)
def chain_jac(t, y, p, J):
    N = int(p[0])
    k = p[3]
    kc = p[4]
    c = p[5]
    n = 2 * N
    for i in range(n):
        for j in range(n):
            J[i, j] = 0.0
    for i in range(N):
        J[i, N + i] = 1.0
    for i in range(N):
        x = y[i]
        m = p[8 + i]
        cg = p[8 + N + i]
        dx_ii = -k * 0.1
        dv_ii = -cg
        if i > 0:
            d = x - y[i - 1]
            kk = k + 3.0 * kc * d * d
            dx_ii -= kk
            dv_ii -= c
            J[N + i, i - 1] += kk / m
            J[N + i, N + i - 1] += c / m
        if i < N - 1:
            d = x - y[i + 1]
            kk = k + 3.0 * kc * d * d
            dx_ii -= kk
            dv_ii -= c
            J[N + i, i + 1] += kk / m
            J[N + i, N + i + 1] += c / m
        J[N + i, i] += dx_ii / m
        J[N + i, N + i] += dv_ii / m


def chain_system(N=28, w=10.0, F=1.0, k=100.0, kc=50.0, c=0.5, c_stiff=50.0, m_ring=0.02):
    """n = 2N chain; four light 'ring' masses with dampers to ground giving real
    eigenvalues near -c_stiff/m_ring (= -2500 by default, ~ -250 w).
    """
    masses = np.ones(N)
    cg = np.zeros(N)
    rings = [3, 4, N - 5, N - 4]
    masses[rings] = m_ring
    cg[rings] = c_stiff
    p = np.concatenate([[N, w, F, k, kc, c, 0.0, 0.0], masses, cg])
    return System(chain_rhs, chain_jac, p, 2 * N, param_index={'w': 1, 'F': 2},
                  period=lambda p: 2 * np.pi / p[1])
