"""
Amplitude spectra in orders of shaft speed, full spectrum, synchronous (1x) phasors.

Units: a signal ``x`` (any unit, e.g. m or clearance fractions) sampled at ``fs`` samples per
unit time; the shaft speed ``omega`` in rad per the same unit time (rad/s in SI; the
dimensionless time of the model works as well). Frequencies are returned in cycles per unit
time (Hz in SI) and as *orders* ``n = 2*pi*f/omega`` (dimensionless, 1 = synchronous).

Scaling is amplitude-correct: a sinusoid ``A*cos(2*pi*f*t + phi)`` whose frequency falls on a
bin reads ``A`` at its order, whatever the window (the DFT is divided by the window sum,
i.e. by ``n * coherent_gain``). Between bins the peak bin reads low by the window's
scalloping loss (rect 3.92 dB, Hann 1.42 dB, Blackman-Harris 0.83 dB, flat-top < 0.02 dB;
see :func:`window_properties`); :func:`refine_peak` removes it by maximising the windowed
DTFT around the bin. Zero padding (``pad``) interpolates the spectrum without changing the
scaling.

The full spectrum is the DFT of ``z = x + i*y``: forward whirl (turning from +x to +y, the
shaft's direction) at positive orders, backward whirl at negative orders. A circular forward
orbit of radius r reads r at +1x and 0 at -1x; an ellipse ``x = a*cos, y = b*sin`` reads
(a+b)/2 at +1x and (a-b)/2 at -1x.
"""
import functools
import math
from dataclasses import dataclass
from typing import Optional

import numba as nb
import numpy as np
from scipy.signal import get_window

#: half width of the window's main lobe in bins (used to guard DC and 1x neighbourhoods)
LOBE_HALF_WIDTH = {'boxcar': 1, 'rect': 1, 'hann': 2, 'hamming': 2, 'blackman': 3,
                   'blackmanharris': 4, 'flattop': 5}
_ALIASES = {'rect': 'boxcar', 'rectangular': 'boxcar', 'hanning': 'hann'}


@dataclass
class Spectrum:
    """
    An amplitude spectrum.

    freq : frequencies in cycles per unit time (Hz in SI), ascending.
    order : ``2*pi*freq/omega`` (dimensionless), None when no shaft speed was given.
    amp : amplitude, same unit as the signal (a bin-centred sinusoid of amplitude A reads A).
    coef : complex amplitudes; real input: ``x ~ Re(coef*exp(2j*pi*f*t))`` (one-sided),
        complex input: ``z ~ sum(coef*exp(2j*pi*f*t))`` (two-sided). Time t from the first
        sample.
    full : True for a full (two-sided, complex-input) spectrum.
    window : window name; df : bin spacing in cycles per unit time.
    """

    freq: np.ndarray
    order: Optional[np.ndarray]
    amp: np.ndarray
    coef: np.ndarray
    full: bool
    window: str
    df: float


@dataclass
class Peak:
    """
    A spectral peak.

    A spectral peak: order (dimensionless, signed for full spectra: + forward, - backward),
    freq (cycles per unit time), amplitude (signal unit), phase (rad, at the first sample),
    snr (amplitude over the median amplitude of the searched band, dimensionless).
    """

    order: float
    freq: float
    amplitude: float
    phase: float
    snr: float


@dataclass
class Phasor:
    """
    A synchronous (order-tracked) component ``x ~ A*cos(order*phi - phase_lag)``.

    amplitude : A (signal unit); phase_lag : rad, the angle the positive peak lags the
    keyphasor mark (phi = 0); coef : ``A*exp(-1j*phase_lag)``; revolutions : whole revolutions
    used.
    """

    amplitude: float
    phase_lag: float
    coef: complex
    revolutions: int


def _wname(window):
    w = str(window).lower()
    return _ALIASES.get(w, w)


def make_window(window, n):
    """Periodic (DFT-even) window of length ``n`` by name ('hann', 'rect', 'flattop', ...).

    Cached per (name, n): the live analyzer asks for the same window thousands of times.
    The returned array is read-only (shared between callers).
    """
    return _cached_window(_wname(window), int(n))


@functools.lru_cache(maxsize=64)
def _cached_window(name, n):
    w = get_window(name, n, fftbins=True).astype(float)
    w.setflags(write=False)
    return w


def window_properties(window, n=4096):
    """
    Coherent gain (mean of w), ENBW (bins) and scalloping loss (dB, positive) of a window.

    Scalloping is computed from the window's DTFT at half a bin: ``-20*log10(|W(1/2)|/W(0))``.
    """
    w = make_window(window, n)
    k = np.arange(n)
    half = abs(np.sum(w * np.exp(-1j * np.pi * k / n)))
    return {'coherent_gain': float(np.mean(w)),
            'enbw_bins': float(n * np.sum(w ** 2) / np.sum(w) ** 2),
            'scalloping_db': float(-20.0 * np.log10(half / np.sum(w)))}


def _prepare(x, detrend):
    x = np.asarray(x)
    x = x.astype(complex) if np.iscomplexobj(x) else x.astype(float)
    if detrend == 'mean':
        x = x - np.mean(x)
    elif detrend == 'linear':
        n = np.arange(x.size)
        for part in ([x.real, x.imag] if np.iscomplexobj(x) else [x]):
            part -= np.polyval(np.polyfit(n, part, 1), n)
    elif detrend not in (None, 'none'):
        raise ValueError("detrend must be 'mean', 'linear' or 'none'")
    return x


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
        f, shift = _full_grid(nfft, float(fs))
        c = np.fft.fft(xw, nfft)[shift] / s         # fftshift by a cached gather
        f = f.copy()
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


@functools.lru_cache(maxsize=64)
def _full_grid(nfft, fs):
    """Shifted frequencies of an nfft-point DFT at fs and the unshifted index of each
    (``fftshift(fftfreq(nfft, 1/fs))``, ``fftshift(arange(nfft))``), read-only.
    """
    f = np.fft.fftshift(np.fft.fftfreq(nfft, 1.0 / fs))
    shift = np.fft.fftshift(np.arange(nfft))
    f.setflags(write=False)
    shift.setflags(write=False)
    return f, shift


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
    d = _dtft_nb(w * x, 2.0 * np.pi * freq / fs) / np.sum(w)
    return complex(d if np.iscomplexobj(x) else 2.0 * d)


#: block length of :func:`_phasor` (its rounding error grows like the block length)
_PHASOR_BLOCK = 256


def _phasor(dphi, n):
    """``exp(-1j * dphi * k)`` for k = 0..n-1: powers of ``exp(-1j dphi)`` within blocks of
    :data:`_PHASOR_BLOCK`, times exact block phasors. Relative error ~ block length x
    rounding (2e-14 measured), at a third of the cost of ``np.exp`` of n complex values.
    """
    b = min(_PHASOR_BLOCK, n)
    base = np.empty(b, complex)
    base[0] = 1.0
    base[1:] = np.exp(-1j * dphi)
    np.cumprod(base, out=base)
    nblk = -(-n // b)
    blocks = np.exp(-1j * dphi * b * np.arange(nblk))
    return (blocks[:, None] * base[None, :]).ravel()[:n]


def _dtft(wx, dphi):
    """``sum_k wx[k] exp(-1j dphi k)`` (``dphi`` in radians per sample), numpy: the
    reference of the compiled :func:`_dtft_nb`.
    """
    return np.dot(wx, _phasor(dphi, wx.size))


@nb.njit(cache=True)
def _dtft_nb(wx, dphi):
    """``sum_k wx[k] exp(-1j dphi k)``, compiled: the same blocked recurrence as
    :func:`_phasor` (exact phasors every :data:`_PHASOR_BLOCK` samples, powers of
    ``exp(-1j dphi)`` in between, two interleaved streams stepping by its square), summed
    per block. Equal to :func:`_dtft` to rounding (a few 1e-15 of ``sum |wx|`` measured at
    1280 samples; the recurrence's error grows like the block length), 7x faster.
    """
    n = wx.size
    r = complex(math.cos(dphi), -math.sin(dphi))
    r2 = r * r
    total = 0j
    for j0 in range(0, n, _PHASOR_BLOCK):
        a = dphi * j0
        p0 = complex(math.cos(a), -math.sin(a))
        p1 = p0 * r
        s0 = 0j
        s1 = 0j
        j1 = min(j0 + _PHASOR_BLOCK, n)
        k = j0
        while k + 1 < j1:
            s0 += wx[k] * p0
            s1 += wx[k + 1] * p1
            p0 *= r2
            p1 *= r2
            k += 2
        if k < j1:
            s0 += wx[k] * p0
        total += s0 + s1
    return total


@nb.njit(cache=True)
def _dtft_many_nb(wx, dphis):
    """:func:`_dtft_nb` at each of ``dphis``."""
    out = np.empty(dphis.size, np.complex128)
    for i in range(dphis.size):
        out[i] = _dtft_nb(wx, dphis[i])
    return out


@nb.njit(cache=True)
def _neg_abs_dtft(wx, f, fs):
    """The objective of :func:`refine_peak`: ``-|DTFT(wx)|`` at f (fs: samples per unit)."""
    return -abs(_dtft_nb(wx, 2.0 * np.pi * f / fs))


@nb.njit(cache=True)
def _refine_nb(wx, fs, x1, x2, xatol, maxiter):
    """Frequency in [x1, x2] maximising ``|DTFT(wx)|``: scipy's bounded Brent minimiser
    (``minimize_scalar(method='bounded')``, ``scipy.optimize._optimize.
    _minimize_scalar_bounded`` of scipy 1.17, the same steps and stopping rule) on
    ``-|_dtft_nb(wx, 2 pi f / fs)|``, compiled with its objective: a few evaluations of
    3 us instead of scipy's Python loop around numpy DTFTs of 25 us.
    """
    sqrt_eps = math.sqrt(2.2e-16)
    golden_mean = 0.5 * (3.0 - math.sqrt(5.0))
    a, b = x1, x2
    fulc = a + golden_mean * (b - a)
    nfc, xf = fulc, fulc
    rat = e = 0.0
    x = xf
    fx = _neg_abs_dtft(wx, x, fs)
    num = 1
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = sqrt_eps * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    while abs(xf - xm) > (tol2 - 0.5 * (b - a)):
        golden = True
        if abs(e) > tol1:                   # parabolic fit
            golden = False
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r = e
            e = rat
            if (abs(p) < abs(0.5 * q * r)) and (p > q * (a - xf)) and (p < q * (b - xf)):
                rat = (p + 0.0) / q
                x = xf + rat
                if ((x - a) < tol2) or ((b - x) < tol2):
                    si = np.sign(xm - xf) + ((xm - xf) == 0)
                    rat = tol1 * si
            else:
                golden = True
        if golden:                          # golden-section step
            if xf >= xm:
                e = a - xf
            else:
                e = b - xf
            rat = golden_mean * e
        si = np.sign(rat) + (rat == 0)
        x = xf + si * max(abs(rat), tol1)
        fu = _neg_abs_dtft(wx, x, fs)
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if (fu <= fnfc) or (nfc == xf):
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif (fu <= ffulc) or (fulc == xf) or (fulc == nfc):
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = sqrt_eps * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxiter:
            break
    return xf


def _refine_windowed(wx, wsum, real, fs, freq_guess, hw, n, omega):
    """:func:`refine_peak` on the windowed record ``wx`` (window sum ``wsum``)."""
    f = float(_refine_nb(wx, float(fs), freq_guess - hw, freq_guess + hw, 1e-6 * fs / n, 500))
    d = _dtft_nb(wx, 2.0 * np.pi * f / fs) / wsum
    c = complex(2.0 * d if real else d)
    order = float('nan') if omega is None else 2.0 * np.pi * f / omega
    return Peak(order=order, freq=f, amplitude=abs(c), phase=float(np.angle(c)), snr=np.nan)


def refine_peak(x, fs, freq_guess, window='hann', half_width=None, omega=None,
                detrend='mean'):
    """
    Refine a spectral peak near ``freq_guess`` by maximising the windowed DTFT.

    Searches ``freq_guess +- half_width`` (default one bin, fs/n) with scipy's bounded
    Brent method (compiled with its objective, :func:`_refine_nb`; frequency tolerance
    1e-6 of a bin). Removes the scalloping loss: returns a :class:`Peak` whose amplitude and
    frequency are those of the tone (up to leakage from other components).
    """
    x = _prepare(x, detrend)
    n = x.size
    hw = fs / n if half_width is None else half_width
    w = make_window(window, n)
    wx = w * x                                 # the window applied once for every trial f
    return _refine_windowed(wx, np.sum(w), not np.iscomplexobj(x), fs, freq_guess, hw, n,
                            omega)


@nb.njit(cache=True)
def _phasor_nb(dphi, n):
    """:func:`_phasor` compiled (the same blocks and recurrence; equal to rounding)."""
    out = np.empty(n, np.complex128)
    if n == 0:
        return out
    b = min(_PHASOR_BLOCK, n)
    r = complex(math.cos(dphi), -math.sin(dphi))
    base = np.empty(b, np.complex128)
    base[0] = 1.0
    for k in range(1, b):
        base[k] = base[k - 1] * r
    for j in range((n + b - 1) // b):
        a = dphi * b * j
        p = complex(math.cos(a), -math.sin(a))
        for k in range(min(b, n - j * b)):
            out[j * b + k] = p * base[k]
    return out


def _order_design(n, fs, omega, orders, complex_):
    """Design matrix of :func:`remove_orders`: the mean and the tones at ``orders``."""
    b = np.empty((n, 1 + 2 * len(orders)), complex if complex_ else float)
    b[:, 0] = 1.0
    for i, q in enumerate(orders):
        e = _phasor_nb(-q * omega / fs, n)            # exp(1j q omega t)
        if complex_:
            b[:, 1 + 2 * i] = e
            b[:, 2 + 2 * i] = e.conj()
        else:
            b[:, 1 + 2 * i] = e.real
            b[:, 2 + 2 * i] = e.imag
    return b


def _well_conditioned(g, limit=1e8):
    """``np.linalg.cond(g) < limit`` for a Hermitian positive semi-definite ``g``, without
    its SVD where Gershgorin's circles already bound the condition number below limit / 100
    (the SVD's own rounding could not bring it to the limit), as for the nearly orthogonal
    tone columns of :func:`remove_orders`; the SVD otherwise.
    """
    d = np.abs(np.diag(g))
    off = np.sum(np.abs(g), axis=1) - d
    lo, hi = np.min(d - off), np.max(d + off)
    if lo > 0 and hi < 1e-2 * limit * lo:
        return True
    return bool(np.linalg.cond(g) < limit)


def _order_fit(b, rhs):
    """Least-squares coefficients of the columns of ``b`` for the column(s) ``rhs``."""
    coef = None
    if b.shape[0] >= 4 * b.shape[1]:
        # normal equations: the tone columns of a record of several periods are nearly
        # orthogonal (condition number of b near 1), so this equals lstsq to rounding at a
        # fraction of its cost; lstsq where the record is short or the columns repeat
        bh = b.conj().T
        g = bh @ b
        if _well_conditioned(g):
            coef = np.linalg.solve(g, bh @ rhs)
    if coef is None:
        coef = np.linalg.lstsq(b, rhs, rcond=None)[0]
    return coef


def remove_orders(x, fs, omega, orders=(1.0, 2.0)):
    """
    Subtract the mean and least-squares tones at the given orders of a steady record.

    Real x: fits cos/sin at each order; complex x: fits forward and backward whirl at each
    order. Returns the residual (same shape and type as x).
    """
    x = np.asarray(x)
    b = _order_design(x.size, fs, omega, orders, np.iscomplexobj(x))
    return x - b @ _order_fit(b, x)


def remove_orders_many(x, fs, omega, orders=(1.0, 2.0)):
    """
    :func:`remove_orders` of every row of ``x`` (m, n): records of the same length, rate and
    shaft speed share the design matrix and its normal equations (one solve with m right-hand
    sides). Equal to :func:`remove_orders` row by row to rounding.
    """
    x = np.asarray(x)
    b = _order_design(x.shape[1], fs, omega, orders, np.iscomplexobj(x))
    return x - (b @ _order_fit(b, x.T)).T


def peak_lobe(window, fs, n, omega):
    """Main-lobe half width (orders) of an ``n``-sample window at shaft speed ``omega``."""
    return LOBE_HALF_WIDTH.get(_wname(window), 3) * (fs / n) * 2.0 * np.pi / omega


def peak_band(order, lobe, min_order=0.02, guard_1x=0.03, max_order=1.0):
    """
    Bins searched by :func:`pick_peaks`: (slice of ``order`` holding them and their
    neighbours, mask of the searched bins within it), or None if there is none.

    The searched bins are those with ``lo < |order| < hi``, lo = max(min_order, lobe),
    hi = max_order - max(guard_1x, lobe); the slice spans them plus one bin either side.
    """
    lo = max(min_order, lobe)
    hi = max_order - max(guard_1x, lobe)
    ao = np.abs(order)
    idx = np.flatnonzero((ao > lo) & (ao < hi))
    if idx.size == 0:
        return None
    band = slice(max(int(idx[0]) - 1, 0), min(int(idx[-1]) + 2, order.size))
    inside = np.zeros(band.stop - band.start, bool)
    inside[idx - band.start] = True
    return band, inside


def pick_peaks(a, order, lobe, n_peaks=3, min_rel=0.1, min_order=0.02, guard_1x=0.03,
               max_order=1.0, band=None):
    """
    Bins of the subsynchronous peaks of an amplitude spectrum ``a`` at ``order``, largest
    first, and the band's median amplitude (the rules of :func:`subsynchronous_peaks`).

    Local maxima among the searched bins (:func:`peak_band`), largest first, each at least
    two main-lobe half widths ``lobe`` from every larger one kept, at least ``min_rel`` times
    the largest, at most ``n_peaks``. ``band``: :func:`peak_band` of the same orders, given
    when ``a`` holds only its slice (``a[band[0]]``, the live analyzer's shortcut).
    Returns (list of bin indices into ``order``, floor); ([], None) without a candidate.
    """
    full = band is None
    if full:
        band = peak_band(order, lobe, min_order, guard_1x, max_order)
        if band is None:
            return [], None
    sl, inside = band
    ab = a[sl] if full else a
    # the slice's first and last bins are not searched (or the spectrum's ends, never
    # local maxima): the comparisons with both neighbours cover every searched bin
    locmax = np.zeros(ab.size, bool)
    locmax[1:-1] = (ab[1:-1] >= ab[:-2]) & (ab[1:-1] >= ab[2:])
    cand = np.flatnonzero(inside & locmax)
    if cand.size == 0:
        return [], None
    floor = _median(ab[inside])
    cand = cand[np.argsort(ab[cand])[::-1]]
    ac = ab[cand].tolist()
    oc = order[cand + sl.start].tolist()
    thr = min_rel * ac[0]
    chosen, kept = [], []
    for k, ak, o in zip(cand.tolist(), ac, oc):
        # descending amplitudes: the largest is kept, then up to n_peaks down to thr
        if chosen and (len(chosen) >= n_peaks or ak < thr):
            break
        if all(abs(o - q) > 2 * lobe for q in kept):
            chosen.append(k + sl.start)
            kept.append(o)
    return chosen, floor


def _median(a):
    """``float(np.median(a))`` of a 1-D array, without its overhead (the same operations:
    the middle element, or the mean of the two middle ones, of the sorted values).
    """
    s = np.sort(a)
    h = s.size // 2
    return float(s[h]) if s.size % 2 else float((s[h - 1] + s[h]) / 2.0)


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
    lobe = peak_lobe(spec.window, fs, x.size, omega)
    chosen, floor = pick_peaks(spec.amp, spec.order, lobe, n_peaks, min_rel, min_order,
                               guard_1x, max_order)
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


def shaft_angle(t, keyphasor_times):
    """
    Shaft angle (rad) at times ``t`` from keyphasor pulse times (angle 2*pi*k at pulse k).

    Linear in time between pulses; NaN outside the first and last pulse.
    """
    kp = np.asarray(keyphasor_times, float)
    t = np.asarray(t, float)
    phi = np.interp(t, kp, 2.0 * np.pi * np.arange(kp.size))
    phi[(t < kp[0]) | (t > kp[-1])] = np.nan
    return phi


def whole_revolutions(phi):
    """The samples of :func:`order_phasor`: ``(ok, use, dphi, nrev)`` with ``ok`` the
    indices of the samples with a finite shaft angle, ``use`` the mask (over ``phi[ok]``)
    of those within the ``nrev`` whole revolutions from the first, ``dphi`` the angle steps
    (rad) of the rectangle rule.
    """
    phi = np.asarray(phi, float)
    ok = np.flatnonzero(np.isfinite(phi))
    phi = phi[ok]
    if phi.size < 3:
        raise ValueError('need at least 3 samples with a defined shaft angle')
    dphi = np.empty_like(phi)
    dphi[:-1] = np.diff(phi)
    dphi[-1] = dphi[-2]
    nrev = int(np.floor((phi[-1] + dphi[-1] - phi[0]) / (2.0 * np.pi) + 1e-9))
    if nrev < 1:
        raise ValueError('record shorter than one revolution')
    use = phi < phi[0] + 2.0 * np.pi * nrev - 1e-9 * dphi.mean()
    return ok, use, dphi, nrev


def order_phasor(x, phi, order=1.0):
    """
    Compute the synchronous DFT of ``x`` at ``order`` over whole shaft revolutions.

    x : (n,) samples; phi : (n,) shaft angle in rad at each sample, increasing (from the
    keyphasor: phi = 0 at the mark, or :func:`shaft_angle`). Uses the samples with
    ``phi[0] <= phi < phi[0] + 2*pi*N``, N the number of whole revolutions, and the rectangle
    rule in phi, exact for uniformly sampled angle with an integer number of samples per
    revolution and harmonics below the Nyquist order.
    """
    ok, use, dphi, nrev = whole_revolutions(phi)
    x, phi = np.asarray(x, float)[ok], np.asarray(phi, float)[ok]
    c = np.sum(x[use] * np.exp(-1j * order * phi[use]) * dphi[use]) / (np.pi * nrev)
    return Phasor(amplitude=abs(c), phase_lag=float(-np.angle(c)), coef=complex(c),
                  revolutions=nrev)


def synchronous_1x(x, phi):
    """1x amplitude and phase lag (see :func:`order_phasor` with order 1)."""
    return order_phasor(x, phi, 1.0)


def orbit_1x(x, y, phi, order=1.0):
    """
    Return the synchronous (or any order) ellipse of an orbit, by :func:`order_phasor`.

    Returns a dict: forward, backward (complex whirl coefficients of exp(+-1j*order*phi),
    signal unit), semi_major = |f| + |b|, semi_minor = | |f| - |b| |, direction ('forward'
    when |f| >= |b|). An ellipse a*cos(phi), b*sin(phi) gives forward (a+b)/2, backward
    (a-b)/2.
    """
    cx = order_phasor(x, phi, order).coef
    cy = order_phasor(y, phi, order).coef
    f = 0.5 * (cx + 1j * cy)
    b = 0.5 * (np.conj(cx) + 1j * np.conj(cy))
    return {'forward': complex(f), 'backward': complex(b), 'semi_major': abs(f) + abs(b),
            'semi_minor': abs(abs(f) - abs(b)),
            'direction': 'forward' if abs(f) >= abs(b) else 'backward'}
