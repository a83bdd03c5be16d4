"""Onset detection on constructed feature sequences with known intervals and films."""
import numpy as np
import pytest

from turbo_rig.analysis import onsets as on

RHO = 0.6            # ring speed ratio: linear inner whirl 0.8x, outer whirl 0.3x


def sweep():
    """
    Speeds 1.0..10.0 (step 0.1).

    Inner-film period doubling (0.5x) on [4.0, 5.0] with a single dropped point at 4.5; a noisy
    one-point blip at 2.5; sub-threshold-on amplitude (between off and on) at 3.8-3.9 and 5.1;
    outer-film whirl 0.3x from 9.0 to the end.
    """
    feats = []
    for s in np.round(np.arange(1.0, 10.01, 0.1), 10):
        f = on.SpeedFeatures(speed=float(s), sync_inner=0.2, sync_outer=0.1, ring_ratio=RHO)
        if s == 2.5:
            f.inner = [on.FilmPeak(0.41, 0.05)]
        if s in (3.8, 3.9, 5.1):
            f.inner = [on.FilmPeak(0.5, 0.015)]
        if 4.0 <= s <= 5.0 and s != 4.5:
            f.inner = [on.FilmPeak(0.5, 0.1 + 0.05 * (s - 4))]
            f.outer = [on.FilmPeak(0.5, 0.02)]         # transmitted through the ring
            f.motion, f.k = 'period-k', 2
        if s >= 9.0:
            f.outer = [on.FilmPeak(0.30 + 0.01 * (s - 9), 0.08)]
            f.inner = [on.FilmPeak(0.30 + 0.01 * (s - 9), 0.03)]
            f.motion = 'quasi-periodic'
        feats.append(f)
    return feats


def test_batch_intervals_blip_gap_and_hysteresis():
    # a settled sweep's stable speed splits an interval (max_gap 0 by default) ...
    res = on.find_onsets(sweep())
    assert [(iv.start, iv.end) for iv in res.inner] == [(4.0, 4.4), (4.6, pytest.approx(5.1))]
    # ... a dropped point of noisy records is bridged with max_gap = 1
    res = on.find_onsets(sweep(), max_gap=1)
    assert len(res.inner) == 1 and len(res.outer) == 1
    iv = res.inner[0]
    # 5.1 (amplitude between off and on) keeps the film unstable once it is unstable, but
    # 3.8-3.9 (same amplitude) do not start it: hysteresis
    assert (iv.start, iv.end) == (pytest.approx(4.0), pytest.approx(5.1))
    assert (iv.before, iv.after) == (pytest.approx(3.9), pytest.approx(5.2))
    assert iv.start_ratio == pytest.approx(0.5) and iv.period_doubling
    assert iv.consistent_linear is False          # 0.5x is not the linear 0.8x: flagged
    assert iv.motions == ['period-k'] and not iv.open_end
    ov = res.outer[0]
    assert ov.start == pytest.approx(9.0) and ov.end == pytest.approx(10.0) and ov.open_end
    assert ov.start_ratio == pytest.approx(0.30) and ov.consistent_linear is True
    assert np.isnan(ov.after) and ov.before == pytest.approx(8.9)


def test_single_point_never_makes_an_interval():
    feats = sweep()
    for f in feats:
        if f.speed >= 3.0:
            f.inner, f.outer = [], []
    res = on.find_onsets(feats)
    assert res.inner == [] and res.outer == []
    # the same blip with min_points=1 does make one: the rule is what removes it
    res1 = on.find_onsets(feats, min_points=1)
    assert len(res1.inner) == 1 and res1.inner[0].start == pytest.approx(2.5)


def _stream(det, feats):
    events = []
    for f in feats:
        events += det.update(f.speed, f)
    events += det.finish()
    return [(e.film, e.kind, round(e.speed, 6), round(e.confirmed_at, 6)) for e in events], \
        events


def test_streaming_events_and_their_confirmation_speeds():
    # spectral evidence only: a start is certain one speed later (min_points = 2)
    det = on.OnsetDetector()                      # live default: confirm_by_motion=False
    got, events = _stream(det, sweep())
    assert got == [('inner', 'start', 4.0, 4.1), ('inner', 'end', 5.1, 5.3),
                   ('outer', 'start', 9.0, 9.1), ('outer', 'end', 10.0, 10.0)]
    assert events[0].whirl_ratio == pytest.approx(0.5)
    assert det.intervals['inner'][0].end == pytest.approx(5.1)
    # with the motion type (period-2, quasi-periodic) as a second witness: certain at once
    got, _ = _stream(on.OnsetDetector(confirm_by_motion=True), sweep())
    assert got[0] == ('inner', 'start', 4.0, 4.0) and got[2] == ('outer', 'start', 9.0, 9.0)


def test_single_speed_confirmed_by_motion_type():
    feats = [on.SpeedFeatures(float(s)) for s in np.arange(1.0, 6.01, 0.5)]
    feats[4].inner = [on.FilmPeak(0.5, 0.25)]         # 3.0: period-2, one sweep point
    feats[4].motion = 'period-k'
    (iv,) = on.find_onsets(feats).inner
    assert (iv.start, iv.end, iv.n_points) == (3.0, 3.0, 1)
    feats[4].motion = 'period-1'                      # the spectrum alone: not enough
    assert on.find_onsets(feats).inner == []


def test_run_down_keeps_sweep_order():
    feats = sweep()[::-1]
    res = on.find_onsets(feats, sort=False, max_gap=1)
    assert res.outer[0].start == pytest.approx(10.0) and res.outer[0].end == pytest.approx(9.0)
    # hysteresis works in sweep order: now 5.1 does not start it, 3.9-3.8 keep it going
    assert res.inner[0].start == pytest.approx(5.0) and res.inner[0].end == pytest.approx(3.8)


def test_film_identification_by_relative_motion_not_by_band():
    # 0.3x (the outer film's linear band) carried by the journal-ring motion: inner film
    f = on.SpeedFeatures(5.0, inner=[on.FilmPeak(0.3, 0.12)], outer=[on.FilmPeak(0.3, 0.02)],
                         ring_ratio=RHO)
    (c,) = on.assign_components(f)
    assert (c.film, c.by) == ('inner', 'amplitude')
    # 0.78x (the inner band) carried by the ring: outer film
    f = on.SpeedFeatures(5.0, inner=[on.FilmPeak(0.78, 0.02)], outer=[on.FilmPeak(0.782, 0.1)],
                         ring_ratio=RHO)
    (c,) = on.assign_components(f)
    assert (c.film, c.amp_inner, c.amp_outer) == ('outer', 0.02, 0.1)
    # comparable amplitudes: the frequency decides (0.78 near (1+rho)/2 = 0.8 -> inner)
    f = on.SpeedFeatures(5.0, inner=[on.FilmPeak(0.78, 0.05)], outer=[on.FilmPeak(0.78, 0.045)],
                         ring_ratio=RHO)
    (c,) = on.assign_components(f)
    assert (c.film, c.by) == ('inner', 'frequency')
    # two components at once: 0.5x inner and 0.3x outer
    f = on.SpeedFeatures(5.0, inner=[on.FilmPeak(0.5, 0.1), on.FilmPeak(0.3, 0.01)],
                         outer=[on.FilmPeak(0.3, 0.07), on.FilmPeak(0.5, 0.01)], ring_ratio=RHO)
    comps = sorted(on.assign_components(f), key=lambda c: c.order)
    assert [(c.order, c.film) for c in comps] == [(0.3, 'outer'), (0.5, 'inner')]
    assert comps[1].period_doubling


def test_combination_frequencies_are_not_a_second_instability():
    # outer-film whirl at 0.192x with its intermodulation products 1 - q (0.808),
    # 2q (0.384) and 1 - 2q (0.616): all belong to the outer film
    f = on.SpeedFeatures(7.5, ring_ratio=0.372,
                         inner=[on.FilmPeak(0.192, 0.030), on.FilmPeak(0.808, 0.033),
                                on.FilmPeak(0.384, 0.005), on.FilmPeak(0.616, 0.007)],
                         outer=[on.FilmPeak(0.192, 0.120), on.FilmPeak(0.808, 0.015),
                                on.FilmPeak(0.384, 0.013), on.FilmPeak(0.616, 0.005)])
    comps = on.assign_components(f)
    assert comps[0].order == 0.192 and comps[0].film == 'outer' and comps[0].independent
    assert all(c.by == 'combination' and c.parent == 0.192 and c.film == 'outer'
               for c in comps[1:])
    feats = [f] + [on.SpeedFeatures(s, ring_ratio=0.372, inner=list(f.inner),
                                    outer=list(f.outer)) for s in (8.0, 8.5)]
    res = on.find_onsets(feats)
    assert res.inner == [] and len(res.outer) == 1
    # an independent inner-film whirl next to it (0.70x, not a combination of 0.192) counts
    g = on.SpeedFeatures(5.0, inner=[on.FilmPeak(0.25, 0.03), on.FilmPeak(0.70, 0.04)],
                         outer=[on.FilmPeak(0.25, 0.12), on.FilmPeak(0.70, 0.005)])
    films = {c.order: (c.film, c.independent) for c in on.assign_components(g)}
    assert films == {0.25: ('outer', True), 0.70: ('inner', True)}


def test_features_from_synthetic_orbits():
    ci, co = 20e-6, 80e-6
    omega, fs = 2 * np.pi * 100.0, 100.0 * 64
    t = np.arange(64 * 80) / fs
    th = omega * t
    # ring: 1x circle, a weak 0.5x circle and a 0.3x ellipse (a = 0.04, b = 0.01, forward)
    ring = np.column_stack([0.2 * np.cos(th) + 0.01 * np.cos(0.5 * th) + 0.04 * np.cos(0.3 * th),
                            -0.3 + 0.2 * np.sin(th) + 0.01 * np.sin(0.5 * th)
                            + 0.01 * np.sin(0.3 * th)]) * co
    # journal relative to ring: 1x ellipse (semi-axes 0.1, 0.05), strong 0.5x circle
    rel = np.column_stack([0.1 * np.cos(th) + 0.15 * np.cos(0.5 * th),
                           -0.5 + 0.05 * np.sin(th) + 0.15 * np.sin(0.5 * th)]) * ci
    f = on.features_from_orbits(5.0, omega, fs, ring + rel, ring, ci, co, ring_ratio=RHO)
    # the same frequency list in both films, each film's amplitude measured at each one
    assert [abs(p.order) for p in f.inner] == pytest.approx([0.5, 0.3], abs=1e-3)
    assert [abs(p.order) for p in f.outer] == pytest.approx([0.5, 0.3], abs=1e-3)
    assert f.inner[0].order > 0 and f.inner[0].amplitude == pytest.approx(0.15, rel=1e-2)
    assert f.outer[0].amplitude == pytest.approx(0.01, rel=3e-2)
    assert f.outer[1].amplitude == pytest.approx(0.04, rel=1e-2)   # semi-major of the ellipse
    assert f.inner[1].amplitude < 1e-3
    assert f.sync_inner == pytest.approx(0.1, rel=1e-6)             # semi-major of 1x ellipse
    assert f.sync_outer == pytest.approx(0.2, rel=1e-6)
    comps = {round(abs(c.order), 2): c.film for c in on.assign_components(f)}
    assert comps == {0.5: 'inner', 0.3: 'outer'}


def test_linear_whirl_ratios():
    assert on.linear_whirl_ratio('inner', 0.372) == pytest.approx(0.686)
    assert on.linear_whirl_ratio('outer', 0.372) == pytest.approx(0.186)
    with pytest.raises(ValueError):
        on.OnsetDetector(on=0.01, off=0.02)


def test_floquet_crossings_closed_form():
    from turbo_rig.analysis import floquet_onsets as fo
    p = np.linspace(0.0, 10.0, 41)
    mus = []
    for x in p:
        pd = -np.exp(0.2 * (x - 3.0)) * np.exp(-0.5 * max(x - 4.0, 0) ** 2)   # PD in, PD out
        ns = 0.9 * np.exp(0.1 * (x - 5.0)) * np.exp(2j * np.pi * 0.3)       # NS at 6.0536
        mus.append(np.array([pd, ns, np.conj(ns), 0.1, 1.0 + 0j]))
    cr = fo.stability_crossings(p, mus, exclude_trivial=True)
    kinds = [(c.kind, c.direction) for c in cr]
    assert kinds[0] == ('period-doubling', 'loss')
    assert cr[0].param == pytest.approx(3.0, abs=1e-12) and cr[0].whirl_ratio == 0.5
    assert kinds[1] == ('period-doubling', 'gain')
    # gain: 0.2 (x-3) = 0.5 (x-4)^2 -> x = 4.2 + sqrt(0.44); log|mu| is quadratic here, so
    # linear interpolation on the 0.25 grid is off by at most h^2/8 * |g''| / |g'| ~ 0.02
    assert cr[1].param == pytest.approx(4.2 + np.sqrt(0.44), abs=0.02)
    assert kinds[2] == ('neimark-sacker', 'loss')
    assert cr[2].param == pytest.approx(5.0 - 10 * np.log(0.9), abs=1e-9)
    assert cr[2].whirl_ratio == pytest.approx(0.3)
    iv = fo.unstable_intervals(p, mus, exclude_trivial=True)
    assert [(i['start_kind'], i['end_kind']) for i in iv] == [('period-doubling',
                                                               'period-doubling'),
                                                              ('neimark-sacker', None)]
    assert iv[1]['end'] == 10.0
    assert fo.film_of_mode([0.3, 0.3j], [0.05, 0.05j])[0] == 'inner'
    assert fo.film_of_mode([0.01], [0.2j]) == ('outer', pytest.approx(0.05))


def synthetic_record(s, ci=20e-6, co=80e-6):
    """
    Build a synthetic steady record.

    Steady record at speed s (time unit 1/s-scaled): inner-film 0.5x on [3, 4], outer-film
    quasi-periodic whirl at the golden order 0.382 from 5.25 on.
    """
    from turbo_rig.analysis.sweep import SpeedRecord
    q = (3 - np.sqrt(5)) / 2
    omega, m, nrev = s, 64, 64
    fs = m * omega / (2 * np.pi)
    th = 2 * np.pi * np.arange(m * nrev) / m
    ring = 0.2 * np.exp(1j * th) - 0.3j
    rel = 0.1 * np.exp(1j * th) - 0.5j
    if 3.0 <= s <= 4.0:
        rel = rel + 0.15 * np.exp(0.5j * th)
        ring = ring + 0.01 * np.exp(0.5j * th)
    if s >= 5.25:
        ring = ring + 0.1 * np.exp(1j * q * th)
        rel = rel + 0.02 * np.exp(1j * q * th)
    jz = ring * co + rel * ci
    jxy = np.column_stack([jz.real, jz.imag])
    rxy = np.column_stack([(ring * co).real, (ring * co).imag])
    return SpeedRecord(s, omega, fs, jxy, jxy[::m], rxy, ring_ratio=0.6)


def test_analyse_sweep_end_to_end_on_synthetic_records():
    from turbo_rig.analysis.sweep import analyse_sweep
    speeds = np.arange(1.0, 6.01, 0.25)
    res = analyse_sweep([synthetic_record(s) for s in speeds[::-1]], 20e-6, 80e-6)
    assert np.allclose(res.speeds, speeds)
    kinds = {s: (m.kind, m.k) for s, m in zip(res.speeds, res.motions)}
    assert kinds[2.0] == ('period-1', 1)
    assert kinds[3.5] == ('period-k', 2)
    assert kinds[5.5][0] == 'quasi-periodic'
    (iv,) = res.onsets.inner
    assert (iv.start, iv.end, iv.start_ratio) == (3.0, 4.0, pytest.approx(0.5, abs=1e-3))
    assert iv.motions == ['period-k']
    (ov,) = res.onsets.outer
    assert (ov.start, ov.end, ov.open_end) == (5.25, 6.0, True)
    assert ov.start_ratio == pytest.approx((3 - np.sqrt(5)) / 2, abs=1e-3)
    assert res.waterfall.amp.shape[0] == speeds.size
    assert len(res.bifurcation) == speeds.size and res.bifurcation[10].shape == (64,)


# ---------------------------------------------------------------- issue 10: the artefacts
def feats_grid(lo=1.0, hi=10.0, step=0.25, **kw):
    """Quiet settled features on a speed grid (the paper's 0.25 step)."""
    return [on.SpeedFeatures(float(s), ring_ratio=0.372, n_revs=128, settled=True, **kw)
            for s in np.round(np.arange(lo, hi + 1e-9, step), 9)]


def at(feats, s):
    return next(f for f in feats if abs(f.speed - s) < 1e-9)


def test_every_interval_is_listed_in_rows_json_and_lines():
    import json
    feats = feats_grid()
    for s in (2.0, 2.25, 2.5, 6.0, 6.25):                 # two inner-film 0.5x windows
        at(feats, s).inner = [on.FilmPeak(0.5, 0.08)]
        at(feats, s).motion, at(feats, s).k = 'period-k', 2
    for f in feats:
        if f.speed >= 5.0:                                # e = 0.25: a 0.29x whirl 5..10
            f.outer = [on.FilmPeak(0.29, 0.2)]
            f.motion = 'quasi-periodic'
    res = on.find_onsets(feats)
    assert [(iv.start, iv.end) for iv in res.inner] == [(2.0, 2.5), (6.0, 6.25)]
    assert [(iv.start, iv.end, iv.open_end) for iv in res.outer] == [(5.0, 10.0, True)]
    rows = res.rows(label='e = 0.25')
    assert [(r['label'], r['film'], r['index'], r['start']) for r in rows] == [
        ('e = 0.25', 'inner', 1, 2.0), ('e = 0.25', 'inner', 2, 6.0),
        ('e = 0.25', 'outer', 1, 5.0)]
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    assert len(d['inner']) == 2 and d['outer'][0]['start_ratio'] == pytest.approx(0.29)
    assert d['outer'][0]['after'] is None                 # nan -> null, valid JSON
    lines = res.lines()
    assert len(lines) == 3 and 'inner film unstable omega_bar 6 .. 6.25' in lines[1]
    assert 'open' in lines[2]


def test_period_doubling_family_stays_with_the_film_of_its_0p5x_line():
    # omega_bar 5, e = 0.2: inner-film period-2 orbit (0.5x, inner 3x outer) whose 0.25x
    # side component (period 4) is carried 2x more by the ring: it was filed as an outer
    # onset by the outer/inner ratio alone
    f = on.SpeedFeatures(5.0, ring_ratio=0.372, n_revs=128, settled=True,
                         inner=[on.FilmPeak(0.5, 0.15), on.FilmPeak(0.25, 0.025),
                                on.FilmPeak(0.75, 0.01)],
                         outer=[on.FilmPeak(0.5, 0.05), on.FilmPeak(0.25, 0.05),
                                on.FilmPeak(0.75, 0.004)])
    comps = {abs(c.order): c for c in on.assign_components(f)}
    assert comps[0.5].film == 'inner' and comps[0.5].independent
    for q in (0.25, 0.75):
        assert (comps[q].film, comps[q].by, comps[q].parent) == ('inner', 'family', 0.5)
    # 0.5 +- delta sidebands (torus born from the period-2 orbit) and their delta tone
    g = on.SpeedFeatures(5.0, ring_ratio=0.372, n_revs=128,
                         inner=[on.FilmPeak(0.5, 0.15), on.FilmPeak(0.43, 0.01),
                                on.FilmPeak(0.57, 0.01), on.FilmPeak(0.07, 0.004)],
                         outer=[on.FilmPeak(0.5, 0.04), on.FilmPeak(0.43, 0.03),
                                on.FilmPeak(0.57, 0.025), on.FilmPeak(0.07, 0.03)])
    comps = {abs(c.order): c for c in on.assign_components(g)}
    assert all(comps[q].film == 'inner' and comps[q].by == 'family'
               for q in (0.43, 0.57, 0.07))
    # a sweep over such records has an inner interval and no outer one
    feats = feats_grid(4.0, 6.0)
    for x in feats:
        if 4.75 <= x.speed <= 5.5:
            x.inner, x.outer, x.motion, x.k = list(f.inner), list(f.outer), 'period-k', 4
    res = on.find_onsets(feats)
    assert res.outer == [] and [(iv.start, iv.end) for iv in res.inner] == [(4.75, 5.5)]
    # without the 0.5x line the same 0.25x line is an outer-film line of its own: the
    # family is what moves it, not a blanket rule on 0.25x
    h = on.SpeedFeatures(5.0, inner=[on.FilmPeak(0.25, 0.025)], outer=[on.FilmPeak(0.25, 0.05)])
    (c,) = on.assign_components(h)
    assert (c.film, c.by, c.independent) == ('outer', 'amplitude', True)
    # an independent outer whirl beside a period-2 orbit is not family: 0.3 is no m/8, and
    # its mirror 0.7 is a 1 - q tone of it, not a sideband pair weaker than 0.5x
    k = on.SpeedFeatures(5.0, ring_ratio=0.372, n_revs=128,
                         inner=[on.FilmPeak(0.5, 0.1), on.FilmPeak(0.3, 0.02),
                                on.FilmPeak(0.7, 0.01)],
                         outer=[on.FilmPeak(0.5, 0.02), on.FilmPeak(0.3, 0.2),
                                on.FilmPeak(0.7, 0.02)])
    comps = {abs(c.order): c for c in on.assign_components(k)}
    assert (comps[0.3].film, comps[0.3].independent) == ('outer', True)
    assert comps[0.7].by == 'combination' and comps[0.7].parent == 0.3


def test_combination_tolerance_scales_with_frequency_resolution():
    # e = 0.1 and 0.15, omega_bar 8.5: outer whirl q = 0.187 and an inner line 0.02 off its
    # 1 - 2q tone (0.626): within the 1/32-order resolution of a 32-revolution record, so
    # the same line; at 128 revolutions (resolution 0.0078) 0.02 is a different frequency
    def rec(n_revs):
        return on.SpeedFeatures(8.5, ring_ratio=0.372, n_revs=n_revs, settled=True,
                                inner=[on.FilmPeak(0.187, 0.03), on.FilmPeak(0.646, 0.045)],
                                outer=[on.FilmPeak(0.187, 0.15), on.FilmPeak(0.646, 0.004)])
    assert on.resolution_tolerance(32) == pytest.approx(1 / 32)
    assert on.resolution_tolerance(0) == 0.003 and on.resolution_tolerance(1000) == 0.003
    tone = {abs(c.order): c for c in on.assign_components(rec(32))}[0.646]
    assert (tone.by, tone.parent, tone.film) == ('combination', 0.187, 'outer')
    tone = {abs(c.order): c for c in on.assign_components(rec(128))}[0.646]
    assert (tone.by, tone.film, tone.independent) == ('amplitude', 'inner', True)
    # old fixed 0.003: the 32-rev tone was an inner-film line -> the "inner 8.5-8.5" onset
    feats = feats_grid(8.0, 9.0)
    for f in feats:
        g = rec(32)
        f.inner, f.outer, f.n_revs, f.motion = g.inner, g.outer, 32, 'quasi-periodic'
    res = on.find_onsets(feats)
    assert res.inner == [] and len(res.outer) == 1


def test_one_speed_alone_needs_more_than_the_motion_type():
    base = dict(ring_ratio=0.372, n_revs=128, settled=True, motion='period-k', k=2)

    def one(**kw):
        feats = feats_grid(2.0, 5.0)
        f = at(feats, 3.5)
        for key, v in dict(base, **kw).items():
            setattr(f, key, v)
        return on.find_onsets(feats)
    strong = dict(inner=[on.FilmPeak(0.5, 0.02)], outer=[on.FilmPeak(0.5, 0.1)])
    (iv,) = one(**strong).outer
    assert (iv.start, iv.end, iv.n_points, iv.evidence) == (3.5, 3.5, 1, 'single')
    # an ordinary line whose film rests on a borderline amplitude ratio (1.502) at one speed
    qp = dict(motion='quasi-periodic', k=0)
    assert one(inner=[on.FilmPeak(0.29, 0.1)], outer=[on.FilmPeak(0.29, 0.1502)],
               **qp).outer == []
    assert len(one(inner=[on.FilmPeak(0.29, 0.02)], outer=[on.FilmPeak(0.29, 0.1)],
                   **qp).outer) == 1                                 # a clear film: kept
    # a line just over the on threshold (0.021 < 2 * 0.02): motion type alone would decide
    assert one(inner=[on.FilmPeak(0.5, 0.002)], outer=[on.FilmPeak(0.5, 0.021)]).outer == []
    # a period-1 motion, or an unsettled record, does not confirm a single speed
    assert one(motion='period-1', **strong).outer == []
    assert one(settled=False, **strong).outer == []
    # a period-2 motion does not confirm an incommensurate 0.3x line
    assert one(inner=[on.FilmPeak(0.3, 0.01)], outer=[on.FilmPeak(0.3, 0.1)]).outer == []


def test_period2_orbit_keeps_its_film_when_the_ratio_crosses_the_dominance_factor():
    # e = 0.25, "outer 3.50-3.50". Recorded (settled up sweep, 200 + 128 revs): the period-2
    # orbit born at 2.25 goes on to 4.5; at 3.5 the ring's 0.5x is 0.431 C_o against 0.287
    # C_i (ratio 1.502), and the ratio alone filed that one speed as an outer-film onset.
    # The 0.5x line continues the same orbit: inner film, one interval
    feats = feats_grid(2.0, 4.5)
    for s, ai, ao in ((2.25, 0.427, 0.352), (2.5, 0.411, 0.360), (2.75, 0.356, 0.308),
                      (3.0, 0.261, 0.217), (3.25, 0.146, 0.177), (3.5, 0.287, 0.431),
                      (3.75, 0.363, 0.541)):
        f = at(feats, s)
        f.inner, f.outer, f.motion, f.k = [on.FilmPeak(0.5, ai)], [on.FilmPeak(0.5, ao)], \
            'period-k', 2
    res = on.find_onsets(feats)
    assert res.outer == [] and [(iv.start, iv.end) for iv in res.inner] == [(2.25, 3.75)]
    c = res.components[6][0]                                          # omega_bar 3.5
    assert (c.film, c.by, c.order) == ('inner', 'continuity', 0.5)
    # alone (no period-2 orbit at the speed before) the 0.5x line is filed by its ratio,
    # and the one speed is then kept as a period doubling (exact 0.5x, period-2, strong)
    at(feats, 3.25).inner, at(feats, 3.25).outer, at(feats, 3.25).motion = [], [], 'period-1'
    res = on.find_onsets(feats)
    c = res.components[6][0]
    assert (c.film, c.by) == ('outer', 'amplitude')
    assert [(iv.start, iv.end) for iv in res.inner] == [(2.25, 3.0)]


def test_narrow_genuine_period2_window_is_kept():
    # 90 deg phase difference: a period-2 window only 0.4 wide. On the 0.25 grid it holds
    # one speed ([5.3, 5.7] -> 5.5) or two ([5.1, 5.5] -> 5.25, 5.5): kept both ways
    for lo, hi, want in ((5.3, 5.7, (5.5, 5.5, 1)), (5.1, 5.5, (5.25, 5.5, 2))):
        feats = feats_grid(4.0, 7.0)
        for f in feats:
            if lo <= f.speed <= hi:
                f.inner, f.outer = [on.FilmPeak(0.5, 0.12)], [on.FilmPeak(0.5, 0.03)]
                f.motion, f.k = 'period-k', 2
        (iv,) = on.find_onsets(feats).inner
        assert (iv.start, iv.end, iv.n_points) == want and iv.period_doubling
        assert (iv.before, iv.after) == (want[0] - 0.25, want[1] + 0.25)
    # recorded: paper rotor, e = 0.2 both wheels, 90 deg, up sweep, settled 200 + 128 revs:
    # period-2 at 2.75 (0.5x of 0.004, just past the period doubling) and 3.0 (0.131 C_i,
    # 0.086 C_o: ratio 1.52, no clear film), period-1 at 2.5 and 3.25. One strong speed
    feats = feats_grid(2.0, 3.75)
    for s, ai, ao in ((2.75, 0.004, 0.003), (3.0, 0.131, 0.086)):
        f = at(feats, s)
        f.inner, f.outer, f.motion, f.k = [on.FilmPeak(0.5, ai)], [on.FilmPeak(0.5, ao)], \
            'period-k', 2
    (iv,) = on.find_onsets(feats).inner
    assert (iv.start, iv.end, iv.n_points, iv.evidence) == (3.0, 3.0, 1, 'single')
    assert on.find_onsets(feats).outer == []


def test_unsettled_records_make_no_interval_and_are_listed():
    # e = 0.15, "outer from 7.0": the decaying transient of a cold restart, just over 0.02
    feats = feats_grid(6.0, 10.0)
    for f in feats:
        if f.speed >= 7.0:
            f.outer, f.settled, f.drift = [on.FilmPeak(0.19, 0.021)], False, 0.006
            f.motion = 'quasi-periodic'
    res = on.find_onsets(feats)
    assert res.outer == [] and res.unsettled[0] == 7.0 and len(res.unsettled) == 13
    # the same records taken at face value (require_settled=False) make the artefact
    assert on.find_onsets(feats, require_settled=False).outer[0].start == 7.0


def _record(ci, co, nrev, lines, m=64):
    """(journal, ring) positions (m) of a record of nrev revolutions: 1x orbits and the
    given subsynchronous lines [(order, inner amp, outer amp, decay per rev)].
    """
    th = 2 * np.pi * np.arange(m * nrev) / m
    ring = 0.2 * np.exp(1j * th) - 0.3j
    rel = 0.1 * np.exp(1j * th) - 0.5j
    for q, ai, ao, lam in lines:
        env = np.exp(-lam * th / (2 * np.pi))
        rel = rel + ai * env * np.exp(1j * q * th)
        ring = ring + ao * env * np.exp(1j * q * th)
    jz, rz = ring * co + rel * ci, ring * co
    return np.column_stack([jz.real, jz.imag]), np.column_stack([rz.real, rz.imag])


def test_settled_test_on_records_of_known_lines():
    ci, co, omega = 20e-6, 80e-6, 1.0
    fs = 64 * omega / (2 * np.pi)
    # a steady 0.19x outer whirl of 0.03: settled (the halves differ by round-off only)
    j, r = _record(ci, co, 128, [(0.19, 0.005, 0.03, 0.0)])
    f = on.features_from_orbits(7.0, omega, fs, j, r, ci, co)
    assert f.settled is True and f.drift < 1e-3 and f.n_revs == pytest.approx(128)
    # the same whirl decaying by 0.5 % per revolution (0.03 -> 0.016 over the record,
    # still above 0.02 on average in the first half): unsettled, drift = the halves'
    # RMS difference, computed in closed form for exp(-lam n) over each half
    lam = 0.005
    j, r = _record(ci, co, 128, [(0.19, 0.005, 0.03, lam)])
    f = on.features_from_orbits(7.0, omega, fs, j, r, ci, co)

    def a(n0):
        return 0.03 * np.sqrt(np.mean(np.exp(-2 * lam * (n0 + np.arange(64 * 64) / 64))))
    assert f.settled is False
    assert f.drift == pytest.approx(a(0) - a(64), rel=0.05)
    # a period-2 record (the narrow window) is settled
    j, r = _record(ci, co, 128, [(0.5, 0.12, 0.03, 0.0)])
    assert on.features_from_orbits(5.5, omega, fs, j, r, ci, co).settled is True


def test_streaming_api_for_the_live_analyzer():
    # live windows of a run-up: a start-up transient (first 3 windows loud), then an
    # inner-film whirl seen in 7 windows, one dropped after its confirmation, on two
    # bearings
    def window(s, loud):
        f = on.SpeedFeatures(s, ring_ratio=0.4)
        if loud:
            f.inner = [on.FilmPeak(0.94, 0.05)]
        return f
    speeds = 600.0 + 10.0 * np.arange(30)
    loud = lambda i: i < 3 or 10 <= i <= 16 and i != 14       # noqa: E731
    bo = on.BearingOnsets(['turbine', 'compressor'], min_points=3, skip_first=3,
                          max_gap=1)
    events = []
    for i, s in enumerate(speeds):
        for b in ('turbine', 'compressor'):
            events += [(b, e.kind, e.speed, e.confirmed_at)
                       for e in bo.update(b, s, window(s, loud(i)))]
    events += [(b, e.kind, e.speed, e.confirmed_at) for b, e in bo.finish()]
    # the start-up windows make nothing; the whirl is one interval per bearing (the dropped
    # window is bridged), confirmed at the third window, ended after two quiet windows
    assert events == [(b, 'start', 700.0, 720.0) for b in ('turbine', 'compressor')] + \
        [(b, 'end', 760.0, 780.0) for b in ('turbine', 'compressor')]
    lines = bo.lines(unit='rad/s')
    assert len(lines) == 2 and lines[0].startswith('turbine: inner film unstable rad/s 700')
    assert bo.results()['turbine'].skipped == [600.0, 610.0, 620.0]
    # without the start-up rule the transient would be an onset at 600 rad/s
    det = on.OnsetDetector(min_points=3)
    for i, s in enumerate(speeds):
        det.update(s, window(s, loud(i)))
    det.finish()
    assert det.intervals['inner'][0].start == 600.0
    # intervals whose gap (680 -> 710 rad/s) is within merge_within are one line
    for within, want in ((30.0, [(650.0, 740.0, 8)]),
                         (25.0, [(650.0, 680.0, 4), (710.0, 740.0, 4)])):
        det = on.OnsetDetector(min_points=2, max_gap=0, merge_within=within)
        for i, s in enumerate(speeds):
            det.update(s, window(s, 5 <= i <= 8 or 11 <= i <= 14))
        det.finish()
        assert [(iv.start, iv.end, iv.n_points) for iv in det.intervals['inner']] == want


def test_fundamental_owns_its_tones_even_where_a_tone_is_stronger():
    # recorded: paper rotor, e = 0.2 both wheels, up sweep at omega_bar 5.5 (128 revs).
    # The outer whirl q = 0.2537 (ring 0.059, journal-ring 0.020) with its tones 2q = 0.5086,
    # 1 - 2q = 0.4915 and 1 - q = 0.7459. Both 0.49/0.51 tones are 5x the fundamental in the
    # inner film and comparable in both films, so "a weaker line belongs to the stronger"
    # made 0.4915 an inner-film whirl and stretched the inner interval to 5.5
    f = on.SpeedFeatures(5.5, ring_ratio=0.372, n_revs=128.0, settled=True,
                         inner=[on.FilmPeak(0.5086, 0.0985), on.FilmPeak(0.4915, 0.0928),
                                on.FilmPeak(0.2537, 0.0201), on.FilmPeak(0.7459, 0.0292)],
                         outer=[on.FilmPeak(0.5086, 0.0932), on.FilmPeak(0.4915, 0.1021),
                                on.FilmPeak(0.2537, 0.0588), on.FilmPeak(0.7459, 0.0053)])
    comps = {abs(c.order): c for c in on.assign_components(f)}
    assert comps[0.2537].independent and comps[0.2537].film == 'outer'
    for q in (0.5086, 0.4915, 0.7459):
        assert (comps[q].by, comps[q].parent, comps[q].film) == ('combination', 0.2537,
                                                                 'outer')
    # a line too weak to be the source (< 0.25 of the tone) does not adopt a strong line
    g = on.SpeedFeatures(5.5, n_revs=128.0, inner=[on.FilmPeak(0.4, 0.2)],
                         outer=[on.FilmPeak(0.2, 0.01), on.FilmPeak(0.6, 0.005)])
    comps = {abs(c.order): c for c in on.assign_components(g)}
    assert comps[0.4].independent and comps[0.4].film == 'inner'
