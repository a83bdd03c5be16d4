"""
The live analyzer's window (shared fits, batched FFTs, compiled peak search:
:mod:`turbo_rig.analysis.live_window`) equals the one-probe-at-a-time analysis it replaced
(``tests/analysis_reference.py``, the code of commit d96c5ab) to rounding.

Records, fed block by block with their keyphasors to both analyzers: the simulator core at
30,000 rpm (omega_bar 10, 20 kHz, BDF at the rig's rtol: chaotic and quasi-periodic
windows) and the shipped sample run-up (``bags/sample_runup``, 10 kHz, omega_bar 1 -> 10 in
1 s: transient, quasi-periodic and chaotic windows, and onsets).

Tolerances, and why they hold on any CPU. The two paths do the same arithmetic in another
order (a batched FFT, the x spectrum from the FFT of x + i y, the fit of every probe at once
and the films' fits by linearity, another summation order in the DTFT), so each quantity
differs by a few rounding errors of the largest quantity it is computed from; numpy's FFT,
BLAS and libm differ between CPUs by the same amount, so the reference itself is only
defined to that:

* frequency grids (orders): the same expressions on the same grids, relative 1e-14;
* spectra: 1e-12 of the largest amplitude of the window's full spectrum (FFT rounding is
  ~1e-16 x log2 n of it);
* 1x amplitude 1e-12 relative, phase 1e-12 rad;
* refined peaks: the same bounded Brent steps on an objective that differs by rounding can
  end anywhere within its stopping tolerance, ``tol1 = sqrt(2.2e-16) |f| + xatol / 3`` with
  ``xatol = 1e-6 fs / n``; allowed: 4 (tol1 + xatol) in frequency (a few 1e-6 of a bin,
  1e-7 orders here), the amplitude 1e-8 relative (the peak is flat there: 1e-11) plus 1e-13
  of the record; a film amplitude is measured at the merged peak frequency, where the other
  film's or the other whirl direction's spectrum has a slope (Hann: below 2 per bin,
  relative), so it may also differ by twice the frequency tolerance in bins;
* motion types, settled flags, signs of the film whirl: equal. These are decisions on
  quantities that are far from their thresholds in these records (a tie within rounding
  would flip them on some CPU; none is within 1e-6 here).
"""
import os
import sys

import numpy as np
import pytest

from turbo_rig.analysis import live_window, spectra
from turbo_rig.ros.analyzer_core import (MERGE_WITHIN, MIN_POINTS, SKIP_FIRST, WindowAnalyzer,
                                         bearing_specs)

sys.path.insert(0, os.path.dirname(__file__))
import analysis_reference as ref  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config', 'paper_turbocharger.yaml')
BAG = os.path.join(ROOT, 'bags', 'sample_runup')


def _cores():
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    specs = bearing_specs(build_model(load_config(CONFIG)))
    kw = dict(skip_first=SKIP_FIRST, merge_within=MERGE_WITHIN)
    return (WindowAnalyzer(specs, 32, 8, 2.0, 0.02, 0.01, MIN_POINTS, 1, **kw),
            ref.ReferenceAnalyzer(specs, 32, 8, 2.0, 0.02, 0.01, MIN_POINTS, 1, **kw))


@pytest.fixture(scope='module')
def sim_record():
    """(fs, names, [(block, [(bearing, part, t, x, y)])]): 0.3 s at omega_bar 10, 20 kHz."""
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    from turbo_rig.ros.sim_core import SimCore, waveform_block, waveform_channels
    fs = 20000.0
    speed = float(build_model(load_config(CONFIG)).omega(10.0))
    core = SimCore(CONFIG, fs, speed0=speed, rtol=1e-7, atol=1e-9, method='bdf')
    core.settle(0.05)
    parts = core.parts
    names = waveform_channels(parts)
    chunks = []
    for k in range(1, 16):
        r = core.step(0.02 * k, speed, core.feed)
        assert r.status == 0, r.message
        kps = []
        for name, part in parts:
            xy = (r.journal if part == 'journal' else r.ring)[name]
            kps += [(name, part, float(r.t[i]), float(xy[i, 0]), float(xy[i, 1]))
                    for i in np.flatnonzero(r.is_rev)]
        chunks.append((waveform_block(r, parts), kps))
    return fs, names, chunks


@pytest.fixture(scope='module')
def bag_record():
    """The sample run-up's waveform blocks and keyphasors, in the order they were logged."""
    pytest.importorskip('mcap')
    pytest.importorskip('rclpy')
    from turbo_rig.ros import topics
    from turbo_rig.ros.bag import read_bag
    want = ['/rig/waveform'] + ['/rig/%s/%s/keyphasor' % (b, p) for b in
                                ('turbine', 'compressor') for p in ('journal', 'ring')]
    fs, names, chunks, kps = None, None, [], []
    for topic, _, _, m in read_bag(BAG, topics=want, decode=True):
        if topic == '/rig/waveform':
            fs, names, data = topics.parse_waveform(m)
            chunks.append((data, kps))
            kps = []
        else:
            _, b, p, _ = topic.strip('/').split('/')
            kps.append((b, p, topics.stamp_to_s(m.header.stamp), m.point.x, m.point.y))
    return fs, names, chunks


def _run(record):
    fs, names, chunks = record
    fast, slow = _cores()
    out = []
    for core in (fast, slow):
        res = []
        for data, kps in chunks:
            for b, p, t, x, y in kps:
                core.add_keyphasor(b, p, t, x, y)
            res += core.add_block(fs, names, data)
        res_end = core.finish()
        out.append((res, res_end, core))
    return fs, out


def _df_tol(fs, n, f):
    """Allowed frequency difference of a refined peak at f (module docstring)."""
    xatol = 1e-6 * fs / n
    return 4 * (np.sqrt(2.2e-16) * abs(f) + xatol / 3 + xatol)


def _same_peak(fs, n, omega, o1, a1, o2, a2, scale, at_peak=True):
    """Orders within the Brent tolerance; amplitudes to 1e-8 at the peak (flat there), or,
    measured at a frequency that is a peak of the other film or whirl direction, also to the
    window's slope (< 2 per bin) times that tolerance.
    """
    dft = _df_tol(fs, n, o2 * omega / (2 * np.pi))
    assert o1 == pytest.approx(o2, abs=dft * 2 * np.pi / omega)
    rel = 1e-8 if at_peak else 1e-8 + 2 * dft / (fs / n)
    assert a1 == pytest.approx(a2, rel=rel, abs=1e-13 * scale)


def _compare(fs, fast, slow):
    (rf, ef, cf), (rs, es, cs) = fast, slow
    assert len(rf) == len(rs) > 10
    assert cf.skips == cs.skips == []
    motions = set()
    for a, b in zip(rf, rs):
        assert (a.t_start, a.t_end, a.speed) == (b.t_start, b.t_end, b.speed)
        n = int(round((a.t_end - a.t_start) * fs)) + 1
        assert a.probes.keys() == b.probes.keys()
        for key in a.probes:
            p, q = a.probes[key], b.probes[key]
            top = np.max(q.full_amplitude)
            np.testing.assert_allclose(p.orders, q.orders, rtol=1e-14, atol=0)
            np.testing.assert_allclose(p.full_orders, q.full_orders, rtol=1e-14, atol=0)
            np.testing.assert_allclose(p.amplitude, q.amplitude, rtol=0, atol=1e-12 * top)
            np.testing.assert_allclose(p.full_amplitude, q.full_amplitude, rtol=0,
                                       atol=1e-12 * top)
            assert p.sync_amplitude == pytest.approx(q.sync_amplitude, rel=1e-12)
            assert p.sync_phase == pytest.approx(q.sync_phase, abs=1e-12)
            _same_peak(fs, n, a.speed, p.subsync_ratio, p.subsync_amplitude,
                       q.subsync_ratio, q.subsync_amplitude, top)
            assert p.motion == q.motion
            motions.add(p.motion)
        assert a.features.keys() == b.features.keys()
        for name in a.features:
            f, g = a.features[name], b.features[name]
            for attr in ('speed', 'ring_ratio', 'motion', 'k', 'n_revs', 'settled'):
                assert getattr(f, attr) == getattr(g, attr), attr
            assert f.sync_inner == pytest.approx(g.sync_inner, rel=1e-12)
            assert f.sync_outer == pytest.approx(g.sync_outer, rel=1e-12)
            assert f.drift == pytest.approx(g.drift, rel=1e-9, abs=1e-13)
            assert (len(f.inner), len(f.outer)) == (len(g.inner), len(g.outer))
            for pf, pg in zip(f.inner + f.outer, g.inner + g.outer):
                assert np.sign(pf.order) == np.sign(pg.order)
                _same_peak(fs, n, a.speed, pf.order, pf.amplitude, pg.order, pg.amplitude,
                           1.0, at_peak=False)
        assert [(bn, e.kind, e.film, e.speed) for bn, e in a.events] == \
            [(bn, e.kind, e.film, e.speed) for bn, e in b.events]
    assert [(bn, e.kind, e.film) for bn, e in ef] == [(bn, e.kind, e.film) for bn, e in es]
    return motions


def test_window_at_30000_rpm_equals_the_one_probe_at_a_time_analysis(sim_record):
    fs, (fast, slow) = _run(sim_record)
    motions = _compare(fs, fast, slow)
    assert {'quasi-periodic', 'chaotic'} <= motions


def test_window_over_the_sample_runup_equals_the_one_probe_at_a_time_analysis(bag_record):
    fs, (fast, slow) = _run(bag_record)
    motions = _compare(fs, fast, slow)
    assert len(motions) >= 3
    assert any(ev for r in fast[0] for ev in r.events)        # onsets were detected


def test_analyse_window_without_films_and_with_non_finite_angles():
    """Probes only (no floating ring) and a shaft angle with NaNs (order_phasor drops those
    samples) equal the per-probe functions.
    """
    rng = np.random.default_rng(3)
    fs, omega, n = 10000.0, 1566.0, 1300
    t = np.arange(n) / fs
    phi = omega * t + 0.3
    z = 1e-6 * np.exp(1j * phi) + 4e-7 * np.exp(0.43j * omega * t) + \
        1e-8 * (rng.normal(size=n) + 1j * rng.normal(size=n))
    phi[[5, 700]] = np.nan
    (pw,), feats = live_window.analyse_window(fs, omega, phi, [(z.real, z.imag)])
    assert feats == []
    ok = np.isfinite(phi)
    ph = spectra.synchronous_1x((z.real - z.real.mean())[ok], phi[ok])
    assert pw.sync.amplitude == pytest.approx(ph.amplitude, rel=1e-12)
    assert pw.sync.phase_lag == pytest.approx(ph.phase_lag, abs=1e-12)
    assert pw.sync.revolutions == ph.revolutions
    pk = ref.dominant_subsynchronous(z, fs, omega)
    _same_peak(fs, n, omega, pw.subsync.order, pw.subsync.amplitude, pk.order, pk.amplitude,
               1e-6)
    assert pw.subsync.order == pytest.approx(0.43, abs=1e-3)
    sp = ref.amplitude_spectrum(z.real, fs, omega)
    keep = sp.order <= 2.0
    np.testing.assert_allclose(pw.amplitude, sp.amp[keep], rtol=0, atol=1e-18)
    with pytest.raises(ValueError):
        live_window.analyse_window(fs, omega, phi[:2], [(z.real[:2], z.imag[:2])])
