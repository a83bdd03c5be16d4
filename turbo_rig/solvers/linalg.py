"""Small LU factorisations, compiled and allocation-free, for the stiff integrators.

Dense (:func:`lu_factor`, :func:`lu_solve`, :func:`lu_solve_mat`): partial pivoting,
hand-written so that the 56-state rotor avoids the copy/transposition and workspace
allocation of numba's LAPACK wrappers (``np.linalg.solve``; see
``bench/bench_integrator.py``).

Shifted matrix E = d I - J (d = 1/(h*gamma)): when J has the first-order form of a
mechanical system (rows 0..nq-1 are [0 I], :func:`second_order_split`), E x = r reduces to
the (n-nq) x (n-nq) Schur complement S = d I - C - K/d (K = J[nq:, :nq], C = J[nq:, nq:]).
Two interfaces, same results to rounding:

* :func:`factor_shifted` / :func:`solve_shifted` / :func:`solve_shifted_mat`: dense LU of
  S (or of E when nq = 0), no state between calls;
* :func:`factor_shifted_sym` / :func:`solve_shifted_sym` / :func:`solve_shifted_mat_sym`
  (+ :func:`lu_solve_mat_sym` for S itself): sparse, with workspaces ``(iw, fw)`` from
  :func:`sym_workspace` kept by the caller for one system. A symbolic analysis of the
  pattern of J (made once: minimum-degree order of S, its fill, flat operation lists) lets
  every factorisation form S on its pattern, eliminate along the lists with threshold
  partial pivoting (|pivot| >= 0.1 * column max, bounded growth of U; otherwise that call
  is redone densely with partial pivoting) and the solves touch only the nonzeros of L
  and U. Robust on any matrix: a nonzero of J outside the stored pattern (exact test,
  NaN/inf included) triggers a re-analysis of the union pattern, and a pattern whose
  elimination would cost more than a sixth of the dense LU stays dense.

Measured on the paper rotor (omega_bar = 10, n = 56, nq = 28, 152 + 164 nonzeros in K and
C, d = 1/(0.0027*0.2119); numba loops of 5000 calls, best of 30 rounds on the shared
2-core machine): factor ~3.6 -> ~1.9 us (403 elimination operations instead of the
dense ~7,300 multiply-adds), solve ~1.05 -> ~0.7 us (K r1 dense, 198 nonzeros of L and U,
1/u_kk stored). The pivot test fails (dense fallback for that call) only for steps over
~3x the typical step at rtol 1e-6; after two failures in a row the next 16 calls go dense
directly. Analysis + workspaces cost ~70 us once per integration.

All functions work in place on C-contiguous float64 arrays; ``piv`` is int64 of length n
(n - nq suffices for the shifted functions).
"""
import numpy as np
from numba import njit, types

from .signatures import MAT, VEC

IVEC = types.int64[::1]
#: fast-math without the no-NaN/no-inf assumptions (lets the row updates vectorise while
#: non-finite values still propagate to the error test)
FM = {'reassoc', 'contract', 'nsz', 'arcp'}


@njit(types.boolean(MAT, IVEC), cache=True, fastmath=FM)
def lu_factor(a, piv):
    """Overwrite ``a`` (n x n) by its LU factors (unit lower L below the diagonal).

    Row interchanges are recorded in ``piv`` (row i was swapped with row ``piv[i]``).
    Returns False if a zero pivot was met (singular to working precision).
    """
    n = a.shape[0]
    ok = True
    for k in range(n):
        # pivot search in column k
        p = k
        amax = abs(a[k, k])
        for i in range(k + 1, n):
            v = abs(a[i, k])
            if v > amax:
                amax = v
                p = i
        piv[k] = p
        if amax == 0.0:
            ok = False
            continue
        if p != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        rk = a[k]
        for i in range(k + 1, n):
            ri = a[i]
            lik = ri[k] * inv
            ri[k] = lik
            if lik != 0.0:
                for j in range(k + 1, n):
                    ri[j] -= lik * rk[j]
    return ok


@njit(types.void(MAT, IVEC, VEC), cache=True, fastmath=FM)
def lu_solve(lu, piv, b):
    """Solve ``A x = b`` in place (``b`` becomes ``x``) from the factors of :func:`lu_factor`."""
    n = lu.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(1, n):
        s = b[i]
        for j in range(i):
            s -= lu[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= lu[i, j] * b[j]
        b[i] = s / lu[i, i]


@njit(types.void(MAT, IVEC, MAT), cache=True, fastmath=FM)
def lu_solve_mat(lu, piv, b):
    """Solve ``A X = B`` in place for an n x m right-hand side ``B`` (row-major, row ops)."""
    n = lu.shape[0]
    m = b.shape[1]
    for k in range(n):
        p = piv[k]
        if p != k:
            for c in range(m):
                tmp = b[k, c]
                b[k, c] = b[p, c]
                b[p, c] = tmp
    for i in range(1, n):
        bi = b[i]
        for j in range(i):
            lij = lu[i, j]
            if lij != 0.0:
                bj = b[j]
                for c in range(m):
                    bi[c] -= lij * bj[c]
    for i in range(n - 1, -1, -1):
        bi = b[i]
        for j in range(i + 1, n):
            uij = lu[i, j]
            if uij != 0.0:
                bj = b[j]
                for c in range(m):
                    bi[c] -= uij * bj[c]
        inv = 1.0 / lu[i, i]
        for c in range(m):
            bi[c] *= inv


def solve(a, b):
    """Python convenience: solve ``a x = b`` with the compiled LU (copies its inputs)."""
    lu = np.array(a, dtype=float, order='C')
    piv = np.empty(lu.shape[0], dtype=np.int64)
    if not lu_factor(lu, piv):
        raise np.linalg.LinAlgError('singular matrix')
    x = np.array(b, dtype=float, order='C')
    if x.ndim == 1:
        lu_solve(lu, piv, x)
    else:
        lu_solve_mat(lu, piv, x)
    return x


# --- shifted Jacobian E = d*I - J, with a Schur path for second-order systems -----------
# Mechanical models in first-order form have J = [[0, I, 0], [K, C]] (rows 0..nq-1 say
# q' = v). Then E x = r with x = [a; b] reduces to the (n-nq) x (n-nq) system
# (d I - C - [K/d | 0]) b = r2 + K r1 / d, a = (r1 + b[:nq]) / d: an LU of half the size
# (8x fewer flops) and cheaper solves. ``nq = 0`` means a plain LU of E.

@njit(types.int64(MAT), cache=True, fastmath=FM)
def second_order_split(J):
    """nq if rows 0..nq-1 of J are exactly the unit rows e_{nq+i} (q' = v), else 0.

    After locating nq from row 0, the unit entries are checked and the entries between
    them (contiguous runs of the flattened top block) summed in absolute value: the sum is
    exactly 0 iff they are all zero (a NaN or inf makes it non-zero); branch-free runs
    vectorise (~2x faster than an entry-by-entry test).
    """
    n = J.shape[0]
    nq = -1
    for j in range(n):
        v = J[0, j]
        if v != 0.0:
            if v == 1.0 and nq < 0:
                nq = j
            else:
                return 0
    if nq <= 0 or 2 * nq > n:
        return 0
    F = J.reshape(n * n)
    s = 0.0
    for i in range(nq):
        u = i * n + nq + i
        if F[u] != 1.0:
            return 0
        end = u + n + 1 if i < nq - 1 else nq * n
        seg = F[u + 1:end]
        for k in range(seg.size):
            s += abs(seg[k])
    if s != 0.0:
        return 0
    return nq


@njit(types.boolean(MAT, types.int64, types.float64, MAT, IVEC), cache=True, fastmath=FM)
def factor_shifted(J, nq, d, S, piv):
    """Factor E = d I - J into S (n x n if nq = 0, else (n-nq) x (n-nq) Schur complement)."""
    n = J.shape[0]
    if nq == 0:
        for i in range(n):
            for j in range(n):
                S[i, j] = -J[i, j]
            S[i, i] += d
        return lu_factor(S, piv)
    m = n - nq
    inv_d = 1.0 / d
    for i in range(m):
        for j in range(m):
            S[i, j] = -J[nq + i, nq + j]
        S[i, i] += d
        for j in range(nq):
            S[i, j] -= J[nq + i, j] * inv_d
    return lu_factor(S, piv)


@njit(types.void(MAT, types.int64, types.float64, MAT, IVEC, VEC, VEC), cache=True,
      fastmath=FM)
def solve_shifted(J, nq, d, S, piv, r, w):
    """Solve E x = r in place (``w``: work vector of length n - nq)."""
    if nq == 0:
        lu_solve(S, piv, r)
        return
    n = J.shape[0]
    m = n - nq
    inv_d = 1.0 / d
    for j in range(nq):
        r[j] *= inv_d          # r1 / d
    for i in range(m):
        s = r[nq + i]
        for j in range(nq):
            s += J[nq + i, j] * r[j]
        w[i] = s
    lu_solve(S, piv, w)
    for j in range(nq):
        r[j] += w[j] * inv_d
    for i in range(m):
        r[nq + i] = w[i]


@njit(types.void(MAT, types.int64, types.float64, MAT, IVEC, MAT, MAT), cache=True,
      fastmath=FM)
def solve_shifted_mat(J, nq, d, S, piv, R, W):
    """Solve E X = R in place for an n x mc right-hand side (``W``: (n-nq) x mc work)."""
    if nq == 0:
        lu_solve_mat(S, piv, R)
        return
    n = J.shape[0]
    m = n - nq
    mc = R.shape[1]
    inv_d = 1.0 / d
    for j in range(nq):
        for c in range(mc):
            R[j, c] *= inv_d
    for i in range(m):
        for c in range(mc):
            W[i, c] = R[nq + i, c]
        for j in range(nq):
            kij = J[nq + i, j]
            if kij != 0.0:
                for c in range(mc):
                    W[i, c] += kij * R[j, c]
    lu_solve_mat(S, piv, W)
    for j in range(nq):
        for c in range(mc):
            R[j, c] += W[j, c] * inv_d
    for i in range(m):
        for c in range(mc):
            R[nq + i, c] = W[i, c]


# --- sparse LU of the shifted matrix along a stored elimination schedule ----------------
# The pattern of J (hence of E = d I - J or of its Schur complement S) is the same at every
# step. ``factor_shifted_sym`` keeps, in workspaces owned by the caller, a symbolic
# analysis of that pattern: a fill-reducing elimination order (minimum degree on the
# symmetrised pattern, computed once) and, for the fill of that order, flat lists of the
# operations ``a[t] -= a[l] * a[s]`` (offsets into S in its original row/column order, so
# S is formed and stored unpermuted) and of the nonzeros of K = J[nq:, :nq], L and U for
# the solves. Pivots are taken on the diagonal in that order under threshold partial
# pivoting: each must satisfy |a_kk| >= PIV_TOL * max_i |a_ik| over its column, and U may
# not grow (sum |U_ij| <= GROWTH_MAX * sum |S_ij|); otherwise that factorisation is redone
# densely by :func:`factor_shifted` (partial pivoting): multipliers stay <= 1/PIV_TOL and
# the growth of U bounded, so the backward error stays of the order of that of partial
# pivoting. A nonzero of J outside the stored pattern (tested exactly,
# NaN/inf included) triggers a new analysis of the union of the old and new patterns; a
# pattern whose elimination costs more than a sixth of the dense flops stays dense.
# Measured on the paper rotor (28 x 28 Schur complement, 316 nonzeros in K and C): 403
# elimination operations instead of the ~7,300 multiply-adds of the dense LU (1,075 with
# the fill of partial pivoting in the natural order) and 198 nonzeros in L and U.

#: header slots of the integer workspace ``iw``
(_H_VALID, _H_N, _H_NQ, _H_DENSE, _H_CUR, _H_FK, _H_FO, _H_K0, _H_K1, _H_L0, _H_L1, _H_UP,
 _H_NFALL, _H_NANA, _H_END, _H_G0, _H_G1, _H_P0, _H_P1, _H_RUN, _H_SKIP) = range(21)
#: elimination order q (m entries) from here
_H_ORD = 24
#: a fresh workspace needs only iw[:SYM_HEADER] = 0 (fw may be uninitialised)
SYM_HEADER = _H_ORD
#: threshold partial pivoting on the diagonal of the fill-reducing order
PIV_TOL = 0.1
#: largest accepted growth of U (entrywise 1-norm) before partial pivoting is redone
GROWTH_MAX = 16.0
#: after FALL_RUN consecutive fallbacks (pivots of the stored order no longer acceptable,
#: e.g. much longer steps) the next FALL_SKIP calls go dense directly, then it retries
FALL_RUN = 2
FALL_SKIP = 16


@njit(types.int64(types.int64), cache=True)
def sym_iwork_size(n):
    """Length of the int64 workspace ``iw`` of :func:`factor_shifted_sym` (n states)."""
    return 32 + 4 * n + 3 * ((n * n * n) // 6) + 8 * n * n


@njit(types.int64(types.int64), cache=True)
def sym_fwork_size(n):
    """Length of the float64 workspace ``fw`` of :func:`factor_shifted_sym`."""
    return n * n


def sym_workspace(n):
    """Fresh workspaces ``(iw, fw)`` for :func:`factor_shifted_sym` (no analysis yet).

    Compiled callers may allocate them with ``np.empty`` and zero ``iw[:SYM_HEADER]``.
    """
    return (np.zeros(sym_iwork_size(n), dtype=np.int64),
            np.zeros(sym_fwork_size(n), dtype=np.float64))


def sym_stats(iw):
    """Python helper: the analysis counters in ``iw`` as a dict (tests, benchmarks)."""
    out = {'valid': bool(iw[_H_VALID]), 'dense': bool(iw[_H_DENSE]),
           'sparse_factors': bool(iw[_H_CUR]), 'fallbacks': int(iw[_H_NFALL]),
           'analyses': int(iw[_H_NANA]), 'factor_ops': 0, 'solve_ops': 0}
    if out['valid'] and not out['dense']:
        fo = iw[_H_FO]
        m = iw[_H_N] - iw[_H_NQ]
        out['order'] = [int(v) for v in iw[_H_ORD:_H_ORD + m]]
        out['factor_ops'] = int(iw[fo + m] - iw[fo]) // 3
        out['solve_ops'] = (int(iw[_H_K1] - iw[_H_K0] + iw[_H_L1] - iw[_H_L0]) // 3
                            + int(iw[iw[_H_UP] + m] - iw[iw[_H_UP]]) // 2)
    return out


@njit(types.void(types.boolean[:, ::1], IVEC), cache=True)
def _min_degree(G, order):
    """Minimum-degree elimination order of the symmetric graph G (fill cliques added)."""
    m = G.shape[0]
    alive = np.ones(m, dtype=np.bool_)
    for k in range(m):
        best = -1
        bdeg = m + 1
        for v in range(m):
            if alive[v]:
                dg = 0
                for u in range(m):
                    if alive[u] and G[v, u]:
                        dg += 1
                if dg < bdeg:
                    bdeg = dg
                    best = v
        order[k] = best
        alive[best] = False
        for a in range(m):
            if alive[a] and G[best, a]:
                for b in range(m):
                    if alive[b] and G[best, b] and a != b:
                        G[a, b] = True


@njit(types.void(MAT, types.int64, IVEC, VEC), cache=True)
def _sym_analyse(J, nq, iw, fw):
    """Symbolic analysis of the shifted matrix of J (see above); fills ``iw``, ``fw``."""
    n = J.shape[0]
    m = n - nq
    union = iw[_H_VALID] == 1 and iw[_H_N] == n and iw[_H_NQ] == nq
    # pattern of the lower rows of J (nq = 0: all of J); fw = 1 outside it
    P = np.zeros((m, n), dtype=np.bool_)
    for i in range(m):
        for j in range(n):
            P[i, j] = J[nq + i, j] != 0.0 or (union and fw[i * n + j] == 0.0)
            fw[i * n + j] = 0.0 if P[i, j] else 1.0
    B = np.zeros((m, m), dtype=np.bool_)
    G = np.zeros((m, m), dtype=np.bool_)
    for i in range(m):
        B[i, i] = True
        for j in range(m):
            if P[i, nq + j] or (j < nq and P[i, j]):
                B[i, j] = True
                if i != j:
                    G[i, j] = True
                    G[j, i] = True
    q = np.empty(m, dtype=np.int64)
    _min_degree(G, q)
    # permuted pattern and its fill
    Bp = np.zeros((m, m), dtype=np.bool_)
    for i in range(m):
        iw[_H_ORD + i] = q[i]
        for j in range(m):
            Bp[i, j] = B[q[i], q[j]]
    nops = 0
    for k in range(m):
        nl = 0
        nu = 0
        for i in range(k + 1, m):
            if Bp[i, k]:
                nl += 1
                for j in range(k + 1, m):
                    if Bp[k, j]:
                        Bp[i, j] = True
            if Bp[k, i]:
                nu += 1
        nops += nl * nu
    iw[_H_N] = n
    iw[_H_NQ] = nq
    iw[_H_VALID] = 1
    iw[_H_NANA] += 1
    if 6 * nops > m * m * m:
        iw[_H_DENSE] = 1
        return
    iw[_H_DENSE] = 0
    # lists as uint32 (no wraparound tests, half the memory) in the view iu of iw, with
    # int64 pointers in uint32 units; a list of triples (t, l, s) is stored as the three
    # consecutive blocks t[], l[], s[]
    iu = iw.view(np.uint32)
    fk = _H_ORD + n
    fo = fk + m + 1
    up = fo + m + 1
    pos = 2 * (up + m + 1)
    iw[_H_FK] = fk
    iw[_H_FO] = fo
    iw[_H_UP] = up
    for k in range(m):                  # offsets of the multipliers of pivot k
        iw[fk + k] = pos
        for i in range(k + 1, m):
            if Bp[i, k]:
                iu[pos] = q[i] * m + q[k]
                pos += 1
    iw[fk + m] = pos
    for k in range(m):                  # elimination a[i, j] -= a[i, k] * a[k, j]
        iw[fo + k] = pos
        cnt = 0
        for i in range(k + 1, m):
            if Bp[i, k]:
                for j in range(k + 1, m):
                    cnt += Bp[k, j]
        c = pos
        for i in range(k + 1, m):
            if Bp[i, k]:
                for j in range(k + 1, m):
                    if Bp[k, j]:
                        iu[c] = q[i] * m + q[j]
                        iu[c + cnt] = q[i] * m + q[k]
                        iu[c + 2 * cnt] = q[k] * m + q[j]
                        c += 1
        pos += 3 * cnt
    iw[fo + m] = pos
    cnt = 0                             # K = J[nq:, :nq]: w[i] += J[nq+i, j] r[j]
    for i in range(m):
        for j in range(nq):
            cnt += P[i, j]
    iw[_H_K0] = pos
    c = pos
    for i in range(m):
        for j in range(nq):
            if P[i, j]:
                iu[c] = i
                iu[c + cnt] = (nq + i) * n + j
                iu[c + 2 * cnt] = j
                c += 1
    pos += 3 * cnt
    iw[_H_K1] = pos
    cnt = 0                             # L by pivots: b[q_i] -= L[q_i, q_k] b[q_k]
    for k in range(m):
        for i in range(k + 1, m):
            cnt += Bp[i, k]
    iw[_H_L0] = pos
    c = pos
    for k in range(m):
        for i in range(k + 1, m):
            if Bp[i, k]:
                iu[c] = q[i]
                iu[c + cnt] = q[i] * m + q[k]
                iu[c + 2 * cnt] = q[k]
                c += 1
    pos += 3 * cnt
    iw[_H_L1] = pos
    for k in range(m):                  # U by pivots: b[q_i] -= U[q_i, q_k] b[q_k], i < k
        iw[up + k] = pos
        cnt = 0
        for i in range(k):
            cnt += Bp[i, k]
        c = pos
        for i in range(k):
            if Bp[i, k]:
                iu[c] = q[i]
                iu[c + cnt] = q[i] * m + q[k]
                c += 1
        pos += 2 * cnt
    iw[up + m] = pos
    # formation of S on the closed pattern only: S[i, j] = -J[nq+i, nq+j] - J[nq+i, j]/d
    # (j < nq: triples s, c, k) or -J[nq+i, nq+j] (pairs s, c); + d on the diagonal
    Bo = np.zeros((m, m), dtype=np.bool_)
    for i in range(m):
        for j in range(m):
            Bo[q[i], q[j]] = Bp[i, j]
    cnt = 0
    cnt2 = 0
    for i in range(m):
        for j in range(m):
            if Bo[i, j]:
                if j < nq:
                    cnt += 1
                else:
                    cnt2 += 1
    iw[_H_G0] = pos
    c = pos
    for i in range(m):
        for j in range(nq):
            if Bo[i, j]:
                iu[c] = i * m + j
                iu[c + cnt] = (nq + i) * n + nq + j
                iu[c + 2 * cnt] = (nq + i) * n + j
                c += 1
    pos += 3 * cnt
    iw[_H_G1] = pos
    iw[_H_P0] = pos
    c = pos
    for i in range(m):
        for j in range(nq, m):
            if Bo[i, j]:
                iu[c] = i * m + j
                iu[c + cnt2] = (nq + i) * n + nq + j
                c += 1
    pos += 2 * cnt2
    iw[_H_P1] = pos
    iw[_H_END] = pos


@njit(cache=True)
def _triples(iu, p0, p1):
    """The three blocks t[], l[], s[] of the triple list stored at iu[p0:p1]."""
    cnt = (p1 - p0) // 3
    return iu[p0:p0 + cnt], iu[p0 + cnt:p0 + 2 * cnt], iu[p0 + 2 * cnt:p1]


@njit(types.int64(MAT, IVEC), cache=True, fastmath=FM)
def _lu_scheduled(a, iw):
    """LU of ``a`` in the stored order by the stored operation lists.

    The diagonal entries of U are stored as their reciprocals (the solves multiply).
    Returns 1 (done), 0 (a zero pivot column: singular) or -1 (a pivot failed the
    threshold test; ``a`` is then partly eliminated).
    """
    m = a.shape[0]
    af = a.reshape(m * m)
    iu = iw.view(np.uint32)
    fk = iw[_H_FK]
    fo = iw[_H_FO]
    for k in range(m):
        mult = iu[iw[fk + k]:iw[fk + k + 1]]
        qk = iw[_H_ORD + k]
        akk = af[qk * m + qk]
        amax = 0.0
        for c in range(mult.size):
            v = abs(af[mult[c]])
            if v > amax:
                amax = v
        if amax * PIV_TOL > abs(akk):
            return -1
        if akk == 0.0:
            return 0
        inv = 1.0 / akk
        af[qk * m + qk] = inv         # the solves multiply by the stored reciprocal
        for c in range(mult.size):
            af[mult[c]] *= inv
        p0 = iw[fo + k]
        cnt = (iw[fo + k + 1] - p0) // 3
        t = iu[p0:p0 + cnt]
        lx = iu[p0 + cnt:p0 + 2 * cnt]
        sx = iu[p0 + 2 * cnt:p0 + 3 * cnt]
        for c in range(cnt):
            af[t[c]] -= af[lx[c]] * af[sx[c]]
    return 1


@njit(types.float64(MAT, IVEC), cache=True, fastmath=FM)
def _u_abs_sum(a, iw):
    """sum |U_ij| of the scheduled factors (diagonal and the listed U entries)."""
    m = a.shape[0]
    af = a.reshape(m * m)
    iu = iw.view(np.uint32)
    up = iw[_H_UP]
    tot = 0.0
    for k in range(m):
        qk = iw[_H_ORD + k]
        tot += 1.0 / abs(af[qk * m + qk])     # the diagonal holds 1 / u_kk
    p0 = iw[up]
    p1 = iw[up + m]
    # U lists per pivot are [t..][o..] blocks; sum over the offset blocks
    for k in range(m):
        a0 = iw[up + k]
        cnt = (iw[up + k + 1] - a0) // 2
        ox = iu[a0 + cnt:a0 + 2 * cnt]
        for c in range(cnt):
            tot += abs(af[ox[c]])
    if p1 < p0:
        tot = np.nan
    return tot


@njit(types.float64(MAT, types.int64, types.float64, MAT, VEC, IVEC), cache=True,
      fastmath=FM)
def _form_scheduled(J, nq, d, S, fw, iw):
    """S on the stored (closed) pattern only; sum |S_ij|, or -1 if J left the pattern.

    The entries of S outside the pattern are neither written nor ever read.
    """
    n = J.shape[0]
    m = n - nq
    inv_d = 1.0 / d if nq > 0 else 0.0
    F = J.reshape(n * n)[nq * n:]
    Jf = J.reshape(n * n)
    s = 0.0
    for k in range(m * n):            # indexed from 0 (no wraparound test): vectorises
        s += abs(F[k]) * fw[k]
    if s != 0.0:
        return -1.0
    Sf = S.reshape(m * m)
    iu = iw.view(np.uint32)
    tot = 0.0
    sx, cx, kx = _triples(iu, iw[_H_G0], iw[_H_G1])
    for c in range(sx.size):
        v = -Jf[cx[c]] - Jf[kx[c]] * inv_d
        Sf[sx[c]] = v
        tot += abs(v)
    p0 = iw[_H_P0]
    cnt = (iw[_H_P1] - p0) // 2
    sx = iu[p0:p0 + cnt]
    cx = iu[p0 + cnt:p0 + 2 * cnt]
    for c in range(cnt):
        v = -Jf[cx[c]]
        Sf[sx[c]] = v
        tot += abs(v)
    for i in range(m):
        v = Sf[i * m + i]
        Sf[i * m + i] = v + d
        tot += abs(v + d) - abs(v)
    return tot


@njit(types.boolean(MAT, types.int64, types.float64, MAT, IVEC, IVEC, VEC), cache=True,
      fastmath=FM)
def factor_shifted_sym(J, nq, d, S, piv, iw, fw):
    """Factor E = d I - J like :func:`factor_shifted`, sparse, along a stored analysis.

    ``iw``, ``fw``: workspaces (:func:`sym_workspace`, or zeroed arrays of
    :func:`sym_iwork_size` / :func:`sym_fwork_size` entries) kept between the calls for one
    system; the first call (or a changed nq) analyses the pattern of J. The factors are
    stored in S in a layout of their own (unless the call fell back to the dense partial
    pivoting of :func:`factor_shifted`, recorded in ``iw``): solve with
    :func:`solve_shifted_sym` / :func:`solve_shifted_mat_sym`, which handle both cases.
    Returns False if E is singular to working precision.
    """
    n = J.shape[0]
    if not (iw[_H_VALID] == 1 and iw[_H_N] == n and iw[_H_NQ] == nq):
        iw[_H_VALID] = 0
        _sym_analyse(J, nq, iw, fw)
    if iw[_H_SKIP] > 0:
        iw[_H_SKIP] -= 1
        iw[_H_CUR] = 0
        return factor_shifted(J, nq, d, S, piv)
    if iw[_H_DENSE] == 0:
        ssum = _form_scheduled(J, nq, d, S, fw, iw)
        if ssum < 0.0:              # J left the stored pattern: analyse the union
            _sym_analyse(J, nq, iw, fw)
            if iw[_H_DENSE] == 0:
                ssum = _form_scheduled(J, nq, d, S, fw, iw)
    if iw[_H_DENSE] == 0:
        st = _lu_scheduled(S, iw)
        if st == 0:
            iw[_H_CUR] = 1
            return False
        if st == 1 and not _u_abs_sum(S, iw) > GROWTH_MAX * ssum:
            iw[_H_CUR] = 1
            iw[_H_RUN] = 0
            return True
        iw[_H_NFALL] += 1
        iw[_H_RUN] += 1
        if iw[_H_RUN] >= FALL_RUN:
            iw[_H_RUN] = 0
            iw[_H_SKIP] = FALL_SKIP
    iw[_H_CUR] = 0
    return factor_shifted(J, nq, d, S, piv)


@njit(types.void(MAT, IVEC, VEC), cache=True, fastmath=FM)
def _lu_solve_sym(lu, iw, b):
    """Solve ``A x = b`` in place from the scheduled factors (nonzeros of L, U only)."""
    m = lu.shape[0]
    af = lu.reshape(m * m)
    iu = iw.view(np.uint32)
    t, lx, sx = _triples(iu, iw[_H_L0], iw[_H_L1])
    for c in range(t.size):
        b[t[c]] -= af[lx[c]] * b[sx[c]]
    up = iw[_H_UP]
    for k in range(m - 1, -1, -1):
        qk = iw[_H_ORD + k]
        bk = b[qk] * af[qk * m + qk]
        b[qk] = bk
        p0 = iw[up + k]
        cnt = (iw[up + k + 1] - p0) // 2
        tt = iu[p0:p0 + cnt]
        ox = iu[p0 + cnt:p0 + 2 * cnt]
        for c in range(cnt):
            b[tt[c]] -= af[ox[c]] * bk


@njit(types.void(MAT, IVEC, MAT), cache=True, fastmath=FM)
def _lu_solve_mat_sym(lu, iw, b):
    """Solve ``A X = B`` in place (row axpys) from the scheduled factors."""
    m = lu.shape[0]
    mc = b.shape[1]
    af = lu.reshape(m * m)
    iu = iw.view(np.uint32)
    t, lx, sx = _triples(iu, iw[_H_L0], iw[_H_L1])
    for c in range(t.size):
        lik = af[lx[c]]
        if lik != 0.0:
            bi = b[t[c]]
            bk = b[sx[c]]
            for j in range(mc):
                bi[j] -= lik * bk[j]
    up = iw[_H_UP]
    for k in range(m - 1, -1, -1):
        qk = iw[_H_ORD + k]
        bk = b[qk]
        inv = af[qk * m + qk]
        for j in range(mc):
            bk[j] *= inv
        p0 = iw[up + k]
        cnt = (iw[up + k + 1] - p0) // 2
        tt = iu[p0:p0 + cnt]
        ox = iu[p0 + cnt:p0 + 2 * cnt]
        for c in range(cnt):
            uik = af[ox[c]]
            if uik != 0.0:
                bi = b[tt[c]]
                for j in range(mc):
                    bi[j] -= uik * bk[j]


@njit(types.void(MAT, IVEC, IVEC, MAT), cache=True)
def lu_solve_mat_sym(S, piv, iw, B):
    """Solve S X = B in place with the factors of :func:`factor_shifted_sym` (S: the
    Schur complement, or E itself for nq = 0), whichever layout that call produced.
    """
    if iw[_H_CUR] == 0:
        lu_solve_mat(S, piv, B)
    else:
        _lu_solve_mat_sym(S, iw, B)


@njit(types.void(MAT, types.int64, types.float64, MAT, IVEC, IVEC, VEC, VEC), cache=True,
      fastmath=FM)
def solve_shifted_sym(J, nq, d, S, piv, iw, r, w):
    """Solve E x = r in place after :func:`factor_shifted_sym` (``w``: n - nq work).

    Touches only the nonzeros of K, L and U (or runs :func:`solve_shifted` when that
    factorisation was dense).
    """
    if iw[_H_CUR] == 0:
        solve_shifted(J, nq, d, S, piv, r, w)
        return
    if nq == 0:
        _lu_solve_sym(S, iw, r)
        return
    n = J.shape[0]
    m = n - nq
    inv_d = 1.0 / d
    for j in range(nq):
        r[j] *= inv_d
    r1 = r[:nq]
    for i in range(m):            # K r1 dense: vectorised rows beat the 152 gathers
        Ki = J[nq + i][:nq]
        s = r[nq + i]
        for j in range(nq):
            s += Ki[j] * r1[j]
        w[i] = s
    _lu_solve_sym(S, iw, w)
    for j in range(nq):
        r[j] += w[j] * inv_d
    for i in range(m):
        r[nq + i] = w[i]


@njit(types.void(MAT, types.int64, types.float64, MAT, IVEC, IVEC, MAT, MAT), cache=True,
      fastmath=FM)
def solve_shifted_mat_sym(J, nq, d, S, piv, iw, R, W):
    """Solve E X = R in place after :func:`factor_shifted_sym` (``W``: (n-nq) x mc work)."""
    if iw[_H_CUR] == 0:
        solve_shifted_mat(J, nq, d, S, piv, R, W)
        return
    if nq == 0:
        _lu_solve_mat_sym(S, iw, R)
        return
    n = J.shape[0]
    m = n - nq
    mc = R.shape[1]
    inv_d = 1.0 / d
    Jf = J.reshape(n * n)
    for j in range(nq):
        Rj = R[j]
        for c in range(mc):
            Rj[c] *= inv_d
    for i in range(m):
        Wi = W[i]
        Ri = R[nq + i]
        for c in range(mc):
            Wi[c] = Ri[c]
    t, ox, sx = _triples(iw.view(np.uint32), iw[_H_K0], iw[_H_K1])
    for q in range(t.size):
        kij = Jf[ox[q]]
        if kij != 0.0:
            Wi = W[t[q]]
            Rj = R[sx[q]]
            for c in range(mc):
                Wi[c] += kij * Rj[c]
    _lu_solve_mat_sym(S, iw, W)
    for j in range(nq):
        Rj = R[j]
        Wj = W[j]
        for c in range(mc):
            Rj[c] += Wj[c] * inv_d
    for i in range(m):
        Ri = R[nq + i]
        Wi = W[i]
        for c in range(mc):
            Ri[c] = Wi[c]
