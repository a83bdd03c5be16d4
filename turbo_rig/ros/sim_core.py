"""The simulator's chunk stepper: model + integrator advanced along commanded ramps (no rclpy).

``SimCore.step(t1, speed1, feed1)`` integrates from the current time to ``t1`` with the
shaft speed and feed pressure ramped linearly from their current values (written into ``p``
with the model's ``set_speed_profile`` / ``set_feed_profile``), with output times at the
waveform sample grid ``k / fs`` plus the exact once-per-revolution (keyphasor) times of the
shaft angle. All physics is the model's and the integrator's; this only books the time
grid, the shaft angle and converts states to SI probe positions.
"""
from dataclasses import dataclass, field

import numpy as np

from turbo_rig.config.errors import ConfigError


def probe_name(bearing_name):
    """``compressor_bearing`` -> ``compressor`` (topic and rerun names)."""
    return bearing_name[:-len('_bearing')] if bearing_name.endswith('_bearing') \
        else bearing_name


def revolution_times(t0, t1, phi0, w0, w1, tol=1e-9):
    """Times in (t0, t1] where the shaft angle phi = phi0 + int w dt crosses 2*pi*k.

    The speed ramps linearly from w0 to w1 (rad/s) over [t0, t1]. A crossing within ``tol``
    revolutions of the chunk end belongs to this chunk, one within ``tol`` of its start to the
    previous one, so consecutive chunks neither repeat nor miss a revolution. Returns
    (times, k).
    """
    dt = t1 - t0
    a = 0.5 * (w1 - w0) / dt
    phi1 = chunk_angle(phi0, w0, w1, dt)
    k0 = int(np.floor(phi0 / (2 * np.pi) + tol)) + 1
    k1 = int(np.floor(phi1 / (2 * np.pi) + tol))
    if k1 < k0:
        return np.empty(0), np.empty(0, dtype=int)
    ks = np.arange(k0, k1 + 1)
    d = 2 * np.pi * ks - phi0
    if abs(a) * dt * dt < 1e-12 * max(1.0, abs(w0) * dt):
        tau = d / w0
    else:  # a tau^2 + w0 tau - d = 0, root continuous as a -> 0
        tau = 2 * d / (w0 + np.sqrt(np.maximum(w0 * w0 + 4 * a * d, 0.0)))
    tau = np.clip(tau, 0.0, dt)
    return t0 + tau, ks


def chunk_end(t, chunk):
    """End time (s) of the chunk that starts at ``t`` (s): a multiple of ``chunk``.

    Chunk ends sit on the grid k * chunk instead of accumulating ``t + chunk``: 400 chunks
    of 0.02 s end at 8.0 s exactly, where the sum ends at 7.99999999999992 s and loses
    the samples and the analysis window due at 8.0 s. A start on the grid (to rounding)
    runs one chunk; a start off it (after a live change of ``chunk``) runs to the grid
    point between 0.5 and 1.5 chunks away.
    """
    return float((np.floor(t / chunk + 0.5) + 1.0) * chunk)


def chunk_angle(phi0, w0, w1, dt):
    """Shaft angle at the end of a chunk with the speed ramped linearly from w0 to w1."""
    return phi0 + 0.5 * (w0 + w1) * dt


@dataclass
class ChunkResult:
    """One advanced chunk in SI.

    t : (k,) output times (s); is_sample : uniform waveform samples; is_rev : keyphasor
    times; phi : shaft angle (rad); speed : shaft speed (rad/s); journal / ring : dict
    probe -> (k, 2) positions (m); ring_speed : dict probe -> (k,) ring spin (rad/s);
    ecc : (k, n_films) eccentricity ratios; status : 0 ok, 1 film contact, -1 failure;
    message; t_event; ecc_event (eccentricities at the event); wall : seconds spent.
    """

    t: np.ndarray
    is_sample: np.ndarray
    is_rev: np.ndarray
    phi: np.ndarray
    speed: np.ndarray
    journal: dict
    ring: dict
    ring_speed: dict
    ecc: np.ndarray
    feed: float
    status: int = 0
    message: str = ''
    t_event: float = float('nan')
    ecc_event: np.ndarray = field(default_factory=lambda: np.empty(0))
    nsteps: int = 0

    def positions(self, name, part):
        """The (k, 2) x, y track (m) of probe ``name``'s ``part``: 'journal' or 'ring'."""
        return (self.journal if part == 'journal' else self.ring)[name]


def waveform_channels(parts):
    """Channel names of the waveform block (``name[unit]``) for the probes ``parts``
    ([(probe, 'journal' | 'ring')]): time, shaft angle, shaft speed, then x, y per probe and
    the spin of each ring.
    """
    names = ['t[s]', 'phi[rad]', 'speed[rad/s]']
    for name, part in parts:
        names += ['%s/%s/x[m]' % (name, part), '%s/%s/y[m]' % (name, part)]
        if part == 'ring':
            names.append('%s/ring/spin[rad/s]' % name)
    return names


def waveform_block(r, parts):
    """The uniform samples of a :class:`ChunkResult` as a (samples, channels) array in the
    order of :func:`waveform_channels`.
    """
    sel = np.flatnonzero(r.is_sample)
    cols = [r.t[sel], r.phi[sel], r.speed[sel]]
    for name, part in parts:
        xy = r.positions(name, part)[sel]
        cols += [xy[:, 0], xy[:, 1]]
        if part == 'ring':
            cols.append(r.ring_speed[name][sel])
    return np.column_stack(cols)


class SimCore:
    """Owns the model, the state and the time grid of the simulator."""

    def __init__(self, config_path, sample_rate, speed0=None, feed0=None, rtol=1e-6,
                 atol=1e-8, method=None):
        from turbo_rig.analysis.response import solver_method
        from turbo_rig.config import load_config
        from turbo_rig.model import build_model
        self.cfg = load_config(config_path)
        self.model = m = build_model(self.cfg)
        self.method = solver_method(m, method)     # default: the config's solver.method
        self.fs = float(sample_rate)
        op = self.cfg.get('operating', {}) or {}
        self.speed = float(op.get('speed', 0.0) if speed0 is None else speed0)
        self.feed = float(op.get('feed_pressure', 1e5) if feed0 is None else feed0)
        if not self.speed > 0:
            raise ConfigError('parameter initial_speed', 'shaft speed must be > 0 to start',
                              '(0, 1e5] rad/s')
        self.rtol, self.atol = float(rtol), float(atol)
        self.system = m.system(speed=self.speed, feed_pressure=self.feed)
        self.p = self.system.p
        self.y = np.zeros(m.n_states)
        self.t = 0.0
        self.phi = 0.0
        self.n_sample = 0          # index of the next waveform sample k / fs
        self.bearings = [b for b in m.bearings]
        self.ring_bearings = [i for i, b in enumerate(m.bearings) if b.kind == 'floating_ring']
        self.probes = [probe_name(b.name) for b in m.bearings]
        self.film_names = m.film_names()
        self.stopped = False
        # the model computes the shaft angle from the profile knots in p (constant speed
        # before the first knot); each chunk writes only its own two knots, so the angle the
        # model sees at the chunk start is w0*t0: the imbalance phases are shifted by the
        # difference to the true accumulated angle (continuous forcing across chunks)
        idx = m.param_index
        self._phase_idx = [idx[k] for k in idx if k.startswith('phase.')]
        self._phase0 = np.array([self.p[i] for i in self._phase_idx])
        from turbo_rig.solvers.integrate import bdf_state
        # BDF continues from chunk to chunk (order, step, history, LU) instead of
        # restarting at order 1 in every chunk
        self._bdf = bdf_state(self.system) if self.method == 'bdf' else None

    @property
    def ts(self):
        return self.model.time_scale

    @property
    def parts(self):
        """The probes: [(probe, 'journal'), (probe, 'ring') for a floating ring bearing]."""
        out = []
        for i, b in enumerate(self.bearings):
            out += [(self.probes[i], 'journal')] + \
                ([(self.probes[i], 'ring')] if b.kind == 'floating_ring' else [])
        return out

    def settle(self, duration):
        """Integrate ``duration`` s at the initial speed (transient before t = 0)."""
        if duration <= 0:
            return 0
        from turbo_rig.solvers.integrate import integrate
        m, ts = self.model, self.ts
        m.set_speed_profile(self.p, [0.0], [self.speed * ts])
        m.set_feed_profile(self.p, [0.0], [self.feed])
        tr = integrate(self.system, self.y, np.array([0.0, duration / ts]), self.rtol,
                       self.atol, method=self.method)
        if tr.status != 0:
            raise RuntimeError('settling at %.1f rad/s failed: %s' % (self.speed, tr.message))
        self.y = tr.y[-1].copy()
        self.phi = self.speed * duration      # shaft angle continues into t = 0
        return tr.nsteps

    def step(self, t1, speed1, feed1):
        """Advance to ``t1`` (s) ramping to ``speed1`` (rad/s) and ``feed1`` (Pa)."""
        from turbo_rig.solvers.integrate import integrate
        m, ts = self.model, self.ts
        t0, w0, w1 = self.t, self.speed, float(speed1)
        if not (t1 > t0):
            raise ValueError('t1 must be after the current time')
        m.set_speed_profile(self.p, [t0 / ts, t1 / ts], [w0 * ts, w1 * ts])
        m.set_feed_profile(self.p, [t0 / ts, t1 / ts], [self.feed, float(feed1)])
        shift = self.phi - w0 * t0
        for i, ph in zip(self._phase_idx, self._phase0):
            self.p[i] = ph + shift
        k_end = int(np.floor(t1 * self.fs + 1e-9))
        ks = np.arange(self.n_sample, k_end + 1)
        ts_samples = ks / self.fs
        ts_samples = ts_samples[ts_samples > t0 - 1e-15]
        t_rev, _ = revolution_times(t0, t1, self.phi, w0, w1)
        t_all = np.concatenate([[t0], ts_samples, t_rev, [t1]])
        kind = np.concatenate([[0], np.ones(ts_samples.size), 2 * np.ones(t_rev.size), [0]])
        order = np.lexsort((kind, t_all))
        t_all, kind = t_all[order], kind[order]
        # merge times closer than 1e-12 s (a sample that is also a revolution time)
        keep = np.concatenate([[True], np.diff(t_all) > 1e-12])
        is_sample = np.zeros(t_all.size, bool)
        is_rev = np.zeros(t_all.size, bool)
        grp = np.cumsum(keep) - 1
        is_sample_g = np.zeros(keep.sum(), bool)
        is_rev_g = np.zeros(keep.sum(), bool)
        np.logical_or.at(is_sample_g, grp, kind == 1)
        np.logical_or.at(is_rev_g, grp, kind == 2)
        t_out = t_all[keep]
        t_out[-1] = t1      # a merged sample within 1e-12 s: end exactly where the next starts
        is_sample, is_rev = is_sample_g, is_rev_g
        # BDF: dense output between steps (landing on every waveform sample would cut its
        # steps short); the one-step Rosenbrock methods land on every output time
        if self.method == 'bdf' and self._bdf is None:     # method set live to bdf
            from turbo_rig.solvers.integrate import bdf_state
            self._bdf = bdf_state(self.system)
        state = self._bdf if self.method == 'bdf' else None  # a live switch away: no state
        tr = integrate(self.system, self.y, t_out / ts, self.rtol, self.atol,
                       method=self.method, land=self.method != 'bdf', state=state)
        n = tr.t.size
        t = t_out[:n]
        tau = t - t0
        dt = t1 - t0
        speed = w0 + (w1 - w0) * tau / dt
        phi = self.phi + w0 * tau + 0.5 * (w1 - w0) / dt * tau * tau
        y = tr.y
        journal, ring, ring_speed = {}, {}, {}
        for i, b in enumerate(self.bearings):
            jx, jy = m.journal_position(y, i)
            journal[self.probes[i]] = np.column_stack([jx, jy])
            if b.kind == 'floating_ring':
                rx, ry = m.ring_position(y, i)
                ring[self.probes[i]] = np.column_stack([rx, ry])
        rs = m.ring_speeds(t / ts, y, self.p) if self.ring_bearings and n \
            else np.empty((n, 0))
        for k, i in enumerate(self.ring_bearings):
            ring_speed[self.probes[i]] = rs[:, k]
        ecc = np.atleast_2d(m.film_eccentricities(y, self.p, t_bar=t / ts))
        res = ChunkResult(t=t, is_sample=is_sample[:n], is_rev=is_rev[:n], phi=phi,
                          speed=speed, journal=journal, ring=ring, ring_speed=ring_speed,
                          ecc=ecc, feed=float(feed1), status=tr.status, message=tr.message,
                          nsteps=tr.nsteps)
        if tr.status == 0:
            self.t, self.speed, self.feed = float(t1), w1, float(feed1)
            self.phi = float(chunk_angle(self.phi, w0, w1, t1 - t0))
            self.y = tr.y[-1].copy()
            self.n_sample = k_end + 1
        else:
            self.stopped = True
            if tr.status == 1:
                res.t_event = float(tr.t_event) * ts
                res.ecc_event = np.asarray(m.film_eccentricities(tr.y_event, self.p,
                                                                 t_bar=tr.t_event))
        return res
