"""/rig/markers (visualization_msgs/MarkerArray) against the simulator's own topics and the
model's clearances: one array per chunk, in the housing frames, magnified by marker_scale.
"""
import numpy as np
import pytest

from ros_helpers import ros  # noqa: F401

pytest.importorskip('visualization_msgs')
from geometry_msgs.msg import PolygonStamped  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

from tests.test_ros_nodes import CONFIG, P  # noqa: E402
from turbo_rig.config import load_config  # noqa: E402
from turbo_rig.model import build_model  # noqa: E402
from turbo_rig.ros import topics  # noqa: E402


def test_markers_are_the_orbits_centres_and_clearances_in_the_housing_frames(ros):  # noqa: F811
    from turbo_rig.ros.simulator_node import SimulatorNode
    scale, chunk, dur = 1000.0, 0.01, 0.05
    node = ros.node('rviz_stand_in')
    got = {'markers': [], 'orbit': [], 'wave': []}
    node.create_subscription(MarkerArray, topics.MARKERS, got['markers'].append,
                             topics.RELIABLE)
    node.create_subscription(PolygonStamped, topics.probe_topic('turbine', 'journal', 'orbit'),
                             got['orbit'].append, topics.RELIABLE)
    node.create_subscription(Float64MultiArray, topics.WAVEFORM, got['wave'].append,
                             topics.BLOCKS)
    sim = ros.add(SimulatorNode(context=ros.context, parameter_overrides=[
        P('config', CONFIG), P('duration', dur), P('initial_speed', 1566.0), P('chunk', chunk),
        P('waveform_rate', 10000.0), P('marker_scale', scale), P('marker_rate', 1000.0),
        P('wait_nodes', 'rviz_stand_in')]))       # t = 0 once our subscriptions match
    n_chunks = int(round(dur / chunk))
    assert ros.wait_for(lambda: sim.done and len(got['markers']) == n_chunks
                        and len(got['wave']) == n_chunks, timeout=120)
    model = build_model(load_config(CONFIG))
    clear = {b.name[:-len('_bearing')]: (b.inner_clearance, b.outer_clearance)
             for b in model.bearings}
    last = got['markers'][-1]
    by = {(m.ns, m.id): m for m in last.markers}
    for bearing, (ci, co) in clear.items():
        for part, radius in (('journal', ci + co), ('ring', co)):
            ns = '%s/%s' % (bearing, part)
            for mid in (0, 1, 2):
                assert by[(ns, mid)].header.frame_id == '%s_housing' % bearing
            circle = np.array([[q.x, q.y] for q in by[(ns, 2)].points])
            assert by[(ns, 2)].type == Marker.LINE_STRIP
            assert np.allclose(np.hypot(circle[:, 0], circle[:, 1]), radius * scale,
                               rtol=1e-12)
    # the centre now: the last waveform sample of the last chunk, magnified
    fs, names, data = topics.parse_waveform(got['wave'][-1])
    col = {n.split('[')[0]: k for k, n in enumerate(names)}
    sphere = by[('turbine/journal', 1)]
    assert sphere.type == Marker.SPHERE
    assert sphere.pose.position.x == pytest.approx(data[-1, col['turbine/journal/x']] * scale,
                                                   rel=1e-12, abs=1e-15)
    assert sphere.pose.position.y == pytest.approx(data[-1, col['turbine/journal/y']] * scale,
                                                   rel=1e-12, abs=1e-15)
    # the orbit: the last revolution published on the orbit topic, magnified
    poly = np.array([[q.x, q.y] for q in got['orbit'][-1].polygon.points])
    strip = np.array([[q.x, q.y] for q in by[('turbine/journal', 0)].points])
    assert strip.shape == poly.shape
    assert np.allclose(strip, poly * scale, rtol=1e-6, atol=1e-9)   # Point32 is float32
    assert topics.stamp_to_s(last.markers[0].header.stamp) == pytest.approx(dur)


def test_markers_at_their_rate(ros):  # noqa: F811
    """``marker_rate`` 25 Hz with 10 ms chunks: the first chunk's, then every fourth."""
    from turbo_rig.ros.simulator_node import SimulatorNode
    node = ros.node('rviz_stand_in')
    got = []
    node.create_subscription(MarkerArray, topics.MARKERS, got.append, topics.RELIABLE)
    sim = ros.add(SimulatorNode(context=ros.context, parameter_overrides=[
        P('config', CONFIG), P('duration', 0.09), P('initial_speed', 1566.0),
        P('chunk', 0.01), P('waveform_rate', 10000.0), P('marker_rate', 25.0),
        P('wait_nodes', 'rviz_stand_in')]))
    assert ros.wait_for(lambda: sim.done and len(got) == 3, timeout=120)
    stamps = [topics.stamp_to_s(a.markers[0].header.stamp) for a in got]
    assert stamps == pytest.approx([0.01, 0.05, 0.09])
