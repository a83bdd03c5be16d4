"""Player node: republishes a recorded bag (raw CDR bytes) with its timing, ``rate`` times faster.

The recorded ``/clock`` is republished too, so nodes with ``use_sim_time`` (e.g. the analyzer)
see the run exactly as it was recorded. ``turbo-rig play BAG --rate R`` runs this node.

A bag that cannot be opened (empty, truncated, foreign, broken ``metadata.yaml``) is refused
in one line; topics whose type is not a known message package are not played (a warning);
a damaged chunk is skipped, logged and counted, and the node then exits with code 1.
"""
import sys
import threading
import time

import yaml
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from turbo_rig.ros.bag import SkipCount, iter_messages, open_reader
from turbo_rig.ros.common import QuietEndpoints, ParameterError, declare, run
from turbo_rig.ros.msgdefs import message_class


def _qos_from_metadata(meta):
    try:
        profiles = yaml.safe_load(meta.get('offered_qos_profiles', '')) or []
        p = profiles[0]
        return QoSProfile(
            depth=max(10, int(p.get('depth', 10) or 10)),
            reliability=(ReliabilityPolicy.BEST_EFFORT if p.get('reliability') == 'best_effort'
                         else ReliabilityPolicy.RELIABLE),
            durability=(DurabilityPolicy.TRANSIENT_LOCAL
                        if p.get('durability') == 'transient_local'
                        else DurabilityPolicy.VOLATILE))
    except Exception:
        return QoSProfile(depth=100)


class PlayerNode(QuietEndpoints, Node):
    """Republishes every message of a bag on its topic, in log-time order."""

    def __init__(self, **kwargs):
        super().__init__('turbo_rig_player', **kwargs)
        self.bag = declare(self, 'bag', '', 'bag directory (or .mcap file) to play')
        if not self.bag:
            raise ParameterError('parameter bag', 'empty', 'a bag directory')
        self.rate = declare(self, 'rate', 1.0, 'playback rate factor (0 = as fast as possible)',
                            0.0, 1000.0)
        self.start_delay = declare(self, 'start_delay', 2.0,
                                   'wall seconds to wait before playing (discovery of the '
                                   'subscribers in other processes)', 0.0, 60.0)
        self.wait_for = declare(self, 'wait_for', '',
                                'also wait (up to 60 s) until this topic has a subscriber, '
                                'e.g. /rig/waveform for an analyzer')
        topics = declare(self, 'topics', '', 'comma-separated topics to play ("" = all)')
        self.topics = [t.strip() for t in topics.split(',') if t.strip()] or None
        exclude = declare(self, 'exclude', '',
                          'comma-separated topic prefixes not to play (e.g. /rig/analysis to '
                          'analyse a recorded run again)')
        self.exclude = [e.strip().rstrip('/') for e in exclude.split(',') if e.strip()]
        self._file, _, self._summary = open_reader(self.bag)
        self.publishers_ = {}
        for cid, ch in self._summary.channels.items():
            if self.topics and ch.topic not in self.topics:
                continue
            if any(ch.topic == e or ch.topic.startswith(e + '/') for e in self.exclude):
                continue
            schema = self._summary.schemas.get(ch.schema_id)
            try:
                cls = message_class(schema.name if schema else '')
            except (ValueError, ImportError) as exc:
                self.get_logger().warning('not playing %s: %s' % (ch.topic, exc))
                continue
            self.publishers_[ch.topic] = self.create_publisher(
                cls, ch.topic, _qos_from_metadata(ch.metadata))
        self.count = 0
        self.skipped = SkipCount()
        self.exit_code = 0
        self.done = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._play, daemon=True)
        self._thread.start()

    def _play(self):
        if self._stop.wait(self.start_delay):
            return
        pub = self.publishers_.get(self.wait_for)
        end = time.monotonic() + 60.0
        while pub is not None and pub.get_subscription_count() == 0 and \
                time.monotonic() < end:
            if self._stop.wait(0.05):
                return
        t0_bag = None
        t0_wall = time.monotonic()
        try:
            for _, channel, message in iter_messages(self._file, self._summary, self.topics,
                                                     self.skipped):
                if self._stop.is_set():
                    return
                if t0_bag is None:
                    t0_bag = message.log_time
                if self.rate > 0:
                    due = t0_wall + (message.log_time - t0_bag) * 1e-9 / self.rate
                    delay = due - time.monotonic()
                    if delay > 0 and self._stop.wait(delay):
                        return
                pub = self.publishers_.get(channel.topic)
                if pub is not None:
                    pub.publish(bytes(message.data))
                    self.count += 1
        except Exception as exc:  # context shut down under us, or unreadable data
            if not self._stop.is_set():
                self.get_logger().error('playback stopped: %s' % exc)
                self.exit_code = 1
        finally:
            time.sleep(0.2)
            self.done = True

    def finish(self):
        self._stop.set()
        self._thread.join(timeout=2.0)
        self._file.close()
        for text in self.skipped.errors:
            print('turbo-rig-player: skipped a %s' % text, file=sys.stderr, flush=True)
        if self.skipped.bad_chunks:
            self.exit_code = 1
        print('turbo-rig-player: %d messages played from %s%s' % (
            self.count, self.bag, ', %d damaged chunks skipped' % self.skipped.bad_chunks
            if self.skipped.bad_chunks else ''), flush=True)


def main(args=None):
    return run(lambda: PlayerNode(), args, 'player')


if __name__ == '__main__':
    sys.exit(main())
