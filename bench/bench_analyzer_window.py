"""
CPU per analysis window of the live analyzer (``WindowAnalyzer``), split per part.

Run: .venv/bin/python bench/bench_analyzer_window.py [--duration 0.5] [--repeats 3]

The record is the simulator core's (``SimCore`` on config/paper_turbocharger.yaml at
omega_bar 10 = 30,000 rpm with the simulator's method, tolerances and settling time from
config/rig.yaml, then ``--duration`` s in 20 ms chunks at 20 kHz, 40 samples per
revolution): waveform blocks with the simulator node's channel layout and the keyphasor
samples of every probe, fed to a ``WindowAnalyzer`` built as the analyzer node builds it
(model config -> bearing specs, 32-revolution windows every 8, the node's default
thresholds). Each chunk's keyphasors go in before its block (the worst case: every window
then classifies the motion on all its 32 samples). BLAS runs on one thread, as
``turbo-rig rig`` gives its nodes.

Prints the CPU time (``time.process_time``) per window, best of ``--repeats`` passes over the
same blocks, its median and maximum over the windows, the ratio to a plain baseline
measured in the same run (one ``numpy.fft.rfft`` of one probe's window), and the split per
part and per function (cProfile, cumulative, one more pass; the profiler inflates
Python-heavy parts, so the shares are indicative).
"""
import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')       # as run_rig gives the nodes

import argparse  # noqa: E402
import cProfile  # noqa: E402
import pstats  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

CONFIG = 'config/paper_turbocharger.yaml'
RIG = 'config/rig.yaml'
FS = 20000.0
CHUNK = 0.02
BUDGET_MS = 6.0


def rig_simulator_params(path=RIG):
    """The simulator node's integration settings in the rig's parameter file (defaults if
    absent): method, rtol, atol, settle.
    """
    import yaml
    p = {'method': 'bdf', 'rtol': 5e-7, 'atol': 1e-8, 'settle': 0.05}
    try:
        with open(path) as f:
            got = yaml.safe_load(f)['turbo_rig_simulator']['ros__parameters']
        p.update({k: got[k] for k in p if k in got})
    except (OSError, KeyError, TypeError):
        pass
    return p


def simulate(duration, omega_bar=10.0):
    """Waveform blocks (fs, names, data) and keyphasors [(key, t, x, y)] per chunk."""
    from turbo_rig.ros.sim_core import SimCore, waveform_block, waveform_channels
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    speed = float(build_model(load_config(CONFIG)).omega(omega_bar))
    p = rig_simulator_params()
    core = SimCore(CONFIG, FS, speed0=speed, rtol=float(p['rtol']), atol=float(p['atol']),
                   method=str(p['method']))
    core.settle(float(p['settle']))
    parts = core.parts
    names = waveform_channels(parts)
    chunks = []
    n = int(round(duration / CHUNK))
    for k in range(1, n + 1):
        r = core.step(k * CHUNK, speed, core.feed)
        if r.status != 0:
            raise RuntimeError('simulation stopped: %s' % r.message)
        kps = []
        for name, part in parts:
            xy = (r.journal if part == 'journal' else r.ring)[name]
            for i in np.flatnonzero(r.is_rev):
                kps.append(((name, part), float(r.t[i]), float(xy[i, 0]), float(xy[i, 1])))
        chunks.append((waveform_block(r, parts), sorted(kps, key=lambda s: s[1])))
    return speed, names, chunks


def make_core():
    """A WindowAnalyzer as the analyzer node builds it (node defaults)."""
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    from turbo_rig.ros.analyzer_core import (MERGE_WITHIN, MIN_POINTS, SKIP_FIRST,
                                             WindowAnalyzer, bearing_specs)
    specs = bearing_specs(build_model(load_config(CONFIG)))
    return WindowAnalyzer(specs, 32, 8, 2.0, 0.02, 0.01, MIN_POINTS, 1,
                          skip_first=SKIP_FIRST, merge_within=MERGE_WITHIN)


def feed(core, names, chunks, per_window=None):
    """All chunks through ``core``; returns (CPU seconds in add_block, results)."""
    if per_window is not None:
        inner = core._window

        def timed(phi0, phi1):
            c0 = time.process_time()
            res = inner(phi0, phi1)
            per_window.append(time.process_time() - c0)
            return res
        core._window = timed
    cpu, out = 0.0, []
    for data, kps in chunks:
        for key, t, x, y in kps:
            core.add_keyphasor(key[0], key[1], t, x, y)
        c0 = time.process_time()
        out += core.add_block(FS, names, data)
        cpu += time.process_time() - c0
    return cpu, out


def rfft_baseline(x, seconds=0.5):
    """CPU seconds of one ``np.fft.rfft(x)`` (best of 3 batches)."""
    best = np.inf
    for _ in range(3):
        n, c0 = 0, time.process_time()
        while True:
            for _ in range(200):
                np.fft.rfft(x)
            n += 200
            dt = time.process_time() - c0
            if dt > seconds / 3:
                break
        best = min(best, dt / n)
    return best


def profile(names, chunks, top=18):
    """cProfile of one pass: ([(function, cumulative s, calls)] of turbo_rig, windows)."""
    core = make_core()
    pr = cProfile.Profile()
    pr.enable()
    _, res = feed(core, names, chunks)
    pr.disable()
    st = pstats.Stats(pr)
    rows = []
    for (path, line, fn), (cc, nc, tt, ct, callers) in st.stats.items():
        if 'turbo_rig' in path:
            where = path.split('turbo_rig/', 1)[-1]
            rows.append(('%s:%s' % (where, fn), ct, nc))
    rows.sort(key=lambda r: -r[1])
    return rows, len(res)


#: parts of a window, by the functions that do them (this version's or the previous one's)
PARTS = [('motion type (classify_motion, 4 probes)', ['analysis/motion.py:classify_motion']),
         ('film features (2 bearings)', ['analysis/live_window.py:_film_features',
                                         'analysis/onsets.py:features_from_orbits']),
         ('onset verdict', ['analysis/onset_verdict.py:update'])]
PROBES = ['analysis/live_window.py:analyse_window', 'ros/analyzer_core.py:_probe']


def split(rows):
    """Cumulative profiled seconds per part of the window (PARTS, probe spectra, rest)."""
    ct = {}
    for fn, t, _ in rows:
        ct[fn] = ct.get(fn, 0.0) + t
    parts = [(name, sum(ct.get(f, 0.0) for f in fns)) for name, fns in PARTS]
    films = parts[1][1]
    probes = sum(ct.get(f, 0.0) for f in PROBES)
    if 'analysis/live_window.py:analyse_window' in ct:
        probes -= films                  # analyse_window holds the films' part
    else:
        probes -= parts[0][1]            # _probe held the motion type
    total = ct.get('ros/analyzer_core.py:add_block', 0.0)
    parts.insert(0, ('probe spectra, 1x, subsynchronous peaks (4 probes)', probes))
    parts.append(('windowing, buffering, rest', total - sum(t for _, t in parts)))
    return parts, total


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--duration', type=float, default=0.5, help='sim seconds (default 0.5)')
    ap.add_argument('--repeats', type=int, default=3, help='timed passes (best is kept)')
    ap.add_argument('--no-profile', action='store_true', help='skip the cProfile split')
    a = ap.parse_args()
    c0 = time.process_time()
    speed, names, chunks = simulate(a.duration)
    print('record: %s at %.1f rad/s (%.0f rpm), %.2f s in %d chunks of %d samples, '
          '%.1f samples/rev (simulated in %.1f s CPU)'
          % (CONFIG, speed, speed * 30 / np.pi, a.duration, len(chunks), chunks[0][0].shape[0],
             2 * np.pi * FS / speed, time.process_time() - c0))
    best, per_window, res = np.inf, [], None
    for _ in range(a.repeats):
        pw = []
        cpu, out = feed(make_core(), names, chunks, pw)
        if cpu / len(out) < best:
            best, per_window, res = cpu / len(out), pw, out
    pw = np.array(per_window) * 1e3
    print('windows: %d of 32 revolutions every 8 (%d probes)'
          % (len(res), len(res[0].probes)))
    motions = sorted({p.motion for r in res for p in r.probes.values()})
    ratios = [round(abs(r.probes[k].subsync_ratio), 3) for r in res[-1:] for k in r.probes]
    print('  motions seen: %s; last window |subsync ratio| per probe: %s'
          % (', '.join(motions), ratios))
    x = chunks[-1][0][-1280:, 3].copy()
    base = rfft_baseline(x)
    print('CPU per window (add_block total / windows, best of %d): %.2f ms '
          '(median %.2f, max %.2f over windows; budget %.1f ms)'
          % (a.repeats, best * 1e3, np.median(pw), np.max(pw), BUDGET_MS))
    print('baseline: one numpy rfft of a 1280-sample window %.1f us; window / rfft = %.0fx'
          % (base * 1e6, best / base))
    print('at 62.5 windows per simulated second: %.0f ms CPU per simulated second '
          '(%.0f %% of one core at real time)' % (62.5 * best * 1e3, 6250 * best))
    if a.no_profile:
        return
    rows, nw = profile(names, chunks)
    parts, total = split(rows)
    print('split per part (cProfile shares of the profiled add_block time, applied to the '
          '%.2f ms above):' % (best * 1e3))
    for name, t in parts:
        print('  %-58s %5.1f %%  %6.2f ms' % (name, 100 * t / total, best * 1e3 * t / total))
    print('functions (cProfile, cumulative ms per window, profiler overhead included):')
    for fn, ct, nc in rows[:18]:
        print('  %-58s %8.2f ms  %6.1f calls' % (fn, 1e3 * ct / nw, nc / nw))


if __name__ == '__main__':
    main()
