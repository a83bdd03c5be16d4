"""Compiled right-hand side, Jacobian and contact event of the rotor-bearing model.

Scaled variables: lengths / L (L = C_i + C_o), slopes / (L / l_ref), time t_bar = t / t_s
with t_s = sqrt(L / g_ref); speeds omega_bar = Omega t_s. State
``y = [Q (NQ), dQ/dt_bar (NQ), omega_bar_R (rings, dynamic ring model only)]`` with
``Q = [rotor coordinates (NR), x_R1, y_R1, x_R2, y_R2, ...]``.

Rotor:  Q_r'' = -A_K Q_r - (A_C + omega_bar A_G) Q_r' + gravity + B (imbalance + films)
Ring:   Q_R'' = t_s^2/(m_R L) (F_outer - F_inner - W_R - p_feed A_hole e_y)

Signatures follow :mod:`turbo_rig.solvers.signatures`; all data come from ``p``
(:mod:`turbo_rig.model.layout`). The Jacobian is exact: linear blocks copied, film blocks
from forward-mode derivatives of the film force (:func:`turbo_rig.model.films.capone_g_grad`),
assembled sparsely over the state columns each film depends on.
"""
import numba as nb
import numpy as np

from turbo_rig.model import layout as L
from turbo_rig.model.films import capone_g, capone_g_grad
from turbo_rig.solvers.signatures import EVENT_SIG, JAC_SIG, RHS_SIG


#: fast-math without the no-NaN/no-inf assumptions: lets the dense rotor mat-vecs vectorise
#: (re-association changes results only at rounding level)
FM = {'reassoc', 'contract', 'nsz', 'arcp'}


@nb.njit(cache=True, inline='always')
def _locate(x, xs, n):
    """(lo, hi, f): x = xs[lo] + f (xs[hi] - xs[lo]), clamped to the ends (hi = lo for n=1)."""
    if n == 1 or x <= xs[0]:
        return 0, 0, 0.0
    if x >= xs[n - 1]:
        return n - 1, n - 1, 0.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, hi, (x - xs[lo]) / (xs[hi] - xs[lo])


@nb.njit(cache=True, inline='always')
def interp1(x, xs, ys, n):
    """Piecewise-linear interpolation of (xs, ys)[:n] at x, constant beyond the ends."""
    lo, hi, f = _locate(x, xs, n)
    return ys[lo] + f * (ys[hi] - ys[lo])


@nb.njit(cache=True, inline='always')
def speed_at(t, p):
    """Dimensionless shaft speed, its t_bar-derivative and shaft angle int_0^t omega_bar.

    Piecewise-linear profile of knots (t_k, w_k); constant before the first and after the
    last knot. The angle is computed on the fly from the knots (so a perturbation of any
    knot value is seen consistently by the sensitivity equations).
    """
    o = int(p[L.H_O_SPEED])
    n = int(p[L.H_N_SPEED])
    ts = p[o:o + n]
    ws = p[o + L.MAXK:o + L.MAXK + n]
    if n == 1 or t <= ts[0]:
        return ws[0], 0.0, ws[0] * t
    ang = ws[0] * ts[0]
    for k in range(n - 1):
        t0 = ts[k]
        t1 = ts[k + 1]
        w0 = ws[k]
        w1 = ws[k + 1]
        slope = (w1 - w0) / (t1 - t0)
        if t < t1:
            tau = t - t0
            return w0 + slope * tau, slope, ang + w0 * tau + 0.5 * slope * tau * tau
        ang += 0.5 * (w0 + w1) * (t1 - t0)
    return ws[n - 1], 0.0, ang + ws[n - 1] * (t - ts[n - 1])


@nb.njit(cache=True, inline='always')
def feed_at(t, p):
    """Oil-feed pressure (Pa) at t_bar from the piecewise-linear feed profile."""
    o = int(p[L.H_O_FEED])
    n = int(p[L.H_N_FEED])
    return interp1(t, p[o:o + n], p[o + L.MAXK:o + L.MAXK + n], n)


@nb.njit(cache=True, inline='always')
def ring_speed_bar(w, y, p, b0, nq):
    """Dimensionless ring spin of the bearing block at offset b0 for shaft speed w."""
    model = int(p[L.H_RING_MODEL])
    if model == 2:
        return y[int(p[b0 + L.B_SPIN])]
    if model == 1:
        o = int(p[L.H_O_RTAB])
        n = int(p[L.H_N_RTAB])
        return w * interp1(w, p[o:o + n], p[o + n:o + 2 * n], n)
    return w * p[L.H_RING_RATIO]


@nb.njit(cache=True, inline='always')
def _bilinear(p, r0, r1, i0, i1, fw, fp):
    """Bilinear interpolation between rows starting at p[r0] (feed knot j0) and p[r1] (j1)
    at columns i0, i1 (speed knots) with fractions fw (speed) and fp (feed pressure).
    """
    lo = p[r0 + i0] + fw * (p[r0 + i1] - p[r0 + i0])
    hi = p[r1 + i0] + fw * (p[r1 + i1] - p[r1 + i0])
    return lo + fp * (hi - lo)


@nb.njit(cache=True, inline='always')
def film_scales(w, pf, y, p, b0, nq):
    """Ring spin (dimensionless), B_KIN, B_KOUT, B_FIN, B_FOUT of the floating-ring block
    at offset b0 for shaft speed w and feed pressure pf (Pa).

    Thermal model: bilinear interpolation in the bearing's film table over (omega_bar,
    feed pressure), constant beyond the knots; the table depends on time only through w
    and pf, so the state Jacobian keeps its form. Other models: the constants in the block.
    """
    if int(p[L.H_RING_MODEL]) != 3:
        return (ring_speed_bar(w, y, p, b0, nq), p[b0 + L.B_KIN], p[b0 + L.B_KOUT],
                p[b0 + L.B_FIN], p[b0 + L.B_FOUT])
    o = int(p[L.H_O_RTAB])
    nw = int(p[o])
    npf = int(p[o + 1])
    i0, i1, fw = _locate(w, p[o + 2:o + 2 + nw], nw)
    j0, j1, fp = _locate(pf, p[o + 2 + nw:o + 2 + nw + npf], npf)
    st = nw * npf
    r0 = int(p[b0 + L.B_O_TH]) + j0 * nw
    r1 = int(p[b0 + L.B_O_TH]) + j1 * nw
    return (w * _bilinear(p, r0, r1, i0, i1, fw, fp),
            _bilinear(p, r0 + st, r1 + st, i0, i1, fw, fp),
            _bilinear(p, r0 + 2 * st, r1 + 2 * st, i0, i1, fw, fp),
            _bilinear(p, r0 + 3 * st, r1 + 3 * st, i0, i1, fw, fp),
            _bilinear(p, r0 + 4 * st, r1 + 4 * st, i0, i1, fw, fp))


@nb.njit(cache=True, inline='always')
def _clamp_e2(X, Y, floor):
    """Keep 1 - X^2 - Y^2 above a numerical floor (films past contact stay finite).

    Returns scale factor applied to (X, Y) (1 when inside the floor).
    """
    e2 = 1.0 - X * X - Y * Y
    if e2 >= floor:
        return 1.0
    return np.sqrt((1.0 - floor) / (X * X + Y * Y))


@nb.njit(cache=True, inline='always', fastmath=FM)
def _dot(a, b, lo, hi):
    """sum_{lo <= i < hi} a[i] b[i]."""
    s = 0.0
    for i in range(lo, hi):
        s += a[i] * b[i]
    return s


@nb.njit(cache=True, inline='always')
def bearing_block(p, b0, nr, nq, y):
    """Kind, journal rows (rx, ry), force columns (colx, coly) of the bearing block at
    offset b0, and the journal's scaled position (xj, yj) and velocity (vxj, vyj) in y.

    The dot products run over the stored nonzero range of rx, ry only.
    """
    kind = int(p[b0 + L.B_TYPE])
    v = b0 + L.B_VEC
    rx = p[v:v + nr]
    ry = p[v + nr:v + 2 * nr]
    colx = p[v + 2 * nr:v + 3 * nr]
    coly = p[v + 3 * nr:v + 4 * nr]
    lo = int(p[b0 + L.B_RLO])
    hi = int(p[b0 + L.B_RHI])
    yv = y[nq:]
    return (kind, rx, ry, colx, coly, _dot(rx, y, lo, hi), _dot(ry, y, lo, hi),
            _dot(rx, yv, lo, hi), _dot(ry, yv, lo, hi))


@nb.njit(cache=True)
def _linear_coeffs(p, b0, omega):
    """Interpolated (kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy) of a linear bearing."""
    o = int(p[b0 + L.B_O_LIN])
    n = int(p[b0 + L.B_N_LIN])
    out = np.empty(8)
    sp = p[o:o + n]
    for j in range(8):
        out[j] = interp1(omega, sp, p[o + (j + 1) * n:o + (j + 2) * n], n)
    return out


@nb.njit(cache=True, fastmath=FM)
def _linear_rotor(AKt, ACt, AGt, gsp, w, y, nr, nq, out):
    """out[nq + i] -= (AK q + (AC + w AG) v)_i for the rotor rows (q = y[:nr], v = y[nq:]).

    ``AKt``, ``ACt``, ``AGt`` are the transposed matrices: the products run as column
    updates over contiguous rows of the transposes (vectorised, no horizontal sums; ~2.5x
    faster than row dot products for 24 coordinates, and faster than visiting only the
    band of nonzeros). The gyroscopic term from the nonzeros of AG in ``gsp`` (count, then
    (row, column, value) triples: one per tilt coordinate with polar inertia on a beam),
    or, when AG has more than 2 nr nonzeros (a reduced shaft, whose modal coordinates
    couple to the tilts: 196 of 196 on the paper rotor's), in the dense column updates
    (0.95 -> 0.65 us per rhs there).
    """
    acc = out[nq:nq + nr]
    if int(gsp[0]) > 2 * nr:
        for j in range(nr):
            qj = y[j]
            vj = y[nq + j]
            wvj = w * vj
            a = AKt[j]
            c = ACt[j]
            g = AGt[j]
            for i in range(nr):
                acc[i] -= a[i] * qj + c[i] * vj + g[i] * wvj
        return
    for j in range(nr):
        qj = y[j]
        vj = y[nq + j]
        a = AKt[j]
        c = ACt[j]
        for i in range(nr):
            acc[i] -= a[i] * qj + c[i] * vj
    for k in range(int(gsp[0])):
        b = 1 + 3 * k
        acc[int(gsp[b])] -= w * gsp[b + 2] * y[nq + int(gsp[b + 1])]


@nb.njit(RHS_SIG, cache=True)
def rhs(t, y, p, out):
    """dy/dt_bar of the rotor-bearing model (scaled units, see module docstring)."""
    nr = int(p[L.H_NR])
    nb_ = int(p[L.H_NB])
    nq = int(p[L.H_NQ])
    AKt = p[int(p[L.H_O_AK]):int(p[L.H_O_AK]) + nr * nr].reshape((nr, nr))
    ACt = p[int(p[L.H_O_AC]):int(p[L.H_O_AC]) + nr * nr].reshape((nr, nr))
    og_ = int(p[L.H_O_GSP])
    gsp = p[og_:og_ + 1 + 3 * int(p[og_])]
    og = int(p[L.H_O_GRAV])
    lf = p[L.H_LOAD]
    tsc = p[L.H_TS]
    lsc = p[L.H_LS]
    floor = p[L.H_ECC_CLAMP]
    w, dw, ang = speed_at(t, p)
    vq = y[nq:2 * nq]
    gq = p[og:og + nq]
    acc = out[nq:2 * nq]
    for i in range(nq):
        out[i] = vq[i]
        acc[i] = lf * gq[i]
    # linear rotor
    AGt = p[int(p[L.H_O_AG]):int(p[L.H_O_AG]) + nr * nr].reshape((nr, nr))
    _linear_rotor(AKt, ACt, AGt, gsp, w, y, nr, nq, out)
    # imbalance
    oi = int(p[L.H_O_IMB])
    ni = int(p[L.H_N_IMB])
    si = int(p[L.H_IMB_STRIDE])
    for k in range(ni):
        b = oi + k * si
        amp = p[b + L.I_MASS] * p[b + L.I_ECC] * lsc / (tsc * tsc)
        phi = ang + p[b + L.I_PHASE]
        c = np.cos(phi)
        s_ = np.sin(phi)
        fx = amp * (w * w * c + dw * s_)
        fy = amp * (w * w * s_ - dw * c)
        ux = p[b + L.I_VEC:b + L.I_VEC + nr]
        uy = p[b + L.I_VEC + nr:b + L.I_VEC + 2 * nr]
        acc = out[nq:nq + nr]
        for i in range(int(p[b + L.I_LO]), int(p[b + L.I_HI])):
            acc[i] += ux[i] * fx + uy[i] * fy
    # bearings
    ob = int(p[L.H_O_BEAR])
    sb = int(p[L.H_BEAR_STRIDE])
    pf = feed_at(t, p)
    for k in range(nb_):
        b0 = ob + k * sb
        kind, rx, ry, colx, coly, xj, yj, vxj, vyj = bearing_block(p, b0, nr, nq, y)
        fx = 0.0
        fy = 0.0
        if kind == 0:
            kin = p[b0 + L.B_KIN]
            X = kin * xj
            Y = kin * yj
            sc = _clamp_e2(X, Y, floor)
            gx, gy = capone_g(sc * X, sc * Y, kin * vxj, kin * vyj, w)
            fx = p[b0 + L.B_FIN] * gx
            fy = p[b0 + L.B_FIN] * gy
        elif kind == 1:
            ir = int(p[b0 + L.B_RING])
            xr = y[ir]
            yr = y[ir + 1]
            vxr = y[nq + ir]
            vyr = y[nq + ir + 1]
            wr, kin, kout, fin, fout = film_scales(w, pf, y, p, b0, nq)
            Xi = kin * (xj - xr)
            Yi = kin * (yj - yr)
            sci = _clamp_e2(Xi, Yi, floor)
            gx, gy = capone_g(sci * Xi, sci * Yi, kin * (vxj - vxr), kin * (vyj - vyr),
                              w + p[b0 + L.B_RR] * wr)
            fx = fin * gx
            fy = fin * gy
            Xo = kout * xr
            Yo = kout * yr
            sco = _clamp_e2(Xo, Yo, floor)
            hx, hy = capone_g(sco * Xo, sco * Yo, kout * vxr, kout * vyr, wr)
            fox = fout * hx
            foy = fout * hy
            racc = p[b0 + L.B_RACC]
            out[nq + ir] += racc * (fox - fx)
            out[nq + ir + 1] += racc * (foy - fy - lf * pf * p[b0 + L.B_HOLE])
            isp = int(p[b0 + L.B_SPIN])
            if isp >= 0:
                ei = 1.0 - (sci * Xi) ** 2 - (sci * Yi) ** 2
                eo = 1.0 - (sco * Xo) ** 2 - (sco * Yo) ** 2
                out[isp] = tsc / p[b0 + L.B_IR] * (
                    p[b0 + L.B_KTI] * (w - wr) / np.sqrt(ei)
                    - p[b0 + L.B_KTO] * wr / np.sqrt(eo))
        else:
            cf = _linear_coeffs(p, b0, w / tsc)
            fx = -(cf[0] * xj + cf[1] * yj) * lsc - (cf[4] * vxj + cf[5] * vyj) * lsc / tsc
            fy = -(cf[2] * xj + cf[3] * yj) * lsc - (cf[6] * vxj + cf[7] * vyj) * lsc / tsc
        acc = out[nq:nq + nr]
        for i in range(int(p[b0 + L.B_CLO]), int(p[b0 + L.B_CHI])):
            acc[i] += colx[i] * fx + coly[i] * fy


@nb.njit(cache=True, inline='always')
def _journal_cols(rx, ry, kx, kv, nr, nq, cols, D):
    """Columns of the film inputs (X, Y, dX, dY) that depend on the journal: for each rotor
    coordinate j with rx[j] or ry[j] nonzero, column j (X, Y rows: kx * r) and column
    nq + j (dX, dY rows: kv * r). Fills cols/D (5 x .) from 0; returns the count.
    """
    nc = 0
    for j in range(nr):
        a = rx[j]
        b = ry[j]
        if a == 0.0 and b == 0.0:
            continue
        cols[nc] = j
        D[0, nc] = kx * a
        D[1, nc] = kx * b
        D[2, nc] = 0.0
        D[3, nc] = 0.0
        D[4, nc] = 0.0
        cols[nc + 1] = nq + j
        D[0, nc + 1] = 0.0
        D[1, nc + 1] = 0.0
        D[2, nc + 1] = kv * a
        D[3, nc + 1] = kv * b
        D[4, nc + 1] = 0.0
        nc += 2
    return nc


@nb.njit(cache=True, inline='always')
def _add_col(cols, D, nc, j, m, v):
    """Append column j with the single sensitivity D[m] = v; returns the new count."""
    cols[nc] = j
    for r in range(5):
        D[r, nc] = 0.0
    D[m, nc] = v
    return nc + 1


@nb.njit(cache=True, inline='always')
def _add_film_jac(J, grad, scale, cols, D, nc, rows_r, colx, coly, nr, nq, ring_rows, racc,
                  sign_ring, R0, R1):
    """Add the Jacobian of one film force to J (sparse in the columns).

    grad: 2x5 d(g)/d(X, Y, dX, dY, w); ``cols[:nc]`` the state columns the film inputs
    depend on and ``D[:, :nc]`` (5 x nc) the sensitivities of (X, Y, dX, dY, w) to them;
    the force (scale * g) enters the rotor rows through (colx, coly) when rows_r is true and
    the ring rows ``ring_rows`` (x row; y = x + 1) with factor sign_ring * racc.
    ``R0``, ``R1``: work vectors (length >= nc).
    """
    for c in range(nc):
        R0[c] = 0.0
        R1[c] = 0.0
    for m in range(5):
        g0 = scale * grad[0, m]
        g1 = scale * grad[1, m]
        if g0 == 0.0 and g1 == 0.0:
            continue
        for c in range(nc):
            d = D[m, c]
            if d != 0.0:
                R0[c] += g0 * d
                R1[c] += g1 * d
    if rows_r:
        for i in range(nr):
            cx = colx[i]
            cy = coly[i]
            if cx == 0.0 and cy == 0.0:
                continue
            Ji = J[nq + i]
            for c in range(nc):
                Ji[cols[c]] += cx * R0[c] + cy * R1[c]
    if ring_rows >= 0:
        f = sign_ring * racc
        Jx = J[nq + ring_rows]
        Jy = J[nq + ring_rows + 1]
        for c in range(nc):
            Jx[cols[c]] += f * R0[c]
            Jy[cols[c]] += f * R1[c]


@nb.njit(cache=True, inline='always')
def _linear_jac(AKt, ACt, AGt, w, nr, nq, J):
    """Rotor rows of the linear blocks: J[nq+i, :nr] = -AK, J[nq+i, nq:nq+nr] = -(AC + w AG)
    from the transposed matrices ``AKt``, ``ACt``, ``AGt`` as stored in p.
    """
    for j in range(nr):
        a = AKt[j]
        c = ACt[j]
        g = AGt[j]
        for i in range(nr):
            J[nq + i, j] = -a[i]
            J[nq + i, nq + j] = -(c[i] + w * g[i])


@nb.njit(JAC_SIG, cache=True, fastmath=FM)
def jac(t, y, p, J):
    """Exact Jacobian d(rhs)/dy (linear blocks + forward-mode film derivatives).

    The film blocks are assembled sparsely: only the state columns a film depends on
    (journal coordinates through rx/ry, the ring coordinates and spin) are visited.
    """
    nr = int(p[L.H_NR])
    nb_ = int(p[L.H_NB])
    nq = int(p[L.H_NQ])
    oak = int(p[L.H_O_AK])
    oac = int(p[L.H_O_AC])
    oag = int(p[L.H_O_AG])
    tsc = p[L.H_TS]
    lsc = p[L.H_LS]
    floor = p[L.H_ECC_CLAMP]
    w, dw, ang = speed_at(t, p)
    pf = feed_at(t, p)
    J[:, :] = 0.0
    for i in range(nq):
        J[i, nq + i] = 1.0
    _linear_jac(p[oak:oak + nr * nr].reshape((nr, nr)),
                p[oac:oac + nr * nr].reshape((nr, nr)),
                p[oag:oag + nr * nr].reshape((nr, nr)), w, nr, nq, J)
    ob = int(p[L.H_O_BEAR])
    sb = int(p[L.H_BEAR_STRIDE])
    mc = 2 * nr + 5
    cols = np.empty(mc, dtype=np.int64)
    wk = np.empty(10 + 7 * mc)          # one allocation: grad (2 x 5), D (5 x mc), R0, R1
    grad = wk[:10].reshape((2, 5))
    D = wk[10:10 + 5 * mc].reshape((5, mc))
    R0 = wk[10 + 5 * mc:10 + 6 * mc]
    R1 = wk[10 + 6 * mc:]
    for k in range(nb_):
        b0 = ob + k * sb
        kind, rx, ry, colx, coly, xj, yj, vxj, vyj = bearing_block(p, b0, nr, nq, y)
        if kind == 0:
            kin = p[b0 + L.B_KIN]
            X = kin * xj
            Y = kin * yj
            sc = _clamp_e2(X, Y, floor)
            capone_g_grad(sc * X, sc * Y, kin * vxj, kin * vyj, w, grad)
            nc = _journal_cols(rx, ry, kin * sc, kin, nr, nq, cols, D)
            _add_film_jac(J, grad, p[b0 + L.B_FIN], cols, D, nc, True, colx, coly, nr, nq,
                          -1, 0.0, 0.0, R0, R1)
        elif kind == 1:
            ir = int(p[b0 + L.B_RING])
            isp = int(p[b0 + L.B_SPIN])
            xr = y[ir]
            yr = y[ir + 1]
            vxr = y[nq + ir]
            vyr = y[nq + ir + 1]
            wr, kin, kout, fin, fout = film_scales(w, pf, y, p, b0, nq)
            rr = p[b0 + L.B_RR]
            racc = p[b0 + L.B_RACC]
            # inner film
            Xi = kin * (xj - xr)
            Yi = kin * (yj - yr)
            sci = _clamp_e2(Xi, Yi, floor)
            capone_g_grad(sci * Xi, sci * Yi, kin * (vxj - vxr), kin * (vyj - vyr),
                          w + rr * wr, grad)
            nc = _journal_cols(rx, ry, kin * sci, kin, nr, nq, cols, D)
            nc = _add_col(cols, D, nc, ir, 0, -kin * sci)
            nc = _add_col(cols, D, nc, ir + 1, 1, -kin * sci)
            nc = _add_col(cols, D, nc, nq + ir, 2, -kin)
            nc = _add_col(cols, D, nc, nq + ir + 1, 3, -kin)
            if isp >= 0:
                nc = _add_col(cols, D, nc, isp, 4, rr)
            _add_film_jac(J, grad, fin, cols, D, nc, True, colx, coly, nr, nq,
                          ir, racc, -1.0, R0, R1)
            # outer film
            Xo = kout * xr
            Yo = kout * yr
            sco = _clamp_e2(Xo, Yo, floor)
            capone_g_grad(sco * Xo, sco * Yo, kout * vxr, kout * vyr, wr, grad)
            nc = _add_col(cols, D, 0, ir, 0, kout * sco)
            nc = _add_col(cols, D, nc, ir + 1, 1, kout * sco)
            nc = _add_col(cols, D, nc, nq + ir, 2, kout)
            nc = _add_col(cols, D, nc, nq + ir + 1, 3, kout)
            if isp >= 0:
                nc = _add_col(cols, D, nc, isp, 4, 1.0)
            _add_film_jac(J, grad, fout, cols, D, nc, False, colx, coly, nr,
                          nq, ir, racc, 1.0, R0, R1)
            if isp >= 0:
                # ring spin: c (kTi (w - wr)/si - kTo wr/so), s = sqrt(1 - X^2 - Y^2)
                c = tsc / p[b0 + L.B_IR]
                kti = p[b0 + L.B_KTI]
                kto = p[b0 + L.B_KTO]
                ei = 1.0 - (sci * Xi) ** 2 - (sci * Yi) ** 2
                eo = 1.0 - (sco * Xo) ** 2 - (sco * Yo) ** 2
                si = np.sqrt(ei)
                so = np.sqrt(eo)
                J[isp, isp] += c * (-kti / si - kto / so)
                # d(1/s)/dX = X / s^3 (unclamped region; the clamp freezes e)
                ai = c * kti * (w - wr) / (si ** 3)
                ao = -c * kto * wr / (so ** 3)
                if sci == 1.0:
                    for j in range(nr):
                        J[isp, j] += ai * kin * (Xi * rx[j] + Yi * ry[j])
                    J[isp, ir] += -ai * kin * Xi
                    J[isp, ir + 1] += -ai * kin * Yi
                if sco == 1.0:
                    J[isp, ir] += ao * kout * Xo
                    J[isp, ir + 1] += ao * kout * Yo
        else:
            cf = _linear_coeffs(p, b0, w / tsc)
            for i in range(nr):
                for j in range(nr):
                    J[nq + i, j] -= lsc * (colx[i] * (cf[0] * rx[j] + cf[1] * ry[j])
                                           + coly[i] * (cf[2] * rx[j] + cf[3] * ry[j]))
                    J[nq + i, nq + j] -= lsc / tsc * (
                        colx[i] * (cf[4] * rx[j] + cf[5] * ry[j])
                        + coly[i] * (cf[6] * rx[j] + cf[7] * ry[j]))


@nb.njit(cache=True)
def film_eccentricities(y, p, out):
    """Eccentricity ratio of every film into ``out`` at t_bar = 0 (see
    :func:`film_eccentricities_t`).
    """
    film_eccentricities_t(0.0, y, p, out)


@nb.njit(cache=True)
def film_eccentricities_t(t, y, p, out):
    """Eccentricity ratio of every film into ``out`` at time t_bar: per bearing (inner or
    plain, outer); linear bearings and the missing outer film of plain bearings give -1.
    (The thermal model's clearances follow the speed and feed pressure at t.)
    """
    w, _, _ = speed_at(t, p)
    pf = feed_at(t, p)
    nq = int(p[L.H_NQ])
    nr = int(p[L.H_NR])
    nb_ = int(p[L.H_NB])
    ob = int(p[L.H_O_BEAR])
    sb = int(p[L.H_BEAR_STRIDE])
    for k in range(nb_):
        b0 = ob + k * sb
        kind = int(p[b0 + L.B_TYPE])
        rx = p[b0 + L.B_VEC:b0 + L.B_VEC + nr]
        ry = p[b0 + L.B_VEC + nr:b0 + L.B_VEC + 2 * nr]
        lo = int(p[b0 + L.B_RLO])
        hi = int(p[b0 + L.B_RHI])
        xj = _dot(rx, y, lo, hi)
        yj = _dot(ry, y, lo, hi)
        out[2 * k] = -1.0
        out[2 * k + 1] = -1.0
        if kind == 0:
            kin = p[b0 + L.B_KIN]
            out[2 * k] = kin * np.sqrt(xj * xj + yj * yj)
        elif kind == 1:
            ir = int(p[b0 + L.B_RING])
            _, kin, kout, _, _ = film_scales(w, pf, y, p, b0, nq)
            out[2 * k] = kin * np.sqrt((xj - y[ir]) ** 2 + (yj - y[ir + 1]) ** 2)
            out[2 * k + 1] = kout * np.sqrt(y[ir] ** 2 + y[ir + 1] ** 2)


@nb.njit(cache=True)
def film_eccentricities_record(t, Y, p, out):
    """:func:`film_eccentricities_t` along a record: times ``t`` (n,) in t_bar, states ``Y``
    (n, n_states), into ``out`` (n, 2 n_bearings).
    """
    for i in range(Y.shape[0]):
        film_eccentricities_t(t[i], Y[i], p, out[i])


@nb.njit(cache=True)
def ring_speeds_record(t, Y, p, w_bar, use_w, out):
    """Dimensionless ring spin of every floating ring along a record into ``out``
    (n, n_rings): shaft speed ``w_bar`` (n,) when ``use_w``, else the profile of ``p`` at
    ``t`` (n,); feed pressure from the profile at ``t``.
    """
    nq = int(p[L.H_NQ])
    nb_ = int(p[L.H_NB])
    ob = int(p[L.H_O_BEAR])
    sb = int(p[L.H_BEAR_STRIDE])
    for i in range(Y.shape[0]):
        if use_w:
            w = w_bar[i]
        else:
            w, _, _ = speed_at(t[i], p)
        pf = feed_at(t[i], p)
        j = 0
        for k in range(nb_):
            b0 = ob + k * sb
            if int(p[b0 + L.B_TYPE]) == 1:
                out[i, j] = film_scales(w, pf, Y[i], p, b0, nq)[0]
                j += 1


@nb.njit(EVENT_SIG, cache=True)
def contact_event(t, y, p):
    """Film contact event: eccentricity limit minus the largest film eccentricity."""
    nb_ = int(p[L.H_NB])
    ecc = np.empty(2 * nb_)
    film_eccentricities_t(t, y, p, ecc)
    return p[L.H_ECC_LIMIT] - ecc.max()
