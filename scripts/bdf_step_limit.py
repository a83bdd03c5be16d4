"""What sets the BDF's step count on the paper rotor at omega_bar 10 (issue 12, point 3).

Measurement script behind docs/performance.md section 2b; it changes nothing in turbo_rig.
Three parts, each on the paper rotor at omega_bar 10 (29,909 rpm), settled from rest, then
10 revolutions timed (CPU, best of 2) at the rig's BDF tolerances (rtol 5e-7; atol rtol/50):

1. steps per revolution against the shaft's Rayleigh damping ``beta`` (config 2e-6 s): if
   the lightly damped shaft modes set the step, the count follows the damping;
2. the order the BDF runs at (sampled every T/100 from a resumed state) and the
   lightly damped modes of the Jacobian with their angle from the negative real axis
   (BDF/NDF orders 3, 4, 5 are stable only inside about 86/80, 73/66, 52 degrees);
3. the cost of one step by parts: the same run with the rhs, then the Jacobian, called
   twice per evaluation (compiled wrappers), against the plain one (medians of 7);
4. a Craig-Bampton reduction of the shaft (prototype: ``rotor._flexible_map`` replaced in
   this process only): the forced DOFs (journal and imbalance-disk x, y) kept physical,
   optionally the wheels' tilts (a, b at nodes 1 and 6: their gyroscopics) too, plus the k
   lowest fixed-interface modes; probe positions once per revolution against the full
   model (units C_i + C_o), steps and CPU per revolution; and with the error control on
   the modal coordinates loosened (their atol times 10 ... 1e4).

Run: ``.venv/bin/python scripts/bdf_step_limit.py [--part 1 2 3 4]``
"""
import argparse
import copy
import os
import time

import numpy as np
import scipy.linalg as sla

import turbo_rig.model.rotor as rotor
from turbo_rig.config import load_config
from turbo_rig.model import build_model
from turbo_rig.solvers import bdf
from turbo_rig.solvers.integrate import bdf_state, integrate

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, '..', 'config', 'paper_turbocharger.yaml')
RTOL = 5e-7
OMEGA_BAR = 10.0
_flexible_map = rotor._flexible_map
REDUCTION = {}


def _cb_map(z, M, K, forced):
    """Craig-Bampton T (boundary DOFs, static constraint modes, k fixed-interface modes)."""
    T0, labels, kinds = _flexible_map(z, M, K, forced)
    if not REDUCTION:
        return T0, labels, kinds
    nf = 4 * len(z)
    bset = set(forced)
    for node0 in REDUCTION['tilts']:
        bset.update((rotor.dof(node0, 'a'), rotor.dof(node0, 'b')))
    bset = sorted(bset)
    iset = [k for k in range(nf) if k not in bset]
    Kii, Kib, Mii = K[np.ix_(iset, iset)], K[np.ix_(iset, bset)], M[np.ix_(iset, iset)]
    psi = -np.linalg.solve(Kii, Kib)
    _, phi = sla.eigh(Kii, Mii)
    k = REDUCTION['k']
    phi = phi[:, :k] / np.abs(phi[:, :k]).max(axis=0)
    T = np.zeros((nf, len(bset) + k))
    T[bset, np.arange(len(bset))] = 1.0
    T[np.ix_(iset, np.arange(len(bset)))] = psi
    T[np.ix_(iset, len(bset) + np.arange(k))] = phi
    return (T, [labels[b] for b in bset] + ['mode%d' % j for j in range(k)],
            [kinds[b] for b in bset] + ['translation'] * k)


rotor._flexible_map = _cb_map


def _model(beta=None, reduction=None):
    cfg = copy.deepcopy(load_config(CONFIG))
    if beta is not None:
        cfg['shaft']['rayleigh_beta'] = beta
    REDUCTION.clear()
    REDUCTION.update(reduction or {})
    m = build_model(cfg)
    return m, m.system(omega_bar=OMEGA_BAR)


def _settle(s, revs):
    T = s.period(s.p)
    st = integrate(s, np.zeros(s.n), T * np.arange(revs + 1), rtol=1e-9, atol=1e-11,
                   method='bdf', event=False)
    return st, T


def _timed(s, y, t_eval):
    best = None
    for _ in range(2):
        c0 = time.process_time()
        tr = integrate(s, y, t_eval, rtol=RTOL, atol=RTOL / 50, method='bdf', event=False)
        c = time.process_time() - c0
        best = c if best is None else min(best, c)
    return tr, best


def part_damping():
    print('1. steps per revolution against the shaft damping (rtol %g)' % RTOL)
    print('   %-12s %9s %8s %13s %10s'
          % ('beta [s]', 'steps/rev', 'LU/rev', 'CPU/rev [ms]', 'amplitude'))
    for beta in (0.0, 1e-6, 2e-6, 4e-6, 1e-5, 4e-5):
        _, s = _model(beta)
        st, T = _settle(s, 20)
        tr, c = _timed(s, st.y[-1], T * (20 + np.arange(11)))
        print('   %-12s %9.0f %8.0f %13.3f %10.3f%s'
              % ('%g' % beta, tr.naccept / 10, tr.nlu / 10, c / 10 * 1e3,
                 np.abs(tr.y[:, :4]).max(), '   (config)' if beta == 2e-6 else ''))


def part_modes():
    m, s = _model()
    st, T = _settle(s, 20)
    y = st.y[-1]
    state = bdf_state(s)
    n_samples = 1000
    tt = T * (20 + 10 * np.arange(n_samples + 1) / n_samples)
    orders = []
    for k in range(n_samples):
        tr = integrate(s, y, tt[k:k + 2], rtol=RTOL, atol=RTOL / 50, method='bdf',
                       event=False, land=False, state=state)
        y = tr.y[-1]
        orders.append(int(state.ws[bdf.W_ORDER]))
    tr = integrate(s, st.y[-1], T * (20 + np.arange(11)), rtol=RTOL, atol=RTOL / 50,
                   method='bdf', event=False)
    h = 10 * T / tr.naccept
    shares = ', '.join('%d: %.0f %%' % (o, 100 * orders.count(o) / n_samples)
                       for o in sorted(set(orders)))
    print('2. BDF order over 10 revolutions (share of %d samples): %s; mean step %.2e '
          '(T / %.0f)' % (n_samples, shares, h, T / h))
    J = s.J(0.0, st.y[-1])
    lam = np.linalg.eigvals(J)
    lam = lam[(lam.imag > 1.0)]
    lam = lam[np.argsort(lam.imag)]
    print('   oscillatory modes of the Jacobian (model units; angle from the negative real '
          'axis; |lambda h| at the mean step):')
    for v in lam:
        ang = np.degrees(np.arctan2(v.imag, -v.real))
        print('   %9.1f %+9.1fi  angle %5.1f deg  damping ratio %.3f  |lambda h| %.2f'
              % (v.real, v.imag, ang, -v.real / abs(v), abs(v) * h))


def part_step_cost():
    import dataclasses

    import numba as nb

    from turbo_rig.solvers.signatures import JAC_SIG, RHS_SIG
    _, s = _model()
    f0, j0 = s.rhs, s.jac

    @nb.njit(RHS_SIG)
    def rhs1(t, y, p, out):
        f0(t, y, p, out)

    @nb.njit(RHS_SIG)
    def rhs2(t, y, p, out):
        f0(t, y, p, out)
        f0(t, y, p, out)

    @nb.njit(JAC_SIG)
    def jac1(t, y, p, J):
        j0(t, y, p, J)

    @nb.njit(JAC_SIG)
    def jac2(t, y, p, J):
        j0(t, y, p, J)
        j0(t, y, p, J)

    st, T = _settle(s, 20)
    tt = T * (20 + np.arange(31))
    variants = {'plain': (rhs1, jac1), 'rhs twice': (rhs2, jac1), 'jac twice': (rhs1, jac2)}
    systems = {k: dataclasses.replace(s, rhs=f, jac=j) for k, (f, j) in variants.items()}
    cpu = {k: [] for k in systems}
    for ss in systems.values():
        integrate(ss, st.y[-1], tt[:3], rtol=RTOL, atol=RTOL / 50, method='bdf', event=False)
    for _ in range(7):
        for k, ss in systems.items():
            c0 = time.process_time()
            tr = integrate(ss, st.y[-1], tt, rtol=RTOL, atol=RTOL / 50, method='bdf',
                           event=False)
            cpu[k].append(time.process_time() - c0)
    med = {k: float(np.median(v)) for k, v in cpu.items()}
    step = med['plain'] / tr.naccept
    t_rhs = (med['rhs twice'] - med['plain']) / tr.nfev
    t_jac = (med['jac twice'] - med['plain']) / tr.njev
    print('3. one step %.2f us (30 revolutions, %d steps, %.2f rhs and %.2f Jacobians per '
          'step): rhs %.2f us per call (%.0f %% of the step), Jacobian %.2f us per call '
          '(%.0f %%), the rest (LU, solves, vector work) %.0f %%'
          % (1e6 * step, tr.naccept, tr.nfev / tr.naccept, tr.njev / tr.naccept, 1e6 * t_rhs,
             100 * t_rhs * tr.nfev / med['plain'], 1e6 * t_jac,
             100 * t_jac * tr.njev / med['plain'],
             100 - 100 * (t_rhs * tr.nfev + t_jac * tr.njev) / med['plain']))


def _probes(m, Y):
    """Journal, ring and wheel centres (x, y) of states Y, units C_i + C_o (rows)."""
    return m.centres(Y) / m.length_scale


def _atol(m, s, rtol, modal_factor):
    """atol rtol/50 on every state, times ``modal_factor`` on the modal coordinates."""
    atol = np.full(s.n, rtol / 50)
    k = REDUCTION.get('k', 0)
    for j in range(m.nr - k, m.nr):
        atol[j] *= modal_factor
        atol[m.nq + j] *= modal_factor
    return atol


def part_reduction():
    print('4. Craig-Bampton shaft (boundary: journal and imbalance-disk x, y [+ wheel tilts]) '
          'against the full model, 40 revolutions from rest; "model error": both at rtol '
          '1e-9; "run error": the reduced model at the timed tolerances against the full '
          'model at 1e-9; "modal atol": the factor on atol of the modal coordinates')
    print('   %-28s %6s %6s %6s %9s %13s %-31s %s'
          % ('shaft model', 'states', 'rtol', 'modal', 'steps/rev', 'CPU/rev [ms]',
             'model error, rev 10/20/30/40', 'run error, rev 10/20/30/40'))
    ref = None
    cases = [(None, RTOL, 1.0)] + [(dict(k=k, tilts=()), RTOL, 1.0) for k in (2, 4, 8)] + \
        [(dict(k=k, tilts=(0, 5)), RTOL, 1.0) for k in (2, 4, 6)] + \
        [(dict(k=2, tilts=(0, 5)), RTOL, f) for f in (10.0, 100.0, 1e4)] + \
        [(dict(k=2, tilts=(0, 5)), 3e-7, 1e4), (dict(k=4, tilts=(0, 5)), RTOL, 1e4)]
    for red, rtol, factor in cases:
        m, s = _model(reduction=red)
        st, T = _settle(s, 40)
        atol = _atol(m, s, rtol, factor)
        best = None
        for _ in range(2):
            c0 = time.process_time()
            tr = integrate(s, st.y[-11], T * (30 + np.arange(11)), rtol=rtol, atol=atol,
                           method='bdf', event=False)
            c = time.process_time() - c0
            best = c if best is None else min(best, c)
        run = integrate(s, np.zeros(s.n), T * np.arange(41), rtol=rtol, atol=atol,
                        method='bdf', event=False)
        phys = _probes(m, st.y)
        name = 'full (24 shaft DOFs)' if red is None else '%d boundary + %d modes' % (
            8 + 2 * len(red['tilts']), red['k'])
        if ref is None:
            ref = phys
        pick = [10, 20, 30, 40]
        model_err = '-' if red is None else ' / '.join(
            '%.1e' % e for e in np.abs(phys - ref)[:, pick].max(axis=0))
        run_err = ' / '.join('%.1e' % e for e in
                             np.abs(_probes(m, run.y) - ref)[:, pick].max(axis=0))
        print('   %-28s %6d %6.0e %6g %9.0f %13.3f %-31s %s'
              % (name, s.n, rtol, factor, tr.naccept / 10, best / 10 * 1e3, model_err,
                 run_err))
    print('   (probe amplitude %.2f; units C_i + C_o)' % np.abs(ref).max())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--part', type=int, nargs='*', default=[1, 2, 3, 4])
    a = ap.parse_args(argv)
    for k in a.part:
        {1: part_damping, 2: part_modes, 3: part_step_cost, 4: part_reduction}[k]()
    print('load average %.2f %.2f %.2f (2 cores shared)' % os.getloadavg())
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
