"""
All probes and films of one analysis window at once: the live analyzer's window.

Every window the live analyzer (:mod:`turbo_rig.ros.analyzer_core`) needs, per probe, the
amplitude spectrum of x, the full spectrum of x + i y, the 1x phasor of x and the dominant
subsynchronous peak of x + i y, and, per floating-ring bearing, the onset features of its two
films. Called one probe and one film at a time (:func:`~turbo_rig.analysis.spectra.
amplitude_spectrum`, :func:`~turbo_rig.analysis.spectra.full_spectrum`,
:func:`~turbo_rig.analysis.spectra.synchronous_1x`, :func:`~turbo_rig.analysis.spectra.
dominant_subsynchronous`, :func:`~turbo_rig.analysis.onsets.features_from_orbits`) the same
work is done over and over on records of the same length, rate and speed. Here it is done
once per window:

* one batched FFT of x + i y for the published spectra of all probes, the spectrum of x
  taken from it (``X[k] = (Z[k] + conj Z[-k]) / 2``, no FFT of its own); the frequency grids
  are cached per (length, rate);
* one 1x phasor of the measured shaft angle for the 1x of every probe, one of the model angle
  ``omega t`` for the 1x ellipses of every film;
* :func:`~turbo_rig.analysis.spectra.remove_orders` (mean, 1x and 2x tones out) as one
  least-squares solve for all probe records (:func:`~turbo_rig.analysis.spectra.
  remove_orders_many`); the films' residuals follow by linearity, inner film
  ``(R_J - R_R) / C_i``, outer ``R_R / C_o`` (before, each probe and each film fitted its own
  record: twice per probe);
* the zero-padded spectra of those residuals: one batched FFT of the probes', kept only over
  the bins the peak search looks at (:func:`~turbo_rig.analysis.spectra.peak_band`); the
  films' by the same linear combinations of the probes' (the FFT is linear), and so the
  films' 1x ellipses from the probes' forward and backward 1x coefficients;
* the peaks refined by the compiled bounded-Brent search on the windowed residual and the
  film tones by the compiled DTFT (:mod:`turbo_rig.analysis.spectra`).

The parameters are those the analyzer passes to the one-at-a-time functions: Hann window,
zero padding 2, orders 1 and 2 removed, the probe's largest peak
(:func:`~turbo_rig.analysis.spectra.dominant_subsynchronous`) and the films' three largest
above a tenth of the largest (:func:`~turbo_rig.analysis.onsets.features_from_orbits`).
The results equal those functions' to rounding (``tests/test_live_window.py``).
"""
import functools
from dataclasses import dataclass
from typing import Optional

import numpy as np

from turbo_rig.analysis import spectra
from turbo_rig.analysis.onsets import SETTLE_ABS, SETTLE_REL, FilmPeak, SpeedFeatures
from turbo_rig.analysis.spectra import Peak, Phasor

WINDOW = 'hann'
PAD = 2
REMOVE = (1.0, 2.0)


@dataclass
class FilmSpec:
    """One floating-ring bearing's films: probe indices of its journal and ring, clearances
    (m), ring speed ratio rho and the motion type reported with its features.
    """

    journal: int
    ring: int
    c_inner: float
    c_outer: float
    ring_ratio: float = float('nan')
    motion: str = ''


@dataclass
class ProbeWindow:
    """One probe's window: spectra up to the highest order, 1x phasor, dominant peak."""

    orders: np.ndarray            # of the amplitude spectrum of x
    amplitude: np.ndarray
    full_orders: np.ndarray       # of the full spectrum of x + i y
    full_amplitude: np.ndarray
    sync: Phasor                  # 1x of x (mean removed) against the measured shaft angle
    subsync: Optional[Peak]       # dominant subsynchronous peak of x + i y (None: none)


@functools.lru_cache(maxsize=32)
def _grids(n, fs):
    """Frequency grids of n samples at fs, read-only: rfft bins, shifted fft bins and the
    unshifted index of each, shifted bins of the padded (PAD n) fft and their unshifted index.
    """
    f1 = np.fft.rfftfreq(n, 1.0 / fs)
    ff = np.fft.fftshift(np.fft.fftfreq(n, 1.0 / fs))
    src = np.fft.fftshift(np.arange(n))
    fp = np.fft.fftshift(np.fft.fftfreq(PAD * n, 1.0 / fs))
    srcp = np.fft.fftshift(np.arange(PAD * n))
    for a in (f1, ff, src, fp, srcp):
        a.setflags(write=False)
    return f1, ff, src, fp, srcp


def _phasor_weights(phi):
    """What :func:`spectra.order_phasor` at order 1 weights the samples with: (indices of
    the samples used, ``exp(-i phi) dphi`` at them, whole revolutions).
    """
    ok, use, dphi, nrev = spectra.whole_revolutions(phi)
    phi = np.asarray(phi, float)[ok]
    v = np.exp(-1j * 1.0 * phi[use]) * dphi[use]
    sel = ok[use]
    if sel.size and sel[-1] - sel[0] == sel.size - 1:
        sel = slice(int(sel[0]), int(sel[-1]) + 1)         # the usual case: no gather
    return sel, v, nrev


def _peaks(a, order, freq, band, wx, wsum, lobe, df, fs, n, omega, n_peaks, min_rel):
    """:func:`spectra.subsynchronous_peaks` from its spectrum ``a`` over ``band`` (the
    slice of :func:`spectra.peak_band`) and the windowed record ``wx``.
    """
    chosen, floor = spectra.pick_peaks(a, order, lobe, n_peaks, min_rel, band=band)
    peaks = []
    for k in chosen:
        pk = spectra._refine_windowed(wx, wsum, False, fs, freq[k], df * 1.5, n, omega)
        pk.snr = pk.amplitude / floor if floor > 0 else np.inf
        peaks.append(pk)
    peaks.sort(key=lambda p: -p.amplitude)
    return peaks


def analyse_window(fs, omega, phi, xy, films=(), max_order=2.0, settle_rel=SETTLE_REL,
                   settle_abs=SETTLE_ABS):
    """
    Analyse one window of every probe and film.

    fs : samples per second; omega : shaft speed (rad/s, the window's mean); phi : (n,)
    measured shaft angle (rad); xy : one (x, y) pair of (n,) records (m) per probe; films :
    :class:`FilmSpec` per floating-ring bearing; max_order : highest order kept in the
    spectra. Returns ([:class:`ProbeWindow`] in the order of ``xy``,
    [:class:`~turbo_rig.analysis.onsets.SpeedFeatures`] in the order of ``films``, with
    speed ``omega``). Raises ValueError where the one-at-a-time functions do (fewer than 3
    samples or one revolution).
    """
    fs, omega = float(fs), float(omega)
    if not xy:
        return [], []
    x = np.array([np.asarray(p[0], float) for p in xy])
    y = np.array([np.asarray(p[1], float) for p in xy])
    m, n = x.shape
    if n < 2:
        raise ValueError('need at least 2 samples')
    w = spectra.make_window(WINDOW, n)
    wsum = np.sum(w)
    f1, ff, src, fp, srcp = _grids(n, fs)
    # published spectra: full spectrum of x + i y, and that of x from the same FFT
    # (X[k] = (Z[k] + conj Z[-k]) / 2) instead of an rfft of its own
    xc = x - np.mean(x, axis=1, keepdims=True)
    z = x + 1j * y
    zc = z - np.mean(z, axis=1, keepdims=True)
    cz = np.fft.fft(zc * w, n, axis=1)
    orderf = ff * 2.0 * np.pi / omega
    kf = np.flatnonzero(np.abs(orderf) <= max_order)
    ampf = np.abs(cz[:, src[kf]] / wsum)
    order1 = f1 * 2.0 * np.pi / omega
    k1 = np.flatnonzero(order1 <= max_order)
    c1 = 0.5 * (cz[:, k1] + np.conj(cz[:, -k1 % n])) / wsum
    c1[:, 1:] *= 2.0
    if n % 2 == 0 and k1.size == f1.size:
        c1[:, -1] /= 2.0
    amp1 = np.abs(c1)
    # 1x of each probe's x against the measured angle (order_phasor)
    sel, v, nrev = _phasor_weights(phi)
    xu = xc[:, sel]
    sync = (xu @ v.real + 1j * (xu @ v.imag)) / (np.pi * nrev)
    # dominant subsynchronous peak of each probe: one fit for all, one batched padded FFT,
    # spectra kept only over the searched band
    r = spectra.remove_orders_many(zc, fs, omega, REMOVE)
    wr = r * w
    orderp = fp * 2.0 * np.pi / omega
    df = fs / (PAD * n)
    lobe = spectra.peak_lobe(WINDOW, fs, n, omega)
    band = spectra.peak_band(orderp, lobe)
    sp = None
    if band is not None:
        sp = np.fft.fft(wr, PAD * n, axis=1)[:, srcp[band[0]]] / wsum
    out = []
    for i in range(m):
        pk = _peaks(np.abs(sp[i]), orderp, fp, band, wr[i], wsum, lobe, df, fs, n, omega,
                    1, 0.0) if sp is not None else []
        c = complex(sync[i])
        out.append(ProbeWindow(
            orders=order1[k1], amplitude=amp1[i], full_orders=orderf[kf],
            full_amplitude=ampf[i],
            sync=Phasor(amplitude=abs(c), phase_lag=float(-np.angle(c)), coef=c,
                        revolutions=nrev),
            subsync=pk[0] if pk else None))
    feats = []
    if films:
        # 1x ellipses of the films (orbit_1x against features_from_orbits' angle omega t):
        # forward and backward coefficients of every probe, combined per film below
        sel_m, v_m, nrev_m = _phasor_weights(omega * np.arange(n) / fs)
        zu = zc[:, sel_m]
        fb = np.stack([zu @ v_m, zu @ np.conj(v_m)], axis=1) * (0.5 / (np.pi * nrev_m))
        for f in films:
            feats.append(_film_features(f, fs, omega, n, zc, r, sp, fb, w, wsum, orderp, fp,
                                        band, df, lobe, settle_rel, settle_abs))
    return out, feats


def _film_features(f, fs, omega, n, zc, r, sp, fb, w, wsum, orderp, fp, band, df, lobe,
                   settle_rel, settle_abs):
    """:func:`~turbo_rig.analysis.onsets.features_from_orbits` of one bearing from the
    window's centred probe records ``zc``, residuals ``r``, their padded spectra over the
    band ``sp`` and 1x forward/backward coefficients ``fb``, all linear in the records.
    """
    j, g = f.journal, f.ring
    ci, co = f.c_inner, f.c_outer
    # semi-major axes of the 1x ellipses, |forward| + |backward|
    si = float(np.sum(np.abs((fb[j] - fb[g]) / ci)))
    so = float(np.sum(np.abs(fb[g] / co)))
    zi, zo = (zc[j] - zc[g]) / ci, zc[g] / co          # centred film motions
    zi_r, zo_r = (r[j] - r[g]) / ci, r[g] / co          # their residuals
    wxi, wxo = zi_r * w, zo_r * w
    found = []
    if sp is not None:
        for a, wx in ((np.abs((sp[j] - sp[g]) / ci), wxi), (np.abs(sp[g] / co), wxo)):
            found += _peaks(a, orderp, fp, band, wx, wsum, lobe, df, fs, n, omega, 3, 0.1)
    found.sort(key=lambda p: -p.amplitude)
    n_revs = n * omega / (2.0 * np.pi * fs)
    bin_order = 1.0 / n_revs
    freqs = []
    for p in found:
        if all(abs(abs(p.order) - q) > 2.0 * bin_order for q in freqs):
            freqs.append(abs(p.order))
    lists = [[], []]
    if freqs:
        dph = np.array([2.0 * np.pi * (q * omega / (2.0 * np.pi)) / fs for q in freqs])
        dph = np.concatenate([dph, -dph])
        for out, wx in zip(lists, (wxi, wxo)):
            d = np.abs(spectra._dtft_many_nb(wx, dph) / wsum).tolist()
            for i, q in enumerate(freqs):
                cp, cm = d[i], d[i + len(freqs)]
                out.append(FilmPeak(q if cp >= cm else -q, cp + cm))
    # settled: RMS of each film's motion and residual in the record's halves
    spr = 2.0 * np.pi * fs / omega
    n_half = int(np.floor(n_revs / 2.0)) * int(round(spr)) if abs(spr - round(spr)) < 1e-6 \
        else n // 2
    settled, drift = None, float('nan')
    if n_half >= 8:
        zs = np.array([zi, zo, zi_r, zo_r])
        zs -= np.mean(zs, axis=1, keepdims=True)
        p2 = zs.real ** 2 + zs.imag ** 2
        a = np.sqrt(np.mean(p2[:, :n_half], axis=1))
        b = np.sqrt(np.mean(p2[:, -n_half:], axis=1))
        d = np.abs(a - b)
        drift = float(np.max(d))
        settled = bool(np.all(d <= np.maximum(settle_rel * np.maximum(a, b), settle_abs)))
    return SpeedFeatures(omega, lists[0], lists[1], si, so, f.ring_ratio, f.motion, 0,
                         float(n_revs), settled, drift)


_warm = []


def warm_up():
    """Compile the window's kernels (or load them from numba's cache) once per process.

    The live analyzer calls this when it starts, so that the first window does not wait for
    the compiler (about 5 s with an empty cache, a few ms from the cache).
    """
    if _warm:
        return
    _warm.append(True)
    from turbo_rig.analysis.motion import classify_motion
    fs, omega, n = 1000.0, 2 * np.pi * 25.0, 400
    t = np.arange(n) / fs
    z = 1e-6 * np.exp(1j * omega * t) + 3e-7 * np.exp(0.4j * omega * t)
    analyse_window(fs, omega, omega * t, [(z.real, z.imag), (0.5 * z.real, 0.5 * z.imag)],
                   [FilmSpec(0, 1, 2e-5, 8e-5)])
    th = 2 * np.pi * 0.381966 * np.arange(32)
    classify_motion(np.column_stack([np.cos(th), 0.5 * np.sin(th)]), details=False)
