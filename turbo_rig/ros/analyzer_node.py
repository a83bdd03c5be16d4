"""Analyzer node: spectra, subsynchronous ratio/amplitude, 1x, motion type and onset events.

Subscribes the simulator's waveform blocks and keyphasor samples (reliable, deep queues: no
block may be lost), analyses a window of ``window_revs`` revolutions every ``step_revs``
(:mod:`turbo_rig.ros.analyzer_core` over :mod:`turbo_rig.analysis`) once the keyphasors up to
its end are in (its motion type reads them), and publishes per probe
``/rig/analysis/<bearing>/<journal|ring>/...``, onset/clearance events of the inner and outer
films on ``/rig/analysis/events`` (latched) and a DiagnosticStatus per bearing on
``/diagnostics``: OK, WARN while a film is unstable, ERROR on film contact. Optionally logs
everything to rerun (``rrd`` file and/or a live server on 127.0.0.1).

Input it cannot analyse (a gap from lost blocks, a short or empty window, a malformed block)
is skipped, never fatal: each skip is logged and published as a WARN
``turbo_rig/analyzer/input`` status on ``/diagnostics`` with the windows and samples lost.
After every block the sim time of its last sample goes out on ``/rig/analysis/progress``, so
the simulator can hold back instead of overrunning the block queue (back-pressure).
"""
import collections
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64, Float64MultiArray, String

from turbo_rig.ros import cdr, topics
from turbo_rig.ros.common import (QuietEndpoints, declare, flush_publishers, node_list,
                                  resolve_config, run, set_sim_time, take_waiting,
                                  wait_matched)

OK, WARN, ERROR = b'\x00', b'\x01', b'\x02'
# waveform blocks a complete window waits, at most, for a keyphasor after its end on every
# probe (the simulator publishes a chunk's keyphasor block before its waveform block, so a
# window normally goes with the block that completes it or with the next one; keyphasors
# that stop coming hold it two blocks; a stream without any is analysed at once)
KEYPHASOR_WAIT = 2


def event_text(bearing, ev, at_end=False):
    """One line describing an onset event (speeds in rad/s and rpm)."""
    what = 'onset' if ev.kind == 'start' else (
        'still present at the end of the run, last' if at_end else 'clearance')
    return ('%s %s film instability %s at %.1f rad/s (%.0f rpm), whirl ratio %.3f'
            % (bearing, ev.film, what, ev.speed, ev.speed * 60 / (2 * np.pi), ev.whirl_ratio))


def revolution_strips(carry, t, rev, xy):
    """Split samples into whole revolutions: ``(times, strips, carry)``.

    ``t`` (s), ``rev`` (revolution number of each sample, floor(phi / 2 pi)) and ``xy``
    ((n, 2) m) continue the ``carry`` of the previous call (None at the start). Each strip
    holds one revolution's samples plus the next revolution's first sample (a closed orbit)
    and is stamped with that sample's time; the unfinished revolution is the new carry.
    The first revolution seen is partial and is dropped; so is the carry when ``rev`` goes
    backwards (a restart).
    """
    if carry is not None and carry[1].size and rev.size and rev[0] < carry[1][-1]:
        carry = None
    if carry is None:
        tt, rr_, pts, whole = t, rev, xy, False
    else:
        tt = np.concatenate([carry[0], t])
        rr_ = np.concatenate([carry[1], rev])
        pts = np.concatenate([carry[2], xy])
        whole = carry[3]
    times, strips, a = [], [], 0
    for b in (np.flatnonzero(np.diff(rr_)) + 1).tolist():   # first sample of a new rev
        if whole and b - a >= 2:
            times.append(float(tt[b]))
            strips.append(pts[a:b + 1])
        a, whole = b, True
    return times, strips, (tt[a:], rr_[a:], pts[a:], whole)


class AnalyzerNode(QuietEndpoints, Node):
    """Turns waveform blocks into spectra, subharmonics, motion types and onset events."""

    def __init__(self, **kwargs):
        super().__init__('turbo_rig_analyzer', **set_sim_time(kwargs))
        from turbo_rig.config import load_config
        from turbo_rig.model import build_model
        from turbo_rig.ros.analyzer_core import (MERGE_WITHIN, MIN_POINTS, SKIP_FIRST,
                                                 WindowAnalyzer, bearing_specs)
        cfg = resolve_config(declare(self, 'config', 'paper_turbocharger.yaml',
                                     'model config YAML (clearances and bearing names)'))
        # live parameters apply from the next window (analyzer_core setters)
        window_revs = declare(self, 'window_revs', 32, 'analysis window (shaft revolutions)',
                              4, 100000, on_set=lambda v: self.core.set_window(window_revs=v))
        step_revs = declare(self, 'step_revs', 8, 'revolutions between analysis windows',
                            1, 100000, on_set=lambda v: self.core.set_window(step_revs=v))
        max_order = declare(self, 'max_order', 2.0, 'highest order in published spectra',
                            0.1, 50.0, on_set=lambda v: setattr(self.core, 'max_order', v))
        on = declare(self, 'onset_on', 0.02, 'subsynchronous amplitude (fraction of the film '
                     'clearance) at which a film becomes unstable', 1e-6, 1.0,
                     on_set=lambda v: self.core.set_thresholds(on=v),
                     validate=lambda v: self._check_onset(v, None))
        off = declare(self, 'onset_off', 0.01, 'amplitude below which it is stable again '
                      '(hysteresis, <= onset_on)', 1e-6, 1.0,
                      on_set=lambda v: self.core.set_thresholds(off=v),
                      validate=lambda v: self._check_onset(None, v))
        if off > on:
            from turbo_rig.ros.common import ParameterError
            raise ParameterError('parameter onset_off', 'value %r above onset_on %r' % (off, on),
                                 '(0, onset_on]')
        min_points = declare(self, 'onset_min_windows', MIN_POINTS,
                             'consecutive unstable windows needed for an onset', 1, 1000,
                             on_set=lambda v: self.core.set_thresholds(min_points=v))
        max_gap = declare(self, 'onset_max_gap', 1,
                          'stable windows tolerated inside an instability interval', 0, 1000,
                          on_set=lambda v: self.core.set_thresholds(max_gap=v))
        skip = declare(self, 'onset_skip_windows', SKIP_FIRST,
                       'first analysis windows ignored by the onset detector (start-up '
                       'transient)', 0, 100000,
                       on_set=lambda v: self.core.set_thresholds(skip_first=v))
        merge = declare(self, 'onset_merge_within', MERGE_WITHIN,
                        'rad/s: intervals of a film closer than this are one interval',
                        0.0, 1e5, on_set=lambda v: self.core.set_thresholds(merge_within=v))
        self.contact_ecc = declare(self, 'contact_eccentricity', 0.98,
                                   'film eccentricity ratio reported as contact (ERROR)',
                                   0.5, 1.0, on_set=lambda v: setattr(self, 'contact_ecc', v))
        rrd = declare(self, 'rrd', '', 'write a rerun .rrd here ("" = no file)')
        frame = declare(
            self, 'rerun_frame_period', 0.04, 'sim seconds between two rerun drawings of a '
            "probe's spectrum bar chart, orbit and Poincare set (0.04: 25 frames per second "
            'at real time; 0 = every window and block; each drawing costs ~1 ms); the '
            'waterfall rows, the time series and the topics keep every window', 0.0, 10.0,
            on_set=lambda v: setattr(self.view, 'frame_period', v) if self.view else None)
        port = declare(self, 'rerun_port', 0,
                       'serve the rerun stream on 127.0.0.1:<port> (0 = off)', 0, 65535)
        self.wait_nodes = node_list(declare(
            self, 'wait_nodes', '', 'before the first results, wait until these nodes '
            '(comma-separated) subscribe to every analysis topic and DDS has matched them, so '
            'no window is lost (config/rig.yaml: the recorder)'))
        self.subs_timeout = declare(self, 'subscriber_timeout', 30.0,
                                    'wall seconds to wait for them, then a WARN; read-only',
                                    0.0, 3600.0)
        self._outputs_ready = not self.wait_nodes
        self.stop_on_done = declare(self, 'stop_on_done', False,
                                    'exit after /rig/sweep/done (once the queue is drained)',
                                    on_set=lambda v: setattr(self, 'stop_on_done', v))
        self.model = build_model(load_config(cfg))
        self.specs = bearing_specs(self.model)
        self.core = WindowAnalyzer(self.specs, window_revs, step_revs, max_order, on, off,
                                   min_points, max_gap, skip_first=skip,
                                   merge_within=merge, keyphasor_wait=KEYPHASOR_WAIT)
        self.parts = list(self.core.parts)
        self.view = None
        if rrd or port:
            from turbo_rig.ros.rerun_view import RigView
            self.view = RigView(self.parts, rrd_path=rrd or None, serve_port=port,
                                max_order=max_order, frame_period=frame,
                                clearances={b.name: (b.c_inner, b.c_outer) for b in self.specs})
            if self.view.uri:
                self.get_logger().info('rerun stream: %s' % self.view.uri)
        self._pubs = {}
        for key in self.parts:
            for what, typ in (('spectrum', Float64MultiArray),
                              ('full_spectrum', Float64MultiArray),
                              ('sync_amplitude', Float64), ('sync_phase', Float64),
                              ('subsync_ratio', Float64), ('subsync_amplitude', Float64),
                              ('motion', String)):
                self._pubs[key + (what,)] = self.create_publisher(
                    typ, topics.analysis_topic(key[0], key[1], what), topics.RELIABLE)
        self.pub_speed = self.create_publisher(Float64, topics.AN + '/speed', topics.RELIABLE)
        self.pub_events = self.create_publisher(DiagnosticArray, topics.EVENTS, topics.LATCHED)
        self.pub_diag = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                              topics.RELIABLE)
        self.pub_progress = self.create_publisher(Float64, topics.ANALYZER_PROGRESS,
                                                  topics.RELIABLE)
        sub_block = self.create_subscription(Float64MultiArray, topics.WAVEFORM,
                                             self._on_block, topics.BLOCKS)
        # keyphasor samples: one block per chunk (/rig/keyphasors); the per-probe topics only
        # until the first block comes (a bag recorded before the blocks existed)
        sub_kp = self.create_subscription(Float64MultiArray, topics.KEYPHASORS,
                                          self._on_kp_block, topics.BLOCKS)
        self._kp_subs = [self.create_subscription(
            PointStamped, topics.probe_topic(*key, 'keyphasor'),
            lambda m, k=key: self._on_kp(k, m), topics.PER_REV) for key in self.parts]
        self._kp_recent = {}        # probe -> the last keyphasor times taken in (0.1 us)
        # rerun orbits: one revolution of the waveform's samples, phi from 2 pi k to 2 pi
        # (k + 1); a revolution's samples wait here until the next one starts
        self._orbit_carry = {}
        sub_ecc = self.create_subscription(Float64MultiArray, topics.ECCENTRICITY,
                                           self._on_ecc, topics.RELIABLE)
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag,
                                 topics.RELIABLE)
        self.create_subscription(Bool, topics.SWEEP_DONE, self._on_done, topics.LATCHED)
        # announced in finish(); created now so a recorder knows to wait for it
        self.pub_done = self.create_publisher(DiagnosticArray, topics.ANALYSIS_DONE,
                                              topics.LATCHED)
        # taken directly in poll(), in this order, besides the executor's callbacks
        self._kp_block = (sub_kp, self._on_kp_block)
        self._direct = [self._kp_block, (sub_ecc, self._on_ecc)]
        if self.view is not None:
            self._direct += [
                (self.create_subscription(JointState, topics.SPEEDS, self._on_speeds,
                                          topics.RELIABLE), self._on_speeds),
                (self.create_subscription(JointState, topics.SPEED_SETPOINT,
                                          self._on_setpoint, topics.RELIABLE),
                 self._on_setpoint)]
        self._direct.append((sub_block, self._on_block))
        self.unstable = {b.name: set() for b in self.specs}
        self.contact = None
        self.events = []            # (bearing, OnsetEvent, t, at_end)
        self.latency = []           # wall seconds from block arrival to results out
        # the node's start, then the arrival of each block (monotonic s), the last few: a
        # window's latency runs from the block that completed it, also when it waited for
        # keyphasors, and the run is done a while after the last one
        self._arrivals = collections.deque([time.monotonic()], maxlen=KEYPHASOR_WAIT + 2)
        self.n_blocks = 0
        self.publish_errors = 0
        self.done = False
        self._done_at = None
        self.create_timer(0.5, self._check_done,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info('analyzer ready: %d probes, window %d revolutions every %d'
                               % (len(self.parts), window_revs, step_revs))

    def _check_onset(self, on, off):
        """Reason to refuse a new onset_on / onset_off (hysteresis: off <= on), or None."""
        on = self.get_parameter('onset_on').value if on is None else on
        off = self.get_parameter('onset_off').value if off is None else off
        return None if off <= on else 'onset_off %r above onset_on %r' % (off, on)

    # ---------------------------------------------------------------- inputs
    def _add_keyphasor(self, key, t, x, y):
        """One keyphasor sample (s, m); one of the last 64 taken in again (the same time to
        0.1 us: the per-probe topic and the block both had it) is skipped, and time may
        run backwards (a replay from the start).
        """
        recent = self._kp_recent.setdefault(key, collections.deque(maxlen=64))
        tick = int(round(t * 1e7))
        if tick in recent:
            return
        recent.append(tick)
        self.core.add_keyphasor(key[0], key[1], t, x, y)
        if self.view is not None:
            self.view.poincare(t, key[0], key[1], x, y)

    def _on_kp(self, key, msg):
        self._add_keyphasor(key, topics.stamp_to_s(msg.header.stamp), msg.point.x,
                            msg.point.y)

    def _on_kp_block(self, msg):
        """A chunk's keyphasors of every probe (/rig/keyphasors): 50 messages per simulated
        second instead of 2,000 callbacks at 30,000 rpm.
        """
        if self._kp_subs:           # the blocks come: the per-probe topics are not needed
            for sub in self._kp_subs:
                self.destroy_subscription(sub)
            self._kp_subs = []
        try:
            names, data = topics.parse_table(msg)
            cols = [(key, names.index('%s/%s/x[m]' % key), names.index('%s/%s/y[m]' % key))
                    for key in self.parts]
            it = names.index('t[s]')
        except (IndexError, ValueError, AttributeError) as exc:
            self.core.reject('unreadable keyphasor block: %s' % exc)
            return
        for row in data.tolist():
            for key, ix, iy in cols:
                self._add_keyphasor(key, row[it], row[ix], row[iy])

    def _log_orbits(self, names, data):
        """Rerun orbits from a waveform block: each completed revolution as one strip."""
        try:
            t = data[:, names.index('t[s]')]
            rev = np.floor(data[:, names.index('phi[rad]')] / (2 * np.pi)).astype(np.int64)
            cols = {key: (names.index('%s/%s/x[m]' % key), names.index('%s/%s/y[m]' % key))
                    for key in self.parts}
        except ValueError:
            return
        for key, (ix, iy) in cols.items():
            times, strips, self._orbit_carry[key] = revolution_strips(
                self._orbit_carry.get(key), t, rev, data[:, [ix, iy]])
            if strips:
                self.view.orbits(key[0], key[1], times, strips)

    def _on_speeds(self, msg):
        t = topics.stamp_to_s(msg.header.stamp)
        for name, v in zip(msg.name, msg.velocity):
            self.view.speed(t, name, v)

    def _on_setpoint(self, msg):
        if msg.velocity:
            self.view.speed(topics.stamp_to_s(msg.header.stamp), 'setpoint', msg.velocity[0])

    def _on_ecc(self, msg):
        if self.contact is None and msg.data and max(msg.data) >= self.contact_ecc:
            names = msg.layout.dim[0].label.split(',') if msg.layout.dim else []
            k = int(np.argmax(msg.data))
            film = names[k] if k < len(names) else str(k)
            self.contact = '%s eccentricity %.4f' % (film, msg.data[k])
            self._publish_status(None)

    def _on_diag(self, msg):
        for s in msg.status:
            if s.name.startswith('turbo_rig/simulator/contact') and self.contact is None:
                self.contact = s.message
                self._publish_status(None)
                if self.view is not None:
                    self.view.event(self._t_now(), s.message, 'ERROR')

    def _on_done(self, msg):
        if msg.data and self._done_at is None:
            self._done_at = time.monotonic()

    def _check_done(self):
        if self.stop_on_done and self._done_at is not None and \
                time.monotonic() - self._arrivals[-1] > 1.0:
            self.done = True

    def _t_now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def poll(self, limit=200):
        """Take what waits on the chunk-rate subscriptions directly: a chunk's keyphasor
        block, eccentricities, speeds and setpoints, then its waveform block (at most
        ``limit`` per subscription and call). ``common.run`` calls this after every spin
        step. The executor's ``spin_once`` rebuilds its wait set for each message it hands
        to a callback (see ``RecorderNode.take_all``); here one wake-up takes all of a
        chunk's messages (:func:`common.take_waiting`).
        """
        for sub, callback in self._direct:
            for msg, _ in take_waiting(sub, limit):
                callback(msg)

    # ---------------------------------------------------------------- analysis
    def _outputs(self):
        """The publishers of the analysis results (what a recorder must not miss)."""
        return list(self._pubs.values()) + [self.pub_speed, self.pub_events, self.pub_diag,
                                            self.pub_progress, self.pub_done]

    def _wait_for_outputs(self):
        """Before the first results: until ``wait_nodes`` subscribe to every analysis topic
        and the subscriptions are matched (at most ``subscriber_timeout`` s), then a WARN
        names what is missing. A recorder that discovers topics in passes would otherwise
        miss the first windows on the topics it matched last (seen in a loaded run: 12 of
        13 windows on /rig/analysis/speed).
        """
        self._outputs_ready = True
        left = wait_matched(self, self.wait_nodes, self._outputs(), self.subs_timeout)
        if left:
            text = 'publishing before %s subscribed: %s' % (
                ', '.join(self.wait_nodes),
                '; '.join('%s (%s)' % tw for tw in left[:3]) +
                ('; %d more' % (len(left) - 3) if len(left) > 3 else ''))
            self.get_logger().warning(text)
            arr = DiagnosticArray()
            arr.status = [DiagnosticStatus(level=WARN, name='turbo_rig/analyzer/subscribers',
                                           message=text, hardware_id='turbo_rig_analyzer')]
            self.pub_diag.publish(arr)

    def _on_block(self, msg):
        # the keyphasor blocks that came with it first, also when the executor hands this
        # block over before them: the window's motion type reads the chunk's keyphasors
        sub, on_kp_block = self._kp_block
        for kp, _ in take_waiting(sub, 200):
            on_kp_block(kp)
        if not self._outputs_ready:
            self._wait_for_outputs()
        self._arrivals.append(time.monotonic())
        self.n_blocks += 1
        seen = len(self.core.skips)
        results = []
        try:
            fs, names, data = topics.parse_waveform(msg)
        except (IndexError, ValueError, TypeError) as exc:
            self.core.reject('unreadable waveform block: %s' % exc)
        else:
            self.get_logger().debug('block %d: %d samples' % (self.n_blocks, data.shape[0]))
            if self.view is not None:
                self._log_orbits(names, data)
            try:
                results = self.core.add_block(fs, names, data)
            except Exception as exc:     # never die on one block: report it and go on
                self.core.reject('analyzer error on block %d: %s: %s'
                                 % (self.n_blocks, type(exc).__name__, exc))
        self._publish_windows(results)
        if self.view is not None:
            self.view.flush()           # time series, one column each every few frames
        if self.core.t_seen is not None:
            self.pub_progress.publish(cdr.float64(self.core.t_seen))
        for sk in self.core.skips[seen:]:
            self._report_skip(sk)

    def _publish_windows(self, results, latency=True):
        for res in results:
            try:
                self._publish_window(res)
            except Exception as exc:     # e.g. the rerun file's disk is full: say so, go on
                if not self.context.ok():
                    raise                # shutting down: as any publish after Ctrl-C
                self.publish_errors += 1
                self.get_logger().error('window at t = %.4f s not fully published (%d so '
                                        'far): %s: %s' % (res.t_end, self.publish_errors,
                                                          type(exc).__name__, exc))
            if latency and res.blocks_waited < len(self._arrivals):
                self.latency.append(time.monotonic() - self._arrivals[-1 - res.blocks_waited])

    def _report_skip(self, sk):
        """A skipped stretch of input: a log warning and a WARN status on /diagnostics."""
        text = 'skipped %d window(s), %d samples lost, t = %.4f..%.4f s: %s' % (
            sk.windows, sk.samples, sk.t_start, sk.t_end, sk.reason)
        self.get_logger().warning(text)
        arr = DiagnosticArray()
        if np.isfinite(sk.t_end):
            topics.s_to_stamp(sk.t_end, arr.header.stamp)
        arr.status = [DiagnosticStatus(
            level=WARN, name='turbo_rig/analyzer/input', message=text,
            hardware_id='turbo_rig_analyzer',
            values=[KeyValue(key=k, value=v) for k, v in (
                ('reason', sk.reason), ('t_start_s', '%.6f' % sk.t_start),
                ('t_end_s', '%.6f' % sk.t_end), ('windows_skipped', str(sk.windows)),
                ('samples_lost', str(sk.samples)),
                ('windows_skipped_total', str(self.core.windows_skipped)),
                ('samples_lost_total', str(self.core.samples_lost)),
                ('windows_total', str(self.core.windows)))])]
        self.pub_diag.publish(arr)

    def _publish_window(self, res):
        self.pub_speed.publish(cdr.float64(res.speed))
        for key, pr in res.probes.items():
            p = self._pubs
            # as CDR bytes (turbo_rig.ros.cdr): 1,800 messages per simulated second at
            # 30,000 rpm, a half to a third of the cost of message objects
            p[key + ('spectrum',)].publish(topics.spectrum_cdr(pr.orders, pr.amplitude))
            p[key + ('full_spectrum',)].publish(topics.spectrum_cdr(pr.full_orders,
                                                                    pr.full_amplitude))
            p[key + ('sync_amplitude',)].publish(cdr.float64(pr.sync_amplitude))
            p[key + ('sync_phase',)].publish(cdr.float64(pr.sync_phase))
            p[key + ('subsync_ratio',)].publish(cdr.float64(pr.subsync_ratio))
            p[key + ('subsync_amplitude',)].publish(cdr.float64(pr.subsync_amplitude))
            p[key + ('motion',)].publish(cdr.string(pr.motion))
            if self.view is not None:
                self.view.spectrum(res.t_end, key[0], key[1], pr.orders, pr.amplitude,
                                   speed=res.speed,
                                   bar=self.view.due('spectrum', key, res.t_end))
                self.view.scalar(res.t_end, 'rig/%s/%s/subsync_ratio' % key,
                                 abs(pr.subsync_ratio))
                self.view.scalar(res.t_end, 'rig/%s/%s/subsync_amplitude_um' % key,
                                 pr.subsync_amplitude * 1e6)
        for bearing, ev in res.events:
            self._event(bearing, ev, res.t_end)
        self._publish_status(res)

    def _event(self, bearing, ev, t, at_end=False):
        self.events.append((bearing, ev, t, at_end))
        if ev.kind == 'start':
            self.unstable[bearing].add(ev.film)
        else:
            self.unstable[bearing].discard(ev.film)
        text = event_text(bearing, ev, at_end)
        self.get_logger().info(text)
        arr = DiagnosticArray()
        topics.s_to_stamp(t, arr.header.stamp)
        level = WARN if ev.kind == 'start' or at_end else OK
        arr.status = [DiagnosticStatus(
            level=level,
            name='turbo_rig/analyzer/%s/%s_film' % (bearing, ev.film), message=text,
            hardware_id='turbo_rig_analyzer',
            values=[KeyValue(key=k, value=v) for k, v in (
                ('bearing', bearing), ('film', ev.film),
                ('kind', 'end_of_run' if at_end else ev.kind),
                ('speed_rad_s', '%.6g' % ev.speed), ('whirl_ratio', '%.6g' % ev.whirl_ratio),
                ('confirmed_at_rad_s', '%.6g' % ev.confirmed_at), ('t_s', '%.6f' % t))])]
        self.pub_events.publish(arr)
        if self.view is not None:
            self.view.event(t, text, level)      # the level on the topic

    def _publish_status(self, res):
        """/diagnostics: one status per bearing, as CDR bytes (every window)."""
        sec, ns = cdr.stamp_parts(res.t_end) if res is not None else (0, 0)
        statuses = []
        for b in self.specs:
            films = sorted(self.unstable[b.name])
            if self.contact is not None:
                level, msg = ERROR, 'film contact: %s' % self.contact
            elif films:
                level, msg = WARN, '%s film instability' % ' and '.join(films)
            else:
                level, msg = OK, 'stable'
            values = []
            if res is not None:
                pj = res.probes.get((b.name, 'journal'))
                values = [('speed_rad_s', '%.3f' % res.speed)]
                if pj is not None:
                    values += [('subsync_ratio', '%.4f' % pj.subsync_ratio),
                               ('subsync_amplitude_m', '%.4g' % pj.subsync_amplitude),
                               ('sync_amplitude_m', '%.4g' % pj.sync_amplitude),
                               ('motion', pj.motion)]
            statuses.append((level, 'turbo_rig/analyzer/%s' % b.name, msg,
                             'turbo_rig_analyzer', values))
        self.pub_diag.publish(cdr.diagnostic_array(sec, ns, statuses))

    def summary(self):
        """Onset intervals found so far: bearing -> film -> list of dicts (rad/s)."""
        out = {}
        for bearing, films in self.core.intervals().items():
            out[bearing] = {f: [{'start_rad_s': iv.start, 'end_rad_s': iv.end,
                                 'start_ratio': iv.start_ratio, 'open_end': iv.open_end}
                                for iv in ivs] for f, ivs in films.items()}
        return out

    def _announce_done(self):
        """/rig/analysis/done (latched): the last window and event are out, with their
        counts, so a recorder can finalise its bag once it holds them all.
        """
        if not self.context.ok():
            return                  # Ctrl-C / SIGTERM: nobody is left to tell
        arr = DiagnosticArray()
        arr.status = [DiagnosticStatus(
            level=OK, name='turbo_rig/analyzer/done', hardware_id='turbo_rig_analyzer',
            message='analysis finished: %d windows, %d events' % (self.core.windows,
                                                                  len(self.events)),
            values=[KeyValue(key=k, value=str(v)) for k, v in (
                ('windows', self.core.windows), ('events', len(self.events)),
                ('blocks', self.n_blocks))])]
        try:
            flush_publishers(self)  # the windows and events first, then their count
            self.pub_done.publish(arr)
            self.pub_done.wait_for_all_acked(Duration(seconds=2.0))
        except Exception:           # shut down meanwhile
            pass

    def finish(self):
        """Close open intervals (end events), flush the rerun recording."""
        if getattr(self, '_finished', False):
            return
        self._finished = True
        held = self.core.flush()        # the windows still waiting for keyphasors
        if held and self.context.ok():
            try:
                self._publish_windows(held, latency=False)   # not a live latency
            except Exception:           # shut down meanwhile: the verdict has them
                pass
        t = self._t_now()
        for bearing, ev in self.core.finish():
            try:
                if not self.context.ok():   # Ctrl-C: no logging into a dead rosout
                    raise RuntimeError('context shut down')
                self._event(bearing, ev, t, at_end=ev.open_end)
            except Exception:   # context already shut down: keep the record only
                self.events.append((bearing, ev, t, ev.open_end))
        self._announce_done()
        if self.view is not None:
            self.view.close()
        lat = np.array(self.latency) if self.latency else np.array([0.0])
        print('turbo-rig-analyzer: %d blocks, %d windows, %d events, %d windows skipped '
              '(%d samples lost, %d skips), latency median %.1f ms'
              % (self.n_blocks, self.core.windows, len(self.events),
                 self.core.windows_skipped, self.core.samples_lost, len(self.core.skips),
                 1e3 * np.nanmedian(lat)) + (', %d windows not fully published'
                                             % self.publish_errors if self.publish_errors
                                             else ''), flush=True)
        for bearing, ev, t, at_end in self.events:
            print('turbo-rig-analyzer: ' + event_text(bearing, ev, at_end), flush=True)


def main(args=None):
    return run(lambda: AnalyzerNode(), args, 'analyzer')


if __name__ == '__main__':
    import sys
    sys.exit(main())
