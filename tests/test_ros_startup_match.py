"""No result is published before the nodes that must record it can receive it.

A recorder discovers topics in passes and DDS matches its readers some time after the graph
shows them; a volatile message sent before is lost to it (a loaded CI run's bag had 12 of
13 windows on /rig/analysis/speed). The analyzer's ``wait_nodes`` holds its first results
until those nodes subscribe to every analysis topic and the readers are matched
(:func:`turbo_rig.ros.common.unmatched`).
"""
import os
import time

from ros_helpers import ros  # noqa: F401
from test_ros_analyzer_core import FS, NAMES, record

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from std_msgs.msg import Float64, Float64MultiArray  # noqa: E402

from turbo_rig.ros import topics  # noqa: E402
from turbo_rig.ros.common import unmatched, wait_matched  # noqa: E402

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'config',
                      'paper_turbocharger.yaml')


def _publish_blocks(wave, n, size=200):
    """Publish a recorded run of ``n`` samples as waveform blocks; returns the samples."""
    d = record(n)
    for k in range(0, n, size):
        msg = Float64MultiArray()
        topics.waveform_layout(msg, size, NAMES, FS)
        msg.data = d[k:k + size].ravel().tolist()
        wave.publish(msg)
    return d


def _analyzer(ros, feeder, wait_nodes, timeout):  # noqa: F811
    """An analyzer (8/4-revolution windows) waiting for ``wait_nodes``, and ``feeder``'s
    waveform publisher, matched to it.
    """
    from turbo_rig.ros.analyzer_node import AnalyzerNode
    an = ros.add(AnalyzerNode(context=ros.context, parameter_overrides=[
        Parameter('config', value=CONFIG), Parameter('window_revs', value=8),
        Parameter('step_revs', value=4), Parameter('wait_nodes', value=wait_nodes),
        Parameter('subscriber_timeout', value=timeout)]))
    wave = feeder.create_publisher(Float64MultiArray, topics.WAVEFORM, topics.BLOCKS)
    assert ros.wait_for(lambda: wave.get_subscription_count() > 0)
    return an, wave


def test_unmatched_names_the_missing_node_then_is_empty(ros):  # noqa: F811
    node = ros.node('talker')
    pub = node.create_publisher(Float64, '/rig/test/a', topics.RELIABLE)
    left = unmatched(node, ['late_listener'], [pub])
    assert left == [('/rig/test/a', 'no subscription of late_listener')]
    assert unmatched(node, [], [pub]) == []          # nothing wanted, nothing to match
    other = ros.node('late_listener')
    other.create_subscription(Float64, '/rig/test/a', lambda m: None, topics.RELIABLE)
    assert wait_matched(node, ['late_listener'], [pub], 10.0) == []
    assert pub.get_subscription_count() == 1


def test_analyzer_holds_its_first_window_until_the_recorder_subscribes(ros):  # noqa: F811
    """Blocks arrive before the 'recorder' exists: without the wait its first windows
    would go nowhere; with it, the late subscriber gets every window from the first.
    """
    feeder = ros.node('feeder')
    an, wave = _analyzer(ros, feeder, 'late_recorder', 60.0)
    d = _publish_blocks(wave, 4000)
    time.sleep(1.0)                   # the analyzer has the blocks, and holds its results
    assert an.core.windows == 0
    got = {}
    rec = ros.node('late_recorder')
    for pub in an._outputs():
        got[pub.topic_name] = []
        rec.create_subscription(pub.msg_type, pub.topic_name,
                                lambda m, t=pub.topic_name: got[t].append(m),
                                topics.LATCHED if pub.topic_name in (
                                    topics.EVENTS, topics.ANALYSIS_DONE) else topics.RELIABLE)
    assert ros.wait_for(lambda: an.core.windows > 0 and
                        len(got[topics.AN + '/speed']) == an.core.windows and
                        an.core.t_seen == d[-1, 0], timeout=60)
    time.sleep(0.5)
    n = an.core.windows
    assert n >= 5
    for pub in an._outputs():
        if pub.topic_name.startswith(topics.AN + '/') and pub.topic_name.count('/') == 5:
            assert len(got[pub.topic_name]) == n, pub.topic_name
    assert len(got[topics.ANALYZER_PROGRESS]) == 4000 // 200
    warns = [s for m in got[topics.DIAGNOSTICS] for s in m.status
             if s.name == 'turbo_rig/analyzer/subscribers']
    assert warns == []


def test_analyzer_warns_when_the_wait_times_out(ros):  # noqa: F811
    feeder = ros.node('feeder')
    diags = []
    feeder.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, diags.append,
                               topics.RELIABLE)
    an, wave = _analyzer(ros, feeder, 'no_such_recorder', 0.5)
    d = _publish_blocks(wave, 2000)
    assert ros.wait_for(lambda: an.core.t_seen == d[-1, 0], timeout=30)
    assert ros.wait_for(lambda: any(s.name == 'turbo_rig/analyzer/subscribers'
                                    for m in diags for s in m.status), timeout=10)
    warn = [s for m in diags for s in m.status if s.name == 'turbo_rig/analyzer/subscribers']
    assert len(warn) == 1 and warn[0].level == b'\x01'
    assert 'publishing before no_such_recorder subscribed' in warn[0].message
    assert 'no subscription of no_such_recorder' in warn[0].message
    assert 'more' in warn[0].message            # 35 topics: the first three are named
    assert an.core.windows > 0                        # and it went on
