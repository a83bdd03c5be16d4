"""The analyzer's windowing never raises on lost, short, empty or malformed input: it skips
with a recorded reason and restarts (issue 13: it died on a gap after 116 blocks).

Synthetic records (no integration): constant speed, so phi = omega t exactly and the number
of windows of a gap-free stretch is known in closed form.
"""
import numpy as np
import pytest

from turbo_rig.ros import analyzer_core
from turbo_rig.ros.analyzer_core import BearingSpec, WindowAnalyzer

FS, OMEGA, W, S, BLOCK = 10000.0, 1566.0, 8, 4, 200
BEARINGS = [BearingSpec('turbine', 2.0e-5, 8.0e-5, True),
            BearingSpec('compressor', 2.0e-5, 8.0e-5, True)]
NAMES = ['t[s]', 'phi[rad]', 'speed[rad/s]']
for _b in ('turbine', 'compressor'):
    NAMES += ['%s/journal/x[m]' % _b, '%s/journal/y[m]' % _b, '%s/ring/x[m]' % _b,
              '%s/ring/y[m]' % _b, '%s/ring/spin[rad/s]' % _b]


def record(n):
    """n samples: 1x unbalance orbit plus a 0.45x forward whirl (m), ring at 0.3 x speed."""
    t = np.arange(n) / FS
    phi = OMEGA * t
    cols = [t, phi, np.full(n, OMEGA)]
    for a in (1.0e-6, 1.5e-6):
        z = a * np.exp(1j * phi) + 2 * a * np.exp(0.45j * phi)
        cols += [z.real, z.imag, 0.5 * z.real, 0.5 * z.imag, np.full(n, 0.3 * OMEGA)]
    return np.column_stack(cols)


def n_windows(phi_span):
    """Windows of a contiguous stretch whose shaft angle advances by phi_span (rad)."""
    return max(0, int(np.floor((phi_span - 2 * np.pi * W) / (2 * np.pi * S) + 1e-9)) + 1)


def feed(core, data):
    out = []
    for k in range(0, data.shape[0], BLOCK):
        out += core.add_block(FS, NAMES, data[k:k + BLOCK])
    return out


def test_contiguous_record_gives_every_window():
    d = record(8000)
    core = WindowAnalyzer(BEARINGS, W, S)
    res = feed(core, d)
    assert len(res) == core.windows == n_windows(d[-1, 1] - d[0, 1]) > 10
    assert core.skips == [] and core.windows_skipped == 0
    # the 0.45x whirl is found in every window (the analysis really ran)
    assert all(abs(r.probes[('turbine', 'journal')].subsync_ratio - 0.45) < 0.02 for r in res)


@pytest.mark.parametrize('ulps', [-2, 0, 2])
def test_a_sample_on_a_window_boundary_ends_that_window(ulps):
    """The last sample of a run sits on a window's end (the simulator's 8.000 s sample at
    500 rev/s): that window is analysed whichever way its angle rounded, and every window
    holds the same samples. bench_rig --duration 8 lost the last of 497 windows.
    """
    spr = 40                                   # samples per revolution, exactly
    n = spr * (W + 5 * S) + 1                  # the last sample ends window 6
    d = record(n)
    d[:, 1] = np.arange(n) * (2 * np.pi / spr)
    end = 2 * np.pi * (W + 5 * S)
    last = end
    for _ in range(abs(ulps)):
        last = np.nextafter(last, np.inf if ulps > 0 else -np.inf)
    d[-1, 1] = last
    core = WindowAnalyzer(BEARINGS, W, S)
    res = feed(core, d) + core.flush()
    assert len(res) == 6
    for j, r in enumerate(res):
        assert r.t_start == pytest.approx(j * S * spr / FS, abs=1e-12)
        assert r.t_end == pytest.approx((j * S * spr + W * spr - 1) / FS, abs=1e-12)


@pytest.mark.parametrize('lost', [(2000, 2400), (2000, 2001), (2003, 6000)])
def test_gap_is_skipped_and_windowing_restarts(lost):
    """Samples [a, b) lost upstream (blocks dropped by a full queue): before the fix this
    raised IndexError (empty window) or ValueError (record shorter than one revolution).
    """
    a, b = lost
    d = record(8000)
    kept = np.vstack([d[:a], d[b:]])
    core = WindowAnalyzer(BEARINGS, W, S)
    res = feed(core, kept)
    expect = n_windows(d[a - 1, 1] - d[0, 1]) + n_windows(d[-1, 1] - d[b, 1])
    assert len(res) == core.windows == expect
    assert len(core.skips) == 1
    sk = core.skips[0]
    assert 'gap' in sk.reason and sk.samples == b - a == core.samples_lost
    assert sk.t_start == pytest.approx(d[a - 1, 0]) and sk.t_end == pytest.approx(d[b, 0])
    # every window not completed is counted as lost: the reference run's count, minus the
    # windows made, is what the skip says (bounded: the realignment may save or lose one)
    assert abs(n_windows(d[-1, 1] - d[0, 1]) - expect - sk.windows) <= 1


def test_empty_and_short_windows_are_skipped():
    """A keyphasor glitch: phi jumps by 3 windows while time runs on -> windows with no or
    too few samples (IndexError before the fix).
    """
    d = record(6000)
    d[3000:, 1] += 2 * np.pi * 3 * W
    core = WindowAnalyzer(BEARINGS, W, S)
    res = feed(core, d)
    assert len(res) == core.windows > 0
    short = [s for s in core.skips if s.reason.startswith('short window')]
    assert len(short) >= 3 and core.windows_skipped == len(short)


def test_malformed_blocks_are_skipped():
    d = record(4000)
    core = WindowAnalyzer(BEARINGS, W, S)
    feed(core, d[:2000])
    made = core.windows
    bad_nan = d[2000:2200].copy()
    bad_nan[5, 4] = np.nan
    assert core.add_block(FS, NAMES, bad_nan) == []
    assert core.add_block(FS, NAMES, d[2200:2400, :5]) == []                 # wrong shape
    assert core.add_block(FS, NAMES[:5], d[2200:2400, :5]) == []             # channels missing
    assert core.add_block(FS, NAMES, [['x'] * len(NAMES)]) == []             # not numbers
    assert core.add_block(float('nan'), NAMES, d[2200:2400]) == []           # no sample rate
    assert core.add_block(FS, NAMES, d[:0]) == []                            # empty: nothing
    assert core.add_block(FS, NAMES, d[2400:2600]) == []
    assert core.add_block(FS, NAMES, d[:200]) == []                          # time goes back
    reasons = [s.reason for s in core.skips]
    assert len(reasons) == 6, reasons
    assert reasons[0] == 'non-finite samples in the block'
    assert reasons[1].startswith('malformed block') and reasons[3].startswith('malformed')
    assert reasons[2].startswith('block without the channels turbine/ring/x, ')
    assert reasons[5].startswith('sample time went back')
    res = feed(core, d[200:4000])          # a good stretch afterwards is analysed again
    assert len(res) == n_windows(d[-1, 1] - d[0, 1]) and core.windows > made


def test_failing_analysis_is_skipped(monkeypatch):
    def boom(*a, **k):
        raise ValueError('record shorter than one revolution')
    monkeypatch.setattr(analyzer_core, 'analyse_window', boom)
    core = WindowAnalyzer(BEARINGS, W, S)
    assert feed(core, record(3000)) == []
    assert core.windows == 0 and core.windows_skipped == len(core.skips) > 0
    assert core.skips[0].reason == ('analysis failed: ValueError: record shorter than one '
                                    'revolution')


# ---------------------------------------------------------------- keyphasors and windows
# (the main job's live verdict changed with the message timing: a window's motion type was
# classified from the keyphasors that happened to be in when its waveform block came)

def keyphasors(d):
    """Every probe's keyphasor samples (bearing, part, t, x, y) of record(n) ``d``: the
    revolutions t_k = 2 pi k / OMEGA, the orbit there in closed form.
    """
    k = np.arange(int(np.floor(d[-1, 1] / (2 * np.pi))) + 1)
    tk = 2 * np.pi * k / OMEGA
    out = []
    for i, a in enumerate((1.0e-6, 1.5e-6)):
        z = a * np.exp(1j * OMEGA * tk) + 2 * a * np.exp(0.45j * OMEGA * tk)
        b = BEARINGS[i].name
        out += [(b, p, t, s * zz.real, s * zz.imag) for t, zz in zip(tk, z)
                for p, s in (('journal', 1.0), ('ring', 0.5))]
    return sorted(out, key=lambda s: s[2])


class CountingAnalyzer(WindowAnalyzer):
    """Records, per analysed window and probe, how many keyphasors its motion type read."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.kp_counts = []

    def _motion(self, key, t):
        self.kp_counts.append((key, float(t[-1]),
                               len(self._keyphasors(key, t[0], t[-1] + 1e-9))))
        return super()._motion(key, t)


def chunks(d, kps):
    """(block, its keyphasors): ``d`` in blocks of BLOCK samples, each with the keyphasor
    samples (time-sorted ``kps``) after the previous block's last sample, up to its own.
    """
    i = 0
    for k in range(0, d.shape[0], BLOCK):
        block = d[k:k + BLOCK]
        mine = []
        while i < len(kps) and kps[i][2] <= block[-1, 0]:
            mine.append(kps[i])
            i += 1
        yield block, mine


def feed_with_keyphasors(core, d, kps, waveform_first):
    """Block by block, each with the keyphasors up to its last sample, these before the
    block (the simulator's order) or after it (the waveform overtook them).
    """
    out = []
    for block, mine in chunks(d, kps):
        if waveform_first:
            out += core.add_block(FS, NAMES, block)
        for s in mine:
            core.add_keyphasor(*s)
        if not waveform_first:
            out += core.add_block(FS, NAMES, block)
    return out + core.flush()


def test_a_window_waits_for_its_keyphasors_whatever_the_arrival_order():
    d = record(8000)
    kps = keyphasors(d)
    first = CountingAnalyzer(BEARINGS, W, S)                       # keyphasors first
    ref = feed_with_keyphasors(first, d, kps, waveform_first=False)
    late = CountingAnalyzer(BEARINGS, W, S, keyphasor_wait=2)     # waveform first, waits
    got = feed_with_keyphasors(late, d, kps, waveform_first=True)
    racing = CountingAnalyzer(BEARINGS, W, S)                      # waveform first, no wait
    feed_with_keyphasors(racing, d, kps, waveform_first=True)
    # every window's keyphasors, counted in closed form from its time span
    tk = np.array(sorted({s[2] for s in kps}))
    for _, t1, n in first.kp_counts:
        t0 = t1 - 2 * np.pi * W / OMEGA
        assert abs(n - np.count_nonzero((tk > t0 - 2 / FS) & (tk <= t1 + 1e-9))) <= 1
    assert len(ref) == len(got) == n_windows(d[-1, 1] - d[0, 1]) > 10
    assert late.kp_counts == first.kp_counts
    # a window waits for the next block at most (its keyphasors come with it), and its
    # latency then runs from the block that completed it
    assert {r.blocks_waited for r in ref} == {0}
    assert {r.blocks_waited for r in got[:-2]} <= {0, 1} and \
        any(r.blocks_waited == 1 for r in got)
    for a, b in zip(ref, got):
        assert (a.t_start, a.t_end) == (b.t_start, b.t_end)
        assert {k: p.motion for k, p in a.probes.items()} == \
            {k: p.motion for k, p in b.probes.items()}
        assert repr(a.features) == repr(b.features)
    # without the wait the race is real: windows ending in a block missed its keyphasors
    short = [c for c, r in zip(racing.kp_counts, first.kp_counts) if c[2] < r[2]]
    assert len(short) > len(first.kp_counts) // 2


def test_when_keyphasors_stop_a_window_goes_keyphasor_wait_blocks_late():
    """Keyphasors for the first 2,000 samples only; without any a window goes at once."""
    d = record(6000)
    kps = [s for s in keyphasors(d) if s[2] < d[2000, 0]]
    at_once = WindowAnalyzer(BEARINGS, W, S)
    held = WindowAnalyzer(BEARINGS, W, S, keyphasor_wait=2)
    no_kp = WindowAnalyzer(BEARINGS, W, S, keyphasor_wait=2)
    now, later, plain, waited = [], [], [], []
    for k in range(0, d.shape[0], BLOCK):
        if k < 2000:
            for s in kps:
                if d[k, 0] <= s[2] <= d[k + BLOCK - 1, 0]:
                    at_once.add_keyphasor(*s)
                    held.add_keyphasor(*s)
        now.append([r.t_end for r in at_once.add_block(FS, NAMES, d[k:k + BLOCK])])
        out = held.add_block(FS, NAMES, d[k:k + BLOCK])
        later.append([r.t_end for r in out])
        waited.append([r.blocks_waited for r in out])
        plain.append([r.t_end for r in no_kp.add_block(FS, NAMES, d[k:k + BLOCK])])
    assert plain == now
    # past the last keyphasor, what goes now is what went at once two blocks before
    stop = 2000 // BLOCK
    assert later[stop + 2:] == now[stop:-2]
    assert set(sum(waited[stop + 2:], [])) == {2}
    assert [r.t_end for r in held.flush()] == now[-2] + now[-1]
    assert sum(later[:stop + 2], []) == sum(now[:stop], [])
    assert held.windows == at_once.windows == n_windows(d[-1, 1] - d[0, 1]) > 10
    assert held.flush() == [] and repr(held.finish()) == repr(at_once.finish())


def test_held_windows_keep_their_own_layout():
    """A layout change restarts the windowing; windows held from before it are analysed
    with the columns they were cut with (here the bearings swap columns).
    """
    d = record(3000)
    perm = [0, 1, 2] + list(range(8, 13)) + list(range(3, 8))
    ref = feed(WindowAnalyzer(BEARINGS, W, S), d[:2000])
    held = WindowAnalyzer(BEARINGS, W, S, keyphasor_wait=5)
    for s in keyphasors(d[:1]):             # keyphasors at t = 0 only: the windows wait
        held.add_keyphasor(*s)
    assert held.add_block(FS, NAMES, d[:2000]) == []
    out = held.add_block(FS, [NAMES[i] for i in perm], d[2000:, perm]) + held.flush()
    assert len(held.skips) == 1 and 'layout changed' in held.skips[0].reason
    assert len(out) > len(ref) > 3
    for a, b in zip(ref, out):
        assert a.t_end == b.t_end
        for key, pa in a.probes.items():
            assert pa.sync_amplitude == b.probes[key].sync_amplitude
