"""Node-level tests (rclpy, context per test, executor thread) against independent references:
the dynamics engine run directly, closed-form setpoint ramps, synthetic known-answer signals.
"""
import os

import numpy as np
import pytest
import yaml

from ros_helpers import ros  # noqa: F401

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import PointStamped, PolygonStamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import FluidPressure, JointState  # noqa: E402
from std_msgs.msg import Bool, Float64, Float64MultiArray, String  # noqa: E402

from turbo_rig.config import load_config  # noqa: E402
from turbo_rig.model import build_model  # noqa: E402
from turbo_rig.ros import topics  # noqa: E402
from turbo_rig.ros.common import ParameterError  # noqa: E402

CONFIG = os.path.join(os.path.dirname(__file__), '..', 'config', 'paper_turbocharger.yaml')


class Collector:
    """Subscribes a test node to topics and keeps every message."""

    def __init__(self, harness, subs):
        self.node = harness.node('collector')
        self.msgs = {}
        for topic, typ, qos in subs:
            self.msgs[topic] = []
            self.node.create_subscription(typ, topic, lambda m, t=topic: self.msgs[t].append(m),
                                          qos)


def P(name, value):
    return Parameter(name, value=value)


# ------------------------------------------------------------------ sweep
def test_sweep_publishes_the_profile_ahead_of_the_clock(ros, tmp_path):  # noqa: F811
    from turbo_rig.ros.sweep_node import SweepNode
    prof = tmp_path / 'p.yaml'
    prof.write_text(yaml.safe_dump({'profile': {
        'speed_unit': 'rad_s', 'start': {'speed': 100.0, 'feed_pressure': 1e5},
        'segments': [{'type': 'ramp', 'duration': 0.1, 'speed': 200.0, 'feed_pressure': 2e5}]}}))
    col = Collector(ros, [(topics.SPEED_SETPOINT, JointState, topics.RELIABLE),
                          (topics.FEED_SETPOINT, FluidPressure, topics.RELIABLE),
                          (topics.SWEEP_DONE, Bool, topics.LATCHED),
                          (topics.SWEEP_PROGRESS, Float64, topics.RELIABLE)])
    sw = ros.add(SweepNode(context=ros.context, parameter_overrides=[
        P('profile', str(prof)), P('lookahead', 0.02), P('exit_delay', 0.2), P('rate', 1000.0)]))
    pub = col.node.create_publisher(Clock, topics.CLOCK, topics.RELIABLE)
    assert ros.wait_for(lambda: pub.get_subscription_count() > 0
                        and sw.pub_speed.get_subscription_count() > 0
                        and sw.pub_feed.get_subscription_count() > 0)
    ticks = [0.01 * k for k in range(13)]
    for k, t in enumerate(ticks):
        pub.publish(Clock(clock=topics.s_to_stamp(t, Clock().clock)))
        assert ros.wait_for(lambda: len(col.msgs[topics.SWEEP_PROGRESS]) > k)
    sp = col.msgs[topics.SPEED_SETPOINT]
    stamps = np.array([topics.stamp_to_s(m.header.stamp) for m in sp])
    # the state at the first tick, then each tick's setpoint 20 ms ahead, none past the end:
    # the ticks at 0.08 and 0.09 s both reach the end, 0.1 s, which is sent once
    before_end = [t for t in ticks if t < 0.08 - 1e-9]
    assert np.allclose(stamps, [0.0] + list(np.array(before_end) + 0.02) + [0.1])
    expected = np.interp(stamps, [0, 0.1], [100, 200])       # closed form of the ramp
    assert np.allclose([m.velocity[0] for m in sp], expected)
    assert ros.wait_for(lambda: len(col.msgs[topics.FEED_SETPOINT]) == len(stamps))
    feed = [m.fluid_pressure for m in col.msgs[topics.FEED_SETPOINT]]
    assert np.allclose(feed, np.interp(stamps, [0, 0.1], [1e5, 2e5]))
    assert ros.wait_for(lambda: col.msgs[topics.SWEEP_DONE] and sw.done, timeout=5)
    assert col.msgs[topics.SWEEP_DONE][0].data is True
    prog = [m.data for m in col.msgs[topics.SWEEP_PROGRESS]]
    assert prog == sorted(prog) and prog[-1] == 1.0


def test_sweep_sends_the_profile_breakpoints_between_its_knots(ros, tmp_path):  # noqa: F811
    """A dwell that ends between two knots (0.015 s, ticks every 0.01 s, lookahead 0.02 s):
    its end goes out as a knot of its own, before the knot after it, so the simulator's
    linear interpolation between knots is the profile itself (the closed form below).
    """
    from turbo_rig.ros.sweep_node import SweepNode
    prof = tmp_path / 'p.yaml'
    prof.write_text(yaml.safe_dump({'profile': {
        'speed_unit': 'rad_s', 'start': {'speed': 100.0, 'feed_pressure': 1e5},
        'segments': [{'type': 'dwell', 'duration': 0.015},
                     {'type': 'ramp', 'duration': 0.045, 'speed': 190.0}]}}))
    col = Collector(ros, [(topics.SPEED_SETPOINT, JointState, topics.RELIABLE),
                          (topics.SWEEP_PROGRESS, Float64, topics.RELIABLE)])
    sw = ros.add(SweepNode(context=ros.context, parameter_overrides=[
        P('profile', str(prof)), P('lookahead', 0.02), P('exit_delay', 0.2), P('rate', 1000.0)]))
    pub = col.node.create_publisher(Clock, topics.CLOCK, topics.RELIABLE)
    assert ros.wait_for(lambda: pub.get_subscription_count() > 0
                        and sw.pub_speed.get_subscription_count() > 0)
    for k, t in enumerate([0.0, 0.01, 0.02]):
        pub.publish(Clock(clock=topics.s_to_stamp(t, Clock().clock)))
        assert ros.wait_for(lambda: len(col.msgs[topics.SWEEP_PROGRESS]) > k)
    sp = col.msgs[topics.SPEED_SETPOINT]
    stamps = [topics.stamp_to_s(m.header.stamp) for m in sp]
    # the start, then tick 0: the breakpoint 0.015 before its knot 0.02; ticks 0.01, 0.02
    assert np.allclose(stamps, [0.0, 0.015, 0.02, 0.03, 0.04])
    expected = np.interp(stamps, [0.0, 0.015, 0.06], [100.0, 100.0, 190.0])
    assert np.allclose([m.velocity[0] for m in sp], expected)


def test_bad_parameters_name_parameter_and_range(ros):  # noqa: F811
    from turbo_rig.ros.simulator_node import SimulatorNode
    from turbo_rig.ros.sweep_node import SweepNode
    with pytest.raises(ParameterError) as exc:
        SweepNode(context=ros.context, parameter_overrides=[P('lookahead', -1.0)])
    assert 'lookahead' in str(exc.value) and '[0.0, 10.0]' in str(exc.value)
    with pytest.raises(ParameterError) as exc:
        SimulatorNode(context=ros.context, parameter_overrides=[P('real_time_factor', 500.0)])
    assert 'real_time_factor' in str(exc.value) and '[0.0, 100.0]' in str(exc.value)
    with pytest.raises(ParameterError) as exc:
        SimulatorNode(context=ros.context, parameter_overrides=[P('config', 'nope.yaml')])
    assert 'config' in str(exc.value) and 'nope.yaml' in str(exc.value)


# ------------------------------------------------------------------ simulator
SIM_SUBS = [(topics.WAVEFORM, Float64MultiArray, topics.BLOCKS),
            (topics.CLOCK, Clock, topics.RELIABLE),
            (topics.SPEEDS, JointState, topics.RELIABLE),
            (topics.ECCENTRICITY, Float64MultiArray, topics.RELIABLE),
            (topics.DIAGNOSTICS, DiagnosticArray, topics.RELIABLE),
            (topics.probe_topic('compressor', 'journal', 'keyphasor'), PointStamped,
             topics.BLOCKS),
            (topics.probe_topic('compressor', 'journal', 'orbit'), PolygonStamped,
             topics.RELIABLE),
            (topics.probe_topic('turbine', 'ring', 'position'), PointStamped, topics.RELIABLE)]


def _blocks(col):
    out = [topics.parse_waveform(m) for m in col.msgs[topics.WAVEFORM]]
    fs, names = out[0][0], out[0][1]
    return fs, names, np.vstack([d for _, _, d in out])


def test_simulator_matches_the_engine_run_directly(ros):  # noqa: F811
    from turbo_rig.ros.simulator_node import SimulatorNode
    from turbo_rig.solvers.integrate import integrate
    speed, fs, dur = 1566.0, 20000.0, 0.03
    col = Collector(ros, SIM_SUBS)
    sim = ros.add(SimulatorNode(context=ros.context, parameter_overrides=[
        P('config', CONFIG), P('duration', dur), P('initial_speed', speed), P('chunk', 0.015),
        P('waveform_rate', fs), P('inspection_rate', 1000.0)]))
    assert ros.wait_for(lambda: sim.done, timeout=40)
    n_pos = int(round(dur * 1000)) + 1
    pos_topic = topics.probe_topic('turbine', 'ring', 'position')
    kp_topic = topics.probe_topic('compressor', 'journal', 'keyphasor')
    orbit_topic = topics.probe_topic('compressor', 'journal', 'orbit')
    n_rev = int(speed * dur / (2 * np.pi))
    assert ros.wait_for(lambda: len(col.msgs[topics.WAVEFORM]) == 2
                        and len(col.msgs[pos_topic]) == n_pos
                        and len(col.msgs[kp_topic]) == n_rev
                        and len(col.msgs[orbit_topic]) == n_rev
                        and len(col.msgs[topics.SPEEDS]) == n_pos, timeout=5)
    fs_got, names, data = _blocks(col)
    assert fs_got == fs
    t = data[:, names.index('t[s]')]
    assert np.allclose(np.diff(t), 1 / fs) and t[0] == 0.0 and t[-1] == pytest.approx(dur)
    assert np.allclose(data[:, names.index('speed[rad/s]')], speed)
    assert np.allclose(data[:, names.index('phi[rad]')], speed * t)
    # the engine, run directly over the whole interval (no chunks, no keyphasor outputs)
    m = build_model(load_config(CONFIG))
    s = m.system(speed=speed, feed_pressure=1e5)
    tr = integrate(s, np.zeros(m.n_states), t / m.time_scale, rtol=1e-7, atol=1e-9)
    assert tr.status == 0
    b = [x.name for x in m.bearings].index('compressor_bearing')
    jx, jy = m.journal_position(tr.y, b)
    rx, ry = m.ring_position(tr.y, b)
    tol = 2e-3 * m.length_scale       # integrator tolerance level, metres
    assert np.max(np.abs(data[:, names.index('compressor/journal/x[m]')] - jx)) < tol
    assert np.max(np.abs(data[:, names.index('compressor/journal/y[m]')] - jy)) < tol
    assert np.max(np.abs(data[:, names.index('compressor/ring/x[m]')] - rx)) < tol
    assert np.max(np.abs(data[:, names.index('compressor/ring/y[m]')] - ry)) < tol
    assert np.max(np.abs(jy)) > 50 * tol           # the comparison is not trivial
    # keyphasor: once per revolution, at phi = 2 pi k
    kp = col.msgs[topics.probe_topic('compressor', 'journal', 'keyphasor')]
    tk = np.array([topics.stamp_to_s(k.header.stamp) for k in kp])
    assert np.allclose(tk, 2 * np.pi * np.arange(1, tk.size + 1) / speed, atol=2e-9)
    assert tk.size == int(speed * dur / (2 * np.pi))
    ik = np.interp(tk, t, data[:, names.index('compressor/journal/x[m]')])
    assert np.allclose([k.point.x for k in kp], ik, atol=tol)
    # one orbit per revolution holding the samples of that revolution
    orbits = col.msgs[topics.probe_topic('compressor', 'journal', 'orbit')]
    assert len(orbits) == tk.size - 1 + 1         # the first, partial one included
    n_per_rev = fs * 2 * np.pi / speed
    assert all(abs(len(o.polygon.points) - n_per_rev) <= 3 for o in orbits[1:])
    # speeds: shaft and rings in rad/s from the model
    js = col.msgs[topics.SPEEDS][-1]
    assert js.name[0] == 'shaft' and js.velocity[0] == pytest.approx(speed)
    assert js.velocity[1] == pytest.approx(m.ring_speeds(0.0, tr.y[-1], s.p)[0], rel=1e-3)
    ecc = col.msgs[topics.ECCENTRICITY][-1]
    assert ecc.layout.dim[0].label.split(',') == m.film_names()
    assert all(0 <= e < 1 for e in ecc.data)
    clock = [topics.stamp_to_s(c.clock) for c in col.msgs[topics.CLOCK]]
    assert clock == sorted(clock) and clock[-1] == pytest.approx(dur)
    pos = col.msgs[pos_topic]
    assert pos[0].header.frame_id == 'turbine_housing'
    assert np.allclose([topics.stamp_to_s(x.header.stamp) for x in pos],
                       np.arange(n_pos) * 1e-3)


def test_simulator_follows_stamped_setpoints(ros):  # noqa: F811
    """Setpoints valid at each chunk end make the speed follow the ramp exactly."""
    from turbo_rig.ros.simulator_node import SimulatorNode
    w0, rate = 1000.0, 5000.0                      # rad/s, rad/s^2
    col = Collector(ros, SIM_SUBS)
    pub = col.node.create_publisher(JointState, topics.SPEED_SETPOINT, topics.RELIABLE)

    def on_clock(msg):                             # a minimal sweep: setpoint 20 ms ahead
        ta = topics.stamp_to_s(msg.clock) + 0.02
        js = JointState(name=['shaft'], velocity=[w0 + rate * ta])
        topics.s_to_stamp(ta, js.header.stamp)
        pub.publish(js)
    col.node.create_subscription(Clock, topics.CLOCK, on_clock, topics.RELIABLE)
    sim = ros.add(SimulatorNode(context=ros.context, parameter_overrides=[
        P('config', CONFIG), P('duration', 0.04), P('initial_speed', w0),
        P('waveform_rate', 10000.0), P('wait_first_setpoint', 20.0)]))
    assert ros.wait_for(lambda: sim.done, timeout=50)
    assert ros.wait_for(lambda: len(col.msgs[topics.WAVEFORM]) == 2, timeout=5)
    fs, names, data = _blocks(col)
    t = data[:, 0]
    assert np.allclose(data[:, names.index('speed[rad/s]')], w0 + rate * t)
    assert np.allclose(data[:, names.index('phi[rad]')], w0 * t + 0.5 * rate * t * t)
    assert sim.stats['holds'] == 0
    # across chunk boundaries the state (and the imbalance forcing angle) stays continuous:
    # same positions as the engine integrating the whole ramp in one go
    from turbo_rig.solvers.integrate import integrate
    m = build_model(load_config(CONFIG))
    ts = m.time_scale
    p = m.make_p(feed_pressure=1e5)
    m.set_speed_profile(p, [0.0, 0.04 / ts], [w0 * ts, (w0 + rate * 0.04) * ts])
    tr = integrate(m.system_from_p(p), np.zeros(m.n_states), t / ts, rtol=1e-7, atol=1e-9)
    jx, jy = m.journal_position(tr.y, 0)
    tol = 2e-3 * m.length_scale
    assert np.max(np.abs(data[:, names.index('turbine/journal/x[m]')] - jx)) < tol
    assert np.max(np.abs(data[:, names.index('turbine/journal/y[m]')] - jy)) < tol


def test_simulator_says_by_how_much_it_falls_behind(ros):  # noqa: F811
    """Asked for 100x real time (thousands of times what the model reaches): WARN with the
    factor reached and the lag.
    """
    from turbo_rig.ros.simulator_node import SimulatorNode
    col = Collector(ros, SIM_SUBS + [(topics.SIM_RTF, Float64, topics.RELIABLE)])
    sim = ros.add(SimulatorNode(context=ros.context, parameter_overrides=[
        P('config', CONFIG), P('duration', 0.1), P('chunk', 0.01), P('initial_speed', 1566.0),
        P('real_time_factor', 100.0), P('waveform_rate', 5000.0)]))
    assert ros.wait_for(lambda: sim.done, timeout=50)
    assert ros.wait_for(lambda: len(col.msgs[topics.SIM_RTF]) == 10)
    st = [s for d in col.msgs[topics.DIAGNOSTICS] for s in d.status
          if s.name == 'turbo_rig/simulator']
    assert st and all(s.level == b'\x01' and 'behind real time' in s.message for s in st)
    values = {kv.key: kv.value for kv in st[-1].values}
    rtf = [m.data for m in col.msgs[topics.SIM_RTF]]
    assert 0 < rtf[-1] < 90 and float(values['real_time_factor']) < 90
    assert float(values['target_real_time_factor']) == 100.0
    assert float(values['lag_s']) > 0


def test_film_contact_is_a_diagnostic_not_a_nan(ros, tmp_path):  # noqa: F811
    from turbo_rig.ros.simulator_node import SimulatorNode
    cfg = yaml.safe_load(open(CONFIG))
    cfg['contact'] = {'eccentricity_limit': 0.5}  # the dropping rotor reaches it quickly
    path = tmp_path / 'tight.yaml'
    path.write_text(yaml.safe_dump(cfg))
    col = Collector(ros, SIM_SUBS)
    sim = ros.add(SimulatorNode(context=ros.context, parameter_overrides=[
        P('config', str(path)), P('duration', 0.2), P('initial_speed', 1566.0)]))
    assert ros.wait_for(lambda: sim.done, timeout=40)
    assert ros.wait_for(lambda: any(s.name == 'turbo_rig/simulator/contact'
                                    for d in col.msgs[topics.DIAGNOSTICS] for s in d.status))
    st = [s for d in col.msgs[topics.DIAGNOSTICS] for s in d.status
          if s.name == 'turbo_rig/simulator/contact'][0]
    assert st.level == b'\x02' and 'film contact' in st.message
    values = {kv.key: kv.value for kv in st.values}
    assert values['film'] in build_model(load_config(str(path))).film_names()
    assert float(values[values['film']]) == pytest.approx(0.5, abs=1e-3)
    assert sim.core.t < 0.2 and 'contact' in sim.end_reason
    for topic in (topics.WAVEFORM, topics.ECCENTRICITY):
        for msg in col.msgs[topic]:
            assert np.all(np.isfinite(msg.data))


# ------------------------------------------------------------------ analyzer
def _synthetic_blocks(names, fs, speed, t_end, amp_of_t, ratio, r1, rho):
    """Waveform blocks of a known orbit: 1x circle r1 plus a forward whirl at ``ratio`` of
    amplitude amp_of_t(t) in the journal of every bearing; rings still at the centre.
    """
    n = int(t_end * fs)
    t = np.arange(n) / fs
    phi = speed * t
    cols = {'t': t, 'phi': phi, 'speed': np.full(n, speed)}
    z = r1 * np.exp(1j * phi) + amp_of_t(t) * np.exp(1j * ratio * phi)
    for name in names:
        base = name.split('[')[0]
        if '/' not in base:
            continue
        probe, part, comp = base.split('/')
        if part == 'journal':
            cols[base] = z.real if comp == 'x' else z.imag
        elif comp == 'spin':
            cols[base] = np.full(n, rho * speed)
        else:
            cols[base] = np.zeros(n)
    data = np.column_stack([cols[nm.split('[')[0]] for nm in names])
    return t, phi, z, data


def test_analyzer_known_answer_spectra_and_onset(ros):  # noqa: F811
    from turbo_rig.ros.analyzer_node import AnalyzerNode
    m = build_model(load_config(CONFIG))
    ci = m.bearings[0].inner_clearance
    speed, fs, ratio, r1, rho = 2000.0, 20000.0, 0.45, 2e-6, 0.372
    W, S = 16, 8                                   # window and step in revolutions
    a_on = 0.2 * ci                                # 10x the onset threshold (0.02 C_i)
    probe = 'compressor'
    sub = [(topics.analysis_topic(probe, 'journal', w), typ, topics.RELIABLE) for w, typ in
           (('subsync_ratio', Float64), ('subsync_amplitude', Float64),
            ('sync_amplitude', Float64), ('spectrum', Float64MultiArray),
            ('motion', String))]
    col = Collector(ros, sub + [(topics.EVENTS, DiagnosticArray, topics.LATCHED),
                                (topics.DIAGNOSTICS, DiagnosticArray, topics.RELIABLE)])
    # a dwell at one speed: no merging of intervals (onset_merge_within 0), so the clearance
    # is released at once instead of waiting for the speed to move on
    an = ros.add(AnalyzerNode(context=ros.context, parameter_overrides=[
        P('config', CONFIG), P('window_revs', W), P('step_revs', S),
        P('onset_merge_within', 0.0), P('onset_skip_windows', 0)]))
    wave = col.node.create_publisher(Float64MultiArray, topics.WAVEFORM, topics.BLOCKS)
    assert ros.wait_for(lambda: wave.get_subscription_count() > 0)
    names = ['t[s]', 'phi[rad]', 'speed[rad/s]']
    for b in ('turbine', 'compressor'):
        names += ['%s/journal/x[m]' % b, '%s/journal/y[m]' % b, '%s/ring/x[m]' % b,
                  '%s/ring/y[m]' % b, '%s/ring/spin[rad/s]' % b]
    t_on, t_off = 0.12, 0.32

    def amp(t):
        return np.where((t >= t_on) & (t < t_off), a_on, 0.0)
    t, phi, z, data = _synthetic_blocks(names, fs, speed, 0.5, amp, ratio, r1, rho)
    for k in range(0, t.size, 400):
        msg = Float64MultiArray()
        blk = data[k:k + 400]
        topics.waveform_layout(msg, blk.shape[0], names, fs)
        msg.data = blk.ravel().tolist()
        wave.publish(msg)
    n_win = int((phi[-1] / (2 * np.pi) - W) // S) + 1
    ratio_topic = topics.analysis_topic(probe, 'journal', 'subsync_ratio')
    assert ros.wait_for(lambda: len(col.msgs[ratio_topic]) == n_win, timeout=30)
    ratios = np.array([x.data for x in col.msgs[ratio_topic]])
    amp_topic = topics.analysis_topic(probe, 'journal', 'subsync_amplitude')
    amps = np.array([x.data for x in col.msgs[amp_topic]])
    # windows fully inside the whirl interval read the known ratio and amplitude
    win_end = (W + S * np.arange(n_win)) * 2 * np.pi / speed
    inside = (win_end - W * 2 * np.pi / speed >= t_on) & (win_end < t_off)
    assert inside.sum() >= 3
    assert np.allclose(ratios[inside], ratio, atol=0.005)
    assert np.allclose(amps[inside], a_on, rtol=0.03)
    sync = [x.data for x in col.msgs[topics.analysis_topic(probe, 'journal', 'sync_amplitude')]]
    assert np.allclose(sync, r1, rtol=0.03)
    spec = col.msgs[topics.analysis_topic(probe, 'journal', 'spectrum')][0]
    orders = np.array(spec.data[:len(spec.data) // 2])
    amp_s = np.array(spec.data[len(spec.data) // 2:])
    assert abs(orders[np.argmax(amp_s)] - 1.0) < 0.05
    # onset and clearance of the inner film, with hysteresis (two windows needed)
    assert ros.wait_for(lambda: len(col.msgs[topics.EVENTS]) >= 4, timeout=10)
    ev = [{kv.key: kv.value for kv in s.values} for d in col.msgs[topics.EVENTS]
          for s in d.status]
    mine = [e for e in ev if e['bearing'] == probe]
    assert [(e['film'], e['kind']) for e in mine] == [('inner', 'start'), ('inner', 'end')]
    assert float(mine[0]['whirl_ratio']) == pytest.approx(ratio, abs=0.01)
    assert float(mine[0]['speed_rad_s']) == pytest.approx(speed)
    t_start = float(mine[0]['t_s'])
    assert t_on < t_start < t_on + (W + 3 * S) * 2 * np.pi / speed
    levels = [s.level for d in col.msgs[topics.DIAGNOSTICS] for s in d.status
              if s.name == 'turbo_rig/analyzer/%s' % probe]
    assert b'\x01' in levels and levels[0] == b'\x00' and levels[-1] == b'\x00'
    assert an.contact is None
