"""Sweep node: runs a speed / feed-pressure profile (``config/profile_*.yaml``) in sim time.

On every ``/clock`` tick it publishes the setpoints valid ``lookahead`` seconds ahead
(stamped with that time, so the simulator can integrate its next chunk exactly along the
profile), its progress, and -- when the profile has ended -- ``/rig/sweep/done`` (latched);
then it leaves the spin so the process ends. A manual profile (``manual: true``) sends
only the start values, stamped with the current time, and runs until stopped: the
setpoints then come from ``ros2 topic pub``.
"""
import numpy as np
from rclpy.clock import Clock as RosClock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Bool, Float64

from turbo_rig.ros import topics
from turbo_rig.ros.common import (QuietEndpoints, declare, flush_publishers, missing_subscribers,
                                  node_list, resolve_config, run, set_sim_time)
from turbo_rig.ros.profiles import load_profile


def speed_converter(config_path):
    """``omega_bar -> rad/s`` of the model in ``config_path`` (the model's own conversion)."""
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    model = build_model(load_config(config_path))
    return model.omega


class SweepNode(QuietEndpoints, Node):
    """Publishes speed and feed-pressure setpoints along a profile, then ends the run."""

    def __init__(self, **kwargs):
        super().__init__('turbo_rig_sweep', **set_sim_time(kwargs))
        path = resolve_config(declare(self, 'profile', 'profile_runup.yaml',
                                      'speed/feed profile YAML (config/profile_*.yaml); '
                                      'read-only'), 'profile')
        self.lookahead = declare(self, 'lookahead', 0.04,
                                 'setpoints are published for clock + lookahead (s), never '
                                 'past the profile end; at least the simulator chunk: two '
                                 'chunks (the default, for 0.02 s chunks) and a synced '
                                 'simulator never waits for this node\'s answer', 0.0, 10.0,
                                 on_set=self._setter('lookahead'))
        self.rate = declare(self, 'rate', 50.0, 'max setpoint publish rate (Hz, sim time); '
                            'at least 1 / simulator chunk, or a synced simulator waits',
                            0.1, 10000.0, on_set=self._setter('rate'))
        self.exit_delay = declare(self, 'exit_delay', 0.5,
                                  'wall seconds after the profile end before the node exits',
                                  0.0, 60.0, on_set=self._setter('exit_delay'))
        self.wait_subs = declare(self, 'wait_subscribers', 0,
                                 'answer /clock only once the speed setpoint topic has this '
                                 'many subscribers (simulator, recorder)', 0, 100,
                                 on_set=self._setter('wait_subs'))
        self.wait_nodes = node_list(declare(
            self, 'wait_nodes', '', 'answer /clock only once these nodes (comma-separated) '
            'subscribe to the setpoint topics (config/rig.yaml: simulator, recorder)'))
        self.profile = load_profile(path)
        converter = None
        if self.profile.speed_unit == 'omega_bar':
            converter = speed_converter(resolve_config(
                declare(self, 'config', 'paper_turbocharger.yaml', 'model config YAML '
                        '(for omega_bar -> rad/s); read-only'), 'config'))
        self.speed_knots = self.profile.speed_rad_s(converter)
        self.pub_speed = self.create_publisher(JointState, topics.SPEED_SETPOINT,
                                               topics.RELIABLE)
        self.pub_feed = self.create_publisher(FluidPressure, topics.FEED_SETPOINT,
                                              topics.RELIABLE)
        self.pub_progress = self.create_publisher(Float64, topics.SWEEP_PROGRESS,
                                                  topics.RELIABLE)
        self.pub_done = self.create_publisher(Bool, topics.SWEEP_DONE, topics.LATCHED)
        # the simulator ends the run itself on a film contact or its duration: end too
        self.create_subscription(Bool, topics.SWEEP_DONE, self._on_run_done, topics.LATCHED)
        self.create_subscription(Clock, topics.CLOCK, self._on_clock, topics.RELIABLE)
        self._pending = None          # newest /clock time not answered yet (s)
        self.t_last = -np.inf
        self._last_knot = -np.inf     # stamp (s) of the newest profile knot sent
        self.ended_at = None
        self.done = False
        if self.profile.manual:
            self.get_logger().info(
                'profile %s: manual, starting at %.1f rad/s, %.0f Pa; drive with ros2 topic '
                'pub %s / %s' % (self.profile.name, self.speed_knots[0],
                                 self.profile.feed_pressure[0], topics.SPEED_SETPOINT,
                                 topics.FEED_SETPOINT))
        else:
            self.get_logger().info('profile %s: %.3f s, %d knots, speed %.1f..%.1f rad/s'
                                   % (self.profile.name, self.profile.duration,
                                      len(self.profile.t), self.speed_knots.min(),
                                      self.speed_knots.max()))

    def _setter(self, attr):
        return lambda value: setattr(self, attr, value)

    def setpoint(self, t):
        """(speed rad/s, feed Pa) at profile time ``t``."""
        return (float(np.interp(t, self.profile.t, self.speed_knots)),
                float(np.interp(t, self.profile.t, self.profile.feed_pressure)))

    def _on_clock(self, msg):
        self._pending = topics.stamp_to_s(msg.clock)
        self._answer()

    def _answer(self):
        """Answer the newest /clock tick once the setpoint subscribers are there.

        A tick that arrives before them is kept and answered by :meth:`poll` (called by
        the spin loop), so the simulator (which publishes each /clock stamp once) is never
        left waiting.
        """
        if self._pending is None:
            return
        if self.pub_speed.get_subscription_count() < self.wait_subs or \
                self.pub_feed.get_subscription_count() < self.wait_subs:
            return
        if self.wait_nodes and self.t_last == -np.inf:
            if missing_subscribers(self, self.wait_nodes, [topics.SPEED_SETPOINT])[0] or \
                    missing_subscribers(self, self.wait_nodes, [topics.FEED_SETPOINT])[0]:
                return
        t, self._pending = self._pending, None
        if self.t_last == -np.inf:
            self._publish_setpoint(t)              # the state the run starts from
        if self.profile.manual:    # driven by hand: the start values only, never done
            self.t_last = t
            return
        end = self.profile.duration - 1e-9
        if t < self.t_last + 1.0 / self.rate - 1e-12 and t < end:
            return
        self.t_last = t
        if t < end:           # no setpoints past the end: the run stops at the profile end
            ta = min(t + self.lookahead, self.profile.duration)
            if ta > self._last_knot + 1e-12:
                # the profile's own breakpoints before ta go first, so the simulator's linear
                # interpolation between knots is the profile exactly, however the ticks fall
                lo = max(self._last_knot, t) + 1e-12
                for tb in self.profile.t[(self.profile.t > lo) & (self.profile.t < ta - 1e-12)]:
                    self._publish_setpoint(float(tb))
                self._publish_setpoint(ta)
                self._last_knot = ta
        self.pub_progress.publish(Float64(data=min(1.0, t / self.profile.duration)))
        self._check_end(t)

    def poll(self):
        """Called by the spin loop about every 0.1 s (wall): answer a kept tick."""
        self._answer()

    def _publish_setpoint(self, ta):
        speed, feed = self.setpoint(ta)
        sp = JointState()
        topics.s_to_stamp(ta, sp.header.stamp)
        sp.header.frame_id = 'shaft'
        sp.name = ['shaft']
        sp.velocity = [speed]
        self.pub_speed.publish(sp)
        fp = FluidPressure()
        topics.s_to_stamp(ta, fp.header.stamp)
        fp.header.frame_id = 'oil_feed'
        fp.fluid_pressure = feed
        self.pub_feed.publish(fp)

    def _check_end(self, t):
        if t >= self.profile.duration - 1e-9 and self.ended_at is None:
            self.ended_at = t
            self.pub_done.publish(Bool(data=True))
            self.get_logger().info('profile ended at t = %.3f s' % t)
            # the simulator stops on /rig/sweep/done, so sim time may stand still: wall timer
            self._exit_timer = self.create_timer(
                max(self.exit_delay, 1e-3), self._exit,
                clock=RosClock(clock_type=ClockType.STEADY_TIME))

    def _on_run_done(self, msg):
        if msg.data and self.ended_at is None:
            self.ended_at = float('nan')
            self.get_logger().info('the run ended before the profile (see /diagnostics)')
            self._exit_timer = self.create_timer(
                max(self.exit_delay, 1e-3), self._exit,
                clock=RosClock(clock_type=ClockType.STEADY_TIME))

    def _exit(self):
        self.done = True

    def finish(self):
        """On the way out after the profile's end: wait (bounded) until the subscribers
        hold every setpoint and progress message, so a lagging recorder does not lose the
        last ones when this process exits (a loaded CI run lost the last 5 of 16
        setpoints). Not after a stop signal: ROS is shutting down then, and a wait on it
        can fail (seen once when the rig stopped the sweep after the recorder was killed).
        """
        if self.done:
            flush_publishers(self)


def main(args=None):
    return run(lambda: SweepNode(), args, 'sweep')


if __name__ == '__main__':
    import sys
    sys.exit(main())
