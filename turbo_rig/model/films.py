"""Short-bearing (Capone) oil-film force, as verified in MODEL.md section 2.

For a film of radius R, length L, radial clearance C and viscosity mu whose two surfaces spin
at w1 and w2 (sum w = w1 + w2, rad/s), with the relative position X = x/C, Y = y/C
(dimensionless) and the relative velocity dX/dt, dY/dt (1/s), the force on the inner member
(journal, or ring in the outer film) is

    F = K * g(X, Y, dX/dt, dY/dt, w),   K = mu * R * L * (R/C)^2 * (L/D)^2,   D = 2R,

where ``g`` is the Capone expression multiplied through by w (so it stays finite at w = 0,
where only the squeeze term remains):

    a = w X - 2 dY,  b = w Y + 2 dX,  r = sqrt(a^2 + b^2),  alpha = atan2(b, a) - pi
    e2 = 1 - X^2 - Y^2,  s = sqrt(e2),  u = Y cos(alpha) - X sin(alpha)
    G = (2/s) (pi/2 + arctan(u/s)),  V = (2 + u G)/e2
    v = X cos(alpha) + Y sin(alpha),  S = v/(1 - v^2)
    gx = -(r/e2) (3 X V - sin(alpha) G - 2 cos(alpha) S)
    gy = -(r/e2) (3 Y V + cos(alpha) G - 2 sin(alpha) S)

This is w * sigma * f of MODEL.md with sigma = K * w. The functions are written so that the
same code runs on complex arguments (the complex-step derivative :func:`capone_g_grad_cs`,
exact to rounding); the Jacobian uses the equally exact, cheaper forward-mode derivative
:func:`capone_g_grad`. No trigonometric function of alpha is evaluated:
cos(alpha) = -a/r and sin(alpha) = -b/r, which are also analytic for the complex step
(at the exact centre a = b = 0 a purely imaginary step gives the directional limit).

Time may be physical (s) or scaled (t / t_s); ``dX``, ``dY`` and ``w`` must use the same
time unit, and the force is then K/t_s * g.
"""
import math

import numba as nb
import numpy as np

PI = math.pi
CSTEP = 1e-30   # complex-step size (any tiny value works: no subtraction error)


@nb.njit(cache=True)
def capone_g(X, Y, dX, dY, w):
    """Weighted short-bearing force (gx, gy) = w * f; see module docstring (dimensionless)."""
    a = w * X - 2.0 * dY
    b = w * Y + 2.0 * dX
    r2 = a * a + b * b
    if r2.real == 0.0 and r2.imag == 0.0:
        return 0.0 * X, 0.0 * Y
    r = np.sqrt(r2)
    # alpha = atan2(b, a) - pi, so cos(alpha) = -a/r and sin(alpha) = -b/r (no trig; the
    # same expressions are analytic for the complex step)
    ca = -a / r
    sa = -b / r
    e2 = 1.0 - X * X - Y * Y
    s = np.sqrt(e2)
    u = Y * ca - X * sa
    G = (2.0 / s) * (0.5 * PI + np.arctan(u / s))
    V = (2.0 + u * G) / e2
    v = X * ca + Y * sa
    S = v / (1.0 - v * v)
    k = r / e2
    gx = -k * (3.0 * X * V - sa * G - 2.0 * ca * S)
    gy = -k * (3.0 * Y * V + ca * G - 2.0 * sa * S)
    return gx, gy


@nb.njit(cache=True)
def capone_g_grad_cs(X, Y, dX, dY, w, grad):
    """Complex-step version of :func:`capone_g_grad` (five complex evaluations).

    Used at the exact centre a = b = 0 (where the directional complex step decides the
    branch) and as the independent check of the forward-mode derivative.
    """
    gx, gy = capone_g(X, Y, dX, dY, w)
    h = CSTEP
    ih = 1j * h
    zx, zy = capone_g(X + ih, Y + 0j, dX + 0j, dY + 0j, w + 0j)
    grad[0, 0] = zx.imag / h
    grad[1, 0] = zy.imag / h
    zx, zy = capone_g(X + 0j, Y + ih, dX + 0j, dY + 0j, w + 0j)
    grad[0, 1] = zx.imag / h
    grad[1, 1] = zy.imag / h
    zx, zy = capone_g(X + 0j, Y + 0j, dX + ih, dY + 0j, w + 0j)
    grad[0, 2] = zx.imag / h
    grad[1, 2] = zy.imag / h
    zx, zy = capone_g(X + 0j, Y + 0j, dX + 0j, dY + ih, w + 0j)
    grad[0, 3] = zx.imag / h
    grad[1, 3] = zy.imag / h
    zx, zy = capone_g(X + 0j, Y + 0j, dX + 0j, dY + 0j, w + ih)
    grad[0, 4] = zx.imag / h
    grad[1, 4] = zy.imag / h
    return gx, gy


@nb.njit(cache=True)
def capone_g_grad(X, Y, dX, dY, w, grad):
    """(gx, gy) and their derivatives w.r.t. (X, Y, dX, dY, w) into ``grad`` (2 x 5).

    Real arguments only. Forward-mode (hand-written tangent) differentiation of
    :func:`capone_g`, exact to rounding like the complex step (:func:`capone_g_grad_cs`,
    which it equals to rounding, ~1e-12 of the largest entry). g depends on (X, Y)
    directly and through a = w X - 2 dY, b = w Y + 2 dX, i.e. through r = |(a, b)| (g is
    proportional to r) and the load angle alpha; so four tangents suffice: r (trivial),
    alpha, and X, Y at fixed (a, b), chained as
    d/da = (a/r) d/dr - (b/r^2) d/dalpha, d/db = (b/r) d/dr + (a/r^2) d/dalpha,
    d/dX = w d/da + d/dX|ab, d/dY = w d/db + d/dY|ab, d/d(dX) = 2 d/db,
    d/d(dY) = -2 d/da, d/dw = X d/da + Y d/db. At the exact centre a = b = 0 (no defined
    force direction) the complex step is used.
    """
    a = w * X - 2.0 * dY
    b = w * Y + 2.0 * dX
    r2 = a * a + b * b
    if r2 == 0.0:
        return capone_g_grad_cs(X, Y, dX, dY, w, grad)
    r = np.sqrt(r2)
    ir = 1.0 / r
    ca = -a * ir          # cos(alpha), alpha = atan2(b, a) - pi
    sa = -b * ir          # sin(alpha)
    e2 = 1.0 - X * X - Y * Y
    s = np.sqrt(e2)
    u = Y * ca - X * sa
    q = u / s
    at = 0.5 * PI + np.arctan(q)
    G = (2.0 / s) * at
    V = (2.0 + u * G) / e2
    v = X * ca + Y * sa
    om = 1.0 - v * v
    S = v / om
    k = r / e2
    P = 3.0 * X * V - sa * G - 2.0 * ca * S
    Q = 3.0 * Y * V + ca * G - 2.0 * sa * S
    gx = -k * P
    gy = -k * Q
    ie2 = 1.0 / e2
    is_ = 1.0 / s
    iq2 = 1.0 / (1.0 + q * q)
    dS_dv = (1.0 + v * v) / (om * om)
    # d/dr at fixed alpha, X, Y: g = r * (...)
    rx = -P * ie2
    ry = -Q * ie2
    # d/dalpha at fixed r, X, Y: d(ca) = -sa, d(sa) = ca, so du = -v, dv = u
    tu = -v
    tG = 2.0 * (tu * is_) * iq2 * is_
    tV = (tu * G + u * tG) * ie2
    tS = dS_dv * u
    tP = 3.0 * X * tV - ca * G - sa * tG - 2.0 * (-sa * S + ca * tS)
    tQ = 3.0 * Y * tV - sa * G + ca * tG - 2.0 * (ca * S + sa * tS)
    lx = -k * tP
    ly = -k * tQ
    # d/da, d/db
    ar = a * ir
    br = b * ir
    ir2 = ir * ir
    axd = ar * rx - b * ir2 * lx
    ayd = ar * ry - b * ir2 * ly
    bxd = br * rx + a * ir2 * lx
    byd = br * ry + a * ir2 * ly
    # d/dX, d/dY at fixed a, b (r, alpha fixed): te2 = -2 X (or -2 Y)
    for m in range(2):
        tX = 1.0 if m == 0 else 0.0
        tY = 1.0 - tX
        te2 = -2.0 * (X * tX + Y * tY)
        ts = 0.5 * te2 * is_
        tu = tY * ca - tX * sa
        tq = (tu - q * ts) * is_
        tG = 2.0 * (tq * iq2 - at * ts * is_) * is_
        tV = (tu * G + u * tG - V * te2) * ie2
        tv = tX * ca + tY * sa
        tS = dS_dv * tv
        tk = -k * te2 * ie2
        tP = 3.0 * (tX * V + X * tV) - sa * tG - 2.0 * ca * tS
        tQ = 3.0 * (tY * V + Y * tV) + ca * tG - 2.0 * sa * tS
        grad[0, m] = -(tk * P + k * tP)
        grad[1, m] = -(tk * Q + k * tQ)
    grad[0, 0] += w * axd
    grad[1, 0] += w * ayd
    grad[0, 1] += w * bxd
    grad[1, 1] += w * byd
    grad[0, 2] = 2.0 * bxd
    grad[1, 2] = 2.0 * byd
    grad[0, 3] = -2.0 * axd
    grad[1, 3] = -2.0 * ayd
    grad[0, 4] = X * axd + Y * bxd
    grad[1, 4] = X * ayd + Y * byd
    return gx, gy


def film_coefficient(radius, length, clearance, viscosity):
    """K = mu R L (R/C)^2 (L/D)^2 in N s (so that sigma = K * w is the force scale, N)."""
    d = 2.0 * radius
    return viscosity * radius * length * (radius / clearance) ** 2 * (length / d) ** 2


def capone_force(X, Y, dX, dY, w):
    """Dimensionless short-bearing force f = g / w (MODEL.md's f_x, f_y); w > 0 (rad/s).

    Python convenience for tests and reports; ``dX``, ``dY`` in 1/s.
    """
    gx, gy = capone_g(float(X), float(Y), float(dX), float(dY), float(w))
    return gx / w, gy / w
