"""Recorder node: every rig topic into a rosbag2-compatible MCAP bag (:mod:`turbo_rig.ros.bag`).

Topics are discovered while running (``include`` prefixes), subscribed with ``raw=True`` so
the exact CDR bytes are stored, with a QoS compatible with the publishers', which is also
what the channel's ``offered_qos_profiles`` says. The bag is finalised when the sweep ends
(``/rig/sweep/done``, after ``done_grace`` s), on Ctrl-C and on SIGTERM. Killed (SIGKILL,
power loss aside), the bag loses at most its last 0.5 s of messages and the config is in
already: ``turbo-rig bag recover BAG`` makes it readable (:class:`turbo_rig.ros.bag.BagWriter`).
"""
import os
import struct
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Bool

from turbo_rig.ros import topics
from turbo_rig.ros.bag import BagWriter, qos_from_rclpy
from turbo_rig.ros.common import QuietEndpoints, declare, resolve_config, run, take_waiting


def default_bag_path():
    return os.path.join('bags', time.strftime('rig_%Y%m%d_%H%M%S'))


#: after a stop signal the bag is finalised once no message has come for this long (s,
#: wall), or after DRAIN_MAX: what a lagging recorder had already received is kept
DRAIN_QUIET = 0.3
DRAIN_MAX = 2.0
#: wall seconds to let messages queue after a pass that took some (each subscription's
#: reader queue is KEEP_ALL or 1000 deep: at 5,000 messages/s, 20 ms is 100 messages)
BATCH_WAIT = 0.02


class RecorderNode(QuietEndpoints, Node):
    """Subscribes raw to every matching topic and writes the bytes to a bag."""

    def __init__(self, **kwargs):
        super().__init__('turbo_rig_recorder', **kwargs)
        self.bag_path = declare(self, 'bag', '', 'bag directory to create ("" = '
                                'bags/rig_<date>_<time>)') or default_bag_path()
        include = declare(self, 'include', '/rig,/clock,/diagnostics',
                          'comma-separated topic prefixes to record')
        self.include = [p.strip() for p in include.split(',') if p.strip()]
        self.discovery_period = declare(self, 'discovery_period', 0.2,
                                        'topic discovery period (s, wall clock)', 0.01, 10.0)
        self.done_grace = declare(self, 'done_grace', 1.0,
                                  'wall seconds to keep recording after /rig/sweep/done',
                                  0.0, 60.0)
        self.stop_on_done = declare(self, 'stop_on_done', True,
                                    'finalise the bag and exit when the sweep ends')
        attach = declare(self, 'attach', '', 'comma-separated files to attach (the run config;'
                         ' the first one is attached as config.yaml)')
        files = [resolve_config(a.strip(), 'attach') for a in attach.split(',') if a.strip()]
        config_text = None
        if files:
            with open(files[0], encoding='utf-8') as f:
                config_text = f.read()
        self.writer = BagWriter(self.bag_path, config_text=config_text,
                                config_name='config.yaml',
                                custom_data={'recorder': 'turbo_rig'})
        for extra in files[1:]:
            with open(extra, 'rb') as f:
                self.writer.attach(os.path.basename(extra), f.read(), 'application/yaml')
        self._subs = {}
        self.rejected = {}          # topic -> messages not recorded (malformed CDR)
        self._done_at = None
        self.done = False
        # a stop signal (SIGINT / SIGTERM, run(drain_on_signal=True)): keep taking what DDS
        # already delivered until none has come for DRAIN_QUIET s (at most DRAIN_MAX s)
        self.stop_requested = False
        self._drain_from = None
        self._last_msg = time.monotonic()
        self.create_subscription(Bool, topics.SWEEP_DONE, self._on_done, topics.LATCHED)
        # end handshake: with an analyzer running, finalise only once its announced last
        # window and events (/rig/analysis/done) are in the bag
        self.analyzer_timeout = declare(self, 'analyzer_timeout', 120.0,
                                        'wall seconds after /rig/sweep/done to wait for the '
                                        "analyzer's last window and events", 0.0, 3600.0)
        self._sweep_done_at = None
        self._analysis = None        # the analyzer's counts: {'windows': n, 'events': m}
        self.create_subscription(DiagnosticArray, topics.ANALYSIS_DONE, self._on_analysis_done,
                                 topics.LATCHED)
        self.create_timer(0.1, self._finalise_when_analysed)
        self.create_timer(self.discovery_period, self._discover)
        self._discover()
        self.get_logger().info('recording %s to %s' % (self.include, self.bag_path))

    def _wanted(self, name):
        return any(name == p or name.startswith(p.rstrip('/') + '/') for p in self.include)

    def _discover(self):
        self.writer.flush_if_due()      # bounded loss if this process is killed
        if self._done_at is not None and self.stop_on_done:
            if time.monotonic() >= self._done_at + self.done_grace:
                self.done = True
            # keep recording during the grace period, but no new topics
        for name, types in self.get_topic_names_and_types():
            if name in self._subs or not self._wanted(name) or not types:
                continue
            infos = self.get_publishers_info_by_topic(name)
            if not infos:
                continue
            offered = [qos_from_rclpy(i.qos_profile) for i in infos]
            reliable = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                           for i in infos)
            latched = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                          for i in infos)
            # reliable topics KEEP_ALL: a recorder that lags must not overwrite what it has
            # not yet written (KEEP_LAST(1000) lost 2,000 of a 3,000-message burst); the
            # writers' reliable flow control then holds the rest until it catches up
            qos = QoSProfile(
                depth=1000,
                history=(HistoryPolicy.KEEP_ALL if reliable else HistoryPolicy.KEEP_LAST),
                reliability=(ReliabilityPolicy.RELIABLE if reliable
                             else ReliabilityPolicy.BEST_EFFORT),
                durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                            else DurabilityPolicy.VOLATILE))
            msgtype = types[0]
            try:
                from turbo_rig.ros.msgdefs import message_class
                cls = message_class(msgtype)
            except Exception as exc:
                self.get_logger().warning('cannot record %s (%s): %s' % (name, msgtype, exc))
                self._subs[name] = None
                continue
            self.writer.add_topic(name, msgtype, offered)
            self._subs[name] = self.create_subscription(
                cls, name, lambda data, info, topic=name: self._on_message(
                    topic, data, info.get('received_timestamp')), qos, raw=True)
            self.get_logger().debug('recording %s [%s]' % (name, msgtype))

    def take_all(self, limit=2000):
        """Take and write every message waiting on any subscription (at most ``limit``).

        Each subscription's queue is taken directly (:func:`common.take_waiting`), not
        through the executor's wait set over all ~60 subscriptions, so a recorder this fast
        keeps up with 4,000 per-revolution messages per second. The
        log time is the middleware's reception time, as rosbag2 records it; the messages
        of one pass are written in that order, not topic by topic (readers that stream a
        bag see them as they came; ``pymcap-cli doctor`` counted 12,000 log times out of
        order in a chunk of the main job's bag before).
        """
        got_all = []
        for topic, sub in list(self._subs.items()):
            if sub is None:
                continue
            try:
                got_all += [(info.get('received_timestamp') or 0, topic, data)
                            for data, info in take_waiting(sub, limit - len(got_all))]
            except Exception:           # destroyed meanwhile (shutting down)
                if self.context.ok():
                    raise
                break
        got_all.sort(key=lambda m: m[0])        # stable: a topic's own order is kept
        for stamp, topic, data in got_all:
            self._on_message(topic, data, stamp or None)
        return len(got_all)

    def poll(self):
        """Take what is waiting (:meth:`take_all`); after a stop signal: done once no message
        has come for ``DRAIN_QUIET`` s (the queue delivered before the signal is written),
        or after ``DRAIN_MAX`` s.
        """
        if self.take_all() and not self.stop_requested:
            # more are coming: let them queue up, so that each pass of the executor (a wait
            # set over every subscription) takes tens of messages rather than one
            time.sleep(BATCH_WAIT)
        if not self.stop_requested or self.done:
            return
        now = time.monotonic()
        if self._drain_from is None:
            self._drain_from = now
        if now - self._last_msg >= DRAIN_QUIET or now - self._drain_from >= DRAIN_MAX:
            self.done = True

    def _on_message(self, topic, data, stamp_ns=None):
        self._last_msg = time.monotonic()
        try:
            self.writer.write(topic, data, stamp_ns or time.time_ns())
        except (ValueError, IndexError, struct.error) as exc:   # never die on one message
            self.rejected[topic] = self.rejected.get(topic, 0) + 1
            if self.rejected[topic] == 1:
                self.get_logger().warning('not recording a malformed message on %s (%s); '
                                          'counting the others' % (topic, exc))

    def _on_done(self, msg):
        if msg.data and self._sweep_done_at is None:
            self._sweep_done_at = time.monotonic()
            self._finalise_when_analysed()

    def _on_analysis_done(self, msg):
        for st in msg.status:
            v = {kv.key: kv.value for kv in st.values}
            self._analysis = {'windows': int(v.get('windows', 0)),
                              'events': int(v.get('events', 0))}

    def _analysed(self):
        """The analyzer's announced windows and events are all in the bag."""
        a = self._analysis
        if a is None:
            return False
        got = {t: self.writer.count(t) for t in self.writer.topics}
        # every per-window topic: /rig/analysis/speed and /rig/analysis/<bearing>/<part>/<x>
        # (they travel separately: under load one can lag the others by seconds)
        per_window = [t for t in got if t == topics.AN + '/speed'
                      or (t.startswith(topics.AN + '/') and t.count('/') == 5)]
        return (a['windows'] == 0 or topics.AN + '/speed' in per_window) and \
            all(got[t] >= a['windows'] for t in per_window) and \
            got.get(topics.EVENTS, 0) >= a['events']

    def _finalise_when_analysed(self):
        """After /rig/sweep/done: start the ``done_grace`` countdown once the analyzer (if
        one runs, or has announced) is through, or after ``analyzer_timeout``.
        """
        if self._sweep_done_at is None or self._done_at is not None:
            return
        analyzer = self._analysis is not None or \
            self.count_publishers(topics.ANALYSIS_DONE) > 0
        if analyzer and not self._analysed():
            if time.monotonic() - self._sweep_done_at < self.analyzer_timeout:
                return
            self.get_logger().warning('the analyzer did not finish within %.0f s of the sweep'
                                      % self.analyzer_timeout)
        self._done_at = time.monotonic()
        if self.stop_on_done:
            self.get_logger().info('sweep done%s: finalising the bag in %.1f s'
                                   % (', analysis in' if analyzer else '', self.done_grace))

    def finish(self):
        """Finalise the bag (idempotent)."""
        if not self.writer.closed:
            self.writer.close()
            counts = {t: self.writer.count(t) for t in self.writer.topics}
            print('turbo-rig-recorder: bag %s: %d messages on %d topics%s'
                  % (self.bag_path, sum(counts.values()), len(counts),
                     ''.join('; %d malformed messages on %s not recorded' % (n, t)
                             for t, n in sorted(self.rejected.items()))), flush=True)


def main(args=None):
    return run(lambda: RecorderNode(), args, 'recorder', drain_on_signal=True)


if __name__ == '__main__':
    import sys
    sys.exit(main())
