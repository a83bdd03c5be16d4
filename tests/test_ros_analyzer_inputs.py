"""The analyzer's per-chunk inputs: keyphasor blocks and orbits cut from the waveform.

At 30,000 rpm the per-probe keyphasor and orbit topics are 4,000 messages per simulated
second; the analyzer takes the keyphasors as one /rig/keyphasors block per chunk and cuts
the rerun orbits from the waveform block itself.
"""
import os

import numpy as np

from ros_helpers import ros  # noqa: F401

from geometry_msgs.msg import PointStamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402

from turbo_rig.ros import topics  # noqa: E402
from turbo_rig.ros.analyzer_node import revolution_strips  # noqa: E402

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'config',
                      'paper_turbocharger.yaml')


def _samples(n, fs=20000.0, rev_s=0.002):
    t = np.arange(n) / fs
    phi = 2 * np.pi * t / rev_s + 0.3                 # starts mid-revolution
    xy = np.column_stack([np.cos(phi), np.sin(phi)]) * 1e-5
    return t, np.floor(phi / (2 * np.pi)).astype(np.int64), xy


def test_revolution_strips_whole_revolutions_whatever_the_blocks():
    t, rev, xy = _samples(1000)                      # 25 revolutions of 40 samples
    times, strips, carry = revolution_strips(None, t, rev, xy)
    # the first (partial) revolution is dropped, the last (unfinished) one is carried
    assert len(strips) == rev[-1] - rev[0] - 1
    for tk, s in zip(times, strips):
        k = np.flatnonzero(t == tk)[0]             # the strip ends on the next rev's first
        assert rev[k] == rev[k - 1] + 1
        assert np.array_equal(s[-1], xy[k])
        assert len(s) in (41, 42)                    # 40 samples per rev, closed
        assert len(set(rev[k - len(s) + 1:k])) == 1
    # the same strips when the samples come in uneven blocks
    got_t, got_s, c = [], [], None
    for a, b in ((0, 7), (7, 300), (300, 301), (301, 640), (640, 1000)):
        tt, ss, c = revolution_strips(c, t[a:b], rev[a:b], xy[a:b])
        got_t += tt
        got_s += ss
    assert got_t == times
    assert all(np.array_equal(p, q) for p, q in zip(got_s, strips))
    assert np.array_equal(c[0], carry[0])
    # a restart (revolutions back to 0): the carry is dropped, not joined
    tt, ss, c2 = revolution_strips(c, t[:100], rev[:100], xy[:100])
    assert len(ss) == rev[99] - rev[0] - 1 and tt[0] == t[np.flatnonzero(np.diff(rev))[1] + 1]


def _kp_block(rows, parts):
    names = ['t[s]'] + ['%s/%s/%s[m]' % (b, p, ax) for b, p in parts for ax in 'xy']
    msg = Float64MultiArray()
    data = np.asarray(rows, dtype=float)
    topics.table_layout(msg, 'revolutions', data.shape[0], names)
    msg.data = data.ravel().tolist()
    return msg


def test_keyphasor_blocks_replace_the_per_probe_topics(ros):  # noqa: F811
    from turbo_rig.ros.analyzer_node import AnalyzerNode
    an = ros.add(AnalyzerNode(context=ros.context, parameter_overrides=[
        Parameter('config', value=CONFIG)]))
    node = ros.node('feeder')
    key = an.parts[0]
    per_probe = node.create_publisher(PointStamped, topics.probe_topic(*key, 'keyphasor'),
                                      topics.PER_REV)
    blocks = node.create_publisher(Float64MultiArray, topics.KEYPHASORS, topics.BLOCKS)
    assert ros.wait_for(lambda: per_probe.get_subscription_count() > 0 and
                        blocks.get_subscription_count() > 0)
    # an old bag: per-probe keyphasors only
    m = PointStamped()
    topics.s_to_stamp(0.001, m.header.stamp)
    m.point.x, m.point.y = 1e-6, 2e-6
    per_probe.publish(m)
    assert ros.wait_for(lambda: an.core._kp_seen.get(key) == 1)
    # blocks: every probe's samples; the one already taken in (t = 0.001) not twice
    rows = [[0.001] + [1e-6, 2e-6] * len(an.parts),
            [0.003] + [3e-6, 4e-6] * len(an.parts),
            [0.005] + [5e-6, 6e-6] * len(an.parts)]
    blocks.publish(_kp_block(rows, an.parts))
    assert ros.wait_for(lambda: all(an.core._kp_seen.get(k) == 3 for k in an.parts))
    for k in an.parts:
        got = an.core._keyphasors(k, 0.0, 1.0)
        assert [s[0] for s in got] == [0.001, 0.003, 0.005]
        assert got[-1][1:] == (5e-6, 6e-6)
    assert an._kp_subs == []                # the per-probe subscriptions are gone
    # a replay from the start: earlier times are taken in again
    blocks.publish(_kp_block([[0.0005] + [7e-6, 8e-6] * len(an.parts)], an.parts))
    assert ros.wait_for(lambda: all(an.core._kp_seen.get(k) == 4 for k in an.parts))
    assert ros.wait_for(lambda: per_probe.get_subscription_count() == 0)


def test_poll_takes_a_chunks_messages_directly_keyphasors_first(ros, tmp_path):  # noqa: F811
    """``AnalyzerNode.poll`` (called by ``common.run`` after every spin step) takes what
    waits on the chunk-rate subscriptions without the executor: all of it, the keyphasor
    block first and the waveform block last, whatever order they came in.
    """
    from rclpy.duration import Duration
    from sensor_msgs.msg import JointState

    from turbo_rig.ros.analyzer_node import AnalyzerNode
    an = AnalyzerNode(context=ros.context, parameter_overrides=[
        Parameter('config', value=CONFIG), Parameter('rrd', value=str(tmp_path / 'a.rrd'))])
    ros.nodes.append(an)                    # destroyed at teardown, never spun
    node = ros.node('feeder')
    pubs = {name: node.create_publisher(t, topic, qos) for name, t, topic, qos in (
        ('waveform', Float64MultiArray, topics.WAVEFORM, topics.BLOCKS),
        ('ecc', Float64MultiArray, topics.ECCENTRICITY, topics.RELIABLE),
        ('kp', Float64MultiArray, topics.KEYPHASORS, topics.BLOCKS),
        ('speeds', JointState, topics.SPEEDS, topics.RELIABLE))}
    assert ros.wait_for(lambda: all(p.get_subscription_count() > 0 for p in pubs.values()),
                        timeout=30)
    seen = []
    wrapped = []
    short = {topics.WAVEFORM: 'waveform', topics.ECCENTRICITY: 'ecc', topics.KEYPHASORS: 'kp',
             topics.SPEEDS: 'speeds'}
    for sub, cb in an._direct:
        name = short.get(sub.topic_name, sub.topic_name)
        wrapped.append((sub, lambda m, name=name, cb=cb: (seen.append(name), cb(m))))
    an._direct = wrapped
    row = [[0.001] + [1e-6, 2e-6] * len(an.parts)]
    for _ in range(2):                      # in the reverse order of the takes
        pubs['waveform'].publish(Float64MultiArray())
        pubs['speeds'].publish(JointState(name=['shaft'], velocity=[3000.0]))
        pubs['ecc'].publish(Float64MultiArray(data=[0.1, 0.2]))
        pubs['kp'].publish(_kp_block(row, an.parts))
    for p in pubs.values():
        assert p.wait_for_all_acked(Duration(seconds=30))
    an.poll()
    assert seen == ['kp', 'kp', 'ecc', 'ecc', 'speeds', 'speeds', 'waveform', 'waveform'], seen
    assert all(an.core._kp_seen.get(k) == 1 for k in an.parts)   # the node's own callback
    assert an.n_blocks == 2                 # empty blocks: taken in, rejected as unreadable
    an.poll()
    assert len(seen) == 8                   # nothing left
    # a block the executor hands over before the keyphasor block that came with it
    pubs['kp'].publish(_kp_block([[0.002] + [1e-6, 2e-6] * len(an.parts)], an.parts))
    assert pubs['kp'].wait_for_all_acked(Duration(seconds=30))
    an._on_block(Float64MultiArray())
    assert all(an.core._kp_seen.get(k) == 2 for k in an.parts) and an.n_blocks == 3


def test_a_window_whose_waveform_came_first_waits_for_its_keyphasors(ros):  # noqa: F811
    """The node, fed each chunk's waveform block before its keyphasor block (the order the
    simulator published them in until 2026-12-24), publishes the same motion types as the
    windowing fed the keyphasors first, every window included (the last ones at finish).
    """
    from test_ros_analyzer_core import FS, NAMES, chunks, keyphasors, record

    from turbo_rig.ros.analyzer_core import WindowAnalyzer
    from turbo_rig.ros.analyzer_node import AnalyzerNode
    an = AnalyzerNode(context=ros.context, parameter_overrides=[
        Parameter('config', value=CONFIG)])
    ros.nodes.append(an)                    # destroyed at teardown, never spun
    published = []
    publish = an._publish_window
    an._publish_window = lambda res: (published.append(res), publish(res))
    d = record(7800)        # a window ends in the last block: it goes out at finish
    kps = keyphasors(d)
    ref = WindowAnalyzer(an.specs, an.core.window_revs, an.core.step_revs)
    expected = []
    for block, mine in chunks(d, kps):
        for s in mine:
            ref.add_keyphasor(*s)
        expected += ref.add_block(FS, NAMES, block)
        wave = Float64MultiArray()
        topics.waveform_layout(wave, block.shape[0], NAMES, FS)
        wave.data = block.ravel().tolist()
        an._on_block(wave)                                  # the waveform first
        rows = sorted({s[2] for s in mine})
        an._on_kp_block(_kp_block(
            [[t] + [v for key in an.parts for s in mine if s[2] == t and s[:2] == key
                    for v in s[3:]] for t in rows], an.parts))
    before = len(published)
    an.finish()
    assert len(published) == len(expected) > 10 and len(published) > before
    for got, want in zip(published, expected):
        assert got.t_end == want.t_end
        assert {k: p.motion for k, p in got.probes.items()} == \
            {k: p.motion for k, p in want.probes.items()}
    assert {p.motion for r in expected for p in r.probes.values()} != {'transient/unknown'}
