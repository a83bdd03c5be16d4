"""The model's own prediction for a rig run: the located onsets (bifurcations of the
imbalance response, :func:`turbo_rig.analysis.located_onsets.locate_onsets`) of the run's
model config over the speed range its profile covers, at the profile's feed pressure.

Computing the map takes tens of seconds to minutes, so ``turbo-rig rig`` starts it at the
start of the run as a separate, lower-priority process (``python -m turbo_rig.ros.prediction
REQUEST.json CACHE.json``) and collects it at the end (:class:`Prediction`). Results are
cached as JSON (never pickle) under the output folder, ``<parent of the run
dir>/prediction_cache/<key>.json``, the key a SHA-256 of the model config's content (as
parsed YAML), the omega_bar range, the parameters and the settings, so a second run of the
same config and profile reads it back in milliseconds. A cache file that does not parse or
whose key does not match is recomputed (and said so). No rclpy here.
"""
import hashlib
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import yaml

#: bump when the prediction's content changes (invalidates older cache files)
VERSION = 'located-onsets-1'
CACHE_DIR = 'prediction_cache'


def omega_bar_per_rad_s(model_cfg):
    """omega_bar per rad/s of the model config (sqrt(L/g_ref), the model's time scale)."""
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    return float(build_model(load_config(model_cfg)).time_scale)


def profile_range(profile_path, model_cfg):
    """(omega_bar low, omega_bar high, feed pressure at the start (Pa), feed pressures
    differ along the profile, profile knots (t s, omega_bar)) of a profile file.
    """
    from turbo_rig.ros.profiles import load_profile
    prof = load_profile(profile_path)
    scale = omega_bar_per_rad_s(model_cfg)
    w = prof.speed_rad_s(lambda wb: float(wb) / scale) * scale
    p = np.asarray(prof.feed_pressure, float)
    return (float(np.min(w)), float(np.max(w)), float(p[0]),
            bool(np.ptp(p) > 1e-9 * max(1.0, abs(p[0]))), (prof.t.tolist(), w.tolist()),
            prof.manual)


def request(model_cfg, lo, hi, feed_pressure, settings=None):
    """The prediction's inputs as plain data, with its cache ``key``."""
    with open(model_cfg, encoding='utf-8') as f:
        content = yaml.safe_load(f)
    req = {'version': VERSION, 'config': content, 'config_path': os.path.abspath(model_cfg),
           'omega_bar_range': [float(lo), float(hi)],
           'params': {'feed_pressure': float(feed_pressure)},
           'settings': dict(settings or {})}
    keyed = {k: v for k, v in req.items() if k != 'config_path'}
    req['key'] = hashlib.sha256(json.dumps(keyed, sort_keys=True, default=str)
                                .encode()).hexdigest()[:20]
    return req


def cache_path(out_dir, req):
    """``<parent of the run dir>/prediction_cache/<key>.json``."""
    return os.path.join(os.path.dirname(os.path.abspath(out_dir)), CACHE_DIR,
                        req['key'] + '.json')


def shipped_cache_path(req):
    """The cache file of ``req`` shipped with turbo_rig (``bags/prediction_cache`` of the
    source tree: the main job's prediction), or None if there is none.
    """
    from turbo_rig.ros.common import repo_config_dir
    path = os.path.join(os.path.dirname(repo_config_dir()), 'bags', CACHE_DIR,
                        req['key'] + '.json')
    return path if os.path.isfile(path) else None


def read_cache(path, key):
    """(OnsetMap dict, info dict) from a cache file, or (None, why not)."""
    if not os.path.isfile(path):
        return None, 'no cache'
    try:
        with open(path, encoding='utf-8') as f:
            data = json.load(f)
        if data.get('key') != key:
            return None, 'cache key mismatch'
        from turbo_rig.analysis.located_onsets import OnsetMap
        OnsetMap.from_dict(data['located'])          # parses: usable
        return data['located'], {'wall_s': data.get('wall_s'), 'cpu_s': data.get('cpu_s')}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return None, 'unreadable cache (%s: %s)' % (type(exc).__name__, exc)


def compute(req, path):
    """Locate the onsets of ``req`` and write the cache file atomically."""
    from turbo_rig.analysis.located_onsets import locate_onsets
    from turbo_rig.config import load_config
    from turbo_rig.model import build_model
    t0, c0 = time.perf_counter(), time.process_time()
    model = build_model(load_config(req['config_path']))
    lo, hi = req['omega_bar_range']
    om = locate_onsets(model, lo, hi, params=req['params'], **req['settings'])
    data = {'key': req['key'], 'version': VERSION, 'omega_bar_range': [lo, hi],
            'params': req['params'], 'settings': req['settings'],
            'wall_s': time.perf_counter() - t0, 'cpu_s': time.process_time() - c0,
            'located': om.to_dict()}
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + '.tmp%d' % os.getpid()
    from turbo_rig.jsonio import clean
    with open(tmp, 'w', encoding='utf-8') as f:
        json.dump(clean(data), f, allow_nan=False)
    os.replace(tmp, path)
    return data


class Prediction:
    """The prediction of one run: read from the cache, or computed by a child process.

    ``start()`` returns at once; ``collect(timeout)`` returns a summary dict (see
    :func:`summary_of`) with ``source`` 'cache' | 'computed', or ``error``.
    """

    def __init__(self, req, path, run_dir, log=None):
        self.req, self.path, self.run_dir = req, path, run_dir
        self.proc = None
        self.source = None
        self.t0 = time.monotonic()
        self.note = ''
        self._log = log

    def start(self):
        data, why = read_cache(self.path, self.req['key'])
        if data is not None:
            self.source = 'cache'
            return self
        shipped = shipped_cache_path(self.req)
        if shipped is not None and os.path.abspath(shipped) != os.path.abspath(self.path) \
                and read_cache(shipped, self.req['key'])[0] is not None:
            # a run with --out elsewhere: the shipped prediction of the same config and
            # range, copied into this output's cache (data only: JSON, parsed above)
            os.makedirs(os.path.dirname(self.path), exist_ok=True)
            tmp = self.path + '.tmp%d' % os.getpid()
            shutil.copyfile(shipped, tmp)
            os.replace(tmp, self.path)
            self.source = 'cache'
            self.note = 'copied from %s' % shipped
            return self
        self.note = why
        req_file = os.path.join(self.run_dir, 'prediction_request.json')
        with open(req_file, 'w', encoding='utf-8') as f:
            json.dump(self.req, f, default=str)
        self._logf = open(os.path.join(self.run_dir, 'prediction.log'), 'w',
                          encoding='utf-8')
        env = os.environ.copy()
        env.setdefault('OPENBLAS_NUM_THREADS', '1')
        self.proc = subprocess.Popen(
            [sys.executable, '-m', 'turbo_rig.ros.prediction', req_file, self.path],
            stdout=self._logf, stderr=subprocess.STDOUT, env=env, start_new_session=True,
            preexec_fn=lambda: os.nice(10))     # the rig's nodes keep the CPU first
        self.source = 'computed'
        return self

    def running(self):
        return self.proc is not None and self.proc.poll() is None

    def stop(self):
        """End the child process (run interrupted)."""
        if self.running():
            self.proc.terminate()
            try:
                self.proc.wait(10.0)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def collect(self, timeout=None, keep=False):
        """Wait for the child (at most ``timeout`` s) and read the result. Past the
        timeout the child is stopped, or with ``keep`` left to finish the cache file for
        the next run (said so in the error).
        """
        if self.proc is not None:
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                if keep:
                    return {'error': 'still computing after %.0f s (pid %d): the next run '
                            'of this config and speed range reads it from %s'
                            % (timeout, self.proc.pid, self.path)}
                self.stop()
                return {'error': 'not finished within %.0f s (stopped)' % timeout}
            finally:
                self._logf.close()
            if self.proc.returncode != 0:
                return {'error': 'prediction process %s (see %s)' % (
                    'code %s' % self.proc.returncode,
                    os.path.join(self.run_dir, 'prediction.log'))}
        data, why = read_cache(self.path, self.req['key'])
        if data is None:
            return {'error': why}
        with open(self.path, encoding='utf-8') as f:
            meta = json.load(f)
        out = summary_of(data)
        out.update({'source': self.source, 'cache': self.path, 'wall_s': meta.get('wall_s'),
                    'note': self.note})
        return out


def summary_of(located):
    """Plain summary of an OnsetMap dict: range, params, located intervals per film (rows
    of :func:`turbo_rig.analysis.onset_verdict.predicted_rows`), primary onsets.
    """
    from turbo_rig.analysis.located_onsets import OnsetMap
    from turbo_rig.analysis.onset_verdict import predicted_rows
    om = OnsetMap.from_dict(located)
    return {'omega_bar_range': list(om.omega_bar_range), 'params': om.params,
            'rpm_per_omega_bar': om.rpm_per_omega_bar, 'intervals': predicted_rows(om),
            'onsets': [{'omega_bar': o.omega_bar, 'rpm': o.rpm, 'kind': o.kind,
                        'direction': o.direction, 'film': o.film, 'bearing': o.bearing,
                        'whirl_ratio': o.whirl_unfolded if np.isfinite(o.whirl_unfolded)
                        else o.whirl_ratio, 'k': o.k} for o in om.primary_onsets()],
            'message': om.message}


def main(argv=None):
    """``python -m turbo_rig.ros.prediction REQUEST.json CACHE.json``."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print('usage: python -m turbo_rig.ros.prediction REQUEST.json CACHE.json',
              file=sys.stderr)
        return 2
    with open(argv[0], encoding='utf-8') as f:
        req = json.load(f)
    data = compute(req, argv[1])
    print('prediction: %d located onsets, %d intervals, %.1f s wall (%s)'
          % (len(data['located']['onsets']), len(data['located']['intervals']),
             data['wall_s'], argv[1]), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
