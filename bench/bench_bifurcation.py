"""Benchmark: bifurcation diagram of the paper rotor, omega_bar 1..10 (default 181 speeds),
>= 64 Poincare samples per speed, warm-started, over ``--jobs`` worker processes; and the
scipy baseline (solve_ivp-style LSODA on the same compiled rhs/jac) measured in the same run
on a few speeds and extrapolated to the same number of revolutions.

    .venv/bin/python bench/bench_bifurcation.py                # the full benchmark
    .venv/bin/python bench/bench_bifurcation.py --n 19         # a short run

Prints wall times, revolutions, steps per revolution, the load average (the machine is
shared: ratios measured in the same run are the meaningful numbers), motion types, onsets.
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CFG = os.path.join(HERE, '..', 'config', 'paper_turbocharger.yaml')


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--config', default=CFG)
    ap.add_argument('--n', type=int, default=181)
    ap.add_argument('--from', dest='start', type=float, default=1.0)
    ap.add_argument('--to', dest='end', type=float, default=10.0)
    ap.add_argument('--transient', type=int, default=100, help='upper bound per speed')
    ap.add_argument('--settle', type=float, default=1e-5)
    ap.add_argument('--transient-rtol', type=float, default=1e-4,
                    help='transient tolerance (0: same as rtol)')
    ap.add_argument('--keep', type=int, default=64)
    ap.add_argument('--spr', type=int, default=32, help='samples per revolution')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--rtol', type=float, default=None)
    ap.add_argument('--atol', type=float, default=None)
    ap.add_argument('--baseline-speeds', type=float, nargs='+', default=[1.0, 5.5, 10.0])
    ap.add_argument('--baseline-revs', type=int, default=3)
    from turbo_rig.config.schema import SOLVER_METHODS
    ap.add_argument('--method', default=None, choices=SOLVER_METHODS,
                    help='integrator (default: the config solver.method)')
    ap.add_argument('--out', default=None, help='NPZ of the sweep (optional)')
    a = ap.parse_args(argv)

    from turbo_rig.analysis.response import POLISH_REVS as POLISH
    from turbo_rig.analysis.response import solver_method, steady_state, tolerances
    from turbo_rig.analysis.static import static_equilibrium
    from turbo_rig.analysis.sweep import bifurcation_sweep
    from turbo_rig.model.system import build_model
    from turbo_rig.solvers.integrate import integrate
    from turbo_rig.solvers.reference import integrate_scipy

    model = build_model(a.config)
    rtol, atol = tolerances(model, a.rtol, a.atol)
    method = solver_method(model, a.method)
    steady_state(model, 3.0, n_transient=1, n_keep=1, samples_per_rev=8,
                 method=method)    # JIT warm-up
    print('config %s, method %s, rtol %g, atol %g, transient rtol %g, load average %s'
          % (os.path.basename(a.config), method, rtol, atol, a.transient_rtol or rtol,
             ' '.join('%.2f' % v for v in os.getloadavg())))

    # ---- scipy baseline vs compiled, same start, same output grid, same run (CPU time);
    # at the kept tolerance and, for the transient part, at the transient tolerance
    tr_rtol = a.transient_rtol or rtol
    tr_atol = (a.transient_rtol * 1e-2) if a.transient_rtol else atol
    base = {'full': [], 'transient': []}
    for wb in a.baseline_speeds:
        p = model.make_p(omega_bar=wb)
        sysm = model.system_from_p(p)
        y0 = static_equilibrium(model, p=p).y
        T = 2 * np.pi / wb
        for key, rt, at, spr in (('full', rtol, atol, a.spr), ('transient', tr_rtol, tr_atol, 1)):
            if key == 'transient' and not a.transient_rtol:
                continue
            te = (T / spr) * np.arange(a.baseline_revs * spr + 1)
            t0 = time.process_time()
            rc = integrate(sysm, y0, te, rtol=rt, atol=at, method=method)
            tc = time.process_time() - t0
            t0 = time.process_time()
            rs = integrate_scipy(sysm, y0, te, method='LSODA', rtol=rt, atol=at)
            tsc = time.process_time() - t0
            k = np.arange(0, len(te), spr)
            dev = float(np.max(np.abs(rc.y[k] - rs.y[k]))) if rs.status == 0 else np.nan
            base[key].append((tc / a.baseline_revs, tsc / a.baseline_revs))
            print('baseline omega_bar %5.2f rtol %g (CPU time): compiled %.1f ms/rev (%d '
                  'steps/rev), scipy LSODA %.1f ms/rev (%d steps/rev), ratio %.2fx, max '
                  'strobe difference %.1e' % (wb, rt, 1e3 * tc / a.baseline_revs,
                                              rc.nsteps / a.baseline_revs,
                                              1e3 * tsc / a.baseline_revs,
                                              rs.nsteps / a.baseline_revs, tsc / tc, dev))
    full_c, full_s = (float(np.mean(v)) for v in zip(*base['full']))
    if base['transient']:
        tr_c, tr_s = (float(np.mean(v)) for v in zip(*base['transient']))
    else:
        tr_c, tr_s = full_c, full_s

    # ---- the sweep
    speeds = np.linspace(a.start, a.end, a.n)
    import resource
    ru0 = resource.getrusage(resource.RUSAGE_SELF)
    rc0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    res = bifurcation_sweep(model, speeds, n_transient=a.transient, n_keep=a.keep,
                            samples_per_rev=a.spr, warm=True, jobs=a.jobs, settle=a.settle,
                            rtol=rtol, atol=atol, progress=sys.stderr.isatty(),
                            transient_rtol=a.transient_rtol or None,
                            transient_atol=(a.transient_rtol * 1e-2) or None,
                            method=method)
    wall = time.perf_counter() - t0
    ru1 = resource.getrusage(resource.RUSAGE_SELF)
    rc1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = sum(b.ru_utime + b.ru_stime - a.ru_utime - a.ru_stime
              for a, b in ((ru0, ru1), (rc0, rc1)))
    revs = int(sum(res.info['transient_revs']) + sum(len(s) for s in res.strobe))
    nsteps = res.info['nsteps']
    print('sweep: %d speeds omega_bar %.3g..%.3g, %d Poincare samples each, %d jobs: '
          'wall %.1f s (%.2f s/speed), %d revolutions (%d transient, %d kept), %.0f '
          'steps/rev, %.1f ms/rev per process%s'
          % (len(res.omega_bars), a.start, a.end, a.keep, a.jobs, wall,
             wall / max(1, len(res.omega_bars)), revs, sum(res.info['transient_revs']),
             sum(len(s) for s in res.strobe), nsteps / max(1, revs),
             1e3 * sum(res.info['speed_wall_s']) / max(1, revs),
             ' INTERRUPTED' if res.interrupted else ''))
    print('sweep CPU time (all processes) %.1f s = %.1f ms/rev; wall/CPU-per-core shows the '
          'machine load' % (cpu, 1e3 * cpu / max(1, revs)))
    n_tr = sum(res.info['transient_revs'])
    n_polish = POLISH * len(res.omega_bars) if a.transient_rtol else 0
    n_loose = max(0, n_tr - n_polish)
    n_full = revs - n_loose
    est = tr_s * n_loose + full_s * n_full
    est_c = tr_c * n_loose + full_c * n_full
    print('scipy LSODA baseline estimate for the same work (%d revolutions at rtol %g, %d at '
          'rtol %g; one process, CPU time): %.0f s; compiled estimate %.0f s; sweep CPU '
          '%.0f s, wall %.0f s: baseline/CPU %.2fx, baseline/wall %.2fx, integrator alone '
          '%.2fx' % (n_loose, tr_rtol, n_full, rtol, est, est_c, cpu, wall, est / cpu,
                     est / wall, est / est_c))
    print('projected wall on %d idle cores: %.0f s for these %d speeds, %.0f s for 181'
          % (a.jobs, cpu / a.jobs, len(res.omega_bars),
             cpu / a.jobs * 181 / max(1, len(res.omega_bars))))
    target = 120.0
    if a.n == 181 and a.keep >= 64 and not res.interrupted:
        print('target < %.0f s wall: %s' % (target, 'MET' if wall < target else
                                            'NOT MET (%.1fx over)' % (wall / target)))
    else:
        print('target (< %.0f s for 181 speeds, >= 64 samples) not applicable to this run; '
              'wall extrapolated to 181 speeds: %.0f s' % (target, wall / a.n * 181))
    kinds = {}
    for m, k in zip(res.motion, res.k):
        lab = 'period-%d' % k if m == 'period-k' else m
        kinds[lab] = kinds.get(lab, 0) + 1
    print('motion types: %s' % ', '.join('%s %d' % kv for kv in sorted(kinds.items())))
    on = res.onsets
    if on is not None:
        for film in ('inner', 'outer'):
            for iv in getattr(on, film):
                print('  %s film: start %.3f (ratio %.3f) end %.3f (ratio %.3f)%s'
                      % (film, iv.start, iv.start_ratio, iv.end, iv.end_ratio,
                         ' open' if iv.open_end else ''))
    if a.out:
        res.save(a.out)
        print('saved %s' % a.out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
