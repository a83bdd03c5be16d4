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
