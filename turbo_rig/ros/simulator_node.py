"""Simulator node: advances the rotor-bearing model chunk by chunk and publishes the rig topics.

Simulation time is published on ``/clock``. Speed and feed-pressure setpoints come from
``/rig/setpoint/speed`` (JointState, rad/s) and ``/rig/setpoint/feed_pressure``
(FluidPressure, Pa), stamped with the sim time they are valid for; each chunk ramps linearly
to the setpoint at its end. ``real_time_factor`` 1.0 paces to the wall clock, 0 runs as fast
as possible; falling behind is reported on ``/diagnostics`` and
``/rig/sim/real_time_factor``. Free running, it holds the next chunk while the analyzer is
more than ``analyzer_lead`` waveform blocks behind (:mod:`turbo_rig.ros.backpressure`).
A film contact (eccentricity reaching the model's limit) ends the run with an ERROR on
``/diagnostics``; no NaN is ever published.

The physics lives in :mod:`turbo_rig.model` and :mod:`turbo_rig.solvers`; the stepping and
time grid in :mod:`turbo_rig.ros.sim_core`.
"""
import array
import threading
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, PolygonStamped
from rclpy.duration import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Bool, Float64, Float64MultiArray
from visualization_msgs.msg import MarkerArray

from turbo_rig.config.schema import SOLVER_METHODS
from turbo_rig.ros import cdr, topics
from turbo_rig.ros.common import (QuietEndpoints, declare, flush_publishers, missing_subscribers,
                                  node_list, resolve_config, run, unmatched)
from turbo_rig.ros.sim_core import chunk_end, waveform_block, waveform_channels

OK, WARN, ERROR = b'\x00', b'\x01', b'\x02'
# a setpoint stamped at most this far (s, sim time) ahead of the clock is a profile knot
SCHEDULE_HORIZON = 10.0


def _status(level, name, message, values):
    return DiagnosticStatus(level=level, name=name, message=message,
                            hardware_id='turbo_rig_simulator',
                            values=[KeyValue(key=k, value=str(v)) for k, v in values])


class SimulatorNode(QuietEndpoints, Node):
    """Owns the model and the integrator; publishes positions, orbits, waveforms, speeds."""

    def __init__(self, **kwargs):
        # the simulator is the clock source: it does not use sim time itself
        super().__init__('turbo_rig_simulator', **kwargs)
        from turbo_rig.ros.sim_core import SimCore
        # live parameters take effect at the next chunk; the others are read-only
        cfg = resolve_config(declare(self, 'config', 'paper_turbocharger.yaml',
                                     'model config YAML (config/*.yaml); read-only'))
        self.rtf = declare(self, 'real_time_factor', 0.0,
                           'sim seconds per wall second: 1.0 real time, 0 = as fast as possible',
                           0.0, 100.0, on_set=self._set_rtf)
        self.chunk = declare(self, 'chunk', 0.02, 'sim time advanced per integration chunk (s)',
                             1e-4, 1.0, on_set=self._setter('chunk'))
        fs = declare(self, 'waveform_rate', 20000.0, 'waveform sample rate (Hz); read-only '
                     '(one sample rate per run for the analysis windows)', 100.0, 1e6)
        self.inspect_rate = declare(self, 'inspection_rate', 100.0,
                                    'rate of the decimated position/speed/eccentricity '
                                    'streams (Hz, sim time)', 1.0, 1e5,
                                    on_set=self._set_inspection_rate)
        self.orbit_every = declare(self, 'orbit_every', 1,
                                   'publish one orbit every N revolutions', 1, 100000,
                                   on_set=self._setter('orbit_every'))
        speed0 = declare(self, 'initial_speed', 0.0,
                         'initial shaft speed (rad/s); 0 = config operating.speed; read-only',
                         0.0, 1e5)
        feed0 = declare(self, 'initial_feed_pressure', -1.0,
                        'initial feed pressure (Pa); -1 = config operating.feed_pressure; '
                        'read-only', -1.0, 1e8)
        rtol = declare(self, 'rtol', 1e-6, 'integrator relative tolerance', 1e-12, 1e-2,
                       on_set=lambda v: setattr(self.core, 'rtol', v))
        atol = declare(self, 'atol', 1e-8, 'integrator absolute tolerance (scaled states)',
                       1e-16, 1e-2, on_set=lambda v: setattr(self.core, 'atol', v))
        method = declare(self, 'method', 'config',
                         'integrator: config (the model config solver.method), rodas5p, '
                         'rodas4 or bdf', choices=('config',) + SOLVER_METHODS,
                         on_set=self._set_method)
        settle = declare(self, 'settle', 0.0, 'sim time (s) integrated at the initial speed '
                         'before t = 0; read-only', 0.0, 10.0)
        self.sync = declare(self, 'setpoint_sync', True,
                            'when a sweep sends scheduled setpoints (stamped ahead of the '
                            'clock) and none reaches the next chunk end, wait for its answer '
                            'to the clock',
                            on_set=self._setter('sync'))
        self.sp_timeout = declare(self, 'setpoint_timeout', 5.0,
                                  'wall seconds to wait for a setpoint before holding the last',
                                  0.0, 600.0, on_set=self._setter('sp_timeout'))
        self.wait_first = declare(self, 'wait_first_setpoint', 0.0,
                                  'wall seconds to wait for the first setpoint (0 = start at '
                                  'the initial speed); read-only', 0.0, 600.0)
        self.max_accel = declare(self, 'max_acceleration', 2000.0,
                                 'rate limit of an immediate speed setpoint (rad/s^2)',
                                 1e-3, 1e7, on_set=self._setter('max_accel'))
        self.max_feed_rate = declare(self, 'max_feed_rate', 1e6,
                                     'rate limit of an immediate feed-pressure setpoint (Pa/s)',
                                     1e-3, 1e10, on_set=self._setter('max_feed_rate'))
        self.duration = declare(self, 'duration', 0.0,
                                'stop after this much sim time (s); 0 = run until stopped',
                                0.0, 1e6, on_set=self._setter('duration'))
        self.stop_on_done = declare(self, 'stop_on_done', True,
                                    'stop when /rig/sweep/done arrives',
                                    on_set=self._setter('stop_on_done'))
        self.marker_rate = declare(self, 'marker_rate', 25.0,
                                   '/rig/markers per simulated second (Hz; at most one per '
                                   'chunk: a MarkerArray costs ~1 ms to publish, and 25 per '
                                   'second at real time is what RViz draws)', 0.1, 1e4,
                                   on_set=self._setter('marker_rate'))
        self._marker_t = None
        self.marker_scale = declare(self, 'marker_scale', 1000.0,
                                    'magnification of the /rig/markers lengths (1000: 1 um '
                                    'drawn as 1 mm)', 1.0, 1e6,
                                    on_set=self._setter('marker_scale'))
        self.wait_nodes = node_list(declare(
            self, 'wait_nodes', '', 'before t = 0, wait until these nodes (comma-separated) '
            'subscribe to this node\'s topics, their subscriptions have been steady for '
            '0.5 s and DDS has matched them, so no message of the run is lost '
            '(config/rig.yaml: analyzer, recorder, sweep)'))
        self.wait_subs = declare(self, 'wait_subscribers', 0,
                                 'before t = 0, wait until the waveform topic has this many '
                                 'subscribers (analyzer, recorder) so no block is lost', 0, 100)
        self.subs_timeout = declare(self, 'subscriber_timeout', 60.0,
                                    'wall seconds to wait for them; read-only', 0.0, 3600.0)
        from turbo_rig.ros.backpressure import AnalyzerGate
        self.gate = AnalyzerGate(
            # literal bounds (the parameter tables and `turbo-rig rig` read them from this
            # source): 190 = the waveform queue depth topics.BLOCKS.depth (200) less 10
            declare(self, 'analyzer_lead', 50, 'hold the next chunk while more than this many '
                    'published waveform blocks are not yet taken in by the analyzer '
                    '(/rig/analysis/progress); 0 = never hold. Below the queue depth 200',
                    0, 190, read_only=True),
            declare(self, 'analyzer_timeout', 30.0, 'wall seconds to hold for an analyzer '
                    'that makes no progress before running on', 0.0, 3600.0, read_only=True))
        in_thread = declare(self, 'publish_thread', True,
                            'publish each chunk\'s messages in a second thread while the next '
                            'chunk integrates (the compiled integrator releases the GIL, so '
                            'the two overlap on two cores); false: publish between chunks; '
                            'read-only')
        self.core = SimCore(cfg, fs, speed0=speed0 or None,
                            feed0=None if feed0 < 0 else feed0, rtol=rtol, atol=atol,
                            method=None if method == 'config' else method)
        self.get_logger().info('simulator ready: %s, %d states, bearings %s, %s rtol %g'
                               % (cfg, self.core.model.n_states, ', '.join(self.core.probes),
                                  self.core.method, rtol))
        self.settle = settle
        self.decim = max(1, int(round(fs / self.inspect_rate)))
        self._make_publishers()
        self._sp_speed = []          # scheduled knots (stamp s, rad/s)
        self._sp_feed = []           # scheduled knots (stamp s, Pa)
        self._target = {'speed': None, 'feed': None}    # immediate targets (rad/s, Pa)
        self._start = {'speed': None, 'feed': None}     # immediate values before t = 0
        self._scheduled = False      # the newest speed setpoint was a scheduled knot
        self._any_setpoint = False
        self._answers = 0            # scheduled speed setpoints received ...
        self._answers_at_clock = 0   # ... and their number when /clock was last published
        self._repace = False
        self._sp_event = threading.Condition()
        self._sweep_done = False
        self.create_subscription(JointState, topics.SPEED_SETPOINT, self._on_speed,
                                 topics.RELIABLE)
        self.create_subscription(FluidPressure, topics.FEED_SETPOINT, self._on_feed,
                                 topics.RELIABLE)
        self.create_subscription(Bool, topics.SWEEP_DONE, self._on_done, topics.LATCHED)
        self.create_subscription(Float64, topics.ANALYZER_PROGRESS,
                                 lambda m: self.gate.progress(m.data), topics.RELIABLE)
        self._orbit_buf = {}
        self._revs = 0
        self.stats = {'chunks': 0, 'wall_integrate': 0.0, 'lag': 0.0, 'rtf': float('nan'),
                      'holds': 0, 'setpoint_wait': 0.0}
        self.done = False
        self.end_reason = ''
        self._clock_wall = -1e9
        self._last_health = time.monotonic()
        self._stop = threading.Event()
        from turbo_rig.ros.publish_thread import PublishThread
        self._outbox = PublishThread(self._publish, depth=2, name='sim_publish') \
            if in_thread else None
        self._thread = threading.Thread(target=self._loop, name='sim', daemon=True)
        self._thread.start()

    # --------------------------------------------------------------- live parameters
    def _setter(self, attr):
        return lambda value: setattr(self, attr, value)

    def _set_rtf(self, value):
        self.rtf = value
        self._repace = True          # pace from the next chunk on, from where it stands

    def _set_inspection_rate(self, value):
        self.inspect_rate = value
        self.decim = max(1, int(round(self.core.fs / value)))

    def _set_method(self, value):
        from turbo_rig.analysis.response import solver_method
        self.core.method = solver_method(self.core.model, None if value == 'config' else value)

    # --------------------------------------------------------------- plumbing
    def _make_publishers(self):
        c = self.core
        q = topics.RELIABLE
        self.pub_clock = self.create_publisher(Clock, topics.CLOCK, q)
        self.pub_wave = self.create_publisher(Float64MultiArray, topics.WAVEFORM, topics.BLOCKS)
        self.pub_speeds = self.create_publisher(JointState, topics.SPEEDS, q)
        self.pub_ecc = self.create_publisher(Float64MultiArray, topics.ECCENTRICITY, q)
        self.pub_temp = None if c.model.thermal is None else self.create_publisher(
            Float64MultiArray, topics.FILM_TEMPERATURE, q)       # thermal ring-speed model
        self.pub_feed = self.create_publisher(FluidPressure, topics.FEED_PRESSURE, q)
        self.pub_rtf = self.create_publisher(Float64, topics.SIM_RTF, q)
        self.pub_diag = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, q)
        self.pub_done = self.create_publisher(Bool, topics.SWEEP_DONE, topics.LATCHED)
        self.pub_markers = self.create_publisher(MarkerArray, topics.MARKERS, q)
        self._last_orbit = {}        # (bearing, part) -> (n, 2) m, the last revolution
        self.pub_pos, self.pub_orbit, self.pub_kp = {}, {}, {}
        self.parts = c.parts
        for key in self.parts:
            self.pub_pos[key] = self.create_publisher(
                PointStamped, topics.probe_topic(*key, 'position'), q)
            self.pub_orbit[key] = self.create_publisher(
                PolygonStamped, topics.probe_topic(*key, 'orbit'), topics.PER_REV)
            self.pub_kp[key] = self.create_publisher(
                PointStamped, topics.probe_topic(*key, 'keyphasor'), topics.PER_REV)
        self.pub_kp_block = self.create_publisher(Float64MultiArray, topics.KEYPHASORS,
                                                  topics.BLOCKS)
        self.kp_channels = ['t[s]'] + ['%s/%s/%s[m]' % (name, part, ax)
                                       for name, part in self.parts for ax in 'xy']
        self.channels = waveform_channels(self.parts)

    def _on_speed(self, msg):
        if msg.velocity:
            self._add_setpoint('speed', topics.stamp_to_s(msg.header.stamp),
                               float(msg.velocity[0]))

    def _on_feed(self, msg):
        self._add_setpoint('feed', topics.stamp_to_s(msg.header.stamp),
                           float(msg.fluid_pressure))

    def _add_setpoint(self, which, stamp, value):
        """File a setpoint as a scheduled knot or as an immediate (held) target.

        Stamped ahead of the current sim time, by at most SCHEDULE_HORIZON (what the sweep
        sends: the value valid at clock + lookahead), it is a knot of the commanded
        profile. Any other stamp (0 from ``ros2 topic pub``, a past time, a wall-clock
        time) makes it an immediate target: approached from the current value at
        ``max_acceleration`` / ``max_feed_rate`` and held until the next setpoint.
        """
        with self._sp_event:
            hist = self._sp_speed if which == 'speed' else self._sp_feed
            if self.core.t + 1e-9 < stamp <= self.core.t + SCHEDULE_HORIZON:
                hist.append((stamp, value))
                # the knots behind the run are not used again: keep the newest of them
                while len(hist) > 1 and hist[0][0] < self.core.t - 1e-9 and \
                        hist[1][0] <= self.core.t + 1e-12:
                    del hist[0]
                del hist[:-200]
                self._target[which] = None
                if which == 'speed':
                    self._scheduled = True
                    self._answers += 1
            else:
                self._target[which] = value
                if which == 'speed':
                    self._scheduled = False
                if self.stats['chunks'] == 0:
                    self._start[which] = value      # the run starts there
            self._any_setpoint = True
            self._sp_event.notify_all()

    def _on_done(self, msg):
        if msg.data:
            with self._sp_event:
                self._sweep_done = True
                self._sp_event.notify_all()

    @staticmethod
    def _interp(hist, t, t_now, value_now):
        """The commanded value at ``t``: linear between the knots ``hist`` after ``t_now``,
        starting from where the run stands (``value_now`` at ``t_now``), so a sweep whose
        lookahead spans several chunks is followed from the first chunk on (the knots
        before ``t_now`` are behind the run).
        """
        later = sorted(h for h in hist if h[0] > t_now + 1e-12)
        if not later:                       # held at the newest knot (or where it stands)
            return float(max(hist)[1]) if hist else value_now
        if t >= later[-1][0]:
            return float(later[-1][1])
        t0, v0 = t_now, value_now
        for t1, v1 in later:                # the knots bracketing t (a few ahead at most)
            if t <= t1:
                return float(v0 + (v1 - v0) * (t - t0) / (t1 - t0))
            t0, v0 = t1, v1

    @staticmethod
    def _toward(value, target, max_step):
        """``value`` moved toward ``target`` by at most ``max_step``."""
        return value + float(np.clip(target - value, -max_step, max_step))

    def _setpoints(self, t1):
        """Setpoints for the chunk ending at t1.

        Waits for the first setpoint (``wait_first_setpoint``) before t = 0 and, in sync
        mode while a sweep schedules the profile, for the sweep's answer to the last
        /clock. Immediate targets never wait: they are followed rate-limited.
        """
        c = self.core
        with self._sp_event:
            if not self._any_setpoint and self.wait_first > 0 and c.t == 0.0:
                end = time.monotonic() + self.wait_first
                while not self._any_setpoint and not self._stop.is_set() and \
                        time.monotonic() < end:
                    self._keep_alive_clock()
                    self._sp_event.wait(0.1)
            if self.sync and self._any_setpoint and not self._scheduled and \
                    self.stats['chunks'] == 0:
                # a sweep sends the start value (stamped now, so immediate) and then the
                # first knot: give that knot 0.5 s (wall) to arrive before running on
                end = time.monotonic() + 0.5
                while not self._scheduled and not self._stop.is_set() and \
                        time.monotonic() < end:
                    self._sp_event.wait(0.05)
            if self.sync and self._scheduled and not self._sweep_done:
                w_wait = time.monotonic()
                end = w_wait + self.sp_timeout
                while (self._scheduled and self._answers == self._answers_at_clock
                       and max(h[0] for h in self._sp_speed) < t1 - 1e-9
                       and not self._stop.is_set() and not self._sweep_done):
                    left = end - time.monotonic()
                    if left <= 0:
                        self.stats['holds'] += 1
                        break
                    self._keep_alive_clock()
                    self._sp_event.wait(min(0.1, left))
                self.stats['setpoint_wait'] += time.monotonic() - w_wait
            dt = t1 - c.t
            ts, tf = self._target['speed'], self._target['feed']
            # where the run stands: before the first chunk, where it is going to start
            first = self.stats['chunks'] == 0
            w_now = self._start['speed'] if first and self._start['speed'] is not None \
                else c.speed
            p_now = self._start['feed'] if first and self._start['feed'] is not None \
                else c.feed
            speed = self._interp(self._sp_speed, t1, c.t, w_now) if ts is None else \
                self._toward(c.speed, ts, self.max_accel * dt)
            feed = self._interp(self._sp_feed, t1, c.t, p_now) if tf is None else \
                self._toward(c.feed, tf, self.max_feed_rate * dt)
            return speed, feed

    def _publish_clock(self, t):
        self._answers_at_clock = self._answers
        self.pub_clock.publish(cdr.clock(*cdr.stamp_parts(t)))      # CDR bytes, raw
        self._clock_wall = time.monotonic()

    def _keep_alive_clock(self):
        """While waiting for a setpoint: repeat /clock only after 1 s (wall) without one.

        A sweep that answers (the normal case) sees each /clock stamp once; one that
        started late, or was restarted, gets the current time within a second.
        """
        if time.monotonic() - self._clock_wall >= 1.0:
            self._publish_clock(self.core.t)

    def _data_publishers(self):
        """The publishers of the run's data (not /rosout, /parameter_events)."""
        data = ('/rig', '/clock', '/diagnostics')
        return [p for p in self.publishers if p.topic_name.startswith(data)]

    def _wait_for_nodes(self, end, steady=0.5):
        """Before t = 0: until every node of ``wait_nodes`` subscribes to this node's topics,
        the subscriptions have not changed for ``steady`` s (a recorder discovers the
        topics in passes) and DDS has matched every one of them, or until ``end`` (wall);
        then a WARN names the missing nodes.
        """
        if not self.wait_nodes:
            return
        last, since = None, time.monotonic()
        while not self._stop.is_set() and time.monotonic() < end:
            missing, found = missing_subscribers(self, self.wait_nodes)
            if found != last:
                last, since = found, time.monotonic()
            elif not missing and time.monotonic() - since >= steady and \
                    not unmatched(self, [], self._data_publishers()):
                self.get_logger().info('subscribed: %s' % ', '.join(self.wait_nodes))
                return
            self._stop.wait(0.05)
        missing, _ = missing_subscribers(self, self.wait_nodes)
        if missing:
            self._diag(WARN, 'turbo_rig/simulator', 'started without %s' % ', '.join(missing),
                       [])
            self.get_logger().warning('started without %s' % ', '.join(missing))

    # --------------------------------------------------------------- main loop
    def _loop(self):
        c = self.core
        try:
            end = time.monotonic() + self.subs_timeout
            while self.pub_wave.get_subscription_count() < self.wait_subs and \
                    time.monotonic() < end and not self._stop.is_set():
                self._stop.wait(0.05)
            if self.pub_wave.get_subscription_count() < self.wait_subs:
                self._diag(WARN, 'turbo_rig/simulator', 'started with %d of %d waveform '
                           'subscribers' % (self.pub_wave.get_subscription_count(),
                                            self.wait_subs), [])
            self._wait_for_nodes(end)
            self._publish_clock(c.t)
            wall0, sim0 = None, c.t
            while not self._stop.is_set():
                if self.duration and c.t >= self.duration - 1e-12:
                    self.end_reason = 'duration reached'
                    break
                if self._sweep_done and self.stop_on_done:
                    self.end_reason = 'sweep done'
                    break
                t1 = chunk_end(c.t, self.chunk)
                speed1, feed1 = self._setpoints(t1)
                if self._sweep_done and self.stop_on_done:
                    self.end_reason = 'sweep done'
                    break
                if self.stats['chunks'] == 0:
                    # the run starts on the commanded profile: setpoints valid at t = 0
                    # (an immediate setpoint before t = 0 is where the run starts)
                    with self._sp_event:
                        if self._start['speed'] is not None:
                            c.speed = self._start['speed']
                        if self._start['feed'] is not None:
                            c.feed = self._start['feed']
                        if self._target['speed'] is not None:
                            speed1 = self._toward(c.speed, self._target['speed'],
                                                  self.max_accel * self.chunk)
                        if self._target['feed'] is not None:
                            feed1 = self._toward(c.feed, self._target['feed'],
                                                 self.max_feed_rate * self.chunk)
                    w_s = time.monotonic()
                    c.settle(self.settle)
                    self.get_logger().info(
                        'starting at %.1f rad/s, %.0f Pa (settled %.3f s of sim time in %.2f s)'
                        % (c.speed, c.feed, self.settle, time.monotonic() - w_s))
                if self._stop.is_set():
                    break
                if self.gate.wait(lambda: self.count_publishers(topics.ANALYZER_PROGRESS) > 0,
                                  self._stop):
                    self._diag(WARN, 'turbo_rig/simulator', 'analyzer made no progress for '
                               '%.0f s (%d blocks behind): running on' % (
                                   self.gate.timeout, self.gate.behind), [])
                w = time.monotonic()
                if wall0 is None:
                    wall0 = w
                if self._repace:            # real_time_factor set: pace from here on
                    wall0, sim0, self._repace = w, c.t, False
                res = c.step(t1, speed1, feed1)
                self.stats['wall_integrate'] += time.monotonic() - w
                self.stats['chunks'] += 1
                if res.status == 0:
                    # /clock first: the sweep's answer (the next chunk's setpoint) travels
                    # while this chunk's data is published, instead of after it
                    self._publish_clock(c.t)
                self._emit(res)
                if self.stats['chunks'] == 1:
                    self.get_logger().info('first chunk done: %.3f s of sim time in %.2f s'
                                           % (self.chunk, time.monotonic() - w))
                if res.status != 0:
                    self._drain()           # the chunk's data before the report
                    self._report_stop(res)
                    break
                now = time.monotonic()
                elapsed = now - wall0
                self.stats['rtf'] = (c.t - sim0) / elapsed if elapsed > 0 else float('inf')
                if self.rtf > 0:
                    due = wall0 + (c.t - sim0) / self.rtf
                    if due > now:
                        # in slices, so a new real_time_factor applies at once
                        while due > now and not self._repace and not self._stop.is_set():
                            self._stop.wait(min(0.05, due - now))
                            now = time.monotonic()
                        self.stats['lag'] = 0.0
                    else:
                        self.stats['lag'] = now - due
                self.pub_rtf.publish(cdr.float64(float(self.stats['rtf'])))
                if now - self._last_health >= 1.0:     # status once per wall second
                    self._last_health = now
                    self._publish_health()
            self._drain()                   # every chunk's data before the end
            if not self._stop.is_set():
                self._publish_health(final=True)    # the final status of the run
                if self.end_reason != 'sweep done':
                    self._announce_end()
        except Exception as exc:  # report, never die silently
            if not self.context.ok() or self._stop.is_set():
                # Ctrl-C / SIGTERM shut the context down under a publish: a stop, not an error
                self.end_reason = self.end_reason or 'interrupted'
                return
            self.end_reason = 'error: %s' % exc
            try:
                self._drain()
            except Exception:
                pass
            try:
                self._diag(ERROR, 'turbo_rig/simulator', 'simulator error: %s' % exc, [])
                self._announce_end()
            except Exception:
                pass
            self.get_logger().error('simulator stopped: %s' % exc)
        finally:
            if self._outbox is not None:
                self._outbox.close(timeout=5.0)
            self.done = True

    def _emit(self, res):
        """Publish a chunk's messages: queued for the publish thread, or here."""
        if self._outbox is None:
            self._publish(res)
        else:
            self._outbox.put(res)

    def _drain(self):
        """Wait until every queued chunk is published (raises its publish error)."""
        if self._outbox is not None:
            self._outbox.drain()

    @property
    def exit_code(self):
        """1 when the simulator failed (solver failure, an error); 0 for a normal end,
        a stop, or a film contact (a physical event of the run, reported on /diagnostics).
        """
        r = self.end_reason
        return 1 if r.startswith('error') or r.startswith('solver failure') else 0

    def _announce_end(self):
        """The run is over without the sweep ending it (film contact, ``duration``, an
        error): /rig/sweep/done, latched, so the sweep, the analyzer and the recorder end
        it too. Waits (up to 2 s) until the subscribers have it.
        """
        self.pub_done.publish(Bool(data=True))
        self.pub_done.wait_for_all_acked(Duration(seconds=2.0))

    def _diag(self, level, name, message, values):
        d = DiagnosticArray()
        topics.s_to_stamp(self.core.t, d.header.stamp)
        d.status = [_status(level, name, message, values)]
        self.pub_diag.publish(d)

    def _publish_health(self, final=False):
        c, s = self.core, self.stats
        level, msg = OK, 'finished: %s' % self.end_reason if final else 'running'
        if self.rtf > 0 and s['rtf'] < 0.9 * self.rtf:
            level = WARN
            msg = 'behind real time: real-time factor %.3g of %.3g (lag %.2f s)' % (
                s['rtf'], self.rtf, s['lag'])
        if s['holds']:
            level = WARN
            msg += '; %d chunks ran without a fresh setpoint' % s['holds']
        self._diag(level, 'turbo_rig/simulator', msg, [
            ('sim_time_s', '%.6f' % c.t), ('speed_rad_s', '%.3f' % c.speed),
            ('feed_pressure_pa', '%.1f' % c.feed),
            ('real_time_factor', '%.4g' % s['rtf']), ('target_real_time_factor', self.rtf),
            ('lag_s', '%.3f' % s['lag']), ('chunks', s['chunks']),
            ('analyzer_wait_s', '%.3f' % self.gate.wait_s),
            ('setpoint_wait_s', '%.3f' % s['setpoint_wait'])])

    def _report_stop(self, res):
        c = self.core
        if res.status == 1:
            ecc = res.ecc_event
            k = int(np.argmax(ecc)) if ecc.size else 0
            film = c.film_names[k] if ecc.size else '?'
            self.end_reason = 'film contact (%s)' % film
            text = ('film contact: %s eccentricity %.4f at t = %.6f s, speed %.1f rad/s'
                    % (film, ecc[k] if ecc.size else float('nan'), res.t_event, c.speed))
            values = [('film', film), ('t_s', '%.6f' % res.t_event),
                      ('speed_rad_s', '%.3f' % c.speed)] + \
                [(n, '%.5f' % e) for n, e in zip(c.film_names, ecc)]
            self._diag(ERROR, 'turbo_rig/simulator/contact', text, values)
        else:
            self.end_reason = 'solver failure: %s' % res.message
            text = 'solver failure at t = %.6f s: %s' % (c.t, res.message)
            self._diag(ERROR, 'turbo_rig/simulator/solver', text, [('t_s', '%.6f' % c.t)])
        self.get_logger().error(text)

    def _publish(self, r):
        c = self.core
        n = r.t.size
        if n == 0:
            return
        sel = np.flatnonzero(r.is_sample)
        # the chunk's keyphasors before its waveform: the analyzer classifies a window's
        # motion from them (the topics share the publisher's shared-memory port, in order)
        self._publish_keyphasor_block(r)
        # waveform block (uniform samples), labelled layout
        if sel.size:
            block = waveform_block(r, self.parts)
            if np.all(np.isfinite(block)):
                msg = Float64MultiArray()
                topics.waveform_layout(msg, block.shape[0], self.channels, c.fs)
                msg.data = array.array('d', block.ravel().tobytes())
                self.pub_wave.publish(msg)
                self.gate.published(block[-1, 0])
        # decimated inspection streams
        idx = np.rint(r.t * c.fs).astype(np.int64)
        insp = sel[(idx[sel] % self.decim) == 0]
        for i in insp:
            sec, ns = cdr.stamp_parts(r.t[i])
            for key in self.parts:
                xy = r.positions(*key)[i]
                if np.all(np.isfinite(xy)):
                    self.pub_pos[key].publish(cdr.point_stamped(
                        sec, ns, topics.frame_id(*key), float(xy[0]), float(xy[1])))
            js = JointState()
            js.header.stamp.sec, js.header.stamp.nanosec = sec, ns
            js.name = ['shaft'] + ['%s_ring' % p for p in r.ring_speed]
            vel = [float(r.speed[i])] + [float(v[i]) for v in r.ring_speed.values()]
            if np.all(np.isfinite(vel)):
                js.velocity = vel
                self.pub_speeds.publish(js)
            ecc = r.ecc[i]
            if np.all(np.isfinite(ecc)):
                em = Float64MultiArray()
                topics.labelled_array(em, c.film_names, ecc)
                self.pub_ecc.publish(em)
            if self.pub_temp is not None:
                tm = Float64MultiArray()
                temp = c.model.film_temperatures(float(r.speed[i]), float(r.feed))
                topics.labelled_array(tm, c.film_names, np.nan_to_num(temp, nan=-1.0))
                self.pub_temp.publish(tm)
        fp = FluidPressure()
        topics.s_to_stamp(r.t[-1], fp.header.stamp)
        fp.header.frame_id = 'oil_feed'
        fp.fluid_pressure = float(r.feed)
        self.pub_feed.publish(fp)
        self._publish_per_revolution(r)
        self._publish_markers(r)

    def _publish_keyphasor_block(self, r):
        """/rig/keyphasors: the chunk's keyphasor samples of every probe, one row per
        revolution (for the analyzer); a revolution with a sample that is not finite is
        left out.
        """
        rev = np.flatnonzero(r.is_rev)
        if not rev.size:
            return
        cols, finite = [r.t[rev]], np.ones(rev.size, dtype=bool)
        for key in self.parts:
            xy = r.positions(*key)[rev]
            cols += [xy[:, 0], xy[:, 1]]
            finite &= np.isfinite(xy).all(axis=1)
        if finite.any():
            block = np.column_stack(cols)[finite]
            msg = Float64MultiArray()
            topics.table_layout(msg, 'revolutions', block.shape[0], self.kp_channels)
            msg.data = array.array('d', block.ravel().tobytes())
            self.pub_kp_block.publish(msg)

    def _publish_per_revolution(self, r):
        """Keyphasor samples and orbits of the chunk's revolutions, per probe.

        The messages are built as CDR bytes from the arrays (:mod:`turbo_rig.ros.cdr`) and
        published raw: 4,000 messages per simulated second at 30,000 rpm cost 5-10 times
        more as rclpy objects. An orbit is the samples from one keyphasor to the next,
        both included; a sample that is not finite is left out (and a keyphasor that is not
        finite is not published: its revolution's orbit runs on to the next).
        """
        rows = np.flatnonzero(r.is_sample | r.is_rev)
        rev_pos = np.flatnonzero(r.is_rev[rows])          # positions in rows
        t_rev = r.t[rows[rev_pos]]
        stamps = [cdr.stamp_parts(t) for t in t_rev]
        for key in self.parts:
            xy = r.positions(*key)[rows]
            finite = np.isfinite(xy).all(axis=1)
            frame = topics.frame_id(*key)
            buf = self._orbit_buf.get(key, np.empty((0, 2)))
            start = 0
            for n, pos in enumerate(rev_pos):
                seg = xy[start:pos + 1]
                buf = np.concatenate([buf, seg[finite[start:pos + 1]]])
                start = pos + 1
                if not finite[pos]:
                    continue
                sec, ns = stamps[n]
                x, y = float(xy[pos, 0]), float(xy[pos, 1])
                self.pub_kp[key].publish(cdr.point_stamped(sec, ns, frame, x, y))
                if len(buf) > 2 and (self._revs + n + 1) % self.orbit_every == 0:
                    self.pub_orbit[key].publish(cdr.polygon_stamped(sec, ns, frame, buf))
                    self._last_orbit[key] = buf
                buf = buf[-1:]
            seg = xy[start:]
            self._orbit_buf[key] = np.concatenate([buf, seg[finite[start:]]])
        self._revs += rev_pos.size

    def _publish_markers(self, r):
        """/rig/markers: the bearings at the end of the chunk, for RViz, ``marker_rate``
        times per simulated second (the first chunk's, then the first chunk at least
        1 / marker_rate later).
        """
        from turbo_rig.ros.markers import bearing_markers_cdr
        if self._marker_t is not None and \
                r.t[-1] < self._marker_t + 1.0 / self.marker_rate - 1e-9:
            return
        self._marker_t = float(r.t[-1])
        probes = []
        for i, b in enumerate(self.core.bearings):
            name = self.core.probes[i]
            for key in [k for k in self.parts if k[0] == name]:
                xy = r.positions(*key)[-1]
                if np.all(np.isfinite(xy)):
                    probes.append({'bearing': name, 'part': key[1], 'position': xy,
                                   'orbit': self._last_orbit.get(key, []),
                                   'c_inner': float(b.inner_clearance),
                                   'c_outer': float(b.outer_clearance)})
        self.pub_markers.publish(bearing_markers_cdr(r.t[-1], probes, self.marker_scale))

    def finish(self):
        """Stop the integration thread (called before the node is destroyed)."""
        self._stop.set()
        with self._sp_event:
            self._sp_event.notify_all()
        self._thread.join(timeout=8.0)     # a chunk in progress ends first (< rig grace)
        # the last chunks reach a lagging recorder before we exit (10 s: a recorder
        # seconds behind on a loaded machine; no wait once everything is acknowledged)
        flush_publishers(self, timeout=10.0)
        s = self.stats
        print('turbo-rig-simulator: t = %.4f s, %d chunks, real-time factor %.3g, '
              'waited %.2f s for setpoints%s'
              % (self.core.t, s['chunks'], s['rtf'], s['setpoint_wait'],
                 (', ' + self.end_reason) if self.end_reason else ''), flush=True)


def main(args=None):
    return run(lambda: SimulatorNode(), args, 'simulator')


if __name__ == '__main__':
    import sys
    sys.exit(main())
