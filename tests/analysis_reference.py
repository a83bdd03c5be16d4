"""
The analysis of one live window as it was before the shared/batched fast path (commit
d96c5ab), kept as the reference the fast path is tested against.

Verbatim copies of the functions that were changed for speed (spectra: amplitude_spectrum,
full_spectrum, tone, refine_peak by scipy's bounded minimiser, remove_orders,
subsynchronous_peaks, dominant_subsynchronous; poincare: detect_period, closed_curve_test by
qhull, sequence_peak; motion: zero_one_test, _is_converging, classify_motion; onsets:
features_from_orbits; the analyzer core's one-probe-at-a-time ``_analyse`` and ``_probe``),
calling each other; the helpers that did not change are imported.
"""
import numpy as np
from scipy.optimize import minimize_scalar
from scipy.spatial import ConvexHull, QhullError

from turbo_rig.analysis import poincare as pc
from turbo_rig.analysis.motion import _near_rational, MotionType
from turbo_rig.analysis.onsets import (FilmPeak, half_drift, SETTLE_ABS, SETTLE_REL,
                                       SpeedFeatures)
from turbo_rig.analysis.poincare import as_points, plane_projection, sample_scale
from turbo_rig.analysis.spectra import (_dtft, _phasor, _prepare, _wname, LOBE_HALF_WIDTH,
                                        make_window, orbit_1x, Peak, Spectrum,
                                        synchronous_1x)
from turbo_rig.ros.analyzer_core import ProbeResult, WindowAnalyzer, WindowResult


def amplitude_spectrum(x, fs, omega=None, window='hann', pad=1, detrend='mean'):
    """
    Amplitude spectrum of a sampled signal; full spectrum if ``x`` is complex.

    x : (n,) real signal, or complex ``x + 1j*y`` for the full spectrum.
    fs : samples per unit time (Hz in SI). omega : shaft speed, rad per unit time (optional).
    window : window name. pad : zero-padding factor (>= 1, FFT length ``pad*n``).
    detrend : 'mean' (default; removes the static offset), 'linear' or 'none'.
    """
    x = _prepare(x, detrend)
    n = x.size
    if n < 2:
        raise ValueError('need at least 2 samples')
    w = make_window(window, n)
    nfft = int(round(max(1.0, pad) * n))
    xw = x * w
    s = np.sum(w)
    df = fs / nfft
    if np.iscomplexobj(x):
        c = np.fft.fftshift(np.fft.fft(xw, nfft)) / s
        f = np.fft.fftshift(np.fft.fftfreq(nfft, 1.0 / fs))
        full = True
    else:
        c = np.fft.rfft(xw, nfft) / s
        f = np.fft.rfftfreq(nfft, 1.0 / fs)
        c[1:] *= 2.0
        if nfft % 2 == 0:
            c[-1] /= 2.0
        full = False
    order = None if omega is None else f * 2.0 * np.pi / omega
    return Spectrum(freq=f, order=order, amp=np.abs(c), coef=c, full=full,
                    window=_wname(window), df=df)


def full_spectrum(x, y, fs, omega=None, window='hann', pad=1, detrend='mean'):
    """Full spectrum of the orbit ``(x, y)``: DFT of ``x + 1j*y`` (+ forward, - backward)."""
    z = np.asarray(x, float) + 1j * np.asarray(y, float)
    return amplitude_spectrum(z, fs, omega, window, pad, detrend)


def tone(x, fs, freq, window='hann', detrend='mean'):
    """
    Complex amplitude of frequency ``freq`` (cycles per unit time) by the windowed DTFT.

    Real x: ``A*exp(1j*phi)`` for ``A*cos(2*pi*f*t + phi)``; complex x: the coefficient of
    ``exp(2j*pi*f*t)``. Time t from the first sample.
    """
    x = _prepare(x, detrend)
    w = make_window(window, x.size)
    d = _dtft(w * x, 2.0 * np.pi * freq / fs) / np.sum(w)
    return complex(d if np.iscomplexobj(x) else 2.0 * d)


def refine_peak(x, fs, freq_guess, window='hann', half_width=None, omega=None,
                detrend='mean'):
    """
    Refine a spectral peak near ``freq_guess`` by maximising the windowed DTFT.

    Searches ``freq_guess +- half_width`` (default one bin, fs/n). Removes the scalloping
    loss: returns a :class:`Peak` whose amplitude and frequency are those of the tone (up to
    leakage from other components).
    """
    x = _prepare(x, detrend)
    n = x.size
    hw = fs / n if half_width is None else half_width
    wx = make_window(window, n) * x            # the window applied once for every trial f
    obj = lambda f: -abs(_dtft(wx, 2.0 * np.pi * f / fs))  # noqa: E731
    res = minimize_scalar(obj, bounds=(freq_guess - hw, freq_guess + hw), method='bounded',
                          options={'xatol': 1e-6 * fs / n})
    f = float(res.x)
    c = tone(x, fs, f, window, detrend='none')
    order = float('nan') if omega is None else 2.0 * np.pi * f / omega
    return Peak(order=order, freq=f, amplitude=abs(c), phase=float(np.angle(c)), snr=np.nan)


def remove_orders(x, fs, omega, orders=(1.0, 2.0)):
    """
    Subtract the mean and least-squares tones at the given orders of a steady record.

    Real x: fits cos/sin at each order; complex x: fits forward and backward whirl at each
    order. Returns the residual (same shape and type as x).
    """
    x = np.asarray(x)
    n = x.size
    cols = [np.ones(n)]
    for q in orders:
        e = _phasor(-q * omega / fs, n)            # exp(1j q omega t)
        cols += [e, e.conj()] if np.iscomplexobj(x) else [e.real, e.imag]
    b = np.stack(cols, axis=1)
    coef = None
    if n >= 4 * b.shape[1]:
        # normal equations: the tone columns of a record of several periods are nearly
        # orthogonal (condition number of b near 1), so this equals lstsq to rounding at a
        # fraction of its cost; lstsq where the record is short or the columns repeat
        bh = b.conj().T
        g = bh @ b
        if np.linalg.cond(g) < 1e8:
            coef = np.linalg.solve(g, bh @ x)
    if coef is None:
        coef = np.linalg.lstsq(b, x, rcond=None)[0]
    return x - b @ coef


def subsynchronous_peaks(x, fs, omega, n_peaks=3, min_rel=0.1, window='hann', pad=2,
                         min_order=0.02, guard_1x=0.03, max_order=1.0, detrend='mean',
                         refine=True, remove=(1.0, 2.0)):
    """
    Subsynchronous components of a steady record ``x`` (real, or ``x + 1j*y``), largest first.

    The synchronous tones at orders ``remove`` (and the mean) are first subtracted by least
    squares, so that their window sidelobes are not taken for a component; then local maxima
    with ``min_order < |order| < max_order - guard_1x`` are searched, both guards widened to
    the window's main-lobe half width. Peaks closer than two main-lobe widths to a larger one
    (its sidelobes) or below ``min_rel`` times the largest are dropped; at most ``n_peaks``.
    For complex input the orders are signed (+ forward, - backward). Returns a list of
    :class:`Peak` (frequency and amplitude refined by :func:`refine_peak`), maybe empty.
    """
    x = _prepare(x, detrend)
    if remove:
        x = remove_orders(x, fs, omega, remove)
    spec = amplitude_spectrum(x, fs, omega, window, pad, 'none')
    n = x.size
    lobe = LOBE_HALF_WIDTH.get(spec.window, 3) * (fs / n) * 2.0 * np.pi / omega
    lo = max(min_order, lobe)
    hi = max_order - max(guard_1x, lobe)
    a = spec.amp
    ao = np.abs(spec.order)
    inside = (ao > lo) & (ao < hi)
    locmax = np.zeros_like(inside)
    locmax[1:-1] = (a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:])
    cand = np.flatnonzero(inside & locmax)
    if cand.size == 0:
        return []
    floor = float(np.median(a[inside]))
    chosen = []
    for k in cand[np.argsort(a[cand])[::-1]]:
        if chosen and (len(chosen) >= n_peaks or a[k] < min_rel * a[chosen[0]]):
            break
        if all(abs(spec.order[k] - spec.order[j]) > 2 * lobe for j in chosen):
            chosen.append(k)
    peaks = []
    for k in chosen:
        if refine:
            pk = refine_peak(x, fs, spec.freq[k], window, half_width=spec.df * 1.5,
                             omega=omega, detrend='none')
        else:
            c = spec.coef[k]
            pk = Peak(float(spec.order[k]), float(spec.freq[k]), abs(c), float(np.angle(c)),
                      0.0)
        pk.snr = pk.amplitude / floor if floor > 0 else np.inf
        peaks.append(pk)
    peaks.sort(key=lambda p: -p.amplitude)
    return peaks


def dominant_subsynchronous(x, fs, omega, window='hann', pad=2, min_order=0.02,
                            guard_1x=0.03, max_order=1.0, detrend='mean', refine=True,
                            remove=(1.0, 2.0)):
    """Largest subsynchronous component (see :func:`subsynchronous_peaks`), or None."""
    pk = subsynchronous_peaks(x, fs, omega, 1, 0.0, window, pad, min_order, guard_1x,
                              max_order, detrend, refine, remove)
    return pk[0] if pk else None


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
    for k in range(1, k_max + 1):
        if n < 2 * k:
            break
        d = np.linalg.norm(s[k:] - s[:-k], axis=1)
        if np.max(d) <= tol:
            return k
    return None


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
    p = plane_projection(samples)
    n = p.shape[0]
    ang = np.arctan2(p[:, 1], p[:, 0])
    order = np.argsort(ang)
    q = p[order]
    poly = np.sum(np.linalg.norm(np.diff(np.vstack([q, q[:1]]), axis=0), axis=1))
    try:
        hull = ConvexHull(p)
        perim = hull.area           # in 2-D, "area" is the perimeter
    except (QhullError, ValueError):
        perim = 0.0
    ratio = poly / perim if perim > 0 else np.inf
    gaps = np.diff(np.concatenate([ang[order], ang[order][:1] + 2 * np.pi]))
    max_gap = float(np.max(gaps) / (2 * np.pi))
    dang = np.angle(np.exp(1j * np.diff(ang)))
    rot = float(np.mod(np.mean(dang) / (2 * np.pi), 1.0))
    # the radius must not vanish (curve around the centroid, not through it)
    r = np.hypot(p[:, 0], p[:, 1])
    surrounds = bool(np.min(r) > 0.05 * np.max(r))
    closed = bool(n >= 16 and ratio < 1.5 and max_gap < max(0.1, 4.0 / n) and surrounds)
    return {'closed': closed, 'length_ratio': float(ratio), 'max_gap': max_gap,
            'rotation_number': rot}


def sequence_peak(samples):
    """
    Dominant frequency and sharpness of the sample-sequence spectrum.

    Dominant frequency of the sample sequence (cycles per iterate, signed, in (-0.5, 0.5])
    from the DFT of its principal-plane coordinates ``u + i*v`` (Hann window, refined), and
    its sharpness: peak amplitude over the median amplitude (dimensionless).

    For a stroboscopic sequence this is the non-synchronous frequency modulo the sampling
    rate (orders modulo 1): a quasi-periodic sequence shows a sharp incommensurate peak.
    """
    p = plane_projection(samples)
    z = p[:, 0] + 1j * p[:, 1]
    spec = amplitude_spectrum(z, 1.0, 2 * np.pi, 'hann', pad=4)
    pk = dominant_subsynchronous(z, 1.0, 2 * np.pi, pad=4, min_order=0.0, guard_1x=0.0,
                                 max_order=0.5, remove=())
    if pk is None:
        return float('nan'), 0.0
    med = float(np.median(spec.amp))
    return float(pk.order), float(pk.amplitude / med) if med > 0 else np.inf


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
    rng = np.random.default_rng(seed)
    cs = rng.uniform(c_range[0], c_range[1], n_c)
    j = np.arange(1, n_total + 1)
    nn = np.arange(1, ncut + 1)
    mean2 = np.mean(phi) ** 2
    m = n_total - ncut          # number of terms averaged (the same for every n)
    z = np.cumsum(phi[None, :] * np.exp(1j * np.outer(cs, j)), axis=1)   # p_c + i q_c
    # M_c(n) = mean_{i<m} |z[i+n] - z[i]|^2, the cross term by FFT correlation
    a2 = np.abs(z) ** 2
    c2 = np.concatenate([np.zeros((n_c, 1)), np.cumsum(a2, axis=1)], axis=1)
    head = c2[:, m]                                            # sum_{i<m} |z_i|^2
    tail = c2[:, nn + m] - c2[:, nn]                           # sum_{i<m} |z_{i+n}|^2
    size = 1 << int(np.ceil(np.log2(2 * n_total)))
    zf = np.fft.fft(z, size, axis=1)
    hf = np.fft.fft(z[:, :m], size, axis=1)
    cross = np.fft.ifft(zf * np.conj(hf), axis=1)[:, nn]        # sum_{i<m} z_{i+n} conj(z_i)
    mc = (head[:, None] + tail - 2.0 * cross.real) / m
    d = mc - mean2 * (1 - np.cos(np.outer(cs, nn))) / (1 - np.cos(cs))[:, None]
    dc = d - d.mean(axis=1, keepdims=True)
    nc = nn - nn.mean()
    den = np.sqrt(np.sum(dc ** 2, axis=1) * np.sum(nc ** 2))
    kc = np.where(den > 0, dc @ nc / np.where(den > 0, den, 1.0), 0.0)
    return float(np.median(kc)), kc


def _is_converging(s, tol):
    """Tell whether successive differences shrink steadily (an orbit still settling)."""
    d = np.linalg.norm(np.diff(s, axis=0), axis=1)
    d = d[d > 0]
    if d.size < 8 or d[-1] <= tol:
        return False
    ld = np.log(d)
    i = np.arange(ld.size)
    return bool(np.corrcoef(i, ld)[0, 1] < -0.9 and ld[-1] < ld[0] - np.log(10.0))


def classify_motion(samples, tol=None, rel_tol=1e-3, k_max=16, k_chaotic=0.7,
                    sharp_min=20.0, lyapunov=None, lyapunov_tol=0.0, qp_curves_max=4):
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
    """
    s = pc.as_points(samples)
    n = s.shape[0]
    scale = pc.sample_scale(s)
    tol = rel_tol * scale if tol is None else tol
    det = {'n': n, 'tol': tol}
    k = detect_period(s, tol=tol, k_max=k_max)
    if k is not None:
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
    kval, _ = zero_one_test(pc.plane_projection(s)[:, 0])
    det['K'] = kval
    for nc in range(1, qp_curves_max + 1):
        if n // nc < 32:
            break
        subs = [s[j::nc] for j in range(nc)]
        curves = [closed_curve_test(u) for u in subs]
        freq, sharp = sequence_peak(subs[0])
        rational = _near_rational(abs(freq)) if np.isfinite(freq) else None
        if nc == 1:
            det.update({'curve': curves[0], 'sequence_freq': freq,
                        'sequence_sharpness': sharp, 'near_rational': rational})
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
    if kval >= k_chaotic:
        return MotionType('chaotic', 0, det)
    det['reason'] = 'no test conclusive'
    return MotionType('transient/unknown', 0, det)


def features_from_orbits(speed, omega, fs, journal_xy, ring_xy, c_inner, c_outer,
                         ring_ratio=float('nan'), motion='', k=0, n_peaks=3, window='hann',
                         remove=(1.0, 2.0), settle_rel=SETTLE_REL, settle_abs=SETTLE_ABS,
                         **peak_kw):
    """
    Build :class:`SpeedFeatures` from a steady record of one bearing.

    journal_xy, ring_xy : (n, 2) absolute positions (m) of journal and ring; c_inner,
    c_outer : radial clearances (m); omega : shaft speed (rad per unit time); fs : samples
    per unit time. The subsynchronous peaks of both relative motions (full spectra, after
    removing the orders ``remove``) are merged into one frequency list (peaks closer than
    two bins are one), and *each* film's amplitude is measured at *every* frequency of the
    list, so that the films compare at the same frequencies. The amplitude of frequency q is
    the semi-major axis of that component's ellipse, ``|c(+q)| + |c(-q)|`` (fraction of the
    clearance); its order carries the sign of the larger whirl part (+ forward).
    Settled test: for each film, the RMS of its whole motion and of its subsynchronous part
    (``remove`` orders taken out) in the first and second half of the record (whole
    revolutions) differ by at most ``max(settle_rel * amplitude, settle_abs)``; ``drift`` is
    the largest difference (fraction of clearance).
    """
    j = np.asarray(journal_xy, float)
    r = np.asarray(ring_xy, float)
    zi = ((j[:, 0] - r[:, 0]) + 1j * (j[:, 1] - r[:, 1])) / c_inner
    zo = (r[:, 0] + 1j * r[:, 1]) / c_outer
    phi = omega * np.arange(zi.size) / fs
    si = orbit_1x(zi.real - zi.real.mean(), zi.imag - zi.imag.mean(), phi)['semi_major']
    so = orbit_1x(zo.real - zo.real.mean(), zo.imag - zo.imag.mean(), phi)['semi_major']
    zi_r = remove_orders(zi, fs, omega, remove) if remove else zi - zi.mean()
    zo_r = remove_orders(zo, fs, omega, remove) if remove else zo - zo.mean()
    found = []
    for z in (zi_r, zo_r):
        found += subsynchronous_peaks(z, fs, omega, n_peaks, window=window, remove=(),
                                      **peak_kw)
    found.sort(key=lambda p: -p.amplitude)
    n_revs = zi.size * omega / (2.0 * np.pi * fs)
    bin_order = 1.0 / n_revs
    freqs = []
    for p in found:
        if all(abs(abs(p.order) - q) > 2.0 * bin_order for q in freqs):
            freqs.append(abs(p.order))
    lists = []
    for z in (zi_r, zo_r):
        out = []
        for q in freqs:
            f = q * omega / (2.0 * np.pi)
            cp, cm = abs(tone(z, fs, f, window, 'none')), abs(tone(z, fs, -f, window, 'none'))
            out.append(FilmPeak(q if cp >= cm else -q, cp + cm))
        lists.append(out)
    spr = 2.0 * np.pi * fs / omega
    n_half = int(np.floor(n_revs / 2.0)) * int(round(spr)) if abs(spr - round(spr)) < 1e-6 \
        else zi.size // 2
    settled, drift = None, float('nan')
    if n_half >= 8:
        settled, drift = True, 0.0
        for z in (zi, zo, zi_r, zo_r):
            d, a = half_drift(z, n_half)
            drift = max(drift, d)
            settled = bool(settled and d <= max(settle_rel * a, settle_abs))
    return SpeedFeatures(speed, lists[0], lists[1], si, so, ring_ratio, motion, k,
                         float(n_revs), settled, float(drift))


class ReferenceAnalyzer(WindowAnalyzer):
    """The analyzer core with the window analysis of commit d96c5ab: one probe at a time."""

    def _analyse(self, w, speed, col, fs):
        t = w[:, col['t']]
        ph = w[:, col['phi']]
        res = WindowResult(float(t[0]), float(t[-1]), speed)
        for b in self.bearings:
            parts = ['journal'] + (['ring'] if b.has_ring else [])
            xy = {}
            for part in parts:
                x = w[:, col['%s/%s/x' % (b.name, part)]]
                y = w[:, col['%s/%s/y' % (b.name, part)]]
                xy[part] = np.column_stack([x, y])
                res.probes[(b.name, part)] = self._probe(x, y, ph, fs, speed, t, b.name, part)
            if b.has_ring:
                spin = float(np.mean(w[:, col['%s/ring/spin' % b.name]]))
                rho = spin / speed if speed > 0 else float('nan')
                motion = res.probes[(b.name, 'journal')].motion
                feat = features_from_orbits(speed, speed, fs, xy['journal'], xy['ring'],
                                            b.c_inner, b.c_outer, ring_ratio=rho,
                                            motion=motion)
                res.features[b.name] = feat
                res.events += self.verdict.update(b.name, speed, feat)
        return res

    def _probe(self, x, y, phi, fs, speed, t, bearing, part):
        sp = amplitude_spectrum(x, fs, omega=speed)
        keep = sp.order <= self.max_order
        fu = full_spectrum(x, y, fs, omega=speed)
        keepf = np.abs(fu.order) <= self.max_order
        ph = synchronous_1x(x - np.mean(x), phi)
        pk = dominant_subsynchronous(x + 1j * y, fs, speed)
        motion = 'transient/unknown'
        kp = [s for s in self._kp.get((bearing, part), []) if t[0] <= s[0] <= t[-1] + 1e-9]
        if len(kp) >= 8:
            try:
                motion = classify_motion(np.array([[s[1], s[2]] for s in kp])).kind
            except Exception:
                motion = 'transient/unknown'
        return ProbeResult(
            orders=sp.order[keep], amplitude=sp.amp[keep], full_orders=fu.order[keepf],
            full_amplitude=fu.amp[keepf], sync_amplitude=float(ph.amplitude),
            sync_phase=float(ph.phase_lag),
            subsync_ratio=float(pk.order) if pk is not None else 0.0,
            subsync_amplitude=float(pk.amplitude) if pk is not None else 0.0,
            motion=motion)
