"""CDR bytes of the once-per-revolution messages, built from numbers without message objects.

At 30,000 rpm the simulator publishes 4,000 keyphasor and orbit messages per simulated
second. Building each as rclpy objects (41 ``Point32`` for one orbit) and letting rclpy
convert them costs 80-230 us per message; the same bytes published raw
(``Publisher.publish(bytes)``) cost 20-40 us (measured with one local subscriber). The
layout is plain little-endian CDR (XCDR1, what rmw_fastrtps writes): a 4-byte
encapsulation header, then each field aligned to its size counted from after the header.
``tests/test_ros_cdr.py`` checks every encoder against ``rclpy.serialization``.
"""
import struct

import numpy as np

_ENCAPSULATION = b'\x00\x01\x00\x00'          # CDR_LE, no options


def _header(sec, nanosec, frame_id):
    """std_msgs/Header: stamp (int32 sec, uint32 nanosec), frame_id (string)."""
    frame = frame_id.encode('utf-8') + b'\x00'
    return struct.pack('<iII', int(sec), int(nanosec), len(frame)) + frame


def _pad(buf_len, align):
    """Padding bytes that align the next field (offsets count from after the header)."""
    return b'\x00' * ((-(buf_len - 4)) % align)


def stamp_parts(t):
    """Seconds (float) -> (sec, nanosec) as builtin_interfaces/Time holds them."""
    ns = int(round(float(t) * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def point_stamped(sec, nanosec, frame_id, x, y, z=0.0):
    """geometry_msgs/PointStamped (m)."""
    buf = _ENCAPSULATION + _header(sec, nanosec, frame_id)
    return buf + _pad(len(buf), 8) + struct.pack('<3d', x, y, z)


def polygon_stamped(sec, nanosec, frame_id, xy):
    """geometry_msgs/PolygonStamped from an (n, 2) array of x, y (m); z = 0. The points are
    float32 on the wire (``Point32``), rounded as rclpy rounds them.
    """
    xy = np.asarray(xy, dtype=float)
    buf = _ENCAPSULATION + _header(sec, nanosec, frame_id)
    buf += _pad(len(buf), 4) + struct.pack('<I', xy.shape[0])
    pts = np.zeros((xy.shape[0], 3), dtype='<f4')
    pts[:, :2] = xy
    return buf + pts.tobytes()


def clock(sec, nanosec):
    """rosgraph_msgs/Clock (builtin_interfaces/Time)."""
    return _ENCAPSULATION + struct.pack('<iI', int(sec), int(nanosec))


def float64(value):
    """std_msgs/Float64."""
    return _ENCAPSULATION + struct.pack('<d', value)


def string(text):
    """std_msgs/String."""
    data = text.encode('utf-8') + b'\x00'
    return _ENCAPSULATION + struct.pack('<I', len(data)) + data


def float64_multi_array(dims, data, data_offset=0):
    """std_msgs/Float64MultiArray: ``dims`` a list of (label, size, stride), ``data`` the
    values (flattened, float64).
    """
    parts = [_ENCAPSULATION, struct.pack('<I', len(dims))]
    n = 4
    for label, size, stride in dims:
        text = label.encode('utf-8') + b'\x00'
        pad = b'\x00' * ((-n) % 4)
        parts += [pad, struct.pack('<I', len(text)), text]
        n += len(pad) + 4 + len(text)
        pad = b'\x00' * ((-n) % 4)
        parts += [pad, struct.pack('<II', size, stride)]
        n += len(pad) + 8
    values = np.ascontiguousarray(data, dtype='<f8').ravel()
    pad = b'\x00' * ((-n) % 4)
    parts += [pad, struct.pack('<II', data_offset, values.size)]
    n += len(pad) + 8
    if values.size:
        parts.append(b'\x00' * ((-n) % 8))
        parts.append(values.tobytes())
    return b''.join(parts)


class _Writer:
    """Little-endian CDR after the encapsulation header: fields appended in order, each
    aligned to its size counted from after the header.
    """

    def __init__(self):
        self.parts = [_ENCAPSULATION]
        self.n = 0

    def pack(self, fmt, align, *values):
        pad = (-self.n) % align
        data = (b'\x00' * pad) + struct.pack('<' + fmt, *values)
        self.parts.append(data)
        self.n += len(data)

    def string(self, text):
        data = text.encode('utf-8') + b'\x00'
        self.pack('I', 4, len(data))
        self.parts.append(data)
        self.n += len(data)

    def doubles(self, values):
        """A sequence of float64 structs (e.g. Point[]: (n, 3)), aligned to 8."""
        values = np.ascontiguousarray(values, dtype='<f8')
        self.pack('I', 4, values.shape[0] if values.ndim else 0)
        if values.size:
            pad = (-self.n) % 8
            data = (b'\x00' * pad) + values.tobytes()
            self.parts.append(data)
            self.n += len(data)

    def bytes(self):
        return b''.join(self.parts)


def diagnostic_array(sec, nanosec, statuses, frame_id=''):
    """diagnostic_msgs/DiagnosticArray; ``statuses``: (level (a 1-byte bytes or an int),
    name, message, hardware_id, [(key, value), ...]) tuples. rclpy's conversion of the
    analyzer's two-status array cost about 200 us per window.
    """
    w = _Writer()
    w.pack('iI', 4, int(sec), int(nanosec))
    w.string(frame_id)
    w.pack('I', 4, len(statuses))
    for level, name, message, hardware_id, values in statuses:
        w.pack('B', 1, level[0] if isinstance(level, bytes) else int(level))
        w.string(name)
        w.string(message)
        w.string(hardware_id)
        w.pack('I', 4, len(values))
        for key, value in values:
            w.string(key)
            w.string(value)
    return w.bytes()


def marker_array(markers):
    """visualization_msgs/MarkerArray of ADD markers with an identity orientation, no
    lifetime, locked to their frames and without per-point colours, texture or mesh.

    ``markers``: dicts with ``frame``, ``sec``, ``nanosec``, ``ns``, ``id``, ``type``,
    ``position`` (3), ``scale`` (3), ``color`` (r, g, b, a) and ``points`` ((n, 3), n >= 0).
    rclpy's conversion of one MarkerArray of the rig's 12 markers cost 1.1 ms per publish.
    """
    w = _Writer()
    w.pack('I', 4, len(markers))
    for m in markers:
        w.pack('iI', 4, int(m['sec']), int(m['nanosec']))           # header
        w.string(m['frame'])
        w.string(m['ns'])
        w.pack('iii', 4, int(m['id']), int(m['type']), 0)           # action ADD
        w.pack('7d', 8, *(tuple(float(v) for v in m['position']) + (0.0, 0.0, 0.0, 1.0)))
        w.pack('3d', 8, *(float(v) for v in m['scale']))
        w.pack('4f', 4, *(float(v) for v in m['color']))
        w.pack('iI?', 4, 0, 0, True)                                # lifetime, frame_locked
        w.doubles(np.asarray(m['points'], dtype=float).reshape(-1, 3))
        w.pack('I', 4, 0)                                           # colors
        w.string('')                                                # texture_resource
        w.pack('iI', 4, 0, 0)                                       # texture: header,
        w.string('')
        w.string('')                                                # format,
        w.pack('I', 4, 0)                                           # data
        w.pack('I', 4, 0)                                           # uv_coordinates
        w.string('')                                                # text
        w.string('')                                                # mesh_resource
        w.string('')                                                # mesh_file: filename,
        w.pack('I', 4, 0)                                           # data
        w.pack('?', 1, False)                                       # use embedded materials
    return w.bytes()
