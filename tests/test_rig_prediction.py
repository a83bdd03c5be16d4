"""The rig's prediction: the located onsets of the run's config over its profile's speeds,
computed by a child process, cached as JSON by content hash, read back on the next run.
"""
import json
import os

import pytest
import yaml

from turbo_rig.ros import prediction as pr
from turbo_rig.ros.common import resolve_config

CONFIG = resolve_config('paper_turbocharger.yaml', 'config')


def test_profile_range_in_omega_bar(tmp_path):
    prof = tmp_path / 'p.yaml'
    prof.write_text(yaml.safe_dump({'profile': {
        'speed_unit': 'rpm', 'start': {'speed': 6000.0, 'feed_pressure': 2e5},
        'segments': [{'type': 'ramp', 'duration': 1.0, 'speed': 9000.0}]}}))
    lo, hi, feed, varies, (t, w), manual = pr.profile_range(str(prof), CONFIG)
    scale = pr.omega_bar_per_rad_s(CONFIG)       # sqrt((C_i + C_o) / g)
    assert lo == pytest.approx(6000 * 3.141592653589793 / 30 * scale, rel=1e-12)
    assert hi == pytest.approx(1.5 * lo, rel=1e-12) and feed == 2e5 and not varies
    assert t == [0.0, 1.0] and not manual


def test_key_changes_with_config_content_range_and_pressure(tmp_path):
    a = pr.request(CONFIG, 1.9, 1.96, 1e5)
    assert pr.request(CONFIG, 1.9, 1.96, 1e5)['key'] == a['key']
    assert pr.request(CONFIG, 1.9, 1.97, 1e5)['key'] != a['key']
    assert pr.request(CONFIG, 1.9, 1.96, 2e5)['key'] != a['key']
    cfg = yaml.safe_load(open(CONFIG, encoding='utf-8'))
    cfg['imbalance'][0]['eccentricity_ratio'] = 0.2
    other = tmp_path / 'c.yaml'
    other.write_text(yaml.safe_dump(cfg))
    assert pr.request(str(other), 1.9, 1.96, 1e5)['key'] != a['key']
    # the same content elsewhere is the same prediction
    same = tmp_path / 'same.yaml'
    same.write_text(open(CONFIG, encoding='utf-8').read())
    assert pr.request(str(same), 1.9, 1.96, 1e5)['key'] == a['key']


def test_background_prediction_then_cache_then_bad_cache(tmp_path):
    """omega_bar 1.90..1.96 of the shipped config (e = 0.3 both wheels): the synchronous
    orbit loses stability by period doubling near 1.937 (test_located_onsets.py).
    """
    run1 = tmp_path / 'run1'
    run1.mkdir()
    req = pr.request(CONFIG, 1.90, 1.96, 1e5, settings={'follow_period_doubling': False})
    path = pr.cache_path(str(run1), req)
    assert path == str(tmp_path / 'prediction_cache' / (req['key'] + '.json'))
    p = pr.Prediction(req, path, str(run1)).start()
    assert p.source == 'computed' and p.note == 'no cache'
    s = p.collect(timeout=600)
    assert 'error' not in s, s
    (iv,) = s['intervals']
    assert iv['film'] == 'inner' and iv['start_kind'] == 'period_doubling'
    assert 1.92 < iv['start'] < 1.95 and iv['whirl_ratio'] == pytest.approx(0.5)
    json.load(open(path, encoding='utf-8'))                # plain JSON
    run2 = tmp_path / 'run2'
    run2.mkdir()
    p2 = pr.Prediction(req, pr.cache_path(str(run2), req), str(run2)).start()
    assert p2.source == 'cache' and p2.proc is None
    assert p2.collect()['intervals'] == s['intervals']
    # a damaged cache file is no result: recomputed, and said so
    with open(path, 'w', encoding='utf-8') as f:
        f.write('{"key": "%s", "located": {"onsets": [' % req['key'])
    data, why = pr.read_cache(path, req['key'])
    assert data is None and why.startswith('unreadable cache')
    assert pr.read_cache(path, 'other')[0] is None
    os.remove(path)
    assert pr.read_cache(path, req['key']) == (None, 'no cache')


def test_failing_prediction_is_reported_not_silent(tmp_path):
    req = pr.request(CONFIG, 1.90, 1.96, 1e5, settings={'no_such_setting': 1})
    p = pr.Prediction(req, pr.cache_path(str(tmp_path / 'r'), req), str(tmp_path)).start()
    s = p.collect(timeout=300)
    assert s['error'].startswith('prediction process code 1')
    assert 'no_such_setting' in open(tmp_path / 'prediction.log', encoding='utf-8').read()


def test_prediction_left_running_past_the_wait_says_where_its_result_goes(tmp_path):
    req = pr.request(CONFIG, 1.90, 1.96, 1e5, settings={'follow_period_doubling': False})
    path = pr.cache_path(str(tmp_path / 'r'), req)
    p = pr.Prediction(req, path, str(tmp_path)).start()
    s = p.collect(timeout=0.01, keep=True)
    assert s['error'].startswith('still computing after 0 s') and path in s['error']
    assert p.running()
    p.stop()
    assert not p.running()


def test_a_run_elsewhere_reads_the_shipped_prediction(tmp_path):
    """``turbo-rig rig config/rig.yaml --out /elsewhere``: the main job's prediction shipped
    in bags/prediction_cache is found (and copied into that output's cache) instead of
    being computed again for two minutes.
    """
    prof = resolve_config('profile_runup.yaml', 'config')
    lo, hi, feed, _, _, manual = pr.profile_range(prof, CONFIG)
    req = pr.request(CONFIG, lo, hi, feed)
    assert pr.shipped_cache_path(req) is not None, 'the shipped cache is stale'
    out = tmp_path / 'elsewhere' / 'run'
    out.mkdir(parents=True)
    p = pr.Prediction(req, pr.cache_path(str(out), req), str(out)).start()
    assert p.source == 'cache' and p.proc is None and 'copied from' in p.note
    s = p.collect(1.0)
    assert 'error' not in s and s['intervals'] and s['source'] == 'cache'
    assert os.path.isfile(pr.cache_path(str(out), req))
    # another config: nothing shipped, computed as before (not started here)
    assert pr.shipped_cache_path(pr.request(CONFIG, lo, 0.5 * (lo + hi), feed)) is None
