"""``turbo-rig rig``: start every node as its own process, run a profile, record, summarise.

Order: the recorder, then analyzer, simulator and sweep together (handshakes: the simulator
waits for the waveform subscribers and the first setpoint, the sweep for the setpoint
subscribers). The run ends when
the sweep has finished its profile (or the simulator stops on a film contact, or Ctrl-C /
SIGTERM, or ``timeout``); then the simulator and the analyzer are let finish, the recorder is
stopped last (SIGINT, so the bag is finalised) and anything still alive after its grace time
is killed. Every node is watched: one that dies or stops mid-run ends the run (the others
are stopped, the bag is finalised) with ``failed`` set and a reason naming it, so
``turbo-rig rig`` exits non-zero instead of reporting a truncated run as finished. The summary
(onset speeds, film contact, files, message counts) is read back from the bag.
"""
import ctypes
import os
import random
import signal
import subprocess
import sys
import threading
import time

import yaml

from turbo_rig.config.errors import ConfigError

NODES = ('recorder', 'analyzer', 'simulator', 'sweep')
LAUNCHER = 'turbo_rig.ros.node'      # python -m LAUNCHER NAME: every node the rig starts


def _pdeathsig():
    """Child setup: own process group, and SIGTERM when the rig process dies (Linux)."""
    try:
        libc = ctypes.CDLL('libc.so.6', use_errno=True)
        libc.prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except Exception:
        pass


class Proc:
    """One node process with its output copied to a log (and optionally the console)."""

    def __init__(self, name, argv, env, log, echo):
        self.name = name
        self.p = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, bufsize=1,
                                  start_new_session=True, preexec_fn=_pdeathsig)
        self.lines = []
        self._log = log
        self._echo = echo
        self._t = threading.Thread(target=self._pump, daemon=True)
        self._t.start()

    def _pump(self):
        for line in self.p.stdout:
            line = line.rstrip('\n')
            self.lines.append(line)
            self._log.write('[%s] %s\n' % (self.name, line))
            self._log.flush()
            if self._echo(line):
                print('[%s] %s' % (self.name, line), file=sys.stderr, flush=True)

    def alive(self):
        return self.p.poll() is None

    def signal(self, sig):
        if self.alive():
            try:
                os.killpg(self.p.pid, sig)
            except ProcessLookupError:
                pass

    def wait(self, timeout):
        try:
            return self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, grace=10.0):
        """SIGINT, then SIGTERM, then SIGKILL; returns (returncode, how)."""
        if not self.alive():
            self._t.join(timeout=2.0)
            return self.p.returncode, 'exited'
        for sig, how in ((signal.SIGINT, 'SIGINT'), (signal.SIGTERM, 'SIGTERM'),
                         (signal.SIGKILL, 'SIGKILL')):
            self.signal(sig)
            rc = self.wait(grace if sig != signal.SIGKILL else 5.0)
            if rc is not None:
                self._t.join(timeout=2.0)
                return rc, how
        return None, 'unkillable'


def node_pids(key):
    """{node: pid} of the running rig node processes whose command line holds ``key``
    (e.g. the run's params file), found in /proc (Linux); used by tests and benchmarks.
    The rig starts each node as ``python -m turbo_rig.ros.node NAME``.
    """
    out = {}
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            cmd = open('/proc/%s/cmdline' % pid, 'rb').read().decode().split('\0')
        except OSError:
            continue
        if key in cmd and LAUNCHER in cmd[:-1]:
            name = cmd[cmd.index(LAUNCHER) + 1]
            if name in NODES:
                out[name] = int(pid)
    return out


def read_rig_file(path):
    """(params dict of the ROS parameter file, model config path, profile path)."""
    from turbo_rig.ros.common import repo_config_dir, resolve_config
    path = resolve_config(path, 'CONFIG')
    with open(path, encoding='utf-8') as f:
        data = yaml.safe_load(f) or {}
    if 'bearings' in data:          # a model config: use the default rig parameters with it
        rig = resolve_config(os.path.join(repo_config_dir(), 'rig.yaml'), 'CONFIG')
        with open(rig, encoding='utf-8') as f:
            params = yaml.safe_load(f)
        return rig, params, path
    if not any(isinstance(v, dict) and 'ros__parameters' in v for v in data.values()):
        raise ConfigError('CONFIG', '%s is neither a rig parameter file nor a model config'
                          % path, 'a ROS 2 parameter file like config/rig.yaml, or a model '
                          'config like config/paper_turbocharger.yaml')
    model = (data.get('/**', {}).get('ros__parameters', {}) or {}).get(
        'config', 'paper_turbocharger.yaml')
    return path, data, resolve_config(model, 'config', base=os.path.dirname(path))


def reduced_model(model_cfg, modes):
    """The model config YAML at ``model_cfg`` as a mapping with ``shaft.reduction.modes``
    set (the Craig-Bampton shaft, docs/model.md) and ``_reduced<modes>`` added to its name;
    validated by building the model (a bad ``modes`` is a one-line ConfigError naming
    ``--reduction``).
    """
    from turbo_rig.config import load_config
    from turbo_rig.config.load import load_yaml
    from turbo_rig.model import build_model
    data = load_yaml(model_cfg, field='config')
    shaft = dict(data.get('shaft') or {})
    shaft['reduction'] = dict(shaft.get('reduction') or {}, modes=modes)
    data = dict(data, shaft=shaft, name='%s_reduced%d' % (data.get('name', 'rotor'), modes))
    try:
        build_model(load_config(data))
    except ConfigError as exc:          # the modes asked for: the rig's --reduction
        raise ConfigError('--reduction', exc.problem, exc.allowed) from None
    return data


def _param(params, node, name, default=None):
    for key in ('turbo_rig_' + node, '/turbo_rig_' + node, '/**'):
        v = (params.get(key, {}) or {}).get('ros__parameters', {}) or {}
        if name in v:
            return v[name]
    return default


def run_rig(config, out=None, profile=None, rtf=None, rerun_port=0, timeout=0.0,
            set_params=(), verbose=False, domain_id=None, log=None, network=False,
            prediction=True, prediction_wait=120.0, reduction=None):
    """Run the whole rig; returns a summary dict (see :func:`summarise`).

    ``reduction``: run the model with a Craig-Bampton shaft of that many modes
    (:func:`reduced_model`; the derived config is written into the run directory and
    attached to the bag).

    DDS stays on loopback (:func:`turbo_rig.ros.network.dds_env`) unless ``network``.
    ``prediction``: compute (or read from the cache) the located onsets of the model over
    the profile's speeds meanwhile, and set the observed intervals beside them
    (:mod:`turbo_rig.ros.prediction`, :mod:`turbo_rig.ros.verdict`), waiting at most
    ``prediction_wait`` s for it after the run (then it finishes the cache for the next).
    """
    from turbo_rig.ros.common import resolve_config
    if log is None:
        def log(text):
            print(text, file=sys.stderr, flush=True)
    rig_file, params, model_cfg = read_rig_file(config)
    profile = resolve_config(profile or _param(params, 'sweep', 'profile',
                                               'profile_runup.yaml'), 'profile')
    stamp = time.strftime('%Y%m%d_%H%M%S')
    if out is None:
        out = os.path.join('bags', 'rig_%s_%s' % (
            os.path.splitext(os.path.basename(profile))[0].replace('profile_', ''), stamp))
    out = os.path.abspath(out.rstrip('/'))
    if os.path.exists(out):
        raise ConfigError('--out', 'exists already: %s' % out, 'a new directory')
    name = os.path.basename(out)
    rrd = os.path.join(out, name + '.rrd')
    reduced, base_cfg = None, model_cfg
    if reduction is not None:
        reduced = reduced_model(model_cfg, int(reduction))
        model_cfg = os.path.join(out, reduced['name'] + '.yaml')
    from turbo_rig.ros.network import dds_env
    env = os.environ.copy()
    dds = dds_env(env, network)
    if domain_id is not None:
        env['ROS_DOMAIN_ID'] = str(domain_id)
    env.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 100)))
    env['PYTHONUNBUFFERED'] = '1'
    # each node is one single-threaded process; BLAS threads on top of that oversubscribe the
    # cores: the analyzer's least-squares tone fits ran 12x slower with them on a loaded
    # 2-core machine (4.6 against 0.37 ms a call, /tmp bench in docs/reliability.md)
    env.setdefault('OPENBLAS_NUM_THREADS', '1')
    env.setdefault('PYTHONFAULTHANDLER', '1')    # tracebacks if a node is killed by a fatal signal
    merged = {k: {'ros__parameters': dict((v or {}).get('ros__parameters', {}) or {})}
              for k, v in params.items() if isinstance(v, dict)}

    def put(node, name, value):
        key = '/**' if node is None else 'turbo_rig_' + node
        merged.setdefault(key, {'ros__parameters': {}})['ros__parameters'][name] = value

    put(None, 'config', model_cfg)
    put('recorder', 'bag', out)
    put('recorder', 'stop_on_done', False)
    params_file = os.path.join(out, 'params.yaml')
    put('recorder', 'attach', '%s,%s,%s' % (model_cfg, params_file, profile))
    put('analyzer', 'rrd', rrd)
    put('analyzer', 'stop_on_done', True)
    put('analyzer', 'rerun_port', int(rerun_port))
    put('sweep', 'profile', profile)
    put('sweep', 'wait_subscribers', 2)          # simulator and recorder
    put('simulator', 'wait_subscribers', 2)      # analyzer and recorder
    if rtf is not None:
        put('simulator', 'real_time_factor', float(rtf))
    for item in set_params:               # node.param:=value or param:=value (all nodes)
        name, sep, value = item.partition(':=')
        if not sep:
            raise ConfigError('--set', 'expected [node.]name:=value, got %r' % item,
                              'e.g. simulator.real_time_factor:=1.0')
        node, dot, pname = name.partition('.')
        if dot and node not in NODES:
            raise ConfigError('--set', 'unknown node %r' % node, ', '.join(NODES))
        value = yaml.safe_load(value)
        if dot:
            put(node, pname, value)
        else:
            for n in NODES:
                sec = merged.get('turbo_rig_' + n, {}).get('ros__parameters', {})
                if name in sec:
                    sec[name] = value
            put(None, name, value)
    os.makedirs(out)
    if reduced is not None:
        with open(model_cfg, 'w', encoding='utf-8') as f:
            f.write('# %s with a Craig-Bampton shaft (turbo-rig rig --reduction)\n'
                    % os.path.basename(base_cfg))
            yaml.safe_dump(reduced, f, default_flow_style=False, sort_keys=False)
    with open(params_file, 'w', encoding='utf-8') as f:
        f.write('# effective parameters of this run (from %s and the command line)\n'
                % rig_file)
        yaml.safe_dump(merged, f, default_flow_style=False, sort_keys=False)
    logpath = os.path.join(out, 'rig.log')
    logf = open(logpath, 'w', encoding='utf-8')
    pred, pred_info = _start_prediction(model_cfg, profile, out, log) if prediction \
        else (None, {'error': 'skipped (--no-prediction)'})

    def echo(line):
        # events once, as they happen (the analyzer's closing list is in rig.log)
        return verbose or 'ERROR' in line or 'Traceback' in line or \
            (' onset ' in line and not line.startswith('turbo-rig-analyzer: '))

    procs = {}
    t_start = time.monotonic()
    reason = ''
    failed = False
    interrupted = False
    old_term = signal.getsignal(signal.SIGTERM)
    old_int = signal.getsignal(signal.SIGINT)

    def on_term(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_term)
    signal.signal(signal.SIGINT, on_term)   # also when started with SIGINT ignored (nohup, &)
    try:
        log('turbo-rig rig: ROS_DOMAIN_ID=%s, %s, profile %s, bag %s'
            % (env['ROS_DOMAIN_ID'], dds, os.path.basename(profile), out))
        ready = {'recorder': 'recording', 'analyzer': 'analyzer ready',
                 'simulator': 'simulator ready', 'sweep': 'profile'}
        # the recorder first; the others start together: the simulator waits for the
        # analyzer's and the recorder's waveform subscriptions, the sweep for the simulator's
        # and the recorder's setpoint subscriptions, so no message of the run is lost
        for group in (['recorder'], ['analyzer', 'simulator', 'sweep']):
            for name in group:
                # the launcher catches a stop signal from the first moment (stop_signals)
                argv = [sys.executable, '-m', LAUNCHER, name, '--ros-args',
                        '--params-file', params_file]
                procs[name] = Proc(name, argv, env, logf, echo)
            for name in group:
                if not _wait_line(procs[name], ready[name], 120.0):
                    raise RuntimeError('%s did not start (see %s)' % (name, logpath))
        while True:
            time.sleep(0.2)
            ended = [n for n in NODES if not procs[n].alive()]
            if ended:
                reason, failed = _why_ended(procs, ended[0])
                if failed:
                    log('turbo-rig rig: %s; stopping the other nodes' % reason)
                break
            if timeout and time.monotonic() - t_start > timeout:
                reason = 'timeout after %.0f s' % timeout
                break
    except KeyboardInterrupt:
        interrupted = True
        reason = 'interrupted'
    except RuntimeError as exc:
        interrupted = True
        reason = 'startup failed: %s' % exc
    finally:
        signal.signal(signal.SIGTERM, old_term)
        signal.signal(signal.SIGINT, old_int)
        stopped = _shutdown(procs, interrupted or reason != 'profile finished', reason)
        logf.close()
        if pred is not None and (interrupted or failed):
            pred.stop()
            pred_info = {'error': 'run %s: prediction stopped' % (
                'failed' if failed else 'interrupted')}
    if pred is not None and not (interrupted or failed):
        pred_info = _collect_prediction(pred, log, prediction_wait)
    summary = summarise(out, rrd)
    summary.update({'reason': reason, 'failed': failed, 'log': logpath, 'processes': stopped,
                    'wall_s': time.monotonic() - t_start, 'rig_file': rig_file,
                    'model_config': model_cfg, 'profile': profile, 'params': params_file,
                    'ros_domain_id': int(env['ROS_DOMAIN_ID'])})
    _add_verdict(summary, model_cfg, profile, pred_info)
    return summary


def _start_prediction(model_cfg, profile, out, log):
    """(Prediction started, None) or (None, {'error': why}): never fails the run."""
    from turbo_rig.ros import prediction as pr
    try:
        lo, hi, feed, feed_varies, _, manual = pr.profile_range(profile, model_cfg)
        if manual:
            return None, {'error': 'driven by hand: no speed range to predict over'}
        if hi - lo < 1e-6:
            return None, {'error': 'the profile holds one speed (omega_bar %.4g)' % lo}
        req = pr.request(model_cfg, lo, hi, feed)
        p = pr.Prediction(req, pr.cache_path(out, req), out).start()
    except (OSError, ValueError, ConfigError) as exc:
        return None, {'error': 'could not start: %s' % exc}
    log('turbo-rig rig: predicted onsets (located bifurcations, omega_bar %.3g .. %.3g, '
        'feed %.3g Pa%s): %s' % (lo, hi, feed, ', the profile varies it: start value'
                                 if feed_varies else '',
                                 'from the cache' if p.source == 'cache'
                                 else 'computing in the background (%s)' % p.note))
    return p, None


def _collect_prediction(pred, log, wait):
    if pred.running():
        log('turbo-rig rig: waiting up to %.0f s for the predicted onsets (Ctrl-C skips; '
            '--no-prediction next time; later runs of this config read the cache)' % wait)
    try:
        return pred.collect(wait, keep=True)
    except KeyboardInterrupt:
        pred.stop()
        return {'error': 'interrupted while computing'}


def _add_verdict(summary, model_cfg, profile, pred_info):
    """summary['intervals'] (observed, with the comparison) and summary['prediction']."""
    from turbo_rig.ros import prediction as pr
    from turbo_rig.ros.verdict import observed_intervals, verdict
    summary['prediction'] = pred_info
    try:
        knots = pr.profile_range(profile, model_cfg)[4]
        scale = pr.omega_bar_per_rad_s(model_cfg)
    except (OSError, ValueError, ConfigError) as exc:
        summary['intervals'] = []
        summary['verdict_error'] = str(exc)
        return
    summary['omega_bar_per_rad_s'] = scale
    summary['intervals'] = verdict(observed_intervals(summary.get('onsets', []), scale,
                                                      knots), pred_info)


def exit_text(code):
    """'code 1' or 'killed by SIGKILL' for a process return code."""
    if code is not None and code < 0:
        try:
            return 'killed by %s' % signal.Signals(-code).name
        except ValueError:
            return 'killed by signal %d' % -code
    return 'code %s' % code


def _why_ended(procs, name):
    """(reason, failed) when node ``name`` is the first to have ended.

    The sweep ending with 0 is the normal end; so is the simulator or the analyzer ending
    with 0 just before it (they stop on /rig/sweep/done). The simulator ending with 0 on its
    own (film contact, its duration) ends the run normally, with the reason on /diagnostics.
    Anything else -- a node killed, crashed, or stopped while the profile runs -- fails the run.
    """
    code = procs[name].p.returncode
    if name == 'sweep' and code == 0:
        return 'profile finished', False
    if code == 0 and name in ('simulator', 'analyzer') and procs['sweep'].wait(10.0) == 0:
        return 'profile finished', False
    if code == 0 and name == 'simulator':
        return 'simulator stopped (code 0)', False
    return 'node %s %s (%s) before the profile ended' % (
        name, 'stopped' if code == 0 else 'died', exit_text(code)), True


def _wait_line(proc, text, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.alive():
        if any(text in line for line in proc.lines):
            return True
        time.sleep(0.05)
    return False


def _shutdown(procs, abort, reason):
    """Let sim/analyzer finish (unless ``abort``), stop the recorder last.

    Returns name -> (returncode, how it ended).
    """
    out = {}
    order = ['sweep', 'simulator', 'analyzer', 'recorder']
    waits = {'sweep': 5.0, 'simulator': 15.0, 'analyzer': 60.0, 'recorder': 0.0}
    for name in order:
        p = procs.get(name)
        if p is None:
            continue
        if not abort and name != 'recorder':
            p.wait(waits[name])      # ends by itself once the sweep is done
        if name == 'recorder':
            time.sleep(0.5)          # last messages in flight
        out[name] = p.stop()
    return out


def summarise(bag, rrd):
    """Onset events, contact, counts and rates read back from the finished bag."""
    from turbo_rig.ros.bag import bag_topics, read_bag
    from turbo_rig.ros import topics
    s = {'bag': bag, 'rrd': rrd if os.path.isfile(rrd) else None, 'onsets': [],
         'contact': None, 'topics': {}}
    if not os.path.isfile(os.path.join(bag, 'metadata.yaml')):
        s['error'] = 'bag not finalised (make it readable: turbo-rig bag recover %s)' % bag
        return s
    s['topics'] = {t: c for t, (_, c) in bag_topics(bag).items()}
    sim_t, rtf = 0.0, None
    want = [topics.EVENTS, topics.DIAGNOSTICS, topics.CLOCK, topics.SIM_RTF]
    for topic, _, _, msg in read_bag(bag, topics=want, decode=True):
        if topic == topics.CLOCK:
            sim_t = max(sim_t, topics.stamp_to_s(msg.clock))
        elif topic == topics.SIM_RTF:
            rtf = msg.data
        elif topic == topics.EVENTS:
            for st in msg.status:
                v = {kv.key: kv.value for kv in st.values}
                s['onsets'].append({'bearing': v.get('bearing'), 'film': v.get('film'),
                                    'kind': v.get('kind'),
                                    'speed_rad_s': float(v.get('speed_rad_s', 'nan')),
                                    'whirl_ratio': float(v.get('whirl_ratio', 'nan')),
                                    't_s': float(v.get('t_s', 'nan')), 'text': st.message})
        elif topic == topics.DIAGNOSTICS and s['contact'] is None:
            for st in msg.status:
                if st.name.startswith('turbo_rig/simulator/contact') or \
                        st.name.startswith('turbo_rig/simulator/solver'):
                    s['contact'] = st.message
    s['sim_time_s'] = sim_t
    s['real_time_factor'] = rtf
    return s


def format_summary(s):
    """Human-readable summary lines."""
    lines = ['turbo-rig rig: %s after %.1f s wall, %.3f s simulated (real-time factor %s)'
             % (s.get('reason', ''), s.get('wall_s', 0.0), s.get('sim_time_s', 0.0),
                '%.3g' % s['real_time_factor'] if s.get('real_time_factor') else 'n/a')]
    if s.get('contact'):
        lines.append('  film contact: %s' % s['contact'])
    from turbo_rig.ros.verdict import format_verdict
    lines += format_verdict(s)
    lines.append('  bag: %s (%d messages on %d topics)'
                 % (s['bag'], sum(s.get('topics', {}).values()), len(s.get('topics', {}))))
    lines.append('  rerun: %s' % (s.get('rrd') or 'none'))
    lines.append('  log: %s' % s.get('log', ''))
    bad = {k: v for k, v in s.get('processes', {}).items()
           if v[0] not in (0, None) or v[1] in ('SIGKILL', 'unkillable')}
    if bad:
        lines.append('  processes not ending cleanly: %s' % bad)
    return lines
