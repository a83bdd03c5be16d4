"""End to end: `turbo-rig rig` with the real node processes, read back with rosbags and
mcap_ros2, against the commanded profile and the dynamics engine run directly.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

pytest.importorskip('rclpy')
from mcap_ros2.reader import read_ros2_messages  # noqa: E402
from rosbags.highlevel import AnyReader  # noqa: E402

from turbo_rig.config import load_config  # noqa: E402
from turbo_rig.model import build_model  # noqa: E402
from turbo_rig.ros import topics  # noqa: E402
from turbo_rig.ros.analyzer_core import WindowAnalyzer, bearing_specs  # noqa: E402
from turbo_rig.ros.profiles import load_profile  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, '..', 'config', 'paper_turbocharger.yaml')
FS, CHUNK, INSPECT, W, S = 10000.0, 0.02, 100.0, 8, 4


def run_rig(tmp_path, profile, *extra, timeout=150):
    out = tmp_path / 'bag'
    cmd = [os.path.join(os.path.dirname(sys.executable), 'turbo-rig'), 'rig', 'rig.yaml',
           '--profile', str(profile), '--out', str(out), '--json',
           '--set', 'simulator.waveform_rate:=%g' % FS,
           '--set', 'simulator.inspection_rate:=%g' % INSPECT,
           '--set', 'simulator.settle:=0.0',
           '--set', 'analyzer.window_revs:=%d' % W, '--set', 'analyzer.step_revs:=%d' % S,
           *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                       start_new_session=True)
    return p, out


def test_rig_end_to_end(tmp_path):
    prof = tmp_path / 'profile_test.yaml'
    prof.write_text(yaml.safe_dump({'profile': {
        'name': 'test run-up', 'speed_unit': 'omega_bar', 'start': {'speed': 4.0},
        'segments': [{'type': 'ramp', 'duration': 0.12, 'speed': 5.0},
                     {'type': 'dwell', 'duration': 0.04}]}}))
    p, bag = run_rig(tmp_path, prof)
    assert p.returncode == 0, p.stdout + p.stderr
    summary = json.loads(p.stdout)
    assert summary['reason'] == 'profile finished'
    assert all(v == [0, 'exited'] or v[0] == 0 for v in summary['processes'].values())
    assert os.path.isfile(summary['rrd'])

    m = build_model(load_config(CONFIG))
    profile = load_profile(str(prof))
    w_knots = np.array([float(m.omega(v)) for v in profile.speed])

    # ---- read back with both independent readers
    got = {}
    with AnyReader([bag]) as r:
        for con, stamp, raw in r.messages():
            got.setdefault(con.topic, []).append((stamp, r.deserialize(raw, con.msgtype)))
    n_mcap = sum(1 for _ in read_ros2_messages(str(bag / 'bag_0.mcap')))
    assert n_mcap == sum(len(v) for v in got.values())

    probes = [('turbine', 'journal'), ('turbine', 'ring'), ('compressor', 'journal'),
              ('compressor', 'ring')]
    expected = {topics.CLOCK, topics.DIAGNOSTICS, topics.WAVEFORM, topics.SPEEDS,
                topics.ECCENTRICITY, topics.FEED_PRESSURE, topics.SIM_RTF,
                topics.SPEED_SETPOINT, topics.FEED_SETPOINT, topics.SWEEP_PROGRESS,
                topics.SWEEP_DONE, topics.AN + '/speed'}
    for b, part in probes:
        expected |= {topics.probe_topic(b, part, w) for w in ('position', 'orbit', 'keyphasor')}
        expected |= {topics.analysis_topic(b, part, w) for w in (
            'spectrum', 'full_spectrum', 'sync_amplitude', 'sync_phase', 'subsync_ratio',
            'subsync_amplitude', 'motion')}
    assert expected <= set(got), expected - set(got)

    # ---- rates against the nominal ones (sim time)
    t_end = profile.duration
    assert len(got[topics.WAVEFORM]) == int(round(t_end / CHUNK))
    pos = got[topics.probe_topic('compressor', 'journal', 'position')]
    assert len(pos) == int(round(t_end * INSPECT)) + 1
    # revolutions: the shaft angle of the commanded profile, in closed form
    tt = np.linspace(0, t_end, 20001)
    phi_end = np.trapezoid(np.interp(tt, profile.t, w_knots), tt)
    n_rev = int(phi_end // (2 * np.pi))
    for b, part in probes:
        assert len(got[topics.probe_topic(b, part, 'keyphasor')]) == n_rev
        assert abs(len(got[topics.probe_topic(b, part, 'orbit')]) - n_rev) <= 1

    # ---- the commanded speed profile
    for _, sp in got[topics.SPEED_SETPOINT]:
        ts = topics.stamp_to_s(sp.header.stamp)
        assert sp.velocity[0] == pytest.approx(np.interp(ts, profile.t, w_knots), rel=1e-9)
    for _, js in got[topics.SPEEDS]:
        ts = topics.stamp_to_s(js.header.stamp)
        assert js.velocity[0] == pytest.approx(np.interp(ts, profile.t, w_knots), rel=1e-9)

    # ---- the analyzer's live results against the engine run directly on the same profile
    from turbo_rig.solvers.integrate import integrate
    ts_ = m.time_scale
    p_ = m.make_p(feed_pressure=1e5)
    m.set_speed_profile(p_, profile.t / ts_, profile.speed)
    sysm = m.system_from_p(p_)
    k = np.arange(int(np.floor(t_end * FS + 1e-9)) + 1)
    t = k / FS
    tr = integrate(sysm, np.zeros(m.n_states), t / ts_, rtol=1e-6, atol=1e-8)
    assert tr.status == 0
    omega = np.interp(t, profile.t, w_knots)
    phi = np.concatenate([[0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))])
    cols, names = [t, phi, omega], ['t[s]', 'phi[rad]', 'speed[rad/s]']
    for i, bd in enumerate(m.bearings):
        name = bd.name.replace('_bearing', '')
        jx, jy = m.journal_position(tr.y, i)
        rx, ry = m.ring_position(tr.y, i)
        spin = np.array([m.ring_speeds(a / ts_, y, p_)[i] for a, y in zip(t, tr.y)])
        cols += [jx, jy, rx, ry, spin]
        names += ['%s/journal/x[m]' % name, '%s/journal/y[m]' % name, '%s/ring/x[m]' % name,
                  '%s/ring/y[m]' % name, '%s/ring/spin[rad/s]' % name]
    direct = WindowAnalyzer(bearing_specs(m), window_revs=W, step_revs=S)
    windows = direct.add_block(FS, names, np.column_stack(cols))
    live = [x.data for _, x in got[topics.analysis_topic('compressor', 'journal',
                                                         'subsync_ratio')]]
    assert len(live) == len(windows) >= 4
    ref = [w.probes[('compressor', 'journal')].subsync_ratio for w in windows]
    assert np.allclose(live, ref, atol=0.02), (live, ref)
    amp_live = [x.data for _, x in got[topics.analysis_topic('compressor', 'journal',
                                                             'sync_amplitude')]]
    amp_ref = [w.probes[('compressor', 'journal')].sync_amplitude for w in windows]
    assert np.allclose(amp_live, amp_ref, rtol=0.05, atol=0.02 * m.length_scale)
    ev_ref = [(b, e.film, e.kind, e.speed) for w in windows for b, e in w.events
              if e.kind == 'start']                 # ev_live holds the starts only
    ev_live = [(s['bearing'], s['film'], s['kind'], s['speed_rad_s'])
               for s in summary['onsets'] if s['kind'] == 'start']
    assert [e[:3] for e in ev_live] == [e[:3] for e in ev_ref]
    step = S * 2 * np.pi / np.mean(w_knots)            # one analysis step, in seconds
    dw = (w_knots.max() - w_knots.min()) / 0.12 * step   # speed change over one step
    for a, b in zip(ev_live, ev_ref):
        assert abs(a[3] - b[3]) <= dw + 1e-6

    # ---- a chunk's keyphasor block goes out before its waveform block, so it is received
    # first (the bag's log times are the recorder's reception times). Until 2026-12-24 the
    # waveform went first, and the analyzer classified a window's motion from the
    # keyphasors that had come by then (in the main job 40 % of the windows differed)
    kp_blocks = [(stamp, topics.parse_table(x)[1][:, 0]) for stamp, x in got[topics.KEYPHASORS]]
    assert len(kp_blocks) == len(got[topics.WAVEFORM])
    for (stamp_kp, t_kp), (stamp_w, x) in zip(kp_blocks, got[topics.WAVEFORM]):
        t_w = topics.parse_waveform(x)[2][:, 0]
        assert t_w[0] - 1.5 / FS <= t_kp.min() and t_kp.max() <= t_w[-1]
        assert stamp_kp <= stamp_w

    # ---- every window's motion type read all of its keyphasors: the live motions equal
    # those of the recorded waveform blocks analysed with every keyphasor up to a block's
    # end added before it (exact: the same samples through the same code)
    kps = sorted((topics.stamp_to_s(x.header.stamp), b, part, x.point.x, x.point.y)
                 for b, part in probes
                 for _, x in got[topics.probe_topic(b, part, 'keyphasor')])
    offline = WindowAnalyzer(bearing_specs(m), window_revs=W, step_revs=S)
    windows, i = [], 0
    for _, x in got[topics.WAVEFORM]:
        fs, names_, data = topics.parse_waveform(x)
        while i < len(kps) and kps[i][0] <= data[-1, 0] + 1e-9:
            tk, b, part, kx, ky = kps[i]
            offline.add_keyphasor(b, part, tk, kx, ky)
            i += 1
        windows += offline.add_block(fs, names_, data)
    for b, part in probes:
        live = [x.data for _, x in got[topics.analysis_topic(b, part, 'motion')]]
        assert live == [w.probes[(b, part)].motion for w in windows], (b, part)
