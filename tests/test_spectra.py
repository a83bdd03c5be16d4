"""Spectra, full spectrum, synchronous phasors and waterfalls against signals of known content."""
import numpy as np
import pytest

from turbo_rig.analysis import spectra as sp
from turbo_rig.analysis import waterfall as wf

OMEGA = 2 * np.pi * 50.0          # shaft speed, rad/s (50 Hz, 3000 rpm)
FS = 2000.0                       # Hz


def _t(nrev, fs=FS):
    return np.arange(int(round(nrev * fs / 50.0))) / fs


def _at(spec, order):
    return spec.amp[np.argmin(np.abs(spec.order - order))]


@pytest.mark.parametrize('window', ['hann', 'rect', 'flattop', 'blackmanharris'])
def test_bin_centred_sinusoids_read_their_amplitude(window):
    t = _t(64)                                # 64 revolutions: orders k/64 on bins
    x = 0.3 + 2.0 * np.cos(OMEGA * t + 0.4) + 0.5 * np.cos(0.5 * OMEGA * t)
    s = sp.amplitude_spectrum(x, FS, OMEGA, window=window)
    assert _at(s, 1.0) == pytest.approx(2.0, rel=1e-9)
    assert _at(s, 0.5) == pytest.approx(0.5, rel=1e-9)
    assert np.angle(s.coef[np.argmin(abs(s.order - 1))]) == pytest.approx(0.4, abs=1e-9)
    s0 = sp.amplitude_spectrum(x, FS, OMEGA, window=window, detrend='none')
    assert s0.amp[0] == pytest.approx(0.3, abs=1e-9)


def test_window_properties_closed_forms():
    # coherent gain and half-bin scalloping: rect sinc(1/2) = 2/pi, Hann 8/(3 pi) ... (exact)
    r = sp.window_properties('rect')
    assert r['coherent_gain'] == pytest.approx(1.0)
    assert r['scalloping_db'] == pytest.approx(-20 * np.log10(2 / np.pi), abs=1e-3)   # 3.92
    h = sp.window_properties('hann')
    assert h['coherent_gain'] == pytest.approx(0.5)
    assert h['enbw_bins'] == pytest.approx(1.5, rel=1e-6)
    # Hann at half a bin: sinc(1/2)/(1 - 1/4) / 1 -> 1.42 dB
    assert h['scalloping_db'] == pytest.approx(-20 * np.log10((2 / np.pi) / 0.75), abs=1e-3)
    assert sp.window_properties('flattop')['scalloping_db'] < 0.02


def test_non_integer_bin_scalloping_and_refinement():
    t = _t(40)
    q, a = 0.3712, 1.7                       # off-bin order (bin spacing 1/40 order)
    x = a * np.cos(q * OMEGA * t + 1.0)
    s = sp.amplitude_spectrum(x, FS, OMEGA, 'hann')
    k = np.argmax(s.amp)
    loss = sp.window_properties('hann')['scalloping_db']
    assert a * 10 ** (-loss / 20) * 0.999 < s.amp[k] < a       # reads low, within scalloping
    pk = sp.refine_peak(x, FS, s.freq[k], 'hann', omega=OMEGA)
    assert pk.order == pytest.approx(q, rel=1e-4)
    assert pk.amplitude == pytest.approx(a, rel=2e-3)
    # zero padding keeps the scaling and narrows the scalloping
    s4 = sp.amplitude_spectrum(x, FS, OMEGA, 'hann', pad=8)
    assert s4.df == pytest.approx(s.df / 8)
    assert abs(s4.amp.max() - a) < abs(s.amp.max() - a)
    assert s4.amp.max() == pytest.approx(a, rel=0.01)
    # flat-top reads the amplitude anywhere between bins
    assert sp.amplitude_spectrum(x, FS, OMEGA, 'flattop').amp.max() == pytest.approx(a, rel=3e-3)


def test_full_spectrum_circles_and_ellipse():
    t = _t(32)
    th = OMEGA * t
    fwd = sp.full_spectrum(0.7 * np.cos(th), 0.7 * np.sin(th), FS, OMEGA)
    assert _at(fwd, 1.0) == pytest.approx(0.7, rel=1e-9)
    assert _at(fwd, -1.0) < 1e-12
    bwd = sp.full_spectrum(0.7 * np.cos(th), -0.7 * np.sin(th), FS, OMEGA)
    assert _at(bwd, -1.0) == pytest.approx(0.7, rel=1e-9)
    assert _at(bwd, 1.0) < 1e-12
    a, b = 3.0, 1.0
    ell = sp.full_spectrum(a * np.cos(th), b * np.sin(th), FS, OMEGA)
    assert _at(ell, 1.0) == pytest.approx((a + b) / 2, rel=1e-9)
    assert _at(ell, -1.0) == pytest.approx((a - b) / 2, rel=1e-9)
    # sub-synchronous backward whirl at -0.4x
    z = 0.2 * np.exp(-1j * 0.4 * th)
    pk = sp.dominant_subsynchronous(z, FS, OMEGA)
    assert pk.order == pytest.approx(-0.4, abs=1e-4)
    assert pk.amplitude == pytest.approx(0.2, rel=1e-3)


def test_synchronous_1x_exact_and_from_keyphasor():
    m = 64                                    # samples per revolution
    phi = 2 * np.pi * np.arange(10 * m) / m
    x = 1.3 * np.cos(phi - 0.8) + 0.4 * np.cos(2 * phi + 0.1) + 0.2 * np.cos(0.5 * phi) + 5.0
    # 0.5x over whole (even) revolutions is orthogonal to 1x
    ph = sp.synchronous_1x(x, phi)
    assert ph.revolutions == 10
    assert ph.amplitude == pytest.approx(1.3, rel=1e-12)
    assert ph.phase_lag == pytest.approx(0.8, abs=1e-12)
    assert sp.order_phasor(x, phi, 2).amplitude == pytest.approx(0.4, rel=1e-12)
    # synchronous ellipse a*cos, b*sin (forward) rotated by a phase: (a+b)/2 and (a-b)/2
    e = sp.orbit_1x(3.0 * np.cos(phi + 0.3), 1.0 * np.sin(phi + 0.3), phi)
    assert abs(e['forward']) == pytest.approx(2.0, rel=1e-12)
    assert abs(e['backward']) == pytest.approx(1.0, rel=1e-12)
    assert (e['semi_major'], e['semi_minor'], e['direction']) == \
        (pytest.approx(3.0), pytest.approx(1.0), 'forward')
    assert sp.orbit_1x(np.cos(phi), -np.sin(phi), phi)['direction'] == 'backward'
    # shaft angle from keyphasor pulses of a run-up: phi = a t^2/2 (exact pulse times)
    acc = 400.0                               # rad/s^2
    t = np.linspace(0.5, 2.0, 30001)
    phit = 0.5 * acc * t ** 2
    kp = np.sqrt(2 * 2 * np.pi * np.arange(1, 200) / acc)
    phik = sp.shaft_angle(t, kp)
    ok = np.isfinite(phik)
    # linear interpolation between pulses: error <= acc * dt^2 / 8 (dt the longest revolution)
    dtmax = np.max(np.diff(kp[kp >= t[0] - 0.1]))
    err = np.abs((phik[ok] + 2 * np.pi) - phit[ok])
    assert err.max() <= acc * dtmax ** 2 / 8 * 1.01
    assert err.max() > acc * dtmax ** 2 / 8 * 0.5
    ph2 = sp.synchronous_1x(0.9 * np.cos(phit[ok] - 0.3), phik[ok])
    assert ph2.amplitude == pytest.approx(0.9, rel=2e-3)


def test_dominant_subsynchronous_ignores_dc_and_1x():
    t = _t(80)
    x = 4.0 + 1.0 * np.cos(OMEGA * t) + 0.05 * np.cos(0.43 * OMEGA * t + 0.2)
    x += 0.001 * np.random.default_rng(0).standard_normal(t.size)
    pk = sp.dominant_subsynchronous(x, FS, OMEGA)
    assert pk.order == pytest.approx(0.43, abs=1e-3)
    assert pk.amplitude == pytest.approx(0.05, rel=0.02)
    assert pk.snr > 20
    pure = sp.dominant_subsynchronous(4.0 + np.cos(OMEGA * t), FS, OMEGA)
    assert pure is None or pure.amplitude < 1e-3


def test_waterfall_runup_tracks_orders_and_speed():
    # linear run-up 20 -> 80 Hz; 1x of amplitude 1 and a 0.45x component of amplitude 0.3
    fs = 4000.0
    t = np.arange(0, 6.0, 1 / fs)
    f0, f1 = 20.0, 80.0
    om = 2 * np.pi * (f0 + (f1 - f0) * t / t[-1])
    phi = np.cumsum(om) / fs
    x = np.cos(phi) + 0.3 * np.cos(0.45 * phi)
    w = wf.waterfall_runup(t, x, om, window_revs=32, axis='order', max_order=2.0,
                           pad=4)
    assert w.amp.shape == (w.speeds.size, w.freq.size)
    assert np.all(np.diff(w.speeds) > 0)
    assert w.speeds[0] > 2 * np.pi * f0 and w.speeds[-1] < 2 * np.pi * f1
    for row in w.amp:
        assert w.freq[np.argmax(row)] == pytest.approx(1.0, abs=0.02)
        assert row.max() == pytest.approx(1.0, rel=0.02)
        sub = (w.freq > 0.3) & (w.freq < 0.6)
        assert w.freq[sub][np.argmax(row[sub])] == pytest.approx(0.45, abs=0.02)
        assert row[sub].max() == pytest.approx(0.3, rel=0.05)
    # full-spectrum cascade of a forward circular 1x orbit: +1x only
    zc = wf.waterfall_runup(t, np.exp(1j * phi), om, window_revs=32, max_order=2.0)
    assert zc.freq.min() < -1.9
    assert np.allclose(zc.amp[:, np.argmin(np.abs(zc.freq - 1))], 1.0, rtol=1e-3)
    assert np.all(zc.amp[:, np.argmin(np.abs(zc.freq + 1))] < 1e-3)
    wh = wf.waterfall_runup(t, x, om, window_s=0.5, axis='hz')
    k = len(wh.speeds) // 2
    assert wh.freq[np.argmax(wh.amp[k])] == pytest.approx(wh.speeds[k] / 2 / np.pi, abs=3.0)


def test_waterfall_stepped_sweep():
    recs = []
    for om in (100.0, 200.0, 300.0):
        t = np.arange(int(64 * 2 * np.pi / om * FS)) / FS
        recs.append((om, np.cos(om * t) + (om / 1000) * np.cos(0.5 * om * t), FS))
    w = wf.waterfall_stepped(recs, max_order=1.5)
    assert np.allclose(w.speeds, [100, 200, 300])
    for i, om in enumerate(w.speeds):
        assert w.amp[i].max() == pytest.approx(1.0, rel=0.02)
        half = np.abs(w.freq - 0.5) < 0.05
        assert w.amp[i][half].max() == pytest.approx(om / 1000, rel=0.05)


def test_subsynchronous_peaks_two_components_and_sidelobes():
    t = _t(100)
    th = OMEGA * t
    z = 0.8 * np.exp(1j * th) + 0.1 * np.exp(1j * 0.5 * th) + 0.04 * np.exp(-1j * 0.27 * th)
    pks = sp.subsynchronous_peaks(z, FS, OMEGA, n_peaks=5)
    assert len(pks) == 2                      # Hann sidelobes of 0.5x are not peaks
    assert pks[0].order == pytest.approx(0.5, abs=1e-4)
    assert pks[0].amplitude == pytest.approx(0.1, rel=1e-3)
    assert pks[1].order == pytest.approx(-0.27, abs=1e-3)
    assert pks[1].amplitude == pytest.approx(0.04, rel=1e-2)


def test_phasor_recurrence_matches_the_roots_of_unity():
    """The blocked power recurrence behind tone/remove_orders: exp(-2 pi i k / N) over one
    turn (arguments below 2 pi, so np.exp is exact to rounding there) to 1e-13 for records
    up to 65,536 samples (measured 4e-14: block length 256 x rounding).
    """
    from turbo_rig.analysis.spectra import _phasor
    for n in (7, 256, 1000, 4096, 65536):
        k = np.arange(n)
        assert np.abs(_phasor(2 * np.pi / n, n) - np.exp(-2j * np.pi * k / n)).max() < 1e-13


def test_remove_orders_equals_least_squares():
    """The normal-equation fit equals numpy's lstsq residual to rounding, on whole and
    partial revolutions, real and complex records, short records and repeated orders
    (which fall back to lstsq); a record of only the removed tones leaves nothing.
    """
    from turbo_rig.analysis.spectra import remove_orders
    rng = np.random.default_rng(5)
    for n, revs in ((4096, 64.0), (4100, 64.06), (50, 1.2), (12, 0.5)):
        omega = 2 * np.pi * revs / n
        k = np.arange(n)
        tones = 0.3 * np.exp(1j * omega * k + 0.4) + 0.05 * np.exp(-2j * omega * k) + 0.2
        for x in (tones + 0.1 * np.exp(0.5j * omega * k) + 1e-3 * rng.normal(size=n),
                  (tones + 0.1 * np.exp(0.37j * omega * k)).real):
            for orders in ((1.0, 2.0), (1.0, 1.0), (1.0,)):
                cols = [np.ones(n)]
                for q in orders:
                    cols += ([np.exp(1j * q * omega * k), np.exp(-1j * q * omega * k)]
                             if np.iscomplexobj(x) else
                             [np.cos(q * omega * k), np.sin(q * omega * k)])
                b = np.stack(cols, axis=1)
                ref = x - b @ np.linalg.lstsq(b, x, rcond=None)[0]
                assert np.abs(remove_orders(x, 1.0, omega, orders) - ref).max() < 1e-12
        assert np.abs(remove_orders(tones, 1.0, omega)).max() < 1e-12


# ----------------------------------------------------------------- compiled kernels
# Reference: tests/analysis_reference.py (the previous numpy/scipy implementations).

def _reference():
    import os
    import sys
    sys.path.insert(0, os.path.dirname(__file__))
    import analysis_reference
    return analysis_reference


def test_compiled_dtft_and_phasor_equal_the_numpy_recurrence():
    """_dtft_nb and _phasor_nb run the same blocked recurrence as the numpy _dtft/_phasor
    with another summation order: equal to 1e-13 of sum |wx| (each has an error of about
    block length x rounding, 256 x 1.1e-16, whatever the CPU's libm and SIMD).
    """
    rng = np.random.default_rng(11)
    for n in (1, 2, 7, 255, 256, 257, 1283, 4096):
        for wx in (rng.normal(size=n), rng.normal(size=n) + 1j * rng.normal(size=n)):
            dphis = rng.uniform(-np.pi, np.pi, 8)
            scale = np.sum(np.abs(wx))
            for d in dphis:
                assert abs(sp._dtft_nb(wx, d) - sp._dtft(wx, d)) < 1e-13 * scale
            many = sp._dtft_many_nb(wx, dphis)
            assert np.all(many == np.array([sp._dtft_nb(wx, d) for d in dphis]))
        assert np.abs(sp._phasor_nb(0.37, n) - sp._phasor(0.37, n)).max() < 1e-13
    assert sp._phasor_nb(0.1, 0).size == 0


def test_compiled_brent_is_scipys_bounded_minimiser():
    """On the same (compiled) objective, _refine_nb takes exactly scipy's bounded Brent steps
    (scipy.optimize.minimize_scalar(method='bounded')): the same final point, bit for bit.
    """
    from scipy.optimize import minimize_scalar
    rng = np.random.default_rng(12)
    n, fs = 1283, 20000.0
    t = np.arange(n) / fs
    w = sp.make_window('hann', n)
    for _ in range(20):
        f0 = rng.uniform(20, 400)
        z = np.exp(2j * np.pi * f0 * t) + 0.3 * np.exp(2j * np.pi * rng.uniform(-400, 0) * t)
        wx = w * (z + 1e-3 * (rng.normal(size=n) + 1j * rng.normal(size=n)))
        guess = f0 + rng.uniform(-0.5, 0.5) * fs / n
        hw = 1.5 * fs / (2 * n)
        xatol = 1e-6 * fs / n
        res = minimize_scalar(lambda f: -abs(sp._dtft_nb(wx, 2.0 * np.pi * f / fs)),
                              bounds=(guess - hw, guess + hw), method='bounded',
                              options={'xatol': xatol})
        assert sp._refine_nb(wx, fs, guess - hw, guess + hw, xatol, 500) == res.x


def test_refine_peak_and_tone_equal_the_scipy_numpy_reference():
    """refine_peak (compiled Brent and DTFT) against the previous scipy/numpy version: the
    frequency within the minimiser's own tolerance (4 (sqrt(eps) f + 4/3 xatol): its steps
    on objectives that differ by rounding may stop anywhere within it), the amplitude to
    1e-9 (flat at the peak); tone to 1e-13 of the record.
    """
    ref = _reference()
    rng = np.random.default_rng(13)
    for n, fs in ((1283, 20000.0), (32, 1.0), (4096, 32000.0)):
        t = np.arange(n) / fs
        for real in (True, False):
            f0 = rng.uniform(0.05, 0.3) * fs
            x = 0.7 * np.cos(2 * np.pi * f0 * t + 0.3) if real else \
                0.7 * np.exp(2j * np.pi * f0 * t + 0.3j)
            x = x + 1e-3 * rng.normal(size=n)
            guess = f0 + 0.4 * fs / n
            a = sp.refine_peak(x, fs, guess, omega=2.0)
            b = ref.refine_peak(x, fs, guess, omega=2.0)
            xatol = 1e-6 * fs / n
            assert a.freq == pytest.approx(b.freq, abs=4 * (1.5e-8 * f0 + 4 * xatol / 3))
            assert a.amplitude == pytest.approx(b.amplitude, rel=1e-9)
            if n > 32:          # (32 samples: leakage from the other lines)
                assert a.amplitude == pytest.approx(0.7, rel=2e-3)
            assert a.order == 2.0 * np.pi * a.freq / 2.0
            c1, c2 = sp.tone(x, fs, f0), ref.tone(x, fs, f0)
            assert abs(c1 - c2) < 1e-13 * np.sum(np.abs(x))


def test_remove_orders_many_equals_remove_orders_row_by_row():
    """One fit for several records of the same length, rate and speed equals the fit of
    each to rounding (1e-12 of the records, which are O(1)), real and complex, and the
    previous implementation (numpy phasor, SVD condition number) as well.
    """
    ref = _reference()
    rng = np.random.default_rng(14)
    for n, revs in ((1283, 32.0), (4100, 64.06), (50, 1.2), (12, 0.5)):
        omega = 2 * np.pi * revs / n
        k = np.arange(n)
        z = np.array([a * np.exp(1j * omega * k + a) + 0.1 * np.exp(0.41j * omega * k) +
                      0.2 * a + 1e-3 * rng.normal(size=n) for a in (0.3, 0.5, 1.1)])
        for x in (z, z.real):
            many = sp.remove_orders_many(x, 1.0, omega)
            for row, got in zip(x, many):
                assert np.abs(sp.remove_orders(row, 1.0, omega) - got).max() < 1e-12
                assert np.abs(ref.remove_orders(row, 1.0, omega) - got).max() < 1e-12


def test_well_conditioned_agrees_with_the_condition_number():
    rng = np.random.default_rng(15)
    for scale in (0.0, 1e-3, 0.3, 0.9, 1.0):
        a = np.eye(5) * 100 + scale * 100 * rng.normal(size=(5, 5))
        g = a.T @ a
        assert sp._well_conditioned(g) == (np.linalg.cond(g) < 1e8)
    g = np.ones((5, 5))                     # singular: repeated columns
    assert not sp._well_conditioned(g)


def test_peak_picking_and_spectra_equal_the_previous_code():
    """subsynchronous_peaks without refinement and fit (bin values only) and the spectra
    are bit for bit the previous code's: the picking rules were only moved (pick_peaks,
    peak_band, _median) and fftshift became a cached gather.
    """
    ref = _reference()
    rng = np.random.default_rng(16)
    n = 1283
    k = np.arange(n)
    om = 2 * np.pi * 32 / n
    for trial in range(12):
        z = np.exp(1j * om * k) + sum(rng.uniform(0.01, 0.3) * np.exp(
            1j * rng.uniform(-1, 1) * om * k) for _ in range(4)) + \
            1e-4 * (rng.normal(size=n) + 1j * rng.normal(size=n))
        for x in (z, z.real):
            for kw in (dict(n_peaks=3, min_rel=0.1), dict(n_peaks=1, min_rel=0.0),
                       dict(n_peaks=5, min_rel=0.0, pad=4, min_order=0.0, guard_1x=0.0)):
                a = sp.subsynchronous_peaks(x, 1.0, om, refine=False, remove=(), **kw)
                b = ref.subsynchronous_peaks(x, 1.0, om, refine=False, remove=(), **kw)
                assert a == b
            s1, s2 = sp.amplitude_spectrum(x, 1.0, om, pad=2), \
                ref.amplitude_spectrum(x, 1.0, om, pad=2)
            assert np.array_equal(s1.coef, s2.coef) and np.array_equal(s1.freq, s2.freq)
    for m in range(1, 40):
        a = rng.integers(0, 5, m).astype(float)
        assert sp._median(a) == float(np.median(a))
        a = rng.normal(size=m)
        assert sp._median(a) == float(np.median(a))
