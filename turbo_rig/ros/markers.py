"""visualization_msgs/MarkerArray of the bearings for RViz: orbits, centres, clearance circles.

One array per simulator chunk on ``/rig/markers``; every marker is in its bearing's housing
frame (``<bearing>_housing``: origin at the housing centre, x horizontal, y vertical up, as
on the position topics). The motions are micrometres, so every length is multiplied by
``scale`` (default 1000: 1 um is drawn as 1 mm); the frame's origin and axes are unchanged.

Per bearing and part (``ns`` = ``<bearing>/<part>``): id 0 the last complete revolution
(LINE_STRIP), id 1 the centre now (SPHERE), id 2 the clearance circle (LINE_STRIP, radius
C_i + C_o for the journal, C_o for the ring, about the housing centre).
"""
import functools

import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from turbo_rig.ros import topics

COLORS = {'journal': (0.12, 0.47, 0.71), 'ring': (1.0, 0.50, 0.05)}


def clearance_radius(part, c_inner, c_outer):
    """Radius (m) the centre of ``part`` can reach from the housing centre."""
    co = c_outer if np.isfinite(c_outer) else 0.0
    return c_inner + co if part == 'journal' else co


def _marker(ns, mid, kind, frame, stamp, scale_xyz, rgb, alpha=1.0):
    m = Marker()
    m.header.frame_id = frame
    m.header.stamp = stamp
    m.ns, m.id, m.type, m.action = ns, mid, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.scale.x, m.scale.y, m.scale.z = scale_xyz
    m.color = ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=alpha)
    m.frame_locked = True
    return m


def _points(xy, scale):
    return [Point(x=float(x) * scale, y=float(y) * scale, z=0.0) for x, y in xy]


@functools.lru_cache(maxsize=64)
def _circle_points(radius, scale, n=73):
    """The clearance circle's points (the same in every chunk: built once)."""
    th = np.linspace(0.0, 2 * np.pi, n)
    return _points(np.column_stack([radius * np.cos(th), radius * np.sin(th)]), scale)


def bearing_markers(t, probes, scale=1000.0):
    """MarkerArray at sim time ``t`` (s).

    ``probes``: list of dicts with ``bearing``, ``part``, ``orbit`` ((n, 2) m, the last
    revolution, may be empty), ``position`` ((2,) m), ``c_inner``, ``c_outer`` (m).
    """
    stamp = topics.s_to_stamp(t, Marker().header.stamp)
    arr = MarkerArray()
    for p in probes:
        frame = topics.frame_id(p['bearing'], p['part'])
        ns = '%s/%s' % (p['bearing'], p['part'])
        rgb = COLORS.get(p['part'], (0.5, 0.5, 0.5))
        radius = clearance_radius(p['part'], p['c_inner'], p['c_outer'])
        width = 0.01 * radius * scale            # line width: 1 % of the circle radius
        orbit = np.asarray(p['orbit'], dtype=float).reshape(-1, 2)
        if orbit.shape[0] >= 2:
            m = _marker(ns, 0, Marker.LINE_STRIP, frame, stamp, (width, 0.0, 0.0), rgb)
            m.points = _points(orbit, scale)
            arr.markers.append(m)
        d = 4 * width
        m = _marker(ns, 1, Marker.SPHERE, frame, stamp, (d, d, d), rgb)
        m.pose.position.x = float(p['position'][0]) * scale
        m.pose.position.y = float(p['position'][1]) * scale
        arr.markers.append(m)
        if radius > 0:
            m = _marker(ns, 2, Marker.LINE_STRIP, frame, stamp, (0.5 * width, 0.0, 0.0), rgb,
                        alpha=0.5)
            m.points = _circle_points(float(radius), float(scale))
            arr.markers.append(m)
    return arr
