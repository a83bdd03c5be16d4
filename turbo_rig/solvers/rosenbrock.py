"""Compiled Rosenbrock integrators (Rodas5P, Rodas4) with variational equations: the engine
behind :mod:`turbo_rig.solvers.integrate`.

Method
------
Two L-stable, stiffly accurate Rosenbrock methods in the transformed form of Hairer &
Wanner's RODAS (one generic compiled core; the method is a table of coefficients):

* **Rodas5P** (Steinebach 2023; default): 8 stages, order 5 with an embedded order-4
  estimate and an order-4 continuous extension;
* **Rodas4** (Hairer & Wanner, *Solving ODEs II*, sec. IV.7, RODAS METH=1): 6 stages,
  order 4(3), continuous extension of order 3.

Why Rosenbrock (and these two) for the rotor on floating ring bearings:

* the two light rings sit between two strongly damped films, giving real eigenvalues near
  -200..-300*Omega (-3,000 at omega_bar = 10, plus a -2e4 one); explicit methods are
  stability-limited there (DOP853 ~1,800 steps/rev). L-stability (R(inf) = 0) damps those
  modes in any step and keeps their Floquet multipliers near 0 where they belong (an
  A-stable-only method such as the trapezoidal rule maps them near -1);
* no Newton iteration: per step one Jacobian, one LU and s linear solves, which is cheap
  because the model supplies an analytic Jacobian, and a step can never fail to converge;
  BDF is not A-stable at orders >= 3, which hurts on the lightly damped shaft modes
  (eigenvalues close to the imaginary axis), Radau needs complex LUs and Newton control;
* stiffly accurate (y_new is the last stage argument plus the last increment): no order
  reduction on the slaved ring components from the stage values;
* measured on the paper rotor at omega_bar = 10, rtol 1e-6 (bench/bench_integrator.py):
  Rodas5P ~240 steps/rev, Rodas4 ~350 steps/rev (its step count grows like tol**-1/3
  there, i.e. it loses an order), so Rodas5P is the default; with the same accuracy its
  extra two stages are cheaper than the extra steps.

Formulation: with E = I/(h*gamma) - J(t_n, y_n) and f_t = df/dt(t_n, y_n),
``E U_i = f(t_n + c_i h, y_n + sum_j a_ij U_j) + sum_j (C_ij/h) U_j + h d_i f_t``,
``y_{n+1} = y_n + sum_j b_j U_j``, error estimate ``sum_j e_j U_j`` (the last increment).
``f_t`` is a forward difference in t with step ``sqrt(eps * max(1e-5, |t|))`` (as RODAS):
one rhs call per step. The Jacobian is evaluated once per step and reused after a
rejection (same point); E is factored once per attempted step. When J has the
first-order form of a mechanical system (rows 0..nq-1 equal [0 I], detected exactly at
each Jacobian), E x = r is solved through the (n-nq) x (n-nq) Schur complement
(:mod:`turbo_rig.solvers.linalg`): 8x fewer LU flops for the 56-state rotor. That LU is
sparse (``factor_shifted_sym``: a symbolic analysis of the pattern of J made once per
integration, minimum-degree order, threshold partial pivoting with a dense
partial-pivoting fallback): on the paper rotor factor 3.6 -> 1.8 us and solve 1.0 ->
0.7 us, i.e. ~13 -> ~7.5 us of linear algebra per Rodas5P step (1 factor + 8 solves).
Measured, 50 revolutions at omega_bar = 10, rtol 1e-6, atol 1e-8 (11,916 steps, CPU
time, best of 7 interleaved runs on the shared 2-core machine): 0.47 -> 0.42 s (x1.10-1.13
over repeated measurements).

Error control (exactly as scipy.integrate): a step is accepted when
``sqrt(mean((err_i / (atol_i + rtol * max(|y_old_i|, |y_new_i|)))**2)) <= 1``. Step sizes
follow a PI controller ``h_new = h * 0.9 * err**(-0.7/k) * err_prev**(0.4/k)`` (k = the
order) limited to [0.2, 6] x h; after a rejection ``h_new = h * max(0.2, 0.9 * err**(-1/k))``
and the next step may not grow.

Output times are hit exactly: steps are shortened to land on each requested time (with
``land=False`` intermediate outputs come from the continuous extension instead).

Variational equations (flow map derivatives)
--------------------------------------------
Z = [Phi | s] with Phi' = J(t, y(t)) Phi, Phi(t0) = I and s' = J s + df/dp_k, s(t0) = 0.
After the y-step, Z is advanced over the *same* step with the *same* Rosenbrock scheme
applied to the linear non-autonomous system Z' = A(t) Z + G(t), A(t) = J(t, y(t)); its
Jacobian in Z is exactly J(t_n, y_n), so the factorisation of E is reused. A(t) at the
stage times is evaluated on the step's continuous extension (local error O(h^(q+1)), q the
dense order, so Z keeps the method's order), dA/dt along the trajectory by a central
difference of J over +-1e-3*h, and df/dp_k by a central difference in p[k] with step
``dp = eps**(1/3) * max(|p_k|, 1e-2)`` (truncation O(dp^2) plus round-off O(eps*|f|/dp):
about 1e-10 relative for a smooth rhs; the step can be overridden). The error estimate
of Phi (scaled with atol_i of row i and rtol) is part of the step control:
``err = max(err_y, err_Phi)`` (``control_phi=False`` in :func:`~turbo_rig.solvers.integrate.flow`
leaves the steps to y alone: about half the steps on the rotor, Phi then as accurate as
the y-steps resolve it). The dY/dp column is *not* in the control: its forcing df/dp
carries the difference quotient's round-off (not smooth in t), which would drive the
controller to tiny steps; its homogeneous part is that of Phi (controlled) and its forcing
varies on the time scales of f (controlled through y). Per accepted step this costs one
Jacobian per distinct interior stage time plus 2 for dA/dt (J at the end point is the
next step's J) and, with a parameter, 2 rhs per distinct stage time. dA/dt Z is one
product, (J(t+delta) - J(t-delta)) Z / (2 delta); the flat combinations of the n x m
stage matrices are fused three terms per pass (they are memory-bound). The n x m stage
solves use the explicit inverse of the Schur complement (computed from its sparse
factors) and BLAS products, and A Z is a BLAS product of the lower rows: measured on the
rotor, sparse row-axpy versions of both (5x fewer flops for A Z, 2x for the solve) are
no faster with numba than the dense BLAS kernels (~3 vs ~13 multiply-adds per ns), so
BLAS stays. Flow with monodromy over one period of the paper rotor at omega_bar = 10
(CPU time, best of 7 interleaved runs): rtol 1e-6 (624 steps) 0.175 -> 0.153 s, rtol
1e-8 (2,118 steps) 0.585 -> 0.513 s (x1.14); Phi unchanged to ~1e-13 relative. What is
left per step is essentially the ~2 GEMM-equivalents of 28 x 56 x 57 per stage, the 7
Jacobians and the stage combinations.
"""
import warnings

import numpy as np
from numba import njit, types
from numba.core.errors import NumbaExperimentalFeatureWarning

from .linalg import (IVEC, SYM_HEADER, factor_shifted_sym, lu_solve_mat_sym,
                     second_order_split, solve_shifted_sym, sym_fwork_size, sym_iwork_size)
from .signatures import EVENT_SIG, EVENT_TYPE, JAC_TYPE, MAT, RHS_TYPE, VEC

# first-class function types are "experimental" in numba; they are the project's contract
warnings.filterwarnings('ignore', category=NumbaExperimentalFeatureWarning)


class Tableau:
    """A Rosenbrock method in the transformed (RODAS) form, as arrays for the core.

    ``a`` (s x s): stage arguments Y_i = y + sum_j a_ij U_j; ``C`` (s x s): C_ij / h terms;
    ``c``, ``d``: stage times and f_t weights; ``b``: y_new = y + sum_j b_j U_j; ``e``: error
    estimate sum_j e_j U_j; ``H`` (3 x s): continuous extension
    y(th) = (1-th) y0 + th (y1 + (1-th)(k1 + th (k2 + th k3))), k_r = sum_j H_rj U_j.
    ``order``: order of y_new; ``err_exp``: the error estimate scales as h**err_exp.
    """

    def __init__(self, name, gamma, a, C, c, d, b, e, H, order, dense_order):
        s = len(c)
        self.name = name
        self.gamma = float(gamma)
        self.a = np.ascontiguousarray(a, dtype=float).reshape(s, s)
        self.C = np.ascontiguousarray(C, dtype=float).reshape(s, s)
        self.c = np.ascontiguousarray(c, dtype=float)
        self.d = np.ascontiguousarray(d, dtype=float)
        self.b = np.ascontiguousarray(b, dtype=float)
        self.e = np.ascontiguousarray(e, dtype=float)
        self.H = np.ascontiguousarray(H, dtype=float).reshape(3, s)
        self.order = order
        self.dense_order = dense_order
        self.err_exp = float(order)   # embedded order = order - 1


def _rodas4():
    """Rodas4 (Hairer & Wanner, RODAS METH=1): order 4(3), 6 stages, dense order 3."""
    s = 6
    a = np.zeros((s, s))
    C = np.zeros((s, s))
    a[1, 0] = 1.544
    a[2, :2] = [0.9466785280815826, 0.2557011698983284]
    a[3, :3] = [3.314825187068521, 2.896124015972201, 0.9986419139977817]
    a[4, :4] = [1.221224509226641, 6.019134481288629, 12.53708332932087,
                -0.6878860361058950]
    a[5, :5] = [*a[4, :4], 1.0]
    C[1, 0] = -5.6688
    C[2, :2] = [-2.430093356833875, -0.2063599157091915]
    C[3, :3] = [-0.1073529058151375, -9.594562251023355, -20.47028614809616]
    C[4, :4] = [7.496443313967647, -10.24680431464352, -33.99990352819905,
                11.70890893206160]
    C[5, :5] = [8.083246795921522, -7.981132988064893, -31.52159432874371,
                16.31930543123136, -6.058818238834054]
    c = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0]
    d = [0.25, -0.1043, 0.1035, -0.03620000000000023, 0.0, 0.0]
    b = [*a[4, :4], 1.0, 1.0]
    e = [0, 0, 0, 0, 0, 1.0]
    H = np.zeros((3, s))
    H[0, :5] = [10.12623508344586, -7.487995877610167, -34.80091861555747,
                -7.992771707568823, 1.025137723295662]
    H[1, :5] = [-0.6762803392801253, 6.087714651680015, 16.43084320892478,
                24.76722511418386, -6.594389125716872]
    return Tableau('rodas4', 0.25, a, C, c, d, b, e, H, 4, 3)


def _rodas5p():
    """Rodas5P (Steinebach 2023): order 5(4), 8 stages, dense order 4."""
    s = 8
    a = np.zeros((s, s))
    C = np.zeros((s, s))
    a[1, 0] = 3.0
    a[2, :2] = [2.849394379747939, 0.45842242204463923]
    a[3, :3] = [-6.954028509809101, 2.489845061869568, -10.358996098473584]
    a[4, :4] = [2.8029986275628964, 0.5072464736228206, -0.3988312541770524,
                -0.04721187230404641]
    a[5, :5] = [-7.502846399306121, 2.561846144803919, -11.627539656261098,
                -0.18268767659942256, 0.030198172008377946]
    a[6, :6] = [*a[5, :5], 1.0]
    a[7, :7] = [*a[5, :5], 1.0, 1.0]
    C[1, 0] = -14.155112264123755
    C[2, :2] = [-17.97296035885952, -2.859693295451294]
    C[3, :3] = [147.12150275711716, -1.41221402718213, 71.68940251302358]
    C[4, :4] = [165.43517024871676, -0.4592823456491126, 42.90938336958603,
                -5.961986721573306]
    C[5, :5] = [24.854864614690072, -3.0009227002832186, 47.4931110020768,
                5.5814197821558125, -0.6610691825249471]
    C[6, :6] = [30.91273214028599, -3.1208243349937974, 77.79954646070892,
                34.28646028294783, -19.097331116725623, -28.087943162872662]
    C[7, :7] = [37.80277123390563, -3.2571969029072276, 112.26918849496327,
                66.9347231244047, -40.06618937091002, -54.66780262877968,
                -9.48861652309627]
    c = [0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716,
         0.4288403609558664, 1.0, 1.0, 1.0]
    d = [0.21193756319429014, -0.42387512638858027, -0.3384627126235924,
         1.8046452872882734, 2.325825639765069, 0.0, 0.0, 0.0]
    b = [*a[5, :5], 1.0, 1.0, 1.0]
    e = [0, 0, 0, 0, 0, 0, 0, 1.0]
    H = np.array([
        [25.948786856663858, -2.5579724845846235, 10.433815404888879, -2.3679251022685204,
         0.524948541321073, 1.1241088310450404, 0.4272876194431874, -0.17202221070155493],
        [-9.91568850695171, -0.9689944594115154, 3.0438037242978453, -24.495224566215796,
         20.176138334709044, 15.98066361424651, -6.789040303419874, -6.710236069923372],
        [11.419903575922262, 2.8879645146136994, 72.92137995996029, 80.12511834622643,
         -52.072871366152654, -59.78993625266729, -0.15582684282751913,
         4.883087185713722]])
    return Tableau('rodas5p', 0.21193756319429014, a, C, c, d, b, e, H, 5, 4)


METHODS = {'rodas4': _rodas4(), 'rodas5p': _rodas5p()}

SAFE = 0.9
FAC_MIN = 0.2
FAC_MAX = 6.0
EPS = np.finfo(np.float64).eps

# status codes (info[I_STATUS]) and their messages
ST_OK, ST_EVENT, ST_MAXSTEPS, ST_HMIN, ST_NONFINITE, ST_SINGULAR = 0, 1, -1, -2, -3, -4
MESSAGES = {
    ST_OK: 'The solver successfully reached the end of the integration interval.',
    ST_EVENT: 'A termination event occurred (event(t, y, p) <= 0).',
    ST_MAXSTEPS: 'Maximum number of steps reached before the end of the interval.',
    ST_HMIN: 'Step size fell below 10*eps*|t|: the problem may be singular there.',
    ST_NONFINITE: 'Non-finite initial state or right-hand side at the start.',
    ST_SINGULAR: 'Iteration matrix singular even for very small steps.',
}

# info vector layout
I_STATUS, I_NSTEPS, I_NACC, I_NREJ, I_NFEV, I_NJEV, I_NLU, I_NOUT, I_TEND, I_TEVENT, \
    I_HLAST, I_NQ = range(12)
NINFO = 12


@njit(EVENT_SIG, cache=True)
def no_event(t, y, p):
    """Placeholder event that never triggers (used when a system has none)."""
    return 1.0


@njit(types.float64(VEC, VEC, VEC, VEC, types.float64), cache=True)
def _err_norm(err, y0, y1, atol, rtol):
    """RMS of err_i / (atol_i + rtol*max(|y0_i|, |y1_i|)); inf if not finite."""
    n = err.size
    s = 0.0
    for i in range(n):
        sc = atol[i] + rtol * max(abs(y0[i]), abs(y1[i]))
        e = err[i] / sc
        s += e * e
    r = np.sqrt(s / n)
    if not np.isfinite(r):
        return np.inf
    return r


@njit(types.float64(MAT, MAT, MAT, VEC, types.float64, types.int64), cache=True)
def _err_norm_mat(err, z0, z1, atol, rtol, m):
    """Same norm over the first m columns of n x m' matrices, row i scaled by atol_i."""
    n = err.shape[0]
    s = 0.0
    for i in range(n):
        for c in range(m):
            sc = atol[i] + rtol * max(abs(z0[i, c]), abs(z1[i, c]))
            e = err[i, c] / sc
            s += e * e
    r = np.sqrt(s / (n * m))
    if not np.isfinite(r):
        return np.inf
    return r


@njit(types.void(MAT, MAT, MAT), cache=True, fastmath={'reassoc', 'contract', 'nsz', 'arcp'})
def _matmul(a, b, out):
    """out = a @ b for C-contiguous matrices (i-k-j loop, skips zeros; no allocation)."""
    n, k = a.shape
    m = b.shape[1]
    for i in range(n):
        oi = out[i]
        for c in range(m):
            oi[c] = 0.0
        for j in range(k):
            aij = a[i, j]
            if aij != 0.0:
                bj = b[j]
                for c in range(m):
                    oi[c] += aij * bj[c]


STAGES_SIG = types.float64(RHS_TYPE, VEC, types.float64, VEC, VEC, VEC, MAT, types.int64,
                           types.float64, MAT, IVEC, IVEC, VEC, types.float64, MAT, VEC, VEC,
                           VEC, VEC, types.float64, MAT, MAT, VEC, VEC, VEC, VEC)


@njit(STAGES_SIG, cache=True)
def ros_stages(rhs, p, t, y, f0, ft, J, nq, d, S, piv, iw, w, h, U, ytmp, fs, ynew, atol,
               rtol, ta, tC, tc, td, tb, te):
    """One Rosenbrock step from (t, y) with E = d I - J factored in (S, piv, iw, nq).

    Fills U (s x n) and ynew; returns the scaled error norm. s - 1 rhs calls.
    """
    n = y.size
    ns = tc.size
    ih = 1.0 / h
    for st in range(ns):
        Ui = U[st]
        if st == 0:
            for i in range(n):
                Ui[i] = f0[i] + h * td[0] * ft[i]
        else:
            for i in range(n):
                ytmp[i] = y[i]
            for j in range(st):
                aij = ta[st, j]
                if aij != 0.0:
                    Uj = U[j]
                    for i in range(n):
                        ytmp[i] += aij * Uj[i]
            rhs(t + tc[st] * h, ytmp, p, fs)
            dh = h * td[st]
            for i in range(n):
                Ui[i] = fs[i] + dh * ft[i]
            for j in range(st):
                cij = tC[st, j] * ih
                Uj = U[j]
                for i in range(n):
                    Ui[i] += cij * Uj[i]
        solve_shifted_sym(J, nq, d, S, piv, iw, Ui, w)
    for i in range(n):
        ynew[i] = y[i]
        ytmp[i] = 0.0
    for j in range(ns):
        bj = tb[j]
        ej = te[j]
        Uj = U[j]
        for i in range(n):
            ynew[i] += bj * Uj[i]
            ytmp[i] += ej * Uj[i]
    return _err_norm(ytmp, y, ynew, atol, rtol)


@njit(types.void(MAT, MAT, MAT), cache=True)
def dense_coeffs(U, tH, K):
    """Coefficients K (3 x n) of the continuous extension from the stage values U."""
    n = U.shape[1]
    for r in range(3):
        for i in range(n):
            K[r, i] = 0.0
        for j in range(U.shape[0]):
            hj = tH[r, j]
            if hj != 0.0:
                for i in range(n):
                    K[r, i] += hj * U[j, i]


@njit(types.void(types.float64, VEC, VEC, MAT, VEC), cache=True)
def dense_eval(theta, y0, y1, K, out):
    """y(t_n + theta*h) = (1-th) y0 + th (y1 + (1-th)(k1 + th (k2 + th k3)))."""
    th1 = 1.0 - theta
    for i in range(y0.size):
        out[i] = th1 * y0[i] + theta * (y1[i] + th1 * (K[0, i] + theta * (
            K[1, i] + theta * K[2, i])))


@njit(types.void(RHS_TYPE, VEC, types.int64, types.float64, types.float64, VEC, VEC, VEC),
      cache=True)
def dfdp(rhs, p, k, dp, t, y, fa, fb):
    """fa = (f(t, y, p + dp e_k) - f(t, y, p - dp e_k)) / (2 dp); p restored exactly."""
    pk = p[k]
    p[k] = pk + dp
    rhs(t, y, p, fa)
    p[k] = pk - dp
    rhs(t, y, p, fb)
    p[k] = pk
    inv = 0.5 / dp
    for i in range(fa.size):
        fa[i] = (fa[i] - fb[i]) * inv


@njit(types.void(MAT, types.int64, MAT, MAT), cache=True)
def _jz(A, nq, Zs, out):
    """out = A @ Zs with BLAS; when A has the second-order form (nq unit rows), only the
    lower (n-nq) rows are multiplied (in place into out[nq:], no copies).
    """
    if nq == 0 or second_order_split(A) != nq:
        np.dot(A, Zs, out)
        return
    mc = Zs.shape[1]
    for i in range(nq):
        oi = out[i]
        zi = Zs[nq + i]
        for c in range(mc):
            oi[c] = zi[c]
    np.dot(A[nq:], Zs, out[nq:])


@njit(types.void(types.int64, types.float64, MAT, MAT, MAT, MAT, MAT, MAT), cache=True)
def _solve_inv(nq, d, Sinv, Kc, R, T1, T2, W):
    """Solve E X = R in place with the explicit inverse ``Sinv`` of E (nq = 0) or of its
    Schur complement (``Kc`` = J[nq:, :nq]); BLAS products for the n x m right-hand side.
    """
    n = R.shape[0]
    mc = R.shape[1]
    if nq == 0:
        np.dot(Sinv, R, W)
        for i in range(n):
            for c in range(mc):
                R[i, c] = W[i, c]
        return
    m = n - nq
    inv_d = 1.0 / d
    for j in range(nq):
        for c in range(mc):
            T1[j, c] = R[j, c] * inv_d
    np.dot(Kc, T1, T2)
    for i in range(m):
        for c in range(mc):
            T2[i, c] += R[nq + i, c]
    np.dot(Sinv, T2, R[nq:])
    for j in range(nq):
        for c in range(mc):
            R[j, c] = T1[j, c] + R[nq + j, c] * inv_d


@njit(types.void(VEC, VEC, types.float64, VEC, types.float64, MAT, VEC, types.int64,
                 types.int64), cache=True, fastmath={'reassoc', 'contract', 'nsz', 'arcp'})
def _comb(out, x, ax, y, ay, Vf, cf, j0, j1):
    """out = ax x + ay y + sum_{j0 <= j < j1} cf[j] Vf[j], three terms per pass.

    The flat n*m combinations of the variational stages are memory-bound: fusing the
    terms cuts the passes over the arrays from j1 - j0 + 1 to about (j1 - j0) / 3 + 1.
    """
    nm = out.size
    for k in range(nm):
        out[k] = ax * x[k] + ay * y[k]
    j = j0
    while j + 3 <= j1:
        c0 = cf[j]
        c1 = cf[j + 1]
        c2 = cf[j + 2]
        v0 = Vf[j]
        v1 = Vf[j + 1]
        v2 = Vf[j + 2]
        for k in range(nm):
            out[k] += c0 * v0[k] + c1 * v1[k] + c2 * v2[k]
        j += 3
    if j + 2 == j1:
        c0 = cf[j]
        c1 = cf[j + 1]
        v0 = Vf[j]
        v1 = Vf[j + 1]
        for k in range(nm):
            out[k] += c0 * v0[k] + c1 * v1[k]
    elif j + 1 == j1:
        c0 = cf[j]
        v0 = Vf[j]
        for k in range(nm):
            out[k] += c0 * v0[k]


VAR_SIG = types.float64(RHS_TYPE, JAC_TYPE, VEC, types.float64, VEC, VEC, VEC, MAT,
                        types.int64, types.float64, MAT, IVEC, IVEC, MAT, types.float64, MAT, MAT,
                        VEC, VEC, types.float64, MAT, MAT, types.float64[:, :, ::1],
                        types.float64[:, :, ::1], MAT, MAT, MAT, MAT, types.int64,
                        types.float64, MAT, VEC, VEC, VEC, VEC, MAT, MAT, VEC, VEC, VEC, VEC)


@njit(VAR_SIG, cache=True)
def var_stages(rhs, jac, p, t, y, f0, ynew, J, nq, d, S, piv, iw, W, h, U, K, ytmp, fs, rtol,
               Z, Znew, V, A, Zs, F, Ft, Jw, kparam, dp, G, ga, gb, atol, fcount, ta, tC,
               tc, td, tb, te):
    """Advance Z = [Phi | s] over the accepted y-step (same E); returns the Phi error norm.

    ``A`` (s x n x n): on return A[i] = J at stage time i on the continuous extension
    (A[last] = J(t+h, ynew), the next step's Jacobian). ``fcount[0]``/``[1]`` count the
    rhs/Jacobian calls made here.
    """
    n = y.size
    m = Z.shape[1]
    ns = tc.size
    ih = 1.0 / h
    has_p = kparam >= 0
    pc = m - 1
    # explicit inverse of the (Schur-reduced) E for the n x m solves: BLAS products are
    # faster here than substitution loops, sparse or dense (measured, see the module
    # docstring); E is well conditioned (shifted by 1/(h g))
    ms = n - nq
    Sinv = np.zeros((ms, ms))
    for i in range(ms):
        Sinv[i, i] = 1.0
    lu_solve_mat_sym(S, piv, iw, Sinv)
    Kc = np.empty((ms, max(nq, 1)))
    for i in range(ms):
        for j in range(nq):
            Kc[i, j] = J[nq + i, j]
    T1 = np.empty((max(nq, 1), m))
    T2 = np.empty((ms, m))
    Wn = np.empty((n if nq == 0 else ms, m))
    Al = np.empty((ms, n))
    Jm = np.empty((n, n))
    cf = np.empty(ns)
    gp = np.empty(n)
    # Jacobians (and df/dp) at the stage times from the continuous extension
    for st in range(ns):
        src = -1
        for j in range(st):
            if tc[j] == tc[st]:
                src = j
                break
        if src >= 0:
            A[st, :, :] = A[src]
            G[st, :] = G[src]
            continue
        th = tc[st]
        if th == 0.0:
            A[st, :, :] = J
            for i in range(n):
                ytmp[i] = y[i]
        else:
            if th == 1.0:
                for i in range(n):
                    ytmp[i] = ynew[i]
            else:
                dense_eval(th, y, ynew, K, ytmp)
            jac(t + th * h, ytmp, p, A[st])
            fcount[1] += 1.0
        if has_p:
            dfdp(rhs, p, kparam, dp, t + th * h, ytmp, ga, gb)
            fcount[0] += 2.0
            for i in range(n):
                G[st, i] = ga[i]
    # Ft = dA/dt Z + dG/dt along the trajectory: central difference over +-delta, as
    # one product (J(t+delta) - J(t-delta)) Z / (2 delta) (rows 0..nq-1 of the
    # difference vanish when both Jacobians have the second-order form)
    delta = max(1e-3 * h, 1e3 * EPS * max(1.0, abs(t)))
    inv2d = 0.5 / delta
    for i in range(n):
        ytmp[i] = y[i] + delta * f0[i]
    jac(t + delta, ytmp, p, Jw)
    if has_p:
        dfdp(rhs, p, kparam, dp, t + delta, ytmp, gp, gb)
    for i in range(n):
        ytmp[i] = y[i] - delta * f0[i]
    jac(t - delta, ytmp, p, Jm)
    if has_p:
        dfdp(rhs, p, kparam, dp, t - delta, ytmp, ga, gb)
        fcount[0] += 4.0
    fcount[1] += 2.0
    r0 = 0
    if nq > 0 and second_order_split(Jw) == nq and second_order_split(Jm) == nq:
        r0 = nq
        for i in range(nq):
            for c in range(m):
                Ft[i, c] = 0.0
    mr = n - r0
    Jd = Al if r0 > 0 else Jw
    for i in range(mr):
        for j in range(n):
            Jd[i, j] = (Jw[r0 + i, j] - Jm[r0 + i, j]) * inv2d
    if r0 > 0:
        np.dot(Al, Z, Ft[r0:])
    else:
        np.dot(Jw, Z, Ft)
    if has_p:
        for i in range(n):
            Ft[i, pc] += (gp[i] - ga[i]) * inv2d
    # stages (flat views of the n x m matrices; fused combinations, see _comb)
    nm = n * m
    Zf = Z.reshape(nm)
    Zsf = Zs.reshape(nm)
    Ff = F.reshape(nm)
    Ftf = Ft.reshape(nm)
    Vf = V.reshape((ns, nm))
    for st in range(ns):
        if st == 0:
            for k in range(nm):
                Zsf[k] = Zf[k]
        else:
            for j in range(st):
                cf[j] = ta[st, j]
            _comb(Zsf, Zf, 1.0, Vf[0], cf[0], Vf, cf, 1, st)
        _jz(A[st], nq, Zs, F)
        for j in range(st):
            cf[j] = tC[st, j] * ih
        _comb(Vf[st], Ff, 1.0, Ftf, h * td[st], Vf, cf, 0, st)
        Vi = V[st]
        if has_p:
            for i in range(n):
                Vi[i, pc] += G[st, i]
        _solve_inv(nq, d, Sinv, Kc, Vi, T1, T2, Wn)
    Znf = Znew.reshape(nm)
    for j in range(ns):
        cf[j] = tb[j]
    _comb(Znf, Zf, 1.0, Vf[0], cf[0], Vf, cf, 1, ns)
    for j in range(ns):
        cf[j] = te[j]
    _comb(Ff, Vf[0], cf[0], Vf[0], 0.0, Vf, cf, 1, ns)
    # step control on Phi only: the dY/dp column carries the round-off of the df/dp
    # difference quotient (~eps*|f|/dp, not smooth in t), which would force tiny steps
    return _err_norm_mat(F, Z, Znew, atol, rtol, n)


@njit(cache=True)
def illinois_point(a, b, ga, gb):
    """Regula falsi point of the bracket [a, b] (g(a) > 0 >= g(b)); its midpoint if outside."""
    c = b - gb * (b - a) / (gb - ga)
    if not (c > a and c < b):
        c = 0.5 * (a + b)
    return c


@njit(cache=True)
def illinois_update(a, b, ga, gb, side, c, gc):
    """New bracket (a, b, ga, gb, side) after g(c) = gc: the Illinois rule halves the value
    kept at an end that stays twice in a row (modified regula falsi).
    """
    if gc > 0.0:
        a = c
        ga = gc
        if side == -1:
            gb *= 0.5
        side = -1
    else:
        b = c
        gb = gc
        if side == 1:
            ga *= 0.5
        side = 1
    return a, b, ga, gb, side


@njit(types.float64(EVENT_TYPE, VEC, types.float64, types.float64, types.float64,
                    types.float64, VEC, VEC, MAT, VEC, types.float64), cache=True)
def locate_event(event, p, t, h, g0, g1, y0, y1, K, yev, ttol):
    """Root of g(t + th*h, y(th)) on the continuous extension, g0 > 0 >= g1.

    Illinois (modified regula falsi) on th in [0, 1] until the bracket is shorter than
    ``ttol`` in t. Returns the time of the right end of the bracket (where g <= 0) and
    leaves the interpolated state there in ``yev``.
    """
    a = 0.0
    b = 1.0
    ga = g0
    gb = g1
    side = 0
    for _ in range(200):
        if (b - a) * h <= ttol:
            break
        c = illinois_point(a, b, ga, gb)
        dense_eval(c, y0, y1, K, yev)
        a, b, ga, gb, side = illinois_update(a, b, ga, gb, side, c,
                                             event(t + c * h, yev, p))
    dense_eval(b, y0, y1, K, yev)
    return t + b * h


START_SIG = types.Tuple((types.int64, types.int64, types.float64))(
    RHS_TYPE, EVENT_TYPE, VEC, VEC, VEC, VEC, MAT, types.boolean, VEC, VEC)


@njit(START_SIG, cache=True)
def start_run(rhs, event, p, t_eval, y, f, yout, use_event, info, y_event):
    """Prologue shared by the Rodas and BDF cores; returns (iout, status, g_old).

    Zeroes ``info`` (event time NaN), copies y to the outputs at times <= t_eval[0], sets
    f = rhs(t_eval[0], y) (one call), flags a non-finite start, and evaluates the event
    there (stopping at once if it is already <= 0).
    """
    n = y.size
    nout = t_eval.size
    for i in range(NINFO):
        info[i] = 0.0
    t = t_eval[0]
    info[I_TEVENT] = np.nan
    status = ST_OK
    iout = 0
    while iout < nout and t_eval[iout] <= t:
        for i in range(n):
            yout[iout, i] = y[i]
        iout += 1
    rhs(t, y, p, f)
    for i in range(n):
        if not (np.isfinite(y[i]) and np.isfinite(f[i])):
            status = ST_NONFINITE
    g_old = 1.0
    if use_event and status == ST_OK:
        g_old = event(t, y, p)
        if g_old <= 0.0:
            status = ST_EVENT
            info[I_TEVENT] = t
            for i in range(n):
                y_event[i] = y[i]
    return iout, status, g_old


INIT_SIG = types.float64(RHS_TYPE, VEC, types.float64, VEC, VEC, VEC, types.float64,
                         types.float64, types.float64, VEC, VEC)


@njit(INIT_SIG, cache=True)
def initial_step(rhs, p, t, y, f, atol, rtol, tend, err_exp, ytmp, fs):
    """First step of scipy's ``select_initial_step`` for a local error ~ h**err_exp.

    ``f`` = rhs(t, y); one rhs call (at t + h_a, into ``fs``; ``ytmp`` is work). The result
    is not limited by hmax or by the end time (the callers are). Shared by Rodas and BDF.
    """
    n = y.size
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol[i] + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (f[i] / sc) ** 2
    d0 = np.sqrt(d0 / n)
    d1 = np.sqrt(d1 / n)
    if d0 < 1e-5 or d1 < 1e-5:
        ha = 1e-6
    else:
        ha = 0.01 * d0 / d1
    ha = min(ha, tend - t)
    for i in range(n):
        ytmp[i] = y[i] + ha * f[i]
    rhs(t + ha, ytmp, p, fs)
    d2 = 0.0
    for i in range(n):
        sc = atol[i] + rtol * abs(y[i])
        d2 += ((fs[i] - f[i]) / sc) ** 2
    d2 = np.sqrt(d2 / n) / ha
    if d1 <= 1e-15 and d2 <= 1e-15:
        hb = max(1e-6, ha * 1e-3)
    else:
        hb = (0.01 / max(d1, d2)) ** (1.0 / err_exp)
    return min(100.0 * ha, hb)


CORE_SIG = types.void(RHS_TYPE, JAC_TYPE, EVENT_TYPE, VEC, VEC, VEC, types.float64, VEC,
                      types.float64, types.float64, types.int64, types.boolean,
                      types.boolean, types.float64, MAT, MAT, types.int64, types.float64,
                      VEC, VEC, types.float64, MAT, MAT, VEC, VEC, VEC, VEC, MAT,
                      types.float64, types.boolean, types.boolean)


@njit(CORE_SIG, cache=True)
def solve(rhs, jac, event, p_in, y0, t_eval, rtol, atol, h0, hmax, max_steps, use_event,
          land, ev_tol, yout, Z, kparam, dp, info, y_event, gamma, ta, tC, tc, td, tb, te,
          tH, err_exp, structure, control_var):
    """Integrate from t_eval[0] to t_eval[-1], writing y at each t_eval into ``yout``.

    ``Z`` (n x m): m = 0 for no variational equations; otherwise Z holds the initial
    [Phi | s] on entry and the final one on return (advanced along every step).
    ``kparam`` >= 0 with step ``dp``: the last column of Z is dY/dp_kparam.
    ``info`` (NINFO) returns status and counters (see the I_* indices); on an event,
    ``y_event`` holds the state at ``info[I_TEVENT]``. ``ev_tol``: time tolerance of the
    event location. ``hmax`` <= 0 means unbounded; ``h0`` <= 0: automatic initial step.
    The method is given by its tableau arrays (``Tableau``); ``structure`` enables the
    second-order Schur path of the linear algebra when J has that form;
    ``control_var`` puts the error estimate of Phi into the step control.
    """
    n = y0.size
    nout = t_eval.size
    m = Z.shape[1]
    ns = tc.size
    var = m > 0
    beta1 = 0.7 / err_exp
    beta2 = 0.4 / err_exp
    p = p_in.copy()
    y = y0.copy()
    ynew = np.empty(n)
    f0 = np.empty(n)
    ft = np.empty(n)
    fs = np.empty(n)
    ytmp = np.empty(n)
    K = np.zeros((3, n))
    U = np.empty((ns, n))
    J = np.empty((n, n))
    nq = 0
    S = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    iw = np.empty(sym_iwork_size(n), dtype=np.int64)    # only the header must be 0
    iw[:SYM_HEADER] = 0
    fw = np.empty(sym_fwork_size(n))
    w = np.empty(n)
    mm = max(m, 1)
    nv = n if var else 1
    W = np.empty((nv, mm))
    Znew = np.empty((nv, mm))
    V = np.empty((ns, nv, mm))
    Zs = np.empty((nv, mm))
    F = np.empty((nv, mm))
    Ft = np.empty((nv, mm))
    Jw = np.empty((nv, nv))
    A = np.empty((ns, nv, nv))
    G = np.empty((ns, n))
    ga = np.empty(n)
    gb = np.empty(n)
    fcount = np.zeros(2)
    if hmax <= 0.0:
        hmax = np.inf

    t = t_eval[0]
    tend = t_eval[nout - 1]
    njev = 0
    nlu = 0
    nsteps = 0
    nacc = 0
    nrej = 0
    iout, status, g_old = start_run(rhs, event, p, t_eval, y, f0, yout, use_event, info,
                                    y_event)
    nfev = 1

    # initial step (scipy's select_initial_step, err ~ h**err_exp)
    h = h0
    if h <= 0.0 and status == ST_OK and iout < nout:
        h = initial_step(rhs, p, t, y, f0, atol, rtol, tend, err_exp, ytmp, fs)
        nfev += 1
    h = min(h, hmax)

    err_old = 1e-4
    rejected = False
    jac_ok = False
    while iout < nout and status == ST_OK:
        if nsteps >= max_steps:
            status = ST_MAXSTEPS
            break
        if h < 10.0 * EPS * max(1.0, abs(t)):
            status = ST_HMIN
            break
        tout = t_eval[iout] if land else tend
        h_prop = h
        clipped = False
        if t + 1.0001 * h >= tout:
            h = tout - t
            clipped = True
        if not jac_ok:
            if not (var and nacc > 0):
                jac(t, y, p, J)
                njev += 1
            nq_new = second_order_split(J) if structure else 0
            if nq_new != nq:
                nq = nq_new
                S = np.empty((n - nq, n - nq))
                w = np.empty(n - nq)
                if var:
                    W = np.empty((n - nq, mm))
            dt = np.sqrt(EPS * max(1e-5, abs(t)))
            rhs(t + dt, y, p, fs)
            nfev += 1
            for i in range(n):
                ft[i] = (fs[i] - f0[i]) / dt
            jac_ok = True
        d = 1.0 / (h * gamma)
        nlu += 1
        if not factor_shifted_sym(J, nq, d, S, piv, iw, fw):
            h *= 0.25
            rejected = True
            nrej += 1
            nsteps += 1
            continue
        err = ros_stages(rhs, p, t, y, f0, ft, J, nq, d, S, piv, iw, w, h, U, ytmp, fs, ynew,
                         atol, rtol, ta, tC, tc, td, tb, te)
        nfev += ns - 1
        nsteps += 1
        if var or use_event or not land:
            dense_coeffs(U, tH, K)
        if var and err <= 1.0:
            A[0, :, :] = J
            err_z = var_stages(rhs, jac, p, t, y, f0, ynew, J, nq, d, S, piv, iw, W, h, U, K,
                               ytmp, fs, rtol, Z, Znew, V, A, Zs, F, Ft, Jw, kparam, dp,
                               G, ga, gb, atol, fcount, ta, tC, tc, td, tb, te)
            if control_var:
                err = max(err, err_z)
        if err <= 1.0:
            nacc += 1
            tnew = tout if clipped else t + h
            if use_event:
                g_new = event(tnew, ynew, p)
                if g_new <= 0.0:
                    tev = locate_event(event, p, t, h, g_old, g_new, y, ynew, K,
                                       y_event, ev_tol)
                    # intermediate outputs before the event (dense mode)
                    while (not land) and iout < nout and t_eval[iout] < tev:
                        dense_eval((t_eval[iout] - t) / h, y, ynew, K, ytmp)
                        for i in range(n):
                            yout[iout, i] = ytmp[i]
                        iout += 1
                    info[I_TEVENT] = tev
                    status = ST_EVENT
                    break
                g_old = g_new
            if not land:
                while iout < nout - 1 and t_eval[iout] < tnew:
                    dense_eval((t_eval[iout] - t) / h, y, ynew, K, ytmp)
                    for i in range(n):
                        yout[iout, i] = ytmp[i]
                    iout += 1
            t = tnew
            for i in range(n):
                y[i] = ynew[i]
            if var:
                for i in range(n):
                    for c in range(m):
                        Z[i, c] = Znew[i, c]
                J[:, :] = A[ns - 1]
            rhs(t, y, p, f0)
            nfev += 1
            jac_ok = False
            while iout < nout and t_eval[iout] <= t:
                for i in range(n):
                    yout[iout, i] = y[i]
                iout += 1
            # PI step-size controller
            e = max(err, 1e-10)
            fac = SAFE * e ** (-beta1) * err_old ** beta2
            fac = min(FAC_MAX, max(FAC_MIN, fac))
            if rejected:
                fac = min(fac, 1.0)
            h_new = h * fac
            if clipped:
                h_new = max(h_new, h_prop)
            else:
                err_old = max(err, 1e-4)
            rejected = False
            h = min(h_new, hmax)
        else:
            nrej += 1
            fac = max(FAC_MIN, SAFE * err ** (-1.0 / err_exp)) if np.isfinite(err) \
                else FAC_MIN
            h = h * min(fac, 0.9)
            rejected = True
    info[I_STATUS] = status
    info[I_NSTEPS] = nsteps
    info[I_NACC] = nacc
    info[I_NREJ] = nrej
    info[I_NFEV] = nfev + fcount[0]
    info[I_NJEV] = njev + fcount[1]
    info[I_NLU] = nlu
    info[I_NOUT] = iout
    info[I_TEND] = t
    info[I_HLAST] = h
    info[I_NQ] = nq


def run(tab, rhs, jac, event, p, y0, t_eval, rtol, atol, h0, hmax, max_steps, use_event,
        land, ev_tol, yout, Z, kparam, dp, info, y_event, structure=True, control_var=True):
    """Call :func:`solve` with the arrays of Tableau ``tab``."""
    solve(rhs, jac, event, p, y0, t_eval, rtol, atol, h0, hmax, max_steps, use_event, land,
          ev_tol, yout, Z, kparam, dp, info, y_event, tab.gamma, tab.a, tab.C, tab.c, tab.d,
          tab.b, tab.e, tab.H, tab.err_exp, structure, control_var)
