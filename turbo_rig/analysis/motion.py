"""
Motion type from stroboscopic samples: period-k, quasi-periodic, chaotic.

Tests used (all documented, none is "many points"):

* period-k: :func:`turbo_rig.analysis.poincare.detect_period` (the k-th iterate returns
  within a tolerance).
* chaos: the 0-1 test of Gottwald & Melbourne (SIAM J. Appl. Dyn. Syst. 8 (2009) 129, the
  modified mean-square-displacement form with the correlation method): K near 1 chaotic,
  near 0 regular. Optionally a largest Lyapunov exponent from :func:`largest_lyapunov`
  (Benettin et al. 1980: one tangent vector, renormalised every period).
* quasi-periodic: samples fill a closed curve (:func:`~turbo_rig.analysis.poincare.
  closed_curve_test`) and the sample sequence has a sharp, non-rational spectral line
  (:func:`~turbo_rig.analysis.poincare.sequence_peak`): the rotation number.
"""
import functools
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from turbo_rig.analysis import poincare as pc

KINDS = ('period-1', 'period-k', 'quasi-periodic', 'chaotic', 'transient/unknown')


@dataclass
class MotionType:
    """
    Motion type of a sample sequence.

    kind : one of KINDS; k : period in forcing periods (periodic), number of closed curves
    (quasi-periodic), else 0;
    details : the numbers behind the decision (K, rotation number, tolerances, ...).
    """

    kind: str
    k: int = 0
    details: dict = field(default_factory=dict)


def zero_one_test(phi, n_c=100, ncut=None, seed=0, c_range=(np.pi / 5, 4 * np.pi / 5)):
    """
    0-1 test for chaos on a scalar sequence ``phi`` (dimensionless result K in [-1, 1]).

    For n_c random c in ``c_range``: translation variables p_c, q_c (cumulative sums of
    phi*cos(jc), phi*sin(jc)), modified mean-square displacement D_c(n) = M_c(n) - V_osc(c, n)
    for n <= ncut (default N/10), K_c = corr(n, D_c(n)); K is the median of K_c.
    Returns (K, K_c array).
    """
    phi = np.asarray(phi, float)
    n_total = phi.size
    ncut = max(2, n_total // 10) if ncut is None else ncut
    if isinstance(seed, (int, np.integer)):       # the tables of a given seed are cached
        cs, e, osc, osc0 = _zero_one_tables(n_total, int(n_c), int(ncut), int(seed),
                                            float(c_range[0]), float(c_range[1]))
    else:
        cs, e, osc, osc0 = _zero_one_make(n_total, n_c, ncut, seed, c_range)
    nn = np.arange(1, ncut + 1)
    mean2 = np.mean(phi) ** 2
    m = n_total - ncut          # number of terms averaged (the same for every n)
    size = 1 << int(np.ceil(np.log2(2 * n_total)))
    if ncut * m <= 3 * size * np.log2(size):
        # short records (the live analyzer's 32 keyphasors): the ncut lagged sums directly,
        # compiled (0.33 -> 0.02 ms for 32 samples and 100 c)
        kc = _zero_one_short(phi, e, osc, osc0[:, 0], ncut, mean2)
        return float(np.median(kc)), kc
    z = np.cumsum(phi[None, :] * e, axis=1)                    # p_c + i q_c
    # M_c(n) = mean_{i<m} |z[i+n] - z[i]|^2
    a2 = np.abs(z) ** 2
    c2 = np.concatenate([np.zeros((n_c, 1)), np.cumsum(a2, axis=1)], axis=1)
    head = c2[:, m]                                            # sum_{i<m} |z_i|^2
    tail = c2[:, nn + m] - c2[:, nn]                           # sum_{i<m} |z_{i+n}|^2
    # the cross term by FFT correlation
    zf = np.fft.fft(z, size, axis=1)
    hf = np.fft.fft(z[:, :m], size, axis=1)
    cross = np.fft.ifft(zf * np.conj(hf), axis=1)[:, nn]        # sum_{i<m} z_{i+n} conj z_i
    mc = (head[:, None] + tail - 2.0 * cross.real) / m
    d = mc - mean2 * osc / osc0
    dc = d - d.mean(axis=1, keepdims=True)
    nc = nn - nn.mean()
    den = np.sqrt(np.sum(dc ** 2, axis=1) * np.sum(nc ** 2))
    kc = np.where(den > 0, dc @ nc / np.where(den > 0, den, 1.0), 0.0)
    return float(np.median(kc)), kc


@nb.njit(cache=True)
def _zero_one_short(phi, e, osc, osc0, ncut, mean2):
    """K_c of :func:`zero_one_test` by the lagged sums (one pass per c, no temporaries):
    z = cumsum(phi e_c), M_c(n) = mean_{i<m} |z_{i+n} - z_i|^2 = (sum_{i<m} |z_i|^2 +
    sum_{i<m} |z_{i+n}|^2 - 2 Re sum_{i<m} z_{i+n} conj z_i) / m, D_c = M_c - mean^2
    osc / osc0, K_c = corr(n, D_c).
    """
    n_c, n_total = e.shape
    m = n_total - ncut
    zr = np.empty(n_total)
    zi = np.empty(n_total)
    c2 = np.empty(n_total + 1)
    d = np.empty(ncut)
    kc = np.empty(n_c)
    nbar = 0.5 * (ncut + 1)
    snn = 0.0
    for k in range(ncut):
        snn += (k + 1 - nbar) ** 2
    for i in range(n_c):
        ar = 0.0
        ai = 0.0
        c2[0] = 0.0
        for j in range(n_total):
            ar += phi[j] * e[i, j].real
            ai += phi[j] * e[i, j].imag
            zr[j] = ar
            zi[j] = ai
            c2[j + 1] = c2[j] + (ar * ar + ai * ai)
        head = c2[m]
        dsum = 0.0
        for k in range(ncut):
            n = k + 1
            cr = 0.0
            for j in range(m):
                cr += zr[j + n] * zr[j] + zi[j + n] * zi[j]
            v = (head + (c2[n + m] - c2[n]) - 2.0 * cr) / m - mean2 * osc[i, k] / osc0[i]
            d[k] = v
            dsum += v
        dbar = dsum / ncut
        sdd = 0.0
        sdn = 0.0
        for k in range(ncut):
            dc = d[k] - dbar
            sdd += dc * dc
            sdn += dc * (k + 1 - nbar)
        den = np.sqrt(sdd * snn)
        kc[i] = sdn / den if den > 0 else 0.0
    return kc


def _zero_one_make(n_total, n_c, ncut, seed, c_range):
    """The c values, ``exp(i c j)``, ``1 - cos(c n)`` and ``1 - cos(c)`` of the 0-1 test."""
    rng = np.random.default_rng(seed)
    cs = rng.uniform(c_range[0], c_range[1], n_c)
    e = np.exp(1j * np.outer(cs, np.arange(1, n_total + 1)))
    osc = 1 - np.cos(np.outer(cs, np.arange(1, ncut + 1)))
    return cs, e, osc, (1 - np.cos(cs))[:, None]


@functools.lru_cache(maxsize=8)
def _zero_one_tables(n_total, n_c, ncut, seed, c_lo, c_hi):
    """:func:`_zero_one_make` cached per record length and seed (read-only)."""
    out = _zero_one_make(n_total, n_c, ncut, seed, (c_lo, c_hi))
    for a in out:
        a.setflags(write=False)
    return out


@dataclass
class LyapunovResult:
    """
    Result of :func:`largest_lyapunov`.

    exponent : largest Lyapunov exponent (1/unit time; per iterate for maps with
    period=1); history : running estimate after each period (n_periods,).
    """

    exponent: float
    history: np.ndarray


def largest_lyapunov(step, y0, period, n_periods, n_transient=0, v0=None, seed=0):
    """
    Largest Lyapunov exponent by Benettin's method.

    step : callable ``(y, v) -> (y_new, v_new)`` advancing the state y and a tangent vector v
        (linearised flow, e.g. the variational equations) over one ``period`` (time units).
    y0 : initial state. n_transient : periods discarded (tangent still renormalised).
    The tangent vector is renormalised to unit length after every period and the logs of the
    growth factors are averaged: ``lambda = sum(log|v_k|) / (n_periods * period)``.
    """
    y = np.array(y0, float)
    rng = np.random.default_rng(seed)
    v = rng.standard_normal(y.size) if v0 is None else np.array(v0, float)
    v /= np.linalg.norm(v)
    for _ in range(n_transient):
        y, v = step(y, v)
        v = np.asarray(v, float) / np.linalg.norm(v)
    logs = np.empty(n_periods)
    for i in range(n_periods):
        y, v = step(y, v)
        g = np.linalg.norm(v)
        logs[i] = np.log(g)
        v = np.asarray(v, float) / g
    hist = np.cumsum(logs) / (period * np.arange(1, n_periods + 1))
    return LyapunovResult(float(hist[-1]), hist)


def lyapunov_spectrum(step, y0, period, n_periods, k=None, n_transient=0, seed=0):
    """
    Leading ``k`` Lyapunov exponents by Benettin's method with QR re-orthonormalisation.

    step : callable ``(y, Q) -> (y_new, M)`` advancing y over one ``period`` and the tangent
    vectors (columns of Q, shape (n, k)) by the linearised flow: M = Phi @ Q, Phi the
    monodromy (state-transition) matrix. After each period M = Q R; the exponents are the
    averaged ``log|R_ii|`` over the elapsed time (1/unit time), largest first.
    Returns (exponents (k,), history (n_periods, k)).
    """
    y = np.array(y0, float)
    n = y.size
    k = n if k is None else k
    q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((n, k)))
    for _ in range(n_transient):
        y, m = step(y, q)
        q, _ = np.linalg.qr(np.asarray(m, float))
    acc = np.zeros(k)
    hist = np.empty((n_periods, k))
    for i in range(n_periods):
        y, m = step(y, q)
        q, r = np.linalg.qr(np.asarray(m, float))
        d = np.diag(r)
        q = q * np.sign(d)
        acc += np.log(np.abs(d))
        hist[i] = acc / (period * (i + 1))
    return hist[-1].copy(), hist


def _is_converging(s, tol):
    """Tell whether successive differences shrink steadily (an orbit still settling)."""
    d = np.linalg.norm(np.diff(s, axis=0), axis=1)
    d = d[d > 0]
    if d.size < 8 or d[-1] <= tol:
        return False
    ld = np.log(d)
    if not ld[-1] < ld[0] - np.log(10.0):      # the cheap half of the test first
        return False
    i = np.arange(ld.size)
    return bool(np.corrcoef(i, ld)[0, 1] < -0.9)


def _near_rational(x, q_max=12, tol=2e-3):
    """Nearest p/q (q <= q_max) to x within tol, or None."""
    for q in range(1, q_max + 1):
        p = round(x * q)
        if abs(x - p / q) < tol:
            return (int(p), q)
    return None


def classify_motion(samples, tol=None, rel_tol=1e-3, k_max=16, k_chaotic=0.7,
                    sharp_min=20.0, lyapunov=None, lyapunov_tol=0.0, qp_curves_max=4,
                    details=True):
    """
    Classify the motion from stroboscopic samples (n,) or (n, d).

    Order of tests: period-k (k <= k_max, tolerance ``tol`` or ``rel_tol*scale``); still
    converging -> 'transient/unknown'; a given largest Lyapunov exponent above
    ``lyapunov_tol`` -> 'chaotic'; samples on a closed curve whose sequence spectrum has a
    sharp (peak/median >= sharp_min), non-rational (no p/q with q <= 12) line ->
    'quasi-periodic' (the 0-1 test needs long records to read near 0 here, so it is only
    reported); the same on every c-th iterate (c <= qp_curves_max) -> 'quasi-periodic' on c
    closed curves (a torus born from a period-c orbit; ``k`` = c); a sharp line
    (>= 5*sharp_min) on a curve-like set that failed the tests above (near a resonance) ->
    'transient/unknown', never 'chaotic'; 0-1 test K >= k_chaotic -> 'chaotic'; otherwise
    'transient/unknown'.
    Needs n >= 32 beyond the period test; about 100 or more for a reliable 0-1 test.
    The 0-1 test does not tell chaos from noise: samples must come from a deterministic run.
    details=False (the live analyzer, which reads only ``kind``): the same kind and k, without
    the work done only for ``details``: no clusters of a periodic orbit, and the 0-1 test
    only where the decision needs it (then ``details['K']`` is missing when it did not).
    """
    s = pc.as_points(samples)
    n = s.shape[0]
    scale = pc.sample_scale(s)
    tol = rel_tol * scale if tol is None else tol
    det = {'n': n, 'tol': tol}
    k = pc.detect_period(s, tol=tol, k_max=k_max)
    if k is not None:
        if details:
            det['points'] = pc.cluster(s, tol)[1]
        return MotionType('period-1' if k == 1 else 'period-k', k, det)
    if _is_converging(s, tol):
        det['reason'] = 'converging'
        return MotionType('transient/unknown', 0, det)
    if lyapunov is not None:
        det['lyapunov'] = lyapunov
        if lyapunov > lyapunov_tol:
            return MotionType('chaotic', 0, det)
    if n < 32:
        det['reason'] = 'too few samples'
        return MotionType('transient/unknown', 0, det)
    proj = pc.plane_projection(s)          # of s[0::1] too: projected once, used thrice
    kval = None
    if details:
        kval, _ = zero_one_test(proj[:, 0])
        det['K'] = kval
    for nc in range(1, qp_curves_max + 1):
        if n // nc < 32:
            break
        if nc == 1:
            curves = [pc.closed_curve_projected(proj)]
            freq, sharp = pc.sequence_peak_projected(proj)
            rational = _near_rational(abs(freq)) if np.isfinite(freq) else None
            det.update({'curve': curves[0], 'sequence_freq': freq,
                        'sequence_sharpness': sharp, 'near_rational': rational})
        else:
            # only a return reads these: stop at the first open curve
            projs = [pc.plane_projection(s[j::nc]) for j in range(nc)]
            curves = []
            for q in projs:
                curves.append(pc.closed_curve_projected(q))
                if not curves[-1]['closed']:
                    break
            if not curves[-1]['closed']:
                continue
            freq, sharp = pc.sequence_peak_projected(projs[0])
            rational = _near_rational(abs(freq)) if np.isfinite(freq) else None
        if all(c['closed'] for c in curves) and sharp >= sharp_min and rational is None:
            # sequence_freq is then in cycles per nc iterates
            det.update({'curves': nc, 'curve': curves[0], 'sequence_freq': freq,
                        'sequence_sharpness': sharp, 'near_rational': None,
                        'rotation_number': curves[0]['rotation_number']})
            return MotionType('quasi-periodic', nc, det)
    c1 = det['curve']
    if c1['length_ratio'] < 1.5 and det['sequence_sharpness'] >= 5 * sharp_min:
        # a clean line spectrum on a curve-like set is not chaos, whatever K says (the 0-1
        # test reads near 1 for short records close to a resonance p/q)
        det['reason'] = 'line spectrum on a curve near p/q = %s: phase-locked or slowly ' \
            'drifting quasi-periodic (record too short to tell)' % (det['near_rational'],)
        return MotionType('transient/unknown', 0, det)
    if kval is None:
        kval, _ = zero_one_test(proj[:, 0])
        det['K'] = kval
    if kval >= k_chaotic:
        return MotionType('chaotic', 0, det)
    det['reason'] = 'no test conclusive'
    return MotionType('transient/unknown', 0, det)
