"""Benchmark: compiled stiff integrators vs scipy solve_ivp(LSODA) on the paper rotor.

Paper rotor (config/paper_turbocharger.yaml) at omega_bar = 10 (about 30,000 rpm),
stroboscopic samples at t = k T over ``--revs`` revolutions after ``--settle`` revolutions
of settling. All solvers use the model's compiled rhs/jac (scipy through Python wrappers);
the contact event is off in the timed runs (scipy would call it from Python every step).
Two views: (1) every solver at the same rtol 1e-6, atol 1e-8 (scaled states); (2) equal
accuracy: every solver at the loosest rtol of a grid whose stroboscopic samples are within
``--accuracy`` (1e-5) of a compiled rtol 1e-11 reference. The error is measured on what the
rig shows, once per revolution in units of C_i + C_o: the journal, ring and wheel centres
(x, y), ``--metric positions``; ``--metric displacements`` takes every displacement state
instead (interior shaft nodes and slopes too, slopes in units of (C_i + C_o) / span: the
criterion of 2026-12-20 to 12-23, the same rtol on the full model), and the maximum over all
scaled states (velocities included, the criterion before issue 12) is printed beside it
and is selected by ``--metric states``. Prints CPU and wall times, the
ratio to LSODA at rtol 1e-6, steps, rhs calls, LUs and Jacobians per revolution, both
errors, and the real-time factor (simulated physical seconds per CPU second on one core,
time scale m.time_scale), then the equal-accuracy real-time factor of the compiled BDF and
its ratio to LSODA's, both from this run; and the same BDF in the chunks the rig and
steady_state use (one revolution per call, warm-started and cold), and the rig's chunk
stepper (SimCore: 20 ms chunks, 20 kHz dense output, keyphasor times, probe conversion)
over ``--simcore-chunks`` settled chunks at config/rig.yaml's tolerances and at the
equal-accuracy ones. Also times the linear algebra of one step (Schur LU vs full LU vs
numba's LAPACK solve).

``--reduction MODES`` runs every row on the Craig-Bampton shaft (``shaft.reduction``: the
bearing and disk DOFs kept, MODES fixed-interface modes) and prints its model error against
the full beam; the equal-accuracy rows are then against the reduced model's own reference.

Run: ``.venv/bin/python bench/bench_integrator.py [--revs 50] [--settle 20] [--reduction 2]``
"""
import argparse
import copy
import os
import time

import numpy as np
from numba import njit, types

from turbo_rig.config import load_config
from turbo_rig.model import build_model
from turbo_rig.solvers import linalg
from turbo_rig.ros.sim_core import SimCore
from turbo_rig.solvers.integrate import bdf_state, flow, integrate
from turbo_rig.solvers.reference import integrate_scipy
from turbo_rig.solvers.signatures import JAC_TYPE, MAT, RHS_TYPE, VEC

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, '..', 'config', 'paper_turbocharger.yaml')


@njit(cache=True)
def _lu_schur(J, nq, d, reps):
    n = J.shape[0]
    m = n - nq
    S = np.empty((m, m))
    piv = np.empty(m, dtype=np.int64)
    w = np.empty(m)
    r = np.ones(n)
    for _ in range(reps):
        linalg.factor_shifted(J, nq, d, S, piv)
        for _k in range(8):
            linalg.solve_shifted(J, nq, d, S, piv, r, w)
    return r[0]


@njit(cache=True)
def _lu_lapack(J, d, reps):
    n = J.shape[0]
    r = np.ones(n)
    for _ in range(reps):
        E = d * np.eye(n) - J
        for _k in range(8):
            r = np.linalg.solve(E, r)
    return r[0]


# explicit first-class function types: the model functions are called, not compiled in (a
# plain dispatcher argument would be specialised into a cache entry that goes stale when
# the model changes)
@njit(types.float64(RHS_TYPE, types.float64, VEC, VEC, VEC, types.int64), cache=True)
def _call_rhs(f, t, y, p, out, reps):
    for k in range(reps):
        f(t + 1e-9 * k, y, p, out)
    return out[0]


@njit(types.float64(JAC_TYPE, types.float64, VEC, VEC, MAT, types.int64), cache=True)
def _call_jac(f, t, y, p, J, reps):
    for k in range(reps):
        f(t + 1e-9 * k, y, p, J)
    return J[0, 0]


def _time(f, *args, reps=2000):
    f(*args, 5)
    t0 = time.perf_counter()
    f(*args, reps)
    return (time.perf_counter() - t0) / reps


def timed(fn, repeat=3):
    """(result, wall, cpu) of the run with the least CPU time (the machine is shared: CPU
    time of this process is the robust measure, wall time is reported alongside).
    """
    best = None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        r = fn()
        w, c = time.perf_counter() - w0, time.process_time() - c0
        if best is None or c < best[2]:
            best = (r, w, c)
    return best


def _rig_tolerances():
    """The simulator's (rtol, atol) in config/rig.yaml."""
    import yaml
    with open(os.path.join(HERE, '..', 'config', 'rig.yaml'), encoding='utf-8') as f:
        sim = yaml.safe_load(f)['turbo_rig_simulator']['ros__parameters']
    return float(sim['rtol']), float(sim['atol'])


def _probes(m, Y):
    """Journal, ring and wheel centres of states Y in units of C_i + C_o."""
    return m.centres(Y) / m.length_scale


def reduction_error(cfg, omega_bar, revs=40):
    """Largest once-per-revolution probe difference (units C_i + C_o) of the model of
    ``cfg`` against the same config without ``shaft.reduction``, from rest.
    """
    full = copy.deepcopy(cfg)
    full['shaft']['reduction'] = None
    out = []
    for c in (cfg, load_config(full)):
        m = build_model(c)
        s = m.system(omega_bar=omega_bar)
        T = s.period(s.p)
        tr = integrate(s, np.zeros(s.n), T * np.arange(revs + 1), rtol=1e-9, atol=1e-11,
                       method='bdf', event=False)
        out.append(_probes(m, tr.y))
    return float(np.abs(out[0] - out[1]).max())


def start_state(n):
    """A deterministic start off the bearing centres (scaled units)."""
    return 1e-3 * np.sin(1.0 + np.arange(n))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--revs', type=int, default=50)
    ap.add_argument('--settle', type=int, default=20)
    ap.add_argument('--omega-bar', type=float, default=10.0)
    ap.add_argument('--rtol', type=float, default=1e-6)
    ap.add_argument('--atol', type=float, default=1e-8)
    ap.add_argument('--method', default='rodas5p')
    ap.add_argument('--accuracy', type=float, default=1e-5,
                    help='strobe error bound of the equal-accuracy comparison')
    ap.add_argument('--reduction', type=int, default=None, metavar='MODES',
                    help='run every row on the Craig-Bampton shaft with MODES modes '
                         '(shaft.reduction) and print its model error')
    ap.add_argument('--simcore-chunks', type=int, default=25,
                    help='settled 20 ms chunks timed in the SimCore rows')
    ap.add_argument('--metric', choices=('positions', 'displacements', 'states'),
                    default='positions',
                    help='equal-accuracy error: journal, ring and wheel centres, every '
                         'displacement state (units C_i + C_o), or all scaled states')
    a = ap.parse_args(argv)

    cfg = load_config(CONFIG)
    if a.reduction is not None:
        cfg = copy.deepcopy(cfg)
        cfg['shaft']['reduction'] = {'modes': a.reduction}
        cfg = load_config(cfg)
    m = build_model(cfg)
    s = m.system(omega_bar=a.omega_bar)
    T = s.period(s.p)
    rpm = m.omega(a.omega_bar) * 60.0 / (2.0 * np.pi)
    print('paper rotor%s: n = %d states, omega_bar = %g (%.0f rpm), T = %.4f (scaled), '
          'time scale %.4g s' % ('' if a.reduction is None else
                                 ' with a Craig-Bampton shaft (%d modes, modal atol x %g)'
                                 % (a.reduction, cfg['shaft']['reduction']
                                    ['modal_atol_factor']),
                                 s.n, a.omega_bar, rpm, T, m.time_scale))
    if a.reduction is not None:
        print('model error of the reduction: %.2e of C_i + C_o (journal, ring and wheel '
              'centres once per revolution, 40 revolutions from rest at rtol 1e-9, against '
              'the full model)' % reduction_error(cfg, a.omega_bar))
    # warm-up (compilation / cache load) and settling, not timed
    integrate(s, start_state(s.n), [0.0, T], rtol=a.rtol, atol=a.atol, method=a.method)
    st = integrate(s, start_state(s.n), T * np.arange(a.settle + 1), rtol=1e-8, atol=1e-10)
    y0 = st.y[-1]
    t_eval = T * (a.settle + np.arange(a.revs + 1))
    sim_seconds = a.revs * T * m.time_scale

    methods = ['rodas5p', 'rodas4']
    try:
        integrate(s, y0, [t_eval[0], t_eval[0] + T], rtol=a.rtol, atol=a.atol,
                  method='bdf', event=False)
        methods.append('bdf')
    except ValueError:
        pass
    ref = integrate(s, y0, t_eval, rtol=1e-11, atol=1e-13)

    def compiled(method, rt, at):
        return timed(lambda: integrate(s, y0, t_eval, rtol=rt, atol=at, method=method,
                                       event=False))

    def lsoda(rt, at):
        return timed(lambda: integrate_scipy(s, y0, t_eval, method='LSODA', rtol=rt,
                                             atol=at, event=False))

    ls, w_ls, c_ls = lsoda(a.rtol, a.atol)
    print('%d revolutions after %d settling; simulated %.4f s physical (%.2f ms per '
          'revolution)' % (a.revs, a.settle, sim_seconds, 1e3 * sim_seconds / a.revs))
    print('times: best of 3 by CPU time of this process; "x LSODA" = CPU-time ratio to '
          'LSODA at rtol %g (wall-time ratio in brackets); "err pos" = max |q(kT) - '
          'q_ref(kT)| over the %d samples of %s (units C_i + C_o), "err all" the same '
          'over all scaled states; reference compiled Rodas5P rtol 1e-11'
          % (a.rtol, a.revs + 1, 'every displacement state' if a.metric != 'positions'
             else 'the journal, ring and wheel centres'))
    hdr = '%-30s %8s %8s %15s %9s %8s %7s %7s %11s %9s %9s'
    print(hdr % ('solver', 'wall [s]', 'cpu [s]', 'x LSODA', 'steps/rev', 'rhs/rev',
                 'LU/rev', 'jac/rev', 'real-time x', 'err pos', 'err all'))
    fmt = '%-30s %8.3f %8.3f %6.2f (%6.2f) %9.1f %8.0f %7.1f %7.1f %11.4f %9.2e %9.2e'
    nq = m.nq
    ref_probes = _probes(m, ref.y)

    def errors(y):
        pos = np.abs(_probes(m, y) - ref_probes) if a.metric == 'positions' else \
            np.abs(y[:, :nq] - ref.y[:, :nq])
        return float(np.max(pos)), float(np.max(np.abs(y - ref.y)))

    def error(y):
        return errors(y)[1 if a.metric == 'states' else 0]

    def row(name, tr, wall, cpu):
        assert tr.status == 0, tr.message
        e_pos, e_all = errors(tr.y)
        print(fmt % (name, wall, cpu, c_ls / cpu, w_ls / wall, tr.naccept / a.revs,
                     tr.nfev / a.revs, tr.nlu / a.revs, tr.njev / a.revs, sim_seconds / cpu,
                     e_pos, e_all))
        return sim_seconds / cpu

    print('-- same tolerances: rtol %g, atol %g' % (a.rtol, a.atol))
    for method in methods:
        row('compiled ' + method, *compiled(method, a.rtol, a.atol))
    row('scipy LSODA', ls, w_ls, c_ls)
    # equal accuracy: each solver at the loosest rtol of its grid (atol = rtol / 100) whose
    # stroboscopic samples are within --accuracy of the reference
    print('-- equal accuracy: loosest rtol (atol = rtol/100) with err %s <= %g'
          % ('all' if a.metric == 'states' else 'pos', a.accuracy))
    grids = {'rodas5p': (1e-5, 5e-6, 3e-6, 2e-6, 1e-6, 5e-7, 2e-7),
             'rodas4': (3e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8),
             'bdf': (3e-6, 2e-6, 1.5e-6, 1e-6, 7e-7, 5e-7, 3e-7, 2e-7, 1e-7, 5e-8, 2e-8),
             'LSODA': (3e-6, 2e-6, 1.5e-6, 1e-6, 7e-7, 5e-7, 3e-7, 2e-7, 1e-7, 5e-8)}
    rtf_eq, rt_eq = {}, {}
    for name in methods + ['LSODA']:
        for rt in grids[name]:
            run = lsoda(rt, rt * 1e-2) if name == 'LSODA' else compiled(name, rt, rt * 1e-2)
            if error(run[0].y) <= a.accuracy:
                rtf_eq[name] = row(('scipy ' if name == 'LSODA' else 'compiled ') +
                                   '%s rtol %.1e' % (name, rt), *run)
                rt_eq[name] = rt
                break
        else:
            print('%-30s no rtol of %s reached %g' % (name, grids[name], a.accuracy))
    if 'bdf' in rtf_eq and 'LSODA' in rtf_eq:
        print('SIMULATOR REAL-TIME FACTOR at equal accuracy (err %s <= %g, one core, this '
              'run): compiled BDF %.2f, scipy LSODA %.2f on the same compiled model: '
              'ratio %.2f'
              % ('all' if a.metric == 'states' else 'pos', a.accuracy, rtf_eq['bdf'],
                 rtf_eq['LSODA'], rtf_eq['bdf'] / rtf_eq['LSODA']))
    if 'bdf' in rt_eq:
        # the chunks the rig's simulator and steady_state integrate: one revolution per call
        rt = rt_eq['bdf']
        for warm in (True, False):
            def chunked():
                st = bdf_state(s) if warm else None
                y, ys, nacc = y0, [y0], 0
                for k in range(a.revs):
                    tr = integrate(s, y, t_eval[k:k + 2], rtol=rt, atol=rt * 1e-2,
                                   method='bdf', event=False, state=st)
                    y = tr.y[-1]
                    ys.append(y)
                    nacc += tr.naccept
                return np.array(ys), nacc
            (ys, nacc), wall, cpu = timed(chunked)
            e_pos, e_all = errors(ys)
            print('%-30s %8.3f %8.3f %6.2f (%6.2f) %9.1f %8s %7s %7s %11.4f %9.2e %9.2e'
                  % ('BDF 1 rev/call %s %.1e' % ('warm' if warm else 'cold', rt), wall, cpu,
                     c_ls / cpu, w_ls / wall, nacc / a.revs, '', '', '', sim_seconds / cpu,
                     e_pos, e_all))
        # the rig's chunk stepper (SimCore: 20 ms chunks, 20 kHz dense output, keyphasor
        # times, the contact event, probe conversion), at the rig's tolerances and at the
        # equal-accuracy ones: a cold start and 5 chunks of settling untimed, then
        # --simcore-chunks settled chunks as the rig runs them (the first chunks after a
        # cold start cost up to twice as much: order 1, short steps)
        rig_rt, rig_at = _rig_tolerances()
        for rt_sim, at_sim in sorted({(rig_rt, rig_at), (rt, rt * 1e-2)}, reverse=True):
            def simcore():
                c = SimCore(cfg, 20000.0, speed0=m.omega(a.omega_bar), rtol=rt_sim,
                            atol=at_sim, method='bdf')
                c.y = y0.copy()
                for _ in range(5):
                    assert c.step(c.t + 0.02, c.speed, c.feed).status == 0
                t_start, nst = c.t, 0
                c0 = time.process_time()
                for _ in range(a.simcore_chunks):
                    r = c.step(c.t + 0.02, c.speed, c.feed)
                    assert r.status == 0, r.message
                    nst += r.nsteps
                return time.process_time() - c0, c.t - t_start, nst
            cpu, span, nst = min(simcore() for _ in range(2))
            print('SimCore 20 ms chunks, 20 kHz, rtol %.1e atol %.0e%s: real-time factor '
                  '%.2f (%d settled chunks, %.3f s CPU for %.2f s simulated, %.0f steps/rev)'
                  % (rt_sim, at_sim, ' (config/rig.yaml)' if (rt_sim, at_sim) ==
                     (rig_rt, rig_at) else '', span / cpu, a.simcore_chunks, cpu, span,
                     nst / (span * m.omega(a.omega_bar) / (2 * np.pi))))
    last = compiled(methods[-1], a.rtol, a.atol)[0]
    print('max |strobe(compiled %s) - strobe(LSODA)| at rtol %g = %.2e (scaled)'
          % (methods[-1], a.rtol, np.max(np.abs(last.y - ls.y))))

    # linear algebra of one step: LU + 8 solves
    J = s.J(t_eval[0], y0)
    nq = linalg.second_order_split(J)
    d = 1.0 / (0.25 * T / 200.0)
    print('linear algebra per step (factor + 8 solves, n = %d): Schur (nq = %d) %.1f us, '
          'full LU %.1f us, numba np.linalg.solve %.1f us'
          % (s.n, nq, 1e6 * _time(_lu_schur, J, nq, d), 1e6 * _time(_lu_schur, J, 0, d),
             1e6 * _time(_lu_lapack, J, d, reps=500)))
    out = np.empty(s.n)
    Jm = np.empty((s.n, s.n))
    t0 = time.perf_counter()
    for _ in range(2000):
        s.rhs(0.1, y0, s.p, out)
    t_rhs = (time.perf_counter() - t0) / 2000
    t0 = time.perf_counter()
    for _ in range(1000):
        s.jac(0.1, y0, s.p, Jm)
    t_jac = (time.perf_counter() - t0) / 1000
    print('model calls from Python: rhs %.1f us, jac %.1f us' % (1e6 * t_rhs, 1e6 * t_jac))
    # the same calls from compiled code (what the integrator pays; no Python dispatch)
    t_rhs_c = _time(_call_rhs, s.rhs, 0.1, y0, s.p, out, reps=20000)
    t_jac_c = _time(_call_jac, s.jac, 0.1, y0, s.p, Jm, reps=5000)
    print('model calls from compiled code: rhs %.2f us, jac %.2f us (per Rodas5P step: '
          '%d rhs + 1 jac = %.1f us)'
          % (1e6 * t_rhs_c, 1e6 * t_jac_c, 9, 1e6 * (9 * t_rhs_c + t_jac_c)))
    # monodromy over one period (what shooting pays per Newton step)
    for rt in (1e-6, 1e-8):
        fr, wall, cpu = timed(lambda: flow(s, y0, t_eval[0], T, variational=True, rtol=rt,
                                           atol=rt * 1e-2))
        print('flow with monodromy over one period, rtol %g: wall %.2f s, cpu %.2f s, '
              '%d steps' % (rt, wall, cpu, fr.nsteps))
    print('load average %.2f %.2f %.2f (2 cores shared)' % os.getloadavg())
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
