"""The hand-built CDR of turbo_rig.ros.cdr is what rclpy serialises, byte for byte.

rclpy leaves its alignment padding uninitialised (seen: the bytes of an earlier string), so
the comparison masks the padding: every byte outside it must be equal, the lengths too, and
rclpy must read the bytes back as the same message.
"""
import numpy as np
import pytest

pytest.importorskip('rclpy')
from geometry_msgs.msg import Point32, PointStamped, PolygonStamped  # noqa: E402
from std_msgs.msg import Float64, Float64MultiArray, MultiArrayDimension, String  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402

from turbo_rig.ros import cdr  # noqa: E402

FRAMES = ['', 'a', 'ab', 'abc', 'abcd', 'turbine_housing', 'compressor_housing']


def _padding(frame, total):
    """Byte positions of the padding after the frame_id string (and nowhere else)."""
    end = 4 + 8 + 4 + len(frame.encode()) + 1          # encapsulation, stamp, length, text
    return set(range(end, end + (-(end - 4)) % (8 if total else 4)))


def _equal_but_padding(a, b, pad):
    assert len(a) == len(b)
    diff = {i for i in range(len(a)) if a[i] != b[i]}
    assert diff <= pad, sorted(diff - pad)


@pytest.mark.parametrize('frame', FRAMES)
def test_point_stamped_bytes(frame):
    m = PointStamped()
    m.header.frame_id = frame
    m.header.stamp.sec, m.header.stamp.nanosec = 12, 999999999
    m.point.x, m.point.y, m.point.z = 1.25e-5, -3.5e-6, 0.0
    b = cdr.point_stamped(12, 999999999, frame, 1.25e-5, -3.5e-6)
    _equal_but_padding(serialize_message(m), b, _padding(frame, True))
    assert deserialize_message(b, PointStamped) == m


@pytest.mark.parametrize('frame', FRAMES)
@pytest.mark.parametrize('n', [0, 1, 41])
def test_polygon_stamped_bytes(frame, n):
    xy = np.random.default_rng(n).normal(scale=1e-5, size=(n, 2))
    m = PolygonStamped()
    m.header.frame_id = frame
    m.header.stamp.sec, m.header.stamp.nanosec = 7, 5
    m.polygon.points = [Point32(x=float(x), y=float(y), z=0.0) for x, y in xy]
    b = cdr.polygon_stamped(7, 5, frame, xy)
    _equal_but_padding(serialize_message(m), b, _padding(frame, False))
    # float32 on the wire, rounded alike: what rclpy reads back from its own bytes
    assert deserialize_message(b, PolygonStamped) == \
        deserialize_message(serialize_message(m), PolygonStamped)


def test_stamp_parts_round_to_the_nanosecond():
    assert cdr.stamp_parts(1.5) == (1, 500000000)
    assert cdr.stamp_parts(0.0) == (0, 0)
    assert cdr.stamp_parts(2.9999999999) == (3, 0)
    sec, ns = cdr.stamp_parts(123.456789012)
    assert sec == 123 and ns == 456789012


@pytest.mark.parametrize('value', [0.0, -1.5e-7, 12345.678, float('inf')])
def test_float64_bytes(value):
    assert cdr.float64(value) == serialize_message(Float64(data=value))
    assert deserialize_message(cdr.float64(value), Float64).data == value


@pytest.mark.parametrize('text', ['', 'P1', 'quasi-periodic', 'period 2 \u00b5'])
def test_string_bytes(text):
    b = cdr.string(text)
    a = serialize_message(String(data=text))
    n = len(b)
    assert a[:n] == b and len(a) - n < 4        # rclpy pads the end to 4 bytes
    assert deserialize_message(b, String).data == text


@pytest.mark.parametrize('frame', FRAMES)
@pytest.mark.parametrize('n', [0, 1, 3])
def test_cdr_length_of_struct_sequences(frame, n):
    """The recorder's exact length (``msgdefs.cdr_length``) with its shortcut for sequences
    of one-size structs (Point32[], Point[] after a bool, ColorRGBA[]), against rosbags'
    independent serialiser.
    """
    from geometry_msgs.msg import Point
    from rosbags.typesys import Stores, get_typestore
    from std_msgs.msg import ColorRGBA
    from visualization_msgs.msg import Marker

    from turbo_rig.ros import msgdefs
    ts = get_typestore(Stores.ROS2_JAZZY)
    m = Marker()
    m.header.frame_id = frame
    m.ns = frame[::-1] + 'x'
    m.frame_locked = True
    m.points = [Point(x=float(i), y=2.0, z=3.0) for i in range(n)]
    m.colors = [ColorRGBA(r=1.0, g=0.5, b=0.0, a=1.0) for _ in range(n)]
    m.text = 'ab'[:n]
    pg = PolygonStamped()
    pg.header.frame_id = frame
    pg.polygon.points = [Point32(x=1.0, y=2.0, z=0.0) for _ in range(n)]
    for msg, name in ((m, 'visualization_msgs/msg/Marker'),
                      (pg, 'geometry_msgs/msg/PolygonStamped')):
        raw = serialize_message(msg)
        ref = ts.serialize_cdr(ts.deserialize_cdr(raw, name), name)
        assert msgdefs.cdr_length(name, raw) == len(ref)


@pytest.mark.parametrize('labels', [('order,amplitude[m]', 'bins'), ('', 'a'), ('abc',),
                                    ('samples@20000Hz', 't[s],phi[rad],x[m]')])
@pytest.mark.parametrize('n', [0, 1, 6])
def test_float64_multi_array_bytes(labels, n):
    data = np.arange(n * len(labels), dtype=float) * 1.5e-6 - 2.0
    dims = [(lab, n, n * (len(labels) - k)) for k, lab in enumerate(labels)]
    m = Float64MultiArray()
    m.layout.dim = [MultiArrayDimension(label=lab, size=sz, stride=st) for lab, sz, st in dims]
    m.layout.data_offset = 0
    m.data = data.tolist()
    b = cdr.float64_multi_array(dims, data)
    a = serialize_message(m)
    assert len(a) - len(b) in (0, 4) or len(a) == len(b)
    assert deserialize_message(b, Float64MultiArray) == m
    from turbo_rig.ros import msgdefs
    assert msgdefs.cdr_length('std_msgs/msg/Float64MultiArray', b) == len(b)


@pytest.mark.parametrize('t', [0.0, 0.02, 3.3, 1234.000000001])
def test_clock_bytes(t):
    from rosgraph_msgs.msg import Clock
    m = Clock()
    m.clock.sec, m.clock.nanosec = cdr.stamp_parts(t)
    assert cdr.clock(*cdr.stamp_parts(t)) == serialize_message(m)
    assert deserialize_message(cdr.clock(*cdr.stamp_parts(t)), Clock) == m


def _messages_of_every_shape(k):
    """Messages with nested sequences of strings (DiagnosticArray), string and number
    sequences (JointState), fixed arrays after a quaternion (Imu), a byte before doubles
    (Marker in MarkerArray) and an empty-able layout; ``k`` varies every length.
    """
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from geometry_msgs.msg import Point
    from sensor_msgs.msg import Imu, JointState
    from visualization_msgs.msg import Marker, MarkerArray
    frame = FRAMES[k % len(FRAMES)]
    d = DiagnosticArray()
    d.header.frame_id = frame
    d.status = [DiagnosticStatus(level=bytes([i % 3]), name='n' * i, message=frame * i,
                                 hardware_id='h' * (k % 3),
                                 values=[KeyValue(key='k' * j, value='v' * (i + j))
                                         for j in range(i)]) for i in range(k % 4)]
    js = JointState()
    js.header.frame_id = frame
    js.name = ['shaft' * i for i in range(k % 3)]
    js.position = [float(i) for i in range(k % 3)]
    js.velocity = [1.5] * (k % 2)
    imu = Imu()
    imu.header.frame_id = frame
    imu.orientation_covariance = [float(i) for i in range(9)]
    ma = MarkerArray(markers=[Marker(ns=frame * i, frame_locked=bool(i % 2), text='t' * i,
                                     points=[Point(x=1.0)] * i) for i in range(k % 3)])
    return [(d, 'diagnostic_msgs/msg/DiagnosticArray'), (js, 'sensor_msgs/msg/JointState'),
            (imu, 'sensor_msgs/msg/Imu'), (ma, 'visualization_msgs/msg/MarkerArray')]


@pytest.mark.parametrize('k', range(8))
def test_cdr_length_of_nested_messages_against_rosbags(k):
    """``msgdefs.cdr_length`` (flat skip operations, merged fixed runs) is the length of
    rosbags' independent serialisation, with and without the padding rclpy may append.
    """
    from rosbags.typesys import Stores, get_typestore

    from turbo_rig.ros import msgdefs
    ts = get_typestore(Stores.ROS2_JAZZY)
    for msg, name in _messages_of_every_shape(k):
        raw = serialize_message(msg)
        # rosbags refuses rclpy's 8-byte padding but allows up to 3 bytes: the shortest
        # length it reads is the exact one, and its own serialisation has that length
        exact = []
        for n in range(max(4, len(raw) - 8), len(raw) + 1):
            try:
                exact.append((n, ts.deserialize_cdr(raw[:n], name)))
            except Exception:
                pass
        ref = ts.serialize_cdr(exact[0][1], name)
        assert len(ref) == exact[0][0]
        assert msgdefs.cdr_length(name, raw) == len(ref), name
        assert msgdefs.cdr_length(name, bytes(ref) + b'\0' * 7) == len(ref), name
        assert msgdefs.trim_cdr(name, raw) == bytes(raw[:len(ref)])


@pytest.mark.parametrize('seed', range(4))
def test_marker_array_bytes_are_what_rclpy_serialises(seed):
    """The simulator's /rig/markers as CDR bytes (``bearing_markers_cdr``) read back by rclpy
    as the same MarkerArray as the message object (``bearing_markers``), at the exact CDR
    length of rclpy's own bytes: orbits of 0..40 points, ring and journal, frames of every
    length, an outer clearance that is not finite (a plain bearing: no ring circle).
    """
    from visualization_msgs.msg import MarkerArray

    from turbo_rig.ros import msgdefs
    from turbo_rig.ros.markers import bearing_markers, bearing_markers_cdr
    rng = np.random.default_rng(seed)
    probes = []
    # bearing names of 1..8 characters: every alignment of the points after the strings
    for k, (bearing, part) in enumerate([('t' * (seed + 1), 'journal'), ('turbine', 'ring'),
                                         ('c' * (seed + 5), 'journal'), ('compressor', 'ring')]):
        probes.append({'bearing': bearing, 'part': part,
                       'orbit': rng.normal(scale=1e-5, size=(int(rng.integers(0, 41)), 2)),
                       'position': rng.normal(scale=1e-5, size=2), 'c_inner': 2e-5,
                       'c_outer': float('nan') if (k + seed) % 3 == 0 else 8e-5})
    t = 0.123456789 * (seed + 1)
    obj = bearing_markers(t, probes, scale=1000.0)
    raw = bearing_markers_cdr(t, probes, scale=1000.0)
    ref = serialize_message(obj)
    assert len(raw) == msgdefs.cdr_length('visualization_msgs/msg/MarkerArray', ref)
    assert deserialize_message(raw, MarkerArray) == deserialize_message(ref, MarkerArray)
    assert len(obj.markers) >= 8


@pytest.mark.parametrize('seed', range(4))
def test_diagnostic_array_bytes_are_what_rclpy_serialises(seed):
    """The analyzer's per-window /diagnostics as CDR bytes: rclpy reads them back as the
    message object it serialises, at the exact CDR length of its own bytes; names, messages
    and values of every length mod 4 (each string realigns the next length), 0..3 statuses
    and 0..5 values, the levels OK..STALE as bytes or ints.
    """
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    from turbo_rig.ros import msgdefs
    rng = np.random.default_rng(seed)

    def text():
        return 'ab\u00e9c'[:int(rng.integers(0, 4))] + 'x' * int(rng.integers(0, 9))

    statuses = []
    for k in range(seed):
        level = int(rng.integers(0, 4))
        statuses.append((bytes([level]) if k % 2 else level, text(), text(), text(),
                         [(text(), text()) for _ in range(int(rng.integers(0, 6)))]))
    sec, ns = int(rng.integers(0, 2**31)), int(rng.integers(0, 10**9))
    frame = text()
    obj = DiagnosticArray()
    obj.header.stamp.sec, obj.header.stamp.nanosec, obj.header.frame_id = sec, ns, frame
    obj.status = [DiagnosticStatus(level=bytes([lv]) if isinstance(lv, int) else lv, name=n,
                                   message=m, hardware_id=h,
                                   values=[KeyValue(key=a, value=b) for a, b in v])
                  for lv, n, m, h, v in statuses]
    raw = cdr.diagnostic_array(sec, ns, statuses, frame_id=frame)
    ref = serialize_message(obj)
    assert len(raw) == msgdefs.cdr_length('diagnostic_msgs/msg/DiagnosticArray', ref)
    assert deserialize_message(raw, DiagnosticArray) == obj
