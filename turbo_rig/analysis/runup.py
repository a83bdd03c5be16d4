"""Run-up / run-down through a speed range with the speed profile written into the model.

The shaft speed follows a linear ramp omega_bar(t) from ``omega_bar_start`` to
``omega_bar_end`` over ``duration_s`` seconds (the model carries the imbalance's
Omega-dot term). Outputs are sampled ``samples_per_rev`` times per *shaft revolution*: the
output times solve angle(t) = 2*pi*j/samples_per_rev exactly on the piecewise-linear
profile (quadratic per segment), and the integrator lands on each of them, so the keyphasor
samples (angle = 2*pi*k) are exact. The start state is the steady response at the start
speed (forcing phase 0). Waterfall by computed order tracking
(:func:`turbo_rig.analysis.waterfall.waterfall_runup`). SI outputs.
"""
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from turbo_rig.analysis.response import (CHUNK_REVS, _Counter, _stop, apply_params,
                                         bearing_index, check_omega_bar, contact_report,
                                         default_probe, solver_method, steady_state,
                                         tolerances)
from turbo_rig.config.errors import ConfigError
from turbo_rig.solvers.integrate import integrate


@dataclass
class RunupResult:
    """A run-up (or run-down) record (SI).

    t (n,) s; omega (n,) shaft speed rad/s; omega_bar (n,); journal, ring : dict bearing ->
    (n, 2) m; keyphasor_t (m,) s, keyphasor_omega_bar (m,), keyphasor_y (m, n_states) scaled
    states at the exact once-per-revolution marks; status 'ok' | 'contact' | 'interrupted' |
    'failed', contact dict or None; probe (bearing name); stats.
    """

    t: np.ndarray
    omega: np.ndarray
    omega_bar: np.ndarray
    journal: dict
    ring: dict
    keyphasor_t: np.ndarray
    keyphasor_omega_bar: np.ndarray
    keyphasor_y: np.ndarray
    status: str
    contact: Optional[dict]
    probe: str
    samples_per_rev: int
    stats: dict = field(default_factory=dict)
    message: str = ''
    params: dict = field(default_factory=dict)

    def keyphasor_journal(self, model, bearing=None):
        """(m, 2) journal centre (m) of ``bearing`` (default probe) at the keyphasor marks."""
        b = bearing_index(model, self.probe if bearing is None else bearing)
        x, y = model.journal_position(self.keyphasor_y, b)
        return np.column_stack([x, y])

    def waterfall(self, window_revs=None, full=False, max_order=4.0, bearing=None):
        """Order-tracked waterfall of the probe journal x (``full``: x + i y, forward and
        backward whirl) along the ramp; speeds in rad/s. window_revs : revolutions per
        window (default min(32, max(4, revolutions // 8))).
        """
        from turbo_rig.analysis.waterfall import waterfall_runup
        if window_revs is None:
            window_revs = min(32, max(4, len(self.keyphasor_t) // 8))
        j = self.journal[self.probe if bearing is None else bearing]
        x = j[:, 0] + 1j * j[:, 1] if full else j[:, 0]
        return waterfall_runup(self.t, x, self.omega, window_revs=window_revs,
                               max_order=max_order)

    def save(self, path, model=None):
        """NPZ with the time histories and keyphasor samples."""
        import json
        import os
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        arrays = {'t': self.t, 'omega': self.omega, 'omega_bar': self.omega_bar,
                  'keyphasor_t': self.keyphasor_t,
                  'keyphasor_omega_bar': self.keyphasor_omega_bar,
                  'keyphasor_y': self.keyphasor_y}
        for k, v in self.journal.items():
            arrays['journal__' + k] = v
        for k, v in self.ring.items():
            arrays['ring__' + k] = v
        meta = {'status': self.status, 'contact': self.contact, 'probe': self.probe,
                'samples_per_rev': self.samples_per_rev, 'message': self.message,
                'params': self.params,
                'stats': {k: v for k, v in self.stats.items() if np.isscalar(v)}}
        np.savez_compressed(path, meta=np.array(json.dumps(meta)), **arrays)


def angle_times(t_knots, w_knots, angles):
    """Times at which the shaft angle int_0^t w dt reaches ``angles`` for a piecewise-linear
    speed profile (knots t, w; constant before the first knot, w > 0). Any consistent
    units (model time and rad per model time). Exact (quadratic per segment).
    """
    t_k = np.asarray(t_knots, float)
    w_k = np.asarray(w_knots, float)
    a = np.asarray(angles, float)
    if np.any(w_k <= 0):
        raise ConfigError('speed_profile', 'speed must stay > 0 for keyphasor times', '> 0')
    # angle at each knot (angle 0 at t = 0; before t_k[0] the speed is w_k[0])
    ang_k = np.empty(t_k.size)
    ang_k[0] = w_k[0] * t_k[0]
    for i in range(1, t_k.size):
        ang_k[i] = ang_k[i - 1] + 0.5 * (w_k[i] + w_k[i - 1]) * (t_k[i] - t_k[i - 1])
    out = np.empty_like(a)
    for j, th in enumerate(a):
        if th <= ang_k[0]:
            out[j] = th / w_k[0]
            continue
        i = int(np.searchsorted(ang_k, th, side='right')) - 1
        if i >= t_k.size - 1:
            out[j] = t_k[-1] + (th - ang_k[-1]) / w_k[-1]
            continue
        w0 = w_k[i]
        s = (w_k[i + 1] - w0) / (t_k[i + 1] - t_k[i])
        d = th - ang_k[i]
        # w0 tau + s tau^2 / 2 = d, stable root
        tau = 2.0 * d / (w0 + np.sqrt(max(w0 * w0 + 2.0 * s * d, 0.0)))
        out[j] = t_k[i] + tau
    return out


def runup(model, omega_bar_start, omega_bar_end, duration_s, feed_pressure=None,
          samples_per_rev=64, params=None, probe=None, rtol=None, atol=None,
          n_settle=100, y0=None, progress=False, feed_profile=None, method=None):
    """Run-up (start < end) or run-down (start > end) along a linear speed ramp.

    omega_bar_start, omega_bar_end : dimensionless speeds; duration_s : ramp duration (s);
    feed_pressure : constant oil-feed pressure (Pa, default config); params : as in
    :func:`~turbo_rig.analysis.response.steady_state`; n_settle : revolutions at the start
    speed before the ramp (skipped when ``y0`` is given); progress : tqdm bar over the
    ramp's revolutions. feed_profile : optional (times_s, pressures_Pa) knots of a
    piecewise-linear feed pressure along the ramp (time 0 = ramp start; overrides
    ``feed_pressure`` during the ramp; the settling run uses its first value). method :
    integrator (default config ``solver.method``).
    Returns :class:`RunupResult` (Ctrl-C keeps what is done).
    """
    wall0 = time.perf_counter()
    w0 = check_omega_bar(omega_bar_start, 'omega_bar_start')
    w1 = check_omega_bar(omega_bar_end, 'omega_bar_end')
    if not (np.isfinite(duration_s) and 1e-4 <= duration_s <= 1e4):
        raise ConfigError('duration_s', 'value %r out of range' % (duration_s,),
                          '[1e-4, 1e4] s')
    if int(samples_per_rev) != samples_per_rev or not 8 <= samples_per_rev <= 4096:
        raise ConfigError('samples_per_rev', 'value %r out of range' % (samples_per_rev,),
                          'integer in [8, 4096]')
    spr = int(samples_per_rev)
    rtol, atol = tolerances(model, rtol, atol)
    method = solver_method(model, method)
    probe = default_probe(model) if probe is None else probe
    bearing_index(model, probe)
    prm = dict(params or {})
    if feed_pressure is not None:
        prm['feed_pressure'] = feed_pressure
    ts = model.time_scale
    t_end_bar = duration_s / ts
    if feed_profile is not None:
        fk_t, fk_p = (np.atleast_1d(np.asarray(v, float)) for v in feed_profile)
        model.set_feed_profile(model.make_p(omega_bar=w0), fk_t / ts, fk_p)   # validates
        prm['feed_pressure'] = float(fk_p[0])
    if y0 is None:
        st = steady_state(model, w0, n_transient=n_settle, n_keep=1, samples_per_rev=8,
                          rtol=rtol, atol=atol, params=prm, probe=probe, keep_y=False,
                          method=method)
        if st.status != 'ok':
            return _empty(model, st, probe, spr, prm)
        y0 = st.y_end
    p = apply_params(model, model.make_p(omega_bar=w0), prm)
    model.set_speed_profile(p, [0.0, t_end_bar], [w0, w1])
    if feed_profile is not None:
        model.set_feed_profile(p, fk_t / ts, fk_p)
    system = model.system_from_p(p)
    total_angle = 0.5 * (w0 + w1) * t_end_bar
    n_out = int(np.floor(total_angle / (2 * np.pi) * spr + 1e-9))
    t_out = angle_times([0.0, t_end_bar], [w0, w1], 2 * np.pi / spr * np.arange(n_out + 1))
    t_out[0] = 0.0
    cnt = _Counter()
    y = np.array(y0, float)
    t = 0.0
    h0 = None
    status, message = 'ok', ''
    ts_list, ys_list = [], []
    chunk = CHUNK_REVS * spr
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n_out // spr, desc='run-up' if w1 >= w0 else 'run-down',
                   unit='rev')
    ramp0 = time.perf_counter()
    try:
        i = 0
        while i < n_out:
            j = min(i + chunk, n_out)
            te = t_out[i:j + 1]
            tr = integrate(system, y, te, rtol=rtol, atol=atol, h0=h0, method=method)
            cnt.add(tr)
            k = len(tr.t)
            ts_list.append(tr.t[:k - 1] if tr.status == 0 else tr.t)
            ys_list.append(tr.y[:k - 1] if tr.status == 0 else tr.y)
            if tr.status != 0:
                status, y, t, message = _stop(tr, y, t)
                break
            h0 = tr.extra['h_last']
            y, t = tr.y[-1].copy(), te[-1]
            if bar is not None:
                bar.update((j - i) // spr)
            i = j
    except KeyboardInterrupt:
        status, message = 'interrupted', 'interrupted by the user (Ctrl-C)'
    finally:
        if bar is not None:
            bar.close()
    contact = None
    if status == 'contact':
        w_now = float(model.shaft_speed(t, p))
        contact = contact_report(model, p, t, y, w_now)
        message = 'film %s reached eccentricity %.4g at t = %.6g s, %.1f rad/s' % (
            contact['film'], contact['eccentricity'], contact['time_s'], w_now)
    tb = np.concatenate(ts_list) if ts_list else np.empty(0)
    Y = np.vstack(ys_list) if ys_list else np.empty((0, model.n_states))
    wbar = np.interp(tb, [0.0, t_end_bar], [w0, w1])
    journal, ring = _positions(model, Y)
    kp = np.arange(0, len(tb), spr)
    stats = dict(cnt.d)
    stats.update({'wall_s': time.perf_counter() - wall0, 'revolutions': len(kp),
                  'rtol': rtol, 'atol': atol, 'method': method,
                  'duration_s': float(duration_s),
                  'simulated_s': float(tb[-1] * ts) if len(tb) else 0.0})
    stats['ramp_wall_s'] = time.perf_counter() - ramp0
    stats['real_time_factor'] = stats['simulated_s'] / max(stats['ramp_wall_s'], 1e-12)
    return RunupResult(tb * ts, wbar / ts, wbar, journal, ring, tb[kp] * ts, wbar[kp], Y[kp],
                       status, contact, probe, spr, stats, message, prm)


def _positions(model, Y):
    journal, ring = {}, {}
    for b, info in enumerate(model.bearings):
        jx, jy = model.journal_position(Y, b)
        journal[info.name] = np.column_stack([jx, jy])
        if info.ring_state >= 0:
            rx, ry = model.ring_position(Y, b)
            ring[info.name] = np.column_stack([rx, ry])
    return journal, ring


def _empty(model, st, probe, spr, prm):
    """RunupResult of a run that failed before the ramp (contact while settling)."""
    journal, ring = _positions(model, np.empty((0, model.n_states)))
    e = np.empty(0)
    return RunupResult(e, e, e, journal, ring, e, e, np.empty((0, model.n_states)), st.status,
                       st.contact, probe, spr, dict(st.stats), 'before the ramp: ' + st.message,
                       prm)
