"""Windowing of the simulator's waveform blocks for the analyzer (no rclpy, no DSP of its own).

Blocks (samples x channels, labelled as in :func:`turbo_rig.ros.topics.waveform_layout`) are
buffered; every ``step_revs`` shaft revolutions a window of the last ``window_revs``
revolutions is analysed with :mod:`turbo_rig.analysis` (spectra, subsynchronous peak, 1x
phasor, motion type from the keyphasor samples, film features and the streaming onset
detector with hysteresis), all probes and films of the window at once
(:mod:`turbo_rig.analysis.live_window`: about 5 ms per window of 4 probes at 30,000 rpm and
20 kHz, ``bench/bench_analyzer_window.py``). Used by the analyzer node and, unchanged, on a
direct run of the dynamics engine (tests), so both go through the same analysis. With
``keyphasor_wait`` (the node: 2 blocks) a complete window waits until every probe has a
keyphasor past its end, so its motion type does not depend on the order in which the
keyphasor and waveform topics arrive (:meth:`WindowAnalyzer.add_block`).

The verdict (:class:`~turbo_rig.analysis.onset_verdict.LiveIntervals`): an onset needs
``min_points`` consecutive unstable windows (default 3), the first ``skip_first`` windows
(default 3: the start-up transient from the static equilibrium, which rings at the films'
natural whirl, e.g. 0.94x on both bearings at once) are ignored, and intervals of a film
closer than ``merge_within`` rad/s are one interval. The events (:attr:`WindowResult.events`,
:meth:`WindowAnalyzer.finish`) are one start and one end per final interval.

Nothing here raises on bad or missing data: a gap in the sample times (blocks lost upstream),
a sample time going backwards, a block with the wrong shape or non-finite samples, a window
too short to analyse or an analysis that fails is recorded as a :class:`Skip` (time span,
windows lost, reason) in :attr:`WindowAnalyzer.skips`, and windowing restarts after it.
"""
import bisect
from dataclasses import dataclass, field

import numpy as np

from turbo_rig.analysis.live_window import FilmSpec, analyse_window, warm_up
from turbo_rig.analysis.motion import classify_motion
from turbo_rig.analysis.onset_verdict import LiveIntervals


@dataclass
class ProbeResult:
    orders: np.ndarray
    amplitude: np.ndarray          # m, amplitude spectrum of x
    full_orders: np.ndarray
    full_amplitude: np.ndarray     # m, full spectrum of x + i y
    sync_amplitude: float          # m
    sync_phase: float              # rad (lag of the 1x peak after the keyphasor mark)
    subsync_ratio: float           # signed order of the dominant subsynchronous peak (0: none)
    subsync_amplitude: float       # m (0: none)
    motion: str


@dataclass
class WindowResult:
    t_start: float
    t_end: float
    speed: float                   # mean shaft speed, rad/s
    probes: dict = field(default_factory=dict)      # (bearing, part) -> ProbeResult
    features: dict = field(default_factory=dict)    # bearing -> SpeedFeatures
    events: list = field(default_factory=list)      # (bearing, OnsetEvent)
    blocks_waited: int = 0         # blocks added after the one that completed the window


@dataclass
class Skip:
    """Input that was not analysed: sim-time span (s), windows lost, samples lost, reason."""

    t_start: float
    t_end: float
    windows: int
    samples: int
    reason: str


# a jump between consecutive sample times above this many sample periods is a gap (the
# simulator's samples are k/fs exactly, so anything above 1 + rounding is a lost sample)
GAP_PERIODS = 1.5
# a window holding fewer than this fraction of the samples its revolutions need is too short
MIN_FILL = 0.9
# verdict defaults: windows ignored at the start (start-up transient from the static
# equilibrium: with 32-revolution windows every 8, the first 3 windows hold the first 48
# revolutions), consecutive unstable windows for an onset, and the speed gap (rad/s) that
# joins two intervals of a film: 80 rad/s is ~0.25 omega_bar of the paper rotor (313 rad/s
# per omega_bar), the paper's speed grid step
SKIP_FIRST = 3
MIN_POINTS = 3
MERGE_WITHIN = 80.0
# keyphasor samples kept per probe (8 s at 30,000 rpm; a window needs window_revs of them)
KP_BUFFER = 4096
# a window spans shaft angles [phi0, phi1) less PHI_TOL (rad): a sample that sits on a
# window boundary to rounding (the run's last sample at 8.000 s ends a window exactly) is
# the first of the next window, whichever way phi rounded. Samples are speed / fs apart
# (5e-3 rad at 100 rad/s and 20 kHz): above 0.02 rad/s the shift moves no other sample.
PHI_TOL = 1e-6


@dataclass
class BearingSpec:
    name: str
    c_inner: float                 # m
    c_outer: float                 # m (nan without ring)
    has_ring: bool


def bearing_specs(model):
    """BearingSpec per bearing of a :class:`turbo_rig.model.RotorModel`."""
    from turbo_rig.ros.sim_core import probe_name
    return [BearingSpec(probe_name(b.name), float(b.inner_clearance),
                        float(b.outer_clearance), b.kind == 'floating_ring')
            for b in model.bearings]


class WindowAnalyzer:
    """Buffers waveform blocks and analyses one window every ``step_revs`` revolutions."""

    def __init__(self, bearings, window_revs=32, step_revs=8, max_order=2.0,
                 onset_on=0.02, onset_off=0.01, min_points=MIN_POINTS, max_gap=1, motion_revs=None,
                 skip_first=SKIP_FIRST, merge_within=MERGE_WITHIN, keyphasor_wait=0):
        self.bearings = list(bearings)
        self.keyphasor_wait = int(keyphasor_wait)
        self.window_revs = int(window_revs)
        self.step_revs = int(step_revs)
        self.max_order = float(max_order)
        self.motion_revs = motion_revs
        self.verdict = LiveIntervals([b.name for b in self.bearings],
                                     merge_within=merge_within, on=onset_on, off=onset_off,
                                     min_points=min_points, max_gap=max_gap,
                                     skip_first=skip_first)
        self.detectors = self.verdict.detectors
        self.fs = None
        self.names = None
        self._data = np.empty((0, 0))
        self._next_end = None
        self._step_used = self.step_revs
        self._kp = {}
        self._kp_seen = {}          # keyphasors ever added, per probe
        self._kp_descent = {}       # index (of all ever added) of the last one out of order
        self._kp_last = {}          # time (s) of the keyphasor added last, per probe
        #: (bearing, 'journal' | 'ring') of every probe, bearing by bearing
        self.parts = [(b.name, part) for b in self.bearings
                      for part in ['journal'] + (['ring'] if b.has_ring else [])]
        self._pending = []          # complete windows held for their keyphasors
        self.windows = 0
        self.skips = []             # every Skip, in order
        self.windows_skipped = 0
        self.samples_lost = 0
        self.t_seen = None          # sim time (s) of the last sample of the last block read
        warm_up()                   # compiled kernels ready before the first window

    # ---------------------------------------------------------------- live settings
    def set_window(self, window_revs=None, step_revs=None):
        """New window / step (revolutions) from the next window on.

        The next window ends one new step after the last one (or, for a longer window,
        once that many revolutions are buffered), so no window reuses a stale end.
        """
        if window_revs is not None:
            self.window_revs = int(window_revs)
        if step_revs is not None:
            self.step_revs = int(step_revs)
        if self._next_end is not None and self._data.size:
            two_pi = 2 * np.pi
            first = self._data[0, self._col['phi']] + two_pi * self.window_revs
            if self.windows:
                last = self._next_end - two_pi * self._step_used
                self._next_end = max(last + two_pi * self.step_revs, first)
            else:
                self._next_end = first
        self._step_used = self.step_revs

    def set_thresholds(self, **kw):
        """Onset detector settings (``on``, ``off``, ``min_points``, ``max_gap``,
        ``skip_first``, ``merge_within``) from the next window on; the state of intervals
        in progress is kept.
        """
        if 'merge_within' in kw:
            self.verdict.merge_within = float(kw.pop('merge_within'))
        for det in self.detectors.values():
            for k, v in kw.items():
                setattr(det, k, int(v) if k in ('min_points', 'max_gap', 'skip_first')
                        else float(v))

    # ---------------------------------------------------------------- input
    def add_keyphasor(self, bearing, part, t, x, y):
        key = (bearing, part)
        buf = self._kp.setdefault(key, [])
        seen = self._kp_seen.get(key, 0)
        if buf and not t >= buf[-1][0]:
            self._kp_descent[key] = seen        # the buffer is not in time order
        buf.append((t, x, y))
        self._kp_last[key] = t
        self._kp_seen[key] = seen + 1
        del buf[:-KP_BUFFER]

    def _keyphasors(self, key, t0, t1):
        """The buffered keyphasor samples of a probe with t0 <= t <= t1, in arrival order."""
        buf = self._kp.get(key, [])
        first = self._kp_seen.get(key, 0) - len(buf)     # index of buf[0] among all added
        if self._kp_descent.get(key, -1) <= first:       # in time order: bisect
            lo = bisect.bisect_left(buf, t0, key=_time)
            return buf[lo:bisect.bisect_right(buf, t1, lo=lo, key=_time)]
        return [s for s in buf if t0 <= s[0] <= t1]

    def add_block(self, fs, names, data, _piece=False):
        """Add a block; returns the list of :class:`WindowResult` it releases.

        A window is analysed once it is complete and, with ``keyphasor_wait`` > 0, once
        every probe that has keyphasors has one after the window's end (so its motion type
        reads all of the window's keyphasors, whatever order the topics arrive in), or else
        after ``keyphasor_wait`` more blocks (keyphasors that stopped coming);
        :meth:`flush` analyses the windows still held. With 0 (a caller that adds a
        chunk's keyphasors before its block) every complete window is analysed at once.

        Bad input never raises: it is recorded in :attr:`skips` (see the module docstring).
        """
        try:
            data = np.asarray(data, float)
            fs = float(fs)
            names = [str(n) for n in names]
        except (TypeError, ValueError) as exc:
            return self._skip_block(np.empty((0, 0)), 'malformed block: %s' % exc)
        if data.ndim != 2 or data.shape[1] != len(names) or not np.isfinite(fs) or fs <= 0:
            return self._skip_block(data, 'malformed block: shape %s for %d channels at %r Hz'
                                    % (data.shape, len(names), fs))
        if data.shape[0] == 0:
            return []
        t_col = [i for i, n in enumerate(names) if n.split('[')[0] == 't']
        if t_col and np.isfinite(data[-1, t_col[0]]):
            self.t_seen = float(data[-1, t_col[0]])
        if self.names is None or names != self.names or float(fs) != self.fs:
            missing = self._missing_channels(names)
            if missing:
                return self._skip_block(data, 'block without the channels %s'
                                        % ', '.join(missing))
            if self.names is not None:
                self._restart(None, 'waveform layout changed (%d channels at %g Hz)'
                              % (len(names), fs))
            self.fs, self.names = float(fs), names
            self._col = {n.split('[')[0]: i for i, n in enumerate(self.names)}
            self._data = np.empty((0, len(names)))
        if not np.all(np.isfinite(data)):
            return self._skip_block(data, 'non-finite samples in the block')
        if not _piece:
            for held in self._pending:
                held[2] += 1
        t = data[:, self._col['t']]
        dt = np.diff(t)
        cut = np.flatnonzero((dt > GAP_PERIODS / self.fs) | (dt <= 0)) + 1
        if cut.size:                      # a gap inside the block: analyse the pieces
            out = []
            for piece in np.split(data, cut):
                out += self.add_block(fs, names, piece, _piece=True)
            return out
        if self._data.shape[0]:
            jump = t[0] - self._data[-1, self._col['t']]
            if jump <= 0:
                self._restart(data, 'sample time went back by %.6g s' % -jump)
            elif jump > GAP_PERIODS / self.fs:
                self._restart(data, 'gap of %.6g s in the waveform (blocks lost upstream)'
                              % jump, samples=int(round(jump * self.fs)) - 1)
        self._data = np.vstack([self._data, data])
        phi = self._data[:, self._col['phi']]
        two_pi = 2 * np.pi
        if self._next_end is None:
            self._next_end = phi[0] + two_pi * self.window_revs
        while phi[-1] >= self._next_end - PHI_TOL:
            self._window(self._next_end - two_pi * self.window_revs, self._next_end)
            self._next_end += two_pi * self.step_revs
            self._step_used = self.step_revs
        # drop what no future window needs
        # (one step more than the next window needs: a shorter step set live still has it)
        keep_from = self._next_end - two_pi * (self.window_revs + self.step_revs + 1)
        k = np.searchsorted(phi, keep_from)
        if k > 0:
            self._data = self._data[k:]
        return self._release()

    def reject(self, reason):
        """Record input that could not even be read (e.g. a malformed message) as a Skip."""
        self._skip_block(np.empty((0, 0)), reason)

    def _missing_channels(self, names):
        have = {n.split('[')[0] for n in names}
        need = ['t', 'phi', 'speed']
        for b in self.bearings:
            for part in ['journal'] + (['ring'] if b.has_ring else []):
                need += ['%s/%s/x' % (b.name, part), '%s/%s/y' % (b.name, part)]
            if b.has_ring:
                need.append('%s/ring/spin' % b.name)
        return [n for n in need if n not in have]

    def _skip_block(self, data, reason):
        """Record a block that cannot be used; windowing restarts after it."""
        n = data.shape[0] if data.ndim >= 1 else 0
        span = (float('nan'), float('nan'))
        if self.names is not None and data.ndim == 2 and data.shape == (n, len(self.names)):
            tc = data[:, self._col['t']]
            tc = tc[np.isfinite(tc)]
            if tc.size:
                span = (float(tc.min()), float(tc.max()))
        self._restart(None, reason, samples=n, t_span=span)
        return []

    def _restart(self, data, reason, samples=0, t_span=None):
        """Drop the buffer (the windows it would have completed are lost) and record why."""
        two_pi = 2 * np.pi
        lost = 0
        t0 = t1 = float('nan')
        if self._data.shape[0] and self._next_end is not None:
            phi = self._data[:, self._col['phi']]
            t0 = float(self._data[-1, self._col['t']])     # the last good sample
            # windows begun but not complete, and those the gap up to the next sample
            # (data[0]) would hold: windowing restarts window_revs after that sample
            phi_next = phi[-1] if data is None else float(data[0, self._col['phi']])
            lost = max(0, int(np.ceil((phi_next + two_pi * self.window_revs - self._next_end)
                                      / (two_pi * self.step_revs))))
        if data is not None and data.shape[0]:
            t1 = float(data[0, self._col['t']])
        if t_span is not None:
            t0 = t_span[0] if np.isnan(t0) else t0
            t1 = t_span[1]
        self.skips.append(Skip(t0, t1, lost, int(samples), reason))
        self.windows_skipped += lost
        self.samples_lost += int(samples)
        self._data = np.empty((0, len(self.names))) if self.names is not None \
            else np.empty((0, 0))
        self._next_end = None

    def flush(self):
        """Analyse the windows held for keyphasors; returns their :class:`WindowResult`."""
        return self._release(everything=True)

    def finish(self):
        """Close open instability intervals; returns [(bearing, OnsetEvent)].

        Windows still held are analysed first (call :meth:`flush` before to have their
        results).
        """
        self.flush()
        return self.verdict.finish()

    def intervals(self):
        """bearing -> {'inner': [Interval], 'outer': [Interval]} (merged, as the events)."""
        return self.verdict.intervals()

    # ---------------------------------------------------------------- analysis
    def _col_of(self, d, name):
        return d[:, self._col[name]]

    def _window(self, phi0, phi1):
        """Hold the samples with phi0 <= phi < phi1 (less PHI_TOL) for analysis.

        A window with too few samples is a Skip.
        """
        d = self._data
        phi = self._col_of(d, 'phi')
        w = d[(phi >= phi0 - PHI_TOL) & (phi < phi1 - PHI_TOL)]
        t = self._col_of(w, 't')
        speed = float(np.mean(self._col_of(w, 'speed'))) if w.shape[0] else 0.0
        need = (phi1 - phi0) / speed * self.fs if speed > 0 else np.inf
        if w.shape[0] < max(8, MIN_FILL * need):
            self._skip_window(t, 'short window: %d samples of the %.0f its %d revolutions '
                              'need' % (w.shape[0], need, self.window_revs))
            return
        self._pending.append([w, speed, 0, self._col, self.fs])

    def _keyphasors_in(self, t_end):
        """Whether every probe with keyphasors has had one after ``t_end`` (s): the
        keyphasors of a window ending there are all in (each probe's come in time order).
        A stream without keyphasors has nothing to wait for.
        """
        last = self._kp_last
        return all(last[key] > t_end + 1e-9 for key in self.parts if key in last)

    def _release(self, everything=False):
        """Analyse the held windows, in order, that may go; returns their results."""
        out = []
        while self._pending:
            w, speed, waited, col, fs = self._pending[0]
            if not (everything or waited >= self.keyphasor_wait or
                    self._keyphasors_in(w[-1, col['t']])):
                break
            del self._pending[0]
            try:
                res = self._analyse(w, speed, col, fs)
            except (ValueError, IndexError, ZeroDivisionError, FloatingPointError,
                    np.linalg.LinAlgError) as exc:
                self._skip_window(w[:, col['t']], 'analysis failed: %s: %s'
                                  % (type(exc).__name__, exc))
                continue
            res.blocks_waited = waited
            self.windows += 1
            out.append(res)
        return out

    def _skip_window(self, t, reason):
        t0, t1 = (float(t[0]), float(t[-1])) if t.size else (float('nan'), float('nan'))
        self.skips.append(Skip(t0, t1, 1, 0, reason))
        self.windows_skipped += 1

    def _analyse(self, w, speed, col, fs):
        """All probes and films of the window at once (:func:`~turbo_rig.analysis.
        live_window.analyse_window`: shared fits and batched FFTs, equal to the
        one-probe-at-a-time functions to rounding).
        """
        t = w[:, col['t']]
        res = WindowResult(float(t[0]), float(t[-1]), speed)
        keys, films = self.parts, []
        xy = [(w[:, col['%s/%s/x' % key]], w[:, col['%s/%s/y' % key]]) for key in keys]
        motions = [self._motion(k, t) for k in keys]
        for b in self.bearings:
            if b.has_ring:
                spin = float(np.mean(w[:, col['%s/ring/spin' % b.name]]))
                j = keys.index((b.name, 'journal'))
                films.append(FilmSpec(j, keys.index((b.name, 'ring')), b.c_inner, b.c_outer,
                                      spin / speed if speed > 0 else float('nan'),
                                      motions[j]))
        probes, feats = analyse_window(fs, speed, w[:, col['phi']], xy, films,
                                       self.max_order)
        for key, pw, motion in zip(keys, probes, motions):
            pk = pw.subsync
            res.probes[key] = ProbeResult(
                orders=pw.orders, amplitude=pw.amplitude, full_orders=pw.full_orders,
                full_amplitude=pw.full_amplitude, sync_amplitude=float(pw.sync.amplitude),
                sync_phase=float(pw.sync.phase_lag),
                subsync_ratio=float(pk.order) if pk is not None else 0.0,
                subsync_amplitude=float(pk.amplitude) if pk is not None else 0.0,
                motion=motion)
        ring_bearings = [b for b in self.bearings if b.has_ring]
        for b, feat in zip(ring_bearings, feats):
            res.features[b.name] = feat
            res.events += self.verdict.update(b.name, speed, feat)
        return res

    def _motion(self, key, t):
        """Motion type from the probe's keyphasor samples within the window's time span."""
        kp = self._keyphasors(key, t[0], t[-1] + 1e-9)
        if len(kp) < 8:
            return 'transient/unknown'
        try:
            return classify_motion(np.array([[s[1], s[2]] for s in kp]), details=False).kind
        except Exception:
            return 'transient/unknown'


def _time(sample):
    return sample[0]
