"""Recorder node: raw subscriptions into a bag; Ctrl-C / SIGTERM leave a bag that opens."""
import signal
import time

import pytest

from ros_helpers import interrupt, ros, start_script  # noqa: F401

from rclpy.parameter import Parameter  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Bool, Float64  # noqa: E402

from turbo_rig.ros import topics  # noqa: E402
from turbo_rig.ros.bag import read_metadata  # noqa: E402
from turbo_rig.ros.recorder_node import RecorderNode  # noqa: E402

from rosbags.highlevel import AnyReader  # noqa: E402
from mcap_ros2.reader import read_ros2_messages  # noqa: E402


def _read(path):
    out = {}
    with AnyReader([path]) as r:
        for con, _, raw in r.messages():
            out.setdefault(con.topic, []).append(r.deserialize(raw, con.msgtype))
    return out


def test_recorder_node_records_and_stops_on_sweep_done(ros, tmp_path):  # noqa: F811
    bag = tmp_path / 'rec'
    cfg = tmp_path / 'cfg.yaml'
    cfg.write_text('profile: test\n')
    rec = ros.add(RecorderNode(context=ros.context, parameter_overrides=[
        Parameter('bag', value=str(bag)), Parameter('attach', value=str(cfg)),
        Parameter('done_grace', value=0.3), Parameter('discovery_period', value=0.05)]))
    pub_node = ros.node('pub')
    p_speed = pub_node.create_publisher(JointState, topics.SPEEDS, topics.RELIABLE)
    p_prog = pub_node.create_publisher(Float64, topics.SWEEP_PROGRESS, topics.RELIABLE)
    p_done = pub_node.create_publisher(Bool, topics.SWEEP_DONE, topics.LATCHED)
    p_other = pub_node.create_publisher(Float64, '/not_rig/x', topics.RELIABLE)
    assert ros.wait_for(lambda: topics.SPEEDS in rec.writer.topics
                        and topics.SWEEP_PROGRESS in rec.writer.topics)
    assert ros.wait_for(lambda: p_speed.get_subscription_count() > 0
                        and p_prog.get_subscription_count() > 0)
    for i in range(40):
        js = JointState(name=['shaft', 'compressor_ring'], velocity=[100.0 + i, 30.0 + i])
        p_speed.publish(js)
        p_prog.publish(Float64(data=i / 40))
        p_other.publish(Float64(data=1.0))
        time.sleep(0.002)
    assert ros.wait_for(lambda: rec.writer.count(topics.SPEEDS) == 40)
    p_done.publish(Bool(data=True))
    assert ros.wait_for(lambda: rec.done, timeout=5.0)
    rec.finish()
    got = _read(bag)
    assert [m.velocity[0] for m in got[topics.SPEEDS]] == [100.0 + i for i in range(40)]
    assert len(got[topics.SWEEP_PROGRESS]) == 40
    assert '/not_rig/x' not in got
    assert got[topics.SWEEP_DONE][0].data is True
    assert read_metadata(str(bag))['message_count'] == sum(len(v) for v in got.values())
    from turbo_rig.ros.bag import read_attachment
    assert read_attachment(str(bag), 'config.yaml') == b'profile: test\n'


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_interrupt_mid_recording_leaves_a_bag(ros, tmp_path, sig):  # noqa: F811
    """Recorder as its own process; interrupt it while a 500 Hz stream is running."""
    bag = tmp_path / 'cut'
    proc = start_script('turbo-rig-recorder', '--ros-args', '-p', 'bag:=%s' % bag,
                        '-p', 'discovery_period:=0.05')
    node = ros.node('pub')
    pub = node.create_publisher(Clock, topics.CLOCK, topics.RELIABLE)
    try:
        assert ros.wait_for(lambda: pub.get_subscription_count() > 0, timeout=20.0)
        n = 0
        t_end = time.monotonic() + 1.0
        while time.monotonic() < t_end:
            pub.publish(Clock(clock=topics.s_to_stamp(n * 1e-3, Clock().clock)))
            n += 1
            time.sleep(0.002)
        rc, out = interrupt(proc, sig)
    finally:
        if proc.poll() is None:
            interrupt(proc, signal.SIGKILL)
    assert rc == 0, out
    got = _read(bag)
    stamps = [round(topics.stamp_to_s(m.clock) * 1e3) for m in got[topics.CLOCK]]
    # everything up to the interruption: a gap-free prefix of what was published
    assert stamps == list(range(stamps[0], stamps[0] + len(stamps)))
    assert stamps[0] <= 5 and len(stamps) >= n - 5, (stamps[:3], len(stamps), n)
    assert sum(1 for _ in read_ros2_messages(str(bag / 'cut_0.mcap'))) == len(stamps)


def test_a_burst_then_a_stop_signal_loses_nothing(ros, tmp_path):  # noqa: F811
    """3,000 messages at once, acknowledged, then SIGINT: the bag holds every one. The
    recorder keeps reliable topics KEEP_ALL (KEEP_LAST(1000) lost about 2,000 of such a
    burst while it lagged) and, after the signal, takes what was delivered before it
    finalises (without that, 500-1,200 acknowledged messages were lost at the close).
    """
    from rclpy.duration import Duration
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    bag = tmp_path / 'burst'
    proc = start_script('turbo-rig-recorder', '--ros-args', '-p', 'bag:=%s' % bag,
                        '-p', 'discovery_period:=0.05')
    node = ros.node('pub')
    qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE,
                     history=HistoryPolicy.KEEP_LAST)
    pub = node.create_publisher(Clock, topics.CLOCK, qos)
    n_warm, n = 0, 3000
    try:
        assert ros.wait_for(lambda: pub.get_subscription_count() > 0, timeout=20.0)
        t_end = time.monotonic() + 1.0           # a stream first: matched both ways
        while time.monotonic() < t_end:
            pub.publish(Clock(clock=topics.s_to_stamp(n_warm * 1e-3, Clock().clock)))
            n_warm += 1
            time.sleep(0.002)
        for i in range(n):
            pub.publish(Clock(clock=topics.s_to_stamp(100.0 + i * 1e-3, Clock().clock)))
        assert pub.wait_for_all_acked(Duration(seconds=30))
        rc, out = interrupt(proc, signal.SIGINT)
    finally:
        if proc.poll() is None:
            interrupt(proc, signal.SIGKILL)
    assert rc == 0, out
    stamps = [round(topics.stamp_to_s(m.clock) * 1e3) for m in _read(bag)[topics.CLOCK]]
    assert [s - 100000 for s in stamps if s >= 100000] == list(range(n))


def test_malformed_messages_are_counted_not_fatal(ros, tmp_path):  # noqa: F811
    """A publisher sending broken CDR (raw bytes) on a rig topic: the recorder keeps
    recording the good messages around them and counts the bad ones.
    """
    bag = tmp_path / 'rec'
    rec = ros.add(RecorderNode(context=ros.context, parameter_overrides=[
        Parameter('bag', value=str(bag)), Parameter('discovery_period', value=0.05)]))
    pub = ros.node('pub').create_publisher(JointState, topics.SPEEDS, topics.RELIABLE)
    assert ros.wait_for(lambda: topics.SPEEDS in rec.writer.topics
                        and pub.get_subscription_count() > 0)
    for i in range(10):
        pub.publish(JointState(name=['shaft'], velocity=[float(i)]))
        pub.publish(b'\x00\x01\x00\x00\x07\x00\x00\x00\xff')     # truncated JointState
    assert ros.wait_for(lambda: rec.writer.count(topics.SPEEDS) == 10
                        and rec.rejected.get(topics.SPEEDS) == 10)
    rec.finish()
    assert [m.velocity[0] for m in _read(bag)[topics.SPEEDS]] == [float(i) for i in range(10)]


def test_the_bag_is_analysed_only_when_every_per_window_topic_is_complete():
    # the analyzer announces its windows on /rig/analysis/done; under load one per-window
    # topic can lag the others, and finalising on /rig/analysis/speed alone lost half of
    # the subsync_ratio messages of a run (seen in a loaded CI run)
    from types import SimpleNamespace

    from turbo_rig.ros import topics
    from turbo_rig.ros.recorder_node import RecorderNode
    counts = {topics.AN + '/speed': 8, topics.EVENTS: 4,
              topics.analysis_topic('compressor', 'journal', 'subsync_ratio'): 4,
              topics.analysis_topic('compressor', 'journal', 'spectrum'): 8}
    writer = SimpleNamespace(topics=counts, count=counts.get)
    rec = SimpleNamespace(_analysis={'windows': 8, 'events': 4}, writer=writer)
    assert not RecorderNode._analysed(rec)
    counts[topics.analysis_topic('compressor', 'journal', 'subsync_ratio')] = 8
    assert RecorderNode._analysed(rec)
    counts[topics.EVENTS] = 3
    assert not RecorderNode._analysed(rec)
    # an analyzer that made no window: nothing to wait for but its events
    empty = SimpleNamespace(topics={}, count={}.get)
    assert RecorderNode._analysed(SimpleNamespace(_analysis={'windows': 0, 'events': 0},
                                                  writer=empty))


def test_a_pass_writes_its_messages_in_the_order_they_came(ros, tmp_path):  # noqa: F811
    """``take_all`` takes topic by topic but writes the pass in reception order: a bag read
    as a stream (no sorting) has non-decreasing log times, and the two topics published
    alternately come alternately.
    """
    from mcap.reader import NonSeekingReader
    from rclpy.duration import Duration
    bag = tmp_path / 'order'
    rec = RecorderNode(context=ros.context, parameter_overrides=[
        Parameter('bag', value=str(bag)), Parameter('discovery_period', value=0.05)])
    ros.nodes.append(rec)                   # never spun: discovery and takes by hand
    node = ros.node('pub')
    p_a = node.create_publisher(Float64, topics.SWEEP_PROGRESS, topics.RELIABLE)
    p_b = node.create_publisher(JointState, topics.SPEEDS, topics.RELIABLE)
    assert ros.wait_for(lambda: (rec._discover(), topics.SPEEDS in rec.writer.topics and
                                 topics.SWEEP_PROGRESS in rec.writer.topics)[1], timeout=20)
    assert ros.wait_for(lambda: p_a.get_subscription_count() and p_b.get_subscription_count())
    for i in range(20):
        p_b.publish(JointState(name=['shaft'], velocity=[float(i)]))
        time.sleep(0.002)
        p_a.publish(Float64(data=float(i)))
        time.sleep(0.002)
    assert p_a.wait_for_all_acked(Duration(seconds=30)) and \
        p_b.wait_for_all_acked(Duration(seconds=30))
    assert rec.take_all() == 40
    rec.finish()
    path = next(bag.glob('*.mcap'))
    with open(path, 'rb') as f:
        rows = [(c.topic, m.log_time) for _, c, m in
                NonSeekingReader(f).iter_messages(log_time_order=False)]
    times = [t for _, t in rows]
    assert times == sorted(times)
    assert [tp for tp, _ in rows] == [topics.SPEEDS, topics.SWEEP_PROGRESS] * 20
