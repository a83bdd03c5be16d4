"""Benchmark of the ROS 2 rig at a fixed speed (default 30,000 rpm): message rates per topic
against their nominal rates, latency simulation -> analyzer output, CPU per node process and
the real-time factor reached by the whole rig.

    python bench/bench_rig.py [--rpm 30000] [--duration 0.3] [--rtf 0] [--out DIR]
                              [--reduction MODES]

Runs ``turbo-rig rig`` (all nodes as separate processes, recorder included), samples each
node's CPU time from /proc while it runs, and reads the rates and latencies back from the
bag (recorder receive times). Not a test: it prints numbers.
"""
import argparse
import os
import re
import sys
import tempfile
import threading
import time

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from turbo_rig.ros import topics  # noqa: E402
from turbo_rig.ros.bag import read_bag  # noqa: E402
from turbo_rig.ros.rig import NODES, node_pids, run_rig  # noqa: E402

CLK = os.sysconf('SC_CLK_TCK')


def cpu_seconds(pid):
    try:
        f = open('/proc/%d/stat' % pid).read().rsplit(')', 1)[1].split()
        return (int(f[11]) + int(f[12])) / CLK      # utime + stime
    except (OSError, IndexError):
        return None


class CpuSampler(threading.Thread):
    """Polls the node processes of one run; keeps the last CPU time seen per node."""

    def __init__(self, key):
        super().__init__(daemon=True)
        self.key = key
        self.cpu, self.first_seen, self.last_seen = {}, {}, {}
        self.series = []            # (wall clock s, {node: cpu s}) every poll
        self.stop = threading.Event()

    def run(self):
        while not self.stop.is_set():
            now = {}
            for n, pid in node_pids(self.key).items():
                c = cpu_seconds(pid)
                if c is not None:
                    self.cpu[n] = c
                    now[n] = c
                    self.first_seen.setdefault(n, time.monotonic())
                    self.last_seen[n] = time.monotonic()
            self.series.append((time.time(), now))
            self.stop.wait(0.1)

    def between(self, t0, t1):
        """CPU seconds per node from wall clock t0 to t1 (the nearest polls)."""
        def at(t):
            return min(self.series, key=lambda s: abs(s[0] - t))[1] if self.series else {}
        a, b = at(t0), at(t1)
        return {n: b[n] - a[n] for n in b if n in a}


PAPER = os.path.join(os.path.dirname(HERE), 'config', 'paper_turbocharger.yaml')


def simulator_core_alone(rpm, waveform_rate, chunks=10, config=PAPER):
    """Baseline of this run: CPU seconds per simulated second of the simulator's chunk
    stepper alone (no ROS), at the rig's tolerances (config/rig.yaml) and speed.
    """
    from turbo_rig.ros.sim_core import SimCore
    with open(os.path.join(os.path.dirname(HERE), 'config', 'rig.yaml')) as f:
        p = yaml.safe_load(f)['turbo_rig_simulator']['ros__parameters']
    w = rpm * 2 * np.pi / 60
    core = SimCore(config, waveform_rate, speed0=w, rtol=float(p['rtol']),
                   atol=float(p['atol']), method=p['method'])
    dt = float(p['chunk'])
    core.settle(0.05)
    for _ in range(3):
        core.step(core.t + dt, w, core.feed)
    c0 = time.process_time()
    for _ in range(chunks):
        core.step(core.t + dt, w, core.feed)
    return (time.process_time() - c0) / (chunks * dt)


def analyzer_latency(log):
    """The median latency (ms) of the analyzer's exit line in a run's ``rig.log``, or None:
    from the block that completed each window, which the bag's reception times cannot tell.
    """
    try:
        with open(log, encoding='utf-8', errors='replace') as f:
            text = f.read()
    except OSError:
        return None
    m = re.search(r'turbo-rig-analyzer: \d+ blocks, .*latency median ([0-9.]+) ms', text)
    return float(m.group(1)) if m else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--rpm', type=float, default=30000.0)
    ap.add_argument('--duration', type=float, default=0.3, help='simulated seconds')
    ap.add_argument('--rtf', type=float, default=0.0, help='real_time_factor (0 = max)')
    ap.add_argument('--waveform-rate', type=float, default=20000.0)
    ap.add_argument('--out', default=None, help='run directory (default: a temp dir)')
    ap.add_argument('--reduction', type=int, default=None, metavar='MODES',
                    help='the paper rotor with a Craig-Bampton shaft of MODES modes '
                         '(shaft.reduction; no prediction then: it would be computed)')
    ap.add_argument('--set', action='append', default=[], metavar='NODE.PARAM:=VALUE',
                    help='a node parameter, as turbo-rig rig --set (e.g. '
                         'simulator.publish_thread:=false for the A/B of docs/performance.md)')
    a = ap.parse_args()
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    tmp = tempfile.mkdtemp(prefix='bench_rig_')
    config = PAPER
    if a.reduction is not None:
        with open(PAPER, encoding='utf-8') as f:
            data = yaml.safe_load(f)
        data['name'] = 'paper_turbocharger_cb%d' % a.reduction
        data['shaft']['reduction'] = {'modes': a.reduction}
        config = os.path.join(tmp, data['name'] + '.yaml')
        with open(config, 'w', encoding='utf-8') as f:
            yaml.safe_dump(data, f)
    out = a.out or os.path.join(tmp, 'run')
    prof = os.path.join(tmp, 'profile_bench.yaml')
    with open(prof, 'w') as f:
        yaml.safe_dump({'profile': {'name': 'bench %g rpm' % a.rpm, 'speed_unit': 'rpm',
                                    'start': {'speed': a.rpm},
                                    'segments': [{'type': 'dwell', 'duration': a.duration}]}},
                       f)
    base0 = simulator_core_alone(a.rpm, a.waveform_rate, config=config)
    sampler = CpuSampler(os.path.join(os.path.abspath(out), 'params.yaml'))
    sampler.start()
    t0 = time.monotonic()
    # a model config runs with config/rig.yaml's parameters (turbo-rig rig CONFIG)
    s = run_rig('rig.yaml' if a.reduction is None else config, out=out, profile=prof,
                rtf=a.rtf, set_params=['simulator.waveform_rate:=%g' % a.waveform_rate] + a.set,
                prediction=a.reduction is None)
    wall = time.monotonic() - t0
    sampler.stop.set()
    sampler.join()
    base = 0.5 * (base0 + simulator_core_alone(a.rpm, a.waveform_rate, config=config))

    with open(os.path.join(out, 'params.yaml')) as f:
        params = yaml.safe_load(f)
    simp = params['turbo_rig_simulator']['ros__parameters']
    anp = params['turbo_rig_analyzer']['ros__parameters']
    chunk, insp = float(simp['chunk']), float(simp['inspection_rate'])
    speed = a.rpm * 2 * np.pi / 60
    rev = speed / (2 * np.pi)
    T = s['sim_time_s']
    every = int(simp['orbit_every'])            # one orbit every N revolutions
    nominal = {topics.WAVEFORM: 1 / chunk, topics.SPEEDS: insp, topics.ECCENTRICITY: insp,
               topics.FEED_PRESSURE: 1 / chunk, topics.SIM_RTF: 1 / chunk,
               topics.SPEED_SETPOINT: 1 / chunk, topics.AN + '/speed': rev / anp['step_revs']}
    for b in ('turbine', 'compressor'):
        for part in ('journal', 'ring'):
            nominal[topics.probe_topic(b, part, 'position')] = insp
            nominal[topics.probe_topic(b, part, 'orbit')] = rev / every
            nominal[topics.probe_topic(b, part, 'keyphasor')] = rev
            nominal[topics.analysis_topic(b, part, 'subsync_ratio')] = rev / anp['step_revs']

    # latency: analysis output receive time - receive time of the last block before it (a
    # window held for its keyphasors counts from the block that released it; the analyzer's
    # exit line, in the rig log, counts from the block that completed it)
    last_block, lat, block_times = None, [], []
    for topic, _, t_log, _ in read_bag(out, topics=[topics.WAVEFORM, topics.AN + '/speed']):
        if topic == topics.WAVEFORM:
            last_block = t_log
            block_times.append(t_log)
        elif last_block is not None:
            lat.append((t_log - last_block) * 1e-9)
    run_wall = (block_times[-1] - block_times[0]) * 1e-9 if len(block_times) > 1 else wall

    print('turbo_rig rig benchmark: %.0f rpm (%.1f rad/s, %.1f rev/s), %.3f s simulated, '
          'waveform %g Hz' % (a.rpm, speed, rev, T, a.waveform_rate))
    print('  end: %s; wall %.1f s total, %.1f s simulating' % (s['reason'], wall, run_wall))
    print('  real-time factor of the rig: %.4f (simulator reports %s; target %s)'
          % (T / run_wall if run_wall > 0 else float('nan'),
             '%.4f' % s['real_time_factor'] if s['real_time_factor'] else 'n/a',
             a.rtf or 'as fast as possible'))
    # expected counts: analysis windows start after window_revs revolutions
    n_rev = s['topics'].get(topics.probe_topic('compressor', 'journal', 'keyphasor'), 0)
    n_win = max(0, (n_rev - int(anp['window_revs'])) // int(anp['step_revs']) + 1)

    def expected(topic, nom):
        if topic.startswith(topics.AN):
            return n_win
        if topic.endswith('/orbit'):       # every N-th revolution's orbit
            return int(round(rev * T)) // every
        return int(round(nom * T))
    print('\n  %-48s %7s %8s %9s %9s %6s'
          % ('topic', 'count', 'expected', 'rate[Hz]', 'nominal', 'ratio'))
    for topic in sorted(s['topics']):
        n = s['topics'][topic]
        nom = nominal.get(topic)
        rate = n / T if T > 0 else float('nan')
        exp = None
        if nom:
            exp = expected(topic, nom)
        print('  %-48s %7d %8s %9.1f %9s %6s' % (
            topic, n, exp if exp is not None else '-', rate, '%.1f' % nom if nom else '-',
            '%.3f' % (n / exp) if exp else '-'))
    print('  (rates in simulated time; at real-time factor r the wall-clock rate is r times '
          'that; expected analysis windows = (revolutions - window_revs) / step_revs + 1)')
    if lat:
        lat = np.array(lat)
        print('\n  latency last block -> analyzer output: median %.1f ms, p90 %.1f ms, '
              'max %.1f ms (%d windows)' % (1e3 * np.median(lat),
                                            1e3 * np.percentile(lat, 90), 1e3 * lat.max(),
                                            lat.size))
    own = analyzer_latency(os.path.join(out, 'rig.log'))
    if own is not None:
        print('  latency completing block -> analyzer output (the analyzer\'s exit line; a '
              'window held for its keyphasors counts from the block that completed it): '
              'median %.1f ms' % own)
    # messages lost: every topic with a nominal rate at its expected count
    short = []
    for topic, nom in sorted(nominal.items()):
        exp = expected(topic, nom)
        if topic in (topics.SPEEDS, topics.ECCENTRICITY) or topic.endswith('/position'):
            exp += 1                # the inspection streams include t = 0
        n = s['topics'].get(topic, 0)
        if n < exp:
            short.append('%s %d of %d' % (topic, n, exp))
    lost = '; '.join(short) if short else 'none (every topic at its expected count)'
    print('\n  messages lost: %s' % lost)
    if len(block_times) > 1:
        busy = sampler.between(block_times[0] * 1e-9, block_times[-1] * 1e-9)
        total = sum(busy.values())
        print('\n  CPU per node while simulating (%.1f s wall, first to last waveform block):'
              % run_wall)
        for n in NODES:
            if n in busy:
                print('    %-10s %7.2f s  (%4.2f cores, %5.2f CPU-s per simulated s)'
                      % (n, busy[n], busy[n] / run_wall, busy[n] / T))
        print('    %-10s %7.2f s  (%4.2f cores, %5.2f CPU-s per simulated s; 1x on 2 cores '
              'needs under 2)' % ('all', total, total / run_wall, total / T))
        print('  baseline of this run: the simulator core alone (no ROS, same tolerances) '
              'takes %.2f CPU-s per simulated s (before and after the rig); the whole rig '
              '%.2f times that, the simulator node %.2f times'
              % (base, total / T / base, busy.get('simulator', float('nan')) / T / base))
    print('\n  CPU per node (user+system, over the node process lifetime):')
    for n in NODES:
        if n in sampler.cpu:
            life = sampler.last_seen[n] - sampler.first_seen[n]
            print('    %-10s %7.2f s  (%5.1f %% of one core over %.1f s seen)'
                  % (n, sampler.cpu[n], 100 * sampler.cpu[n] / max(life, 1e-9), life))
    print('\n  bag: %s' % out)


if __name__ == '__main__':
    main()
