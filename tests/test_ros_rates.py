"""Every topic of a recorded run at the rate turbo_rig/ros/TOPICS.md documents.

One short `turbo-rig rig` run at constant speed; the bag is read back with rosbags and each
topic's message count is set against the documented rate: /clock once per chunk (one
message per stamp), waveform, feed pressure and real-time factor once per chunk, the
inspection streams at the inspection rate, keyphasor once per revolution (the shaft angle
in closed form), the analysis topics once per window the analyzer reported.
"""
import re

import numpy as np
import pytest
import yaml

pytest.importorskip('rclpy')
from rosbags.highlevel import AnyReader  # noqa: E402

from tests.test_ros_rig import CONFIG, run_rig  # noqa: E402
from turbo_rig.config import load_config  # noqa: E402
from turbo_rig.model import build_model  # noqa: E402
from turbo_rig.ros import topics  # noqa: E402

FS, CHUNK, INSPECT = 10000.0, 0.02, 100.0
OMEGA_BAR, DURATION = 4.0, 0.3
PROBES = [('turbine', 'journal'), ('turbine', 'ring'), ('compressor', 'journal'),
          ('compressor', 'ring')]


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('rates')
    prof = tmp / 'profile_dwell.yaml'
    prof.write_text(yaml.safe_dump({'profile': {
        'speed_unit': 'omega_bar', 'start': {'speed': OMEGA_BAR},
        'segments': [{'type': 'dwell', 'duration': DURATION}]}}))
    p, bag = run_rig(tmp, prof)
    assert p.returncode == 0, p.stdout + p.stderr
    got = {}
    with AnyReader([bag]) as r:
        for con, stamp, raw in r.messages():
            got.setdefault(con.topic, []).append(r.deserialize(raw, con.msgtype))
    log = (bag / 'rig.log').read_text()
    m = re.search(r'turbo-rig-analyzer: (\d+) blocks, (\d+) windows, (\d+) events', log)
    assert m, log[-3000:]
    return got, tuple(int(x) for x in m.groups())


def test_clock_once_per_chunk_one_message_per_stamp(recorded):
    got, _ = recorded
    stamps = np.array([topics.stamp_to_s(c.clock) for c in got[topics.CLOCK]])
    n_chunks = int(round(DURATION / CHUNK))
    # t = 0 and the end of every chunk, each once, in order
    assert stamps.size == n_chunks + 1
    assert np.allclose(stamps, CHUNK * np.arange(n_chunks + 1), atol=1e-9)


def test_per_chunk_topics_once_per_chunk(recorded):
    got, (blocks, _, _) = recorded
    n_chunks = int(round(DURATION / CHUNK))
    for topic in (topics.WAVEFORM, topics.FEED_PRESSURE, topics.SIM_RTF):
        assert len(got[topic]) == n_chunks, topic
    assert blocks == n_chunks             # the analyzer got every block
    # the sweep: the starting value at t = 0, then one per /clock tick before the end, none
    # past it (the last two ticks' knots are both the profile end, sent once)
    for topic in (topics.SPEED_SETPOINT, topics.FEED_SETPOINT):
        assert len(got[topic]) == n_chunks, topic
    assert len(got[topics.SWEEP_PROGRESS]) == n_chunks + 1
    assert len(got[topics.SWEEP_DONE]) == 1


def test_inspection_and_per_revolution_topics(recorded):
    got, _ = recorded
    n_insp = int(round(DURATION * INSPECT)) + 1            # t = 0 .. DURATION inclusive
    for topic in (topics.SPEEDS, topics.ECCENTRICITY):
        assert len(got[topic]) == n_insp, topic
    omega = float(build_model(load_config(CONFIG)).omega(OMEGA_BAR))
    n_rev = int(omega * DURATION // (2 * np.pi))           # constant speed: phi = omega t
    for b, part in PROBES:
        assert len(got[topics.probe_topic(b, part, 'position')]) == n_insp
        assert len(got[topics.probe_topic(b, part, 'keyphasor')]) == n_rev
        assert abs(len(got[topics.probe_topic(b, part, 'orbit')]) - n_rev) <= 1


def test_analysis_topics_once_per_reported_window(recorded):
    got, (_, windows, events) = recorded
    assert windows >= 3
    assert len(got[topics.AN + '/speed']) == windows
    for b, part in PROBES:
        for what in ('spectrum', 'full_spectrum', 'sync_amplitude', 'sync_phase',
                     'subsync_ratio', 'subsync_amplitude', 'motion'):
            assert len(got[topics.analysis_topic(b, part, what)]) == windows, what
    n_events = sum(len(a.status) for a in got.get(topics.EVENTS, []))
    assert n_events == events
    analyzer = [a for a in got[topics.DIAGNOSTICS]
                if a.status and a.status[0].name.startswith('turbo_rig/analyzer/')]
    assert len(analyzer) == windows
