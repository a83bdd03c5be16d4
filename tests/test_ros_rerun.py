"""rerun recording of the rig: readable by rerun's own reader and CLI, the entity tree and the
blueprint are there, and live serving listens on loopback only.
"""
import os
import shutil
import socket
import subprocess
import sys

import numpy as np
import pytest

rr = pytest.importorskip('rerun')
from rerun.chunk import RrdReader  # noqa: E402

from turbo_rig.ros.rerun_view import RigView  # noqa: E402

PROBES = [('turbine', 'journal'), ('turbine', 'ring'), ('compressor', 'journal'),
          ('compressor', 'ring')]
CLEARANCES = {'turbine': (15e-6, 30e-6), 'compressor': (12e-6, 25e-6)}     # m


def _fill(view, n=30):
    th = np.linspace(0, 2 * np.pi, 40)
    for k in range(n):
        t = 0.01 * k
        view.speed(t, 'shaft', 300.0 + 10 * k)
        view.speed(t, 'setpoint', 300.0 + 10 * k)
        for b, p in PROBES:
            view.orbits(b, p, [t], [1e-5 * np.column_stack([np.cos(th), np.sin(th)])])
            view.poincare(t, b, p, 1e-5 * np.cos(0.4 * k), 1e-5 * np.sin(0.4 * k))
            view.spectrum(t, b, p, np.linspace(0, 2, 65), 1e-6 * np.abs(np.sin(np.arange(65))),
                          speed=300.0 + 10 * k)
            view.scalar(t, 'rig/%s/%s/subsync_ratio' % (b, p), 0.45)
    view.event(0.2, 'compressor inner film instability onset at 500 rad/s')


def test_rrd_has_the_rig_tree_and_a_blueprint(tmp_path):
    path = tmp_path / 'rig.rrd'
    view = RigView(PROBES, rrd_path=str(path), clearances=CLEARANCES)
    _fill(view)
    view.close()
    reader = RrdReader(str(path))
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    paths = set(reader.store().schema().entity_paths())
    for b, p in PROBES:
        for what in ('orbit', 'poincare', 'spectrum', 'waterfall', 'subsync_ratio',
                     'clearance'):
            assert '/rig/%s/%s/%s' % (b, p, what) in paths
    assert {'/rig/speed/shaft', '/rig/speed/setpoint', '/rig/events'} <= paths
    exe = os.path.join(os.path.dirname(sys.executable), 'rerun')
    res = subprocess.run([exe, 'rrd', 'verify', str(path)], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr


def _listeners(port):
    """Local addresses listening on ``port`` (IPv4 and IPv6) from /proc/net/tcp*."""
    out = []
    for name in ('/proc/net/tcp', '/proc/net/tcp6'):
        if not os.path.exists(name):
            continue
        for line in open(name).read().splitlines()[1:]:
            f = line.split()
            addr, p = f[1].rsplit(':', 1)
            if int(p, 16) == port and f[3] == '0A':     # 0A = LISTEN
                out.append(addr)
    return out


def test_live_stream_binds_loopback_only(tmp_path):
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        port = s.getsockname()[1]
    view = RigView(PROBES, rrd_path=str(tmp_path / 'live.rrd'), serve_port=port)
    try:
        _fill(view, 3)
        addrs = _listeners(port)
        assert addrs, 'nothing listening on %d' % port
        assert all(a == '0100007F' for a in addrs), addrs     # 127.0.0.1 only
        assert '127.0.0.1' in view.uri
    finally:
        view.close()


def test_waterfall_rows_are_shaft_speed_highest_on_top():
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        view = RigView(PROBES[:1], rrd_path=os.path.join(d, 'w.rrd'), waterfall_rows=11)
        orders = np.linspace(0, 2, 65)
        for speed, amp in ((1000.0, 1e-6), (3000.0, 3e-6), (2000.0, 2e-6), (2000.0, 5e-6)):
            view.spectrum(0.0, 'turbine', 'journal', orders, np.full(65, amp), speed=speed)
        img, lo, hi = view.waterfall_image(('turbine', 'journal'))
        view.close()
    assert (lo, hi) == (1000.0, 3000.0)
    # rows by speed: 3000 on top (row 0), 1000 at the bottom, 2000 in the middle, where
    # the later window at the same speed (5 um) replaced the earlier one (2 um)
    assert img[0, 10] == pytest.approx(3.0) and img[10, 10] == pytest.approx(1.0)
    assert img[5, 10] == pytest.approx(5.0)
    assert not img[[1, 2, 3, 4, 6, 7, 8, 9]].any()


def test_orbit_panel_bounds_clearance_circles_colours_and_follow_mode(tmp_path):
    view = RigView(PROBES, rrd_path=str(tmp_path / 'v.rrd'), clearances=CLEARANCES)
    try:
        # the journal may reach C_i + C_o from the housing centre: the panel holds that
        assert view._bound('turbine') == pytest.approx(1.15 * 45.0)
        assert len(set(view.colors.values())) == len(PROBES)     # one colour per series
        tp = view.blueprint().time_panel     # newest data, live and in a finished file
        assert str(tp.play_state).lower().endswith('following') and tp.timeline == 'sim_time'
    finally:
        view.close()


def test_event_levels_match_the_topic_and_the_viewer_port_is_refused(tmp_path):
    from turbo_rig.config.errors import ConfigError
    from turbo_rig.ros.rerun_view import level_name
    assert [level_name(b) for b in (b'\x00', b'\x01', b'\x02')] == ['INFO', 'WARN', 'ERROR']
    with pytest.raises(ConfigError) as exc:
        RigView(PROBES, rrd_path=str(tmp_path / 'x.rrd'), serve_port=9876)
    assert '9876' in str(exc.value) and '9877' in str(exc.value)


@pytest.mark.skipif(not shutil.which('xvfb-run'), reason='needs xvfb-run (Debian xvfb) and '
                    'mesa-vulkan-drivers for a headless viewer')
def test_headless_viewer_shows_the_live_stream(tmp_path):
    """The documented live view: `rerun rerun+http://127.0.0.1:PORT/proxy`, PORT != 9876."""
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        port = s.getsockname()[1]
    assert port != 9876
    view = RigView(PROBES, rrd_path=str(tmp_path / 'live.rrd'), serve_port=port,
                   clearances=CLEARANCES)
    shot = tmp_path / 'shot.png'
    try:
        _fill(view)
        view.rec.flush()
        exe = os.path.join(os.path.dirname(sys.executable), 'rerun')
        res = subprocess.run(['xvfb-run', '-a', '-s', '-screen 0 1280x800x24', exe,
                              'rerun+http://127.0.0.1:%d/proxy' % port, '--window-size',
                              '1280x800', '--screenshot-to', str(shot)],
                             capture_output=True, text=True, timeout=240)
    finally:
        view.close()
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    import matplotlib.image as mpimg
    img = mpimg.imread(str(shot))
    assert img.shape[0] >= 700 and img.shape[1] >= 1200
    # not a blank window: the panels draw lines, bars and images in many colours
    colours = np.unique((img[..., :3] * 31).astype(int).reshape(-1, 3), axis=0)
    assert len(colours) > 200, len(colours)


def _rows(path):
    """{entity path: time-stamped rows} from the recording's store summary (a line per
    chunk; static rows, e.g. a series' style, left out).
    """
    out = {}
    for line in RrdReader(str(path)).store().summary().splitlines():
        name, rows, static = line.split()[:3]
        if static == 'static=False':
            out[name] = out.get(name, 0) + int(rows.split('=')[1])
    return out


def test_drawings_at_the_frame_rate_time_series_every_sample(tmp_path):
    """frame_period 0.04 s with a sample every 0.01 s: orbits drawn every fourth sample,
    the Poincare set at most as often, every speed and scalar sample kept (sent as
    columns by flush), nothing left unsent at close.
    """
    path = tmp_path / 'rig.rrd'
    view = RigView(PROBES, rrd_path=str(path), clearances=CLEARANCES, frame_period=0.04)
    th = np.linspace(0, 2 * np.pi, 41)
    strip = 1e-5 * np.column_stack([np.cos(th), np.sin(th)])
    for k in range(30):
        t = 0.01 * k
        view.speed(t, 'shaft', 300.0 + k)
        view.scalar(t, 'rig/turbine/journal/subsync_ratio', 0.45)
        view.orbits('turbine', 'journal', [t], [strip])
        for n in range(8):                      # 8 revolutions per sample
            view.poincare(t, 'turbine', 'journal', 1e-6 * n, 0.0)
        if k % 10 == 9:
            view.flush()
    assert view.due('x', 'k', 0.0) and not view.due('x', 'k', 0.039) and \
        view.due('x', 'k', 0.04)
    view.close()
    rows = _rows(path)
    assert rows['/rig/turbine/journal/orbit'] == 8            # t = 0, 0.04, ..., 0.28
    assert rows['/rig/speed/shaft'] == 30
    assert rows['/rig/turbine/journal/subsync_ratio'] == 30
    assert rows['/rig/turbine/journal/poincare'] == 8 + 1     # every frame, and at close
    # frame_period 0: every drawing
    path0 = tmp_path / 'all.rrd'
    view = RigView(PROBES, rrd_path=str(path0), clearances=CLEARANCES, frame_period=0.0)
    for k in range(30):
        view.orbits('turbine', 'journal', [0.01 * k], [strip])
    view.close()
    assert _rows(path0)['/rig/turbine/journal/orbit'] == 30


def test_drawing_styles_are_static_and_each_frame_logs_its_points_alone(tmp_path):
    """Every orbit and Poincare entity carries its colour and radius once, as static data,
    and its frames the points alone (a style logged per frame cost 0.1 ms of 0.2-0.3 ms).
    """
    path = tmp_path / 'style.rrd'
    view = RigView(PROBES, rrd_path=str(path), clearances=CLEARANCES, frame_period=0.0)
    th = np.linspace(0, 2 * np.pi, 41)
    view.orbits('turbine', 'journal', [0.0], [1e-5 * np.column_stack([np.cos(th),
                                                                      np.sin(th)])])
    for n in range(16):
        view.poincare(0.001 * n, 'turbine', 'journal', 1e-6 * n, 0.0)
    view.close()
    lines = RrdReader(str(path)).store().summary().splitlines()
    for entity, kind, points in (('orbit', 'LineStrips2D', 'strips'),
                                 ('poincare', 'Points2D', 'positions')):
        for b, part in PROBES:
            rows = [ln for ln in lines if ln.startswith('/rig/%s/%s/%s ' % (b, part, entity))]
            static = [ln for ln in rows if 'static=True' in ln]
            assert len(static) == 1 and '%s:colors' % kind in static[0] and \
                '%s:radii' % kind in static[0], rows
        frames = [ln for ln in lines if ln.startswith('/rig/turbine/journal/%s ' % entity)
                  and 'static=False' in ln]
        assert frames and all('%s:%s' % (kind, points) in ln and ':colors' not in ln and
                              ':radii' not in ln for ln in frames), frames


@pytest.mark.parametrize('n', [1, 2, 7, 121, 1000])
def test_bar_values_built_from_buffers_are_what_rerun_builds(n):
    """The spectrum bars' fast path (``BarValues``: the TensorData arrow array from buffers)
    is, value for value and type for type, the array ``rr.BarChart`` converts itself; the
    view uses it only when its own check at start-up says so.
    """
    import rerun as rr

    from turbo_rig.ros.rerun_view import BarValues
    bars = BarValues()
    assert bars.usable
    v = np.random.default_rng(n).normal(size=n).astype(np.float32)
    fast = rr.BarChart(bars(v)).values.as_arrow_array()
    ref = rr.BarChart(v).values.as_arrow_array()
    assert fast.type == ref.type and fast.equals(ref)
    assert np.array_equal(fast[0]['buffer'].value.values.to_numpy(), v)
