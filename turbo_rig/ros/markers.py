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

from turbo_rig.ros import cdr, topics

COLORS = {'journal': (0.12, 0.47, 0.71), 'ring': (1.0, 0.50, 0.05)}


def clearance_radius(part, c_inner, c_outer):
    """Radius (m) the centre of ``part`` can reach from the housing centre."""
    co = c_outer if np.isfinite(c_outer) else 0.0
    return c_inner + co if part == 'journal' else co


def _spec(ns, mid, kind, frame, stamp, scale_xyz, rgb, alpha=1.0, position=(0.0, 0.0),
          points=None):
    """One marker as plain numbers (:func:`turbo_rig.ros.cdr.marker_array`'s fields)."""
    return {'frame': frame, 'sec': stamp[0], 'nanosec': stamp[1], 'ns': ns, 'id': mid,
            'type': kind, 'position': (float(position[0]), float(position[1]), 0.0),
            'scale': scale_xyz, 'color': (rgb[0], rgb[1], rgb[2], alpha),
            'points': np.zeros((0, 3)) if points is None else points}


def _xyz(xy, scale):
    """(n, 3) points in the marker frame: ``xy`` (m) times ``scale``, z = 0."""
    out = np.zeros((len(xy), 3))
    out[:, :2] = np.asarray(xy, dtype=float).reshape(-1, 2) * scale
    return out


@functools.lru_cache(maxsize=64)
def _circle_points(radius, scale, n=73):
    """The clearance circle's points (the same in every chunk: built once)."""
    th = np.linspace(0.0, 2 * np.pi, n)
    pts = _xyz(np.column_stack([radius * np.cos(th), radius * np.sin(th)]), scale)
    pts.setflags(write=False)
    return pts


def marker_specs(t, probes, scale=1000.0):
    """The markers at sim time ``t`` (s) as plain numbers, in their order in the array.

    ``probes``: list of dicts with ``bearing``, ``part``, ``orbit`` ((n, 2) m, the last
    revolution, may be empty), ``position`` ((2,) m), ``c_inner``, ``c_outer`` (m).
    """
    stamp = cdr.stamp_parts(t)
    out = []
    for p in probes:
        frame = topics.frame_id(p['bearing'], p['part'])
        ns = '%s/%s' % (p['bearing'], p['part'])
        rgb = COLORS.get(p['part'], (0.5, 0.5, 0.5))
        radius = clearance_radius(p['part'], p['c_inner'], p['c_outer'])
        width = 0.01 * radius * scale            # line width: 1 % of the circle radius
        orbit = np.asarray(p['orbit'], dtype=float).reshape(-1, 2)
        if orbit.shape[0] >= 2:
            out.append(_spec(ns, 0, Marker.LINE_STRIP, frame, stamp, (width, 0.0, 0.0), rgb,
                             points=_xyz(orbit, scale)))
        d = 4 * width
        out.append(_spec(ns, 1, Marker.SPHERE, frame, stamp, (d, d, d), rgb,
                         position=(float(p['position'][0]) * scale,
                                   float(p['position'][1]) * scale)))
        if radius > 0:
            out.append(_spec(ns, 2, Marker.LINE_STRIP, frame, stamp, (0.5 * width, 0.0, 0.0),
                             rgb, alpha=0.5,
                             points=_circle_points(float(radius), float(scale))))
    return out


def bearing_markers_cdr(t, probes, scale=1000.0):
    """The MarkerArray of :func:`marker_specs` as CDR bytes, published raw (what the
    simulator sends: 25 arrays per simulated second).
    """
    return cdr.marker_array(marker_specs(t, probes, scale))


def bearing_markers(t, probes, scale=1000.0):
    """The MarkerArray of :func:`marker_specs` as an rclpy message."""
    arr = MarkerArray()
    for sp in marker_specs(t, probes, scale):
        m = Marker()
        m.header.frame_id = sp['frame']
        m.header.stamp.sec, m.header.stamp.nanosec = sp['sec'], sp['nanosec']
        m.ns, m.id, m.type, m.action = sp['ns'], sp['id'], sp['type'], Marker.ADD
        m.pose.position.x, m.pose.position.y, m.pose.position.z = sp['position']
        m.pose.orientation.w = 1.0
        m.scale.x, m.scale.y, m.scale.z = sp['scale']
        m.color = ColorRGBA(r=sp['color'][0], g=sp['color'][1], b=sp['color'][2],
                            a=sp['color'][3])
        m.frame_locked = True
        m.points = [Point(x=float(x), y=float(y), z=float(z)) for x, y, z in sp['points']]
        arr.markers.append(m)
    return arr
