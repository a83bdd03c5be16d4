"""
Stroboscopic (Poincare) samples: period-k detection, clustering, closed-curve tests.

Samples are once-per-revolution (or once-per-forcing-period) states, an array of shape
(n,) or (n, d) in any consistent unit (e.g. journal x, y in clearance fractions). Tolerances
are absolute in that unit; a relative tolerance is taken relative to :func:`sample_scale`.
"""
import functools
import math

import numba as nb
import numpy as np
from scipy.interpolate import CubicSpline


def as_points(samples):
    """Return the samples as a float array of shape (n, d)."""
    s = np.asarray(samples, float)
    return s[:, None] if s.ndim == 1 else s


def sample_scale(samples):
    """Size of the sample set: the largest absolute coordinate (> 0), same unit as samples."""
    s = as_points(samples)
    return float(max(np.max(np.abs(s)), np.finfo(float).tiny)) if s.size else 1.0


def stroboscopic(t, y, period, t0=None):
    """
    Stroboscopic samples of a trajectory by interpolation.

    Interpolate a trajectory at ``t0 + k*period`` (cubic spline), for records that were
    not sampled there. t: (n,) times; y: (n,) or (n, d). Returns (times, samples).
    Exact samples should come from the integrator; this is for measured/resampled data.
    """
    t = np.asarray(t, float)
    t0 = t[0] if t0 is None else t0
    k = np.arange(np.ceil((t[0] - t0) / period - 1e-9), np.floor((t[-1] - t0) / period + 1e-9)
                  + 1)
    ts = t0 + k * period
    return ts, CubicSpline(t, np.asarray(y, float), axis=0)(ts)


def detect_period(samples, tol=None, rel_tol=1e-3, k_max=16):
    """
    Smallest k <= k_max whose k-th iterate returns within ``tol`` for every sample.

    ``max_i |s[i+k] - s[i]| <= tol`` (Euclidean norm) over the whole sequence, which must hold
    at least two full periods (n >= 2k). tol defaults to ``rel_tol * sample_scale``.
    Returns k, or None if no period up to k_max fits.
    """
    s = as_points(samples)
    n = s.shape[0]
    tol = rel_tol * sample_scale(s) if tol is None else tol
    kk = min(int(k_max), n // 2)
    if kk < 1:
        return None
    if s.shape[1] < 8:
        # compiled, each k stopped at its first sample pair beyond tol: the same distances
        # as np.linalg.norm (sqrt of the coordinates' squares summed in order; numpy sums
        # fewer than 8 terms in order too), so the same k
        k = _detect_period_nb(np.ascontiguousarray(s), float(tol), kk)
        return int(k) if k > 0 else None
    if kk * n * s.shape[1] > _PERIOD_BATCH:
        for k in range(1, kk + 1):
            d = np.linalg.norm(s[k:] - s[:-k], axis=1)
            if np.max(d) <= tol:
                return k
        return None
    # every k at once: the same distances as the loop, then the max per k
    ks = np.arange(1, kk + 1)
    i = np.arange(n)
    ahead = i[None, :] + ks[:, None]
    valid = ahead < n
    dd = s[np.where(valid, ahead, i[None, :])] - s[None, :, :]
    d = np.sqrt(np.add.reduce(dd * dd, axis=2))
    d[~valid] = 0.0
    hit = np.flatnonzero(np.max(d, axis=1) <= tol)
    return int(ks[hit[0]]) if hit.size else None


@nb.njit(cache=True)
def _detect_period_nb(s, tol, kk):
    """Smallest k <= kk with |s[i+k] - s[i]| <= tol for every i (0: none); NaN fails."""
    n, d = s.shape
    for k in range(1, kk + 1):
        ok = True
        for i in range(n - k):
            acc = 0.0
            for j in range(d):
                e = s[i + k, j] - s[i, j]
                acc += e * e
            if not math.sqrt(acc) <= tol:
                ok = False
                break
        if ok:
            return k
    return 0


#: above this many distances (k x n x d) :func:`detect_period` loops over k instead
_PERIOD_BATCH = 200000


def cluster(samples, tol):
    """
    Cluster samples within a tolerance.

    Greedy tolerance clustering: labels (n,) and centres (m, d); a sample joins the first
    centre within ``tol``, else starts a new cluster.
    """
    s = as_points(samples)
    centres, labels = [], np.empty(s.shape[0], int)
    for i, p in enumerate(s):
        if centres:
            d = np.linalg.norm(np.asarray(centres) - p, axis=1)
            j = int(np.argmin(d))
            if d[j] <= tol:
                labels[i] = j
                continue
        centres.append(p.copy())
        labels[i] = len(centres) - 1
    return labels, np.asarray(centres).reshape(len(centres), s.shape[1])


def plane_projection(samples):
    """Project samples on their two principal directions (centred). Returns (n, 2)."""
    s = as_points(samples)
    c = s - s.mean(axis=0)
    if s.shape[1] == 1:
        return np.column_stack([c[:, 0], np.zeros(len(c))])
    _, _, vt = np.linalg.svd(c, full_matrices=False)
    return c @ vt[:2].T


def closed_curve_test(samples):
    """
    Test whether the samples fill a closed curve around their centroid.

    The points (projected on their principal plane) are sorted by angle about the centroid.
    On a smooth star-shaped curve the polygon through them has about the length of the curve
    (``length_ratio`` = polygon length / convex-hull perimeter near 1); a cloud gives a
    ratio growing with n. ``max_gap`` is the largest empty angular sector (fraction of a turn);
    a filled curve has small gaps. ``rotation_number`` is the mean angle advance per iterate
    (turns, in [0, 1)). Returns a dict with these and ``closed`` (bool).
    """
    return closed_curve_projected(plane_projection(samples))


def closed_curve_projected(p):
    """:func:`closed_curve_test` of samples already projected (:func:`plane_projection`)."""
    n = p.shape[0]
    if n == 0:
        raise ValueError('no samples')
    px, py = np.ascontiguousarray(p[:, 0], float), np.ascontiguousarray(p[:, 1], float)
    ang = np.arctan2(py, px)
    order = np.argsort(ang)
    poly, max_gap, mean_dang, surrounds = _curve_nb(px, py, ang, order)
    perim = hull_perimeter(p)
    ratio = poly / perim if perim > 0 else np.inf
    rot = float(np.mod(mean_dang / (2 * np.pi), 1.0))
    closed = bool(n >= 16 and ratio < 1.5 and max_gap < max(0.1, 4.0 / n) and surrounds)
    return {'closed': closed, 'length_ratio': float(ratio), 'max_gap': float(max_gap),
            'rotation_number': rot}


@nb.njit(cache=True)
def _curve_nb(px, py, ang, order):
    """Of points (px, py) at angles ``ang`` about the centroid, sorted by ``order``: the
    length of the polygon through them in that order, the largest empty sector (turns),
    the mean angle advance per iterate (each wrapped to (-pi, pi]) and whether the radius
    stays above 5 % of its largest.
    """
    n = px.size
    poly = 0.0
    for m in range(n):
        a, b = order[m], order[(m + 1) % n]
        poly += math.sqrt((px[b] - px[a]) ** 2 + (py[b] - py[a]) ** 2)
    gap = ang[order[0]] + 2 * np.pi - ang[order[n - 1]]
    for m in range(n - 1):
        gap = max(gap, ang[order[m + 1]] - ang[order[m]])
    dang = 0.0
    for m in range(n - 1):
        d = ang[m + 1] - ang[m]
        dang += math.atan2(math.sin(d), math.cos(d))
    dang = dang / (n - 1) if n > 1 else np.nan
    rmin, rmax = np.inf, 0.0
    for m in range(n):
        r = math.hypot(px[m], py[m])
        rmin, rmax = min(rmin, r), max(rmax, r)
    return poly, gap / (2 * np.pi), dang, rmin > 0.05 * rmax


def hull_perimeter(p):
    """
    Perimeter of the convex hull of 2-D points ``p`` (n, 2); 0 where qhull finds none.

    Andrew's monotone chain (compiled, :func:`_hull_nb`); a hull with fewer than 3 vertices
    or thinner than 1e-9 of its perimeter squared (where qhull's precision handling decides
    whether it is flat) goes to ``scipy.spatial.ConvexHull`` as before. Equal to
    ``ConvexHull(p).area`` to rounding (the same edges, summed in another order).
    """
    p = np.asarray(p, float)
    if p.ndim == 2 and p.shape[1] == 2 and p.shape[0] >= 3 and np.all(np.isfinite(p)):
        perim, area, nv = _hull_nb(np.ascontiguousarray(p[:, 0]),
                                   np.ascontiguousarray(p[:, 1]))
        if nv >= 3 and area > 1e-9 * perim * perim:
            return float(perim)
    from scipy.spatial import ConvexHull, QhullError
    try:
        return float(ConvexHull(p).area)        # in 2-D, "area" is the perimeter
    except (QhullError, ValueError):
        return 0.0


@nb.njit(cache=True)
def _hull_nb(px, py):
    """Convex hull of the points (px, py) by Andrew's monotone chain: (perimeter, area,
    number of vertices). Collinear points on an edge are not vertices.
    """
    n = px.size
    idx = np.argsort(px, kind='mergesort')
    # ties in x by y (insertion sort within each run of equal x)
    i = 0
    while i < n:
        j = i + 1
        while j < n and px[idx[j]] == px[idx[i]]:
            j += 1
        for a in range(i + 1, j):
            v = idx[a]
            b = a - 1
            while b >= i and py[idx[b]] > py[v]:
                idx[b + 1] = idx[b]
                b -= 1
            idx[b + 1] = v
        i = j
    hull = np.empty(2 * n, np.int64)
    k = 0
    for t in range(n):                  # lower chain, left to right
        v = idx[t]
        while k >= 2 and _cross(px, py, hull[k - 2], hull[k - 1], v) <= 0.0:
            k -= 1
        hull[k] = v
        k += 1
    lower = k + 1
    for t in range(n - 2, -1, -1):      # upper chain, right to left
        v = idx[t]
        while k >= lower and _cross(px, py, hull[k - 2], hull[k - 1], v) <= 0.0:
            k -= 1
        hull[k] = v
        k += 1
    nv = k - 1                          # the last point repeats the first
    perim = 0.0
    area = 0.0
    for m in range(nv):
        a, b = hull[m], hull[m + 1]
        perim += math.sqrt((px[b] - px[a]) ** 2 + (py[b] - py[a]) ** 2)
        area += px[a] * py[b] - px[b] * py[a]
    return perim, 0.5 * abs(area), nv


@nb.njit(cache=True)
def _cross(px, py, o, a, b):
    """z component of (a - o) x (b - o)."""
    return (px[a] - px[o]) * (py[b] - py[o]) - (py[a] - py[o]) * (px[b] - px[o])


def sequence_peak(samples):
    """
    Dominant frequency and sharpness of the sample-sequence spectrum.

    Dominant frequency of the sample sequence (cycles per iterate, signed, in (-0.5, 0.5])
    from the DFT of its principal-plane coordinates ``u + i*v`` (Hann window, refined), and
    its sharpness: peak amplitude over the median amplitude (dimensionless).

    For a stroboscopic sequence this is the non-synchronous frequency modulo the sampling
    rate (orders modulo 1): a quasi-periodic sequence shows a sharp incommensurate peak.
    """
    return sequence_peak_projected(plane_projection(samples))


def sequence_peak_projected(p):
    """:func:`sequence_peak` of samples already projected (:func:`plane_projection`)."""
    from turbo_rig.analysis import spectra

    z = p[:, 0] + 1j * p[:, 1]
    n = z.size
    if n < 2:
        raise ValueError('need at least 2 samples')
    # spectra.amplitude_spectrum(z, 1, 2 pi, 'hann', pad=4) and the peak of
    # spectra.dominant_subsynchronous(z, 1, 2 pi, pad=4, min_order=0, guard_1x=0,
    # max_order=0.5, remove=()) from it: the same operations, the spectrum computed once
    # (not twice), the grids and the searched band cached per record length
    f, shift, order, lobe, band = _sequence_grid(n)
    w = spectra.make_window('hann', n)
    wsum = np.sum(w)
    wx = (z - np.mean(z)) * w
    amp = np.abs(np.fft.fft(wx, 4 * n)[shift] / wsum)
    chosen = []
    if band is not None:
        chosen, _ = spectra.pick_peaks(amp[band[0]], order, lobe, 1, 0.0, band=band)
    if not chosen:
        return float('nan'), 0.0
    pk = spectra._refine_windowed(wx, wsum, False, 1.0, f[chosen[0]], 1.0 / (4 * n) * 1.5, n,
                                  2 * np.pi)
    med = spectra._median(amp)
    return float(pk.order), float(pk.amplitude / med) if med > 0 else np.inf


@functools.lru_cache(maxsize=64)
def _sequence_grid(n):
    """Shifted frequencies (cycles per iterate) of the 4n-point DFT, their unshifted
    indices, orders (as amplitude_spectrum computes them at omega = 2 pi), the Hann lobe
    and :func:`spectra.peak_band` of :func:`sequence_peak`'s search, read-only.
    """
    from turbo_rig.analysis import spectra

    f, shift = spectra._full_grid(4 * n, 1.0)
    order = f * 2.0 * np.pi / (2 * np.pi)
    order.setflags(write=False)
    lobe = spectra.peak_lobe('hann', 1.0, n, 2 * np.pi)
    return f, shift, order, lobe, spectra.peak_band(order, lobe, 0.0, 0.0, 0.5)
