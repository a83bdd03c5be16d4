"""``turbo-rig rig CONFIG``: the whole ROS 2 rig (separate node processes), bag and .rrd."""


def register(subparsers):
    p = subparsers.add_parser(
        'rig', help='run the ROS 2 rig: simulator, analyzer, sweep and recorder nodes',
        description='Start the simulator, analyzer, sweep and recorder nodes as separate '
        'processes, run the profile, record a rosbag2 MCAP bag and a rerun .rrd under '
        'bags/, print the verdict (one line per bearing, film and instability interval, '
        'beside the located onsets of the model: docs/ros.md, "Reading the verdict") and '
        'shut everything down (Ctrl-C safe).')
    p.add_argument('config', nargs='?', default='rig.yaml',
                   help='rig parameter file (config/rig.yaml) or a model config '
                   '(config/paper_turbocharger.yaml); default rig.yaml')
    p.add_argument('--profile', help='speed/feed profile YAML (default: from the rig file)')
    p.add_argument('--manual', action='store_true',
                   help='drive by hand (config/profile_manual.yaml): start at its start '
                   'values, then follow `ros2 topic pub` on /rig/setpoint/speed (rad/s) and '
                   '/rig/setpoint/feed_pressure (Pa), held and rate-limited, until Ctrl-C or '
                   '--timeout (recipe: docs/ros.md)')
    p.add_argument('--out', help='run directory to create (default bags/rig_<profile>_<time>):'
                   ' the bag (metadata.yaml, <name>_0.mcap), <name>.rrd, rig.log, params.yaml')
    p.add_argument('--rtf', type=float, help='real-time factor (0 = as fast as possible)')
    p.add_argument('--rerun-port', type=int, default=0,
                   help='also serve the rerun stream on 127.0.0.1:PORT (not 9876, the '
                   'viewer\'s own port); view it with `rerun rerun+http://127.0.0.1:PORT/proxy`')
    p.add_argument('--timeout', type=float, default=0.0,
                   help='end the run after this many wall seconds (0 = none)')
    p.add_argument('--set', action='append', default=[], metavar='[NODE.]NAME:=VALUE',
                   help='parameter override, e.g. simulator.waveform_rate:=10000')
    p.add_argument('--domain-id', type=int, help='ROS_DOMAIN_ID (default: $ROS_DOMAIN_ID '
                   'or a random one)')
    p.add_argument('--network', action='store_true',
                   help='let DDS use the network (Fast DDS defaults); by default the nodes '
                   'are held on loopback by config/fastdds_localhost.xml')
    p.add_argument('--no-prediction', action='store_true',
                   help='do not compute the located onsets of the model over the profile\'s '
                   'speeds to set beside the observed ones (computed in the background '
                   'during the run, then cached under the output folder: '
                   '<parent of --out>/prediction_cache/; also TURBO_RIG_NO_PREDICTION=1)')
    p.add_argument('--prediction-wait', type=float, default=120.0, metavar='S',
                   help='wall seconds to wait for the prediction after the run; past them it '
                   'goes on in the background and the next run reads it from the cache '
                   '(default 120)')
    p.add_argument('--reduction', type=int, metavar='MODES',
                   help='run the model with a Craig-Bampton shaft of MODES modes '
                   '(shaft.reduction: the bearing and disk DOFs kept, about 1.4-2x less CPU '
                   'for the paper rotor with 2, within 3.4e-6 of C_i + C_o of the full beam; '
                   'docs/model.md); the derived config is written into the run directory')
    p.add_argument('--verbose', action='store_true', help='echo every node log line')
    p.add_argument('--json', action='store_true', help='print the summary as JSON')
    p.set_defaults(func=run)


def declared_parameters(node):
    """{name: (lo, hi, choices)} of the parameters a rig node declares, read from its source
    (:func:`turbo_rig.ros.declared.declared_calls`) without starting it; plus ROS's
    use_sim_time.
    """
    from turbo_rig.ros.declared import declared_calls
    out = {'use_sim_time': (None, None, None)}
    for name, d in declared_calls(node).items():
        out[name] = (d['lo'], d['hi'], d['choices'])
    return out


def _check_value(field, value, lo, hi, choices):
    from turbo_rig.config.errors import ConfigError
    from turbo_rig.config.schema import show
    if choices and value not in choices:
        raise ConfigError(field, 'value %s not allowed' % show(value),
                          'one of ' + ', '.join(map(str, choices)))
    if (lo is not None or hi is not None) and isinstance(value, (int, float)) \
            and not isinstance(value, bool):
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise ConfigError(field, 'value %s out of range' % show(value), '[%s, %s]' % (
                '-inf' if lo is None else lo, 'inf' if hi is None else hi))


def check_rig_input(config, set_params, nodes):
    """Refuse, before any node starts: a rig file that is not a YAML mapping; parameters in
    it or in --set that name no declared parameter, have a malformed YAML value or a value
    out of the node's range (the field and range are printed, not "see rig.log").
    """
    from turbo_rig.config.errors import ConfigError
    from turbo_rig.config.load import load_yaml, parse_yaml
    from turbo_rig.ros.common import resolve_config
    path = resolve_config(config, 'CONFIG')
    data = load_yaml(path, field='CONFIG')
    if not isinstance(data, dict):
        raise ConfigError('CONFIG', '%s is a YAML %s, not a mapping' % (path, type(data).__name__),
                          'a ROS 2 parameter file like config/rig.yaml, or a model config')
    from turbo_rig.config import load_config
    from turbo_rig.ros.rig import read_rig_file
    load_config(read_rig_file(config)[2])           # the rotor model: one line if bad
    declared = {n: declared_parameters(n) for n in nodes}
    if 'bearings' not in data:              # a rig parameter file: check its values
        for sec, body in data.items():
            node = str(sec).lstrip('/').replace('turbo_rig_', '', 1)
            params = (body or {}).get('ros__parameters') if isinstance(body, dict) else None
            if node in declared and isinstance(params, dict):
                for k, v in params.items():
                    if k in declared[node]:
                        _check_value('%s: %s.%s' % (config, sec, k), v, *declared[node][k])
    for item in set_params:
        name, sep, value = item.partition(':=')
        if not sep or not name:
            raise ConfigError('--set', 'expected [node.]name:=value, got %r' % item,
                              'e.g. simulator.real_time_factor:=1.0')
        value = parse_yaml(value, field='--set %s' % name)
        node, dot, pname = name.partition('.')
        if dot and node not in nodes:
            raise ConfigError('--set %s' % name, 'unknown node %r' % node, ', '.join(nodes))
        targets = [node] if dot else [n for n in nodes if name in declared[n]]
        pname = pname if dot else name
        if not targets or pname not in declared[targets[0]]:
            known = declared[node] if dot else set().union(*declared.values())
            raise ConfigError('--set %s' % name, 'no such parameter%s' % (
                ' of the %s node' % node if dot else ' on any node'),
                ', '.join(sorted(known)))
        for n in targets:
            _check_value('--set %s' % name, value, *declared[n][pname])


def run(args):
    import os
    from turbo_rig.jsonio import dump_json
    from turbo_rig.config.errors import ConfigError
    from turbo_rig.ros.rig import NODES, format_summary, run_rig
    check_rig_input(args.config, args.set, NODES)
    if args.rtf is not None and not 0.0 <= args.rtf <= 100.0:
        raise ConfigError('--rtf', 'value %r out of range' % args.rtf, '[0, 100]')
    if not 0 <= args.rerun_port <= 65535 or args.rerun_port == 9876:
        raise ConfigError('--rerun-port', 'value %r out of range (9876 is the rerun '
                          "viewer's own port)" % args.rerun_port,
                          '[0, 65535] except 9876, e.g. 9877')
    if not 0.0 <= args.prediction_wait <= 86400.0:
        raise ConfigError('--prediction-wait', 'value %r out of range' % args.prediction_wait,
                          '[0, 86400] s')
    if args.manual and args.profile:
        raise ConfigError('--manual', 'drives by hand; --profile sets a schedule',
                          'one of --manual, --profile')
    profile = 'profile_manual.yaml' if args.manual else args.profile
    s = run_rig(args.config, out=args.out, profile=profile, rtf=args.rtf,
                rerun_port=args.rerun_port, timeout=args.timeout, set_params=args.set,
                verbose=args.verbose, domain_id=args.domain_id, network=args.network,
                prediction=not (args.no_prediction
                                or os.environ.get('TURBO_RIG_NO_PREDICTION') == '1'),
                prediction_wait=args.prediction_wait, reduction=args.reduction)
    if args.json:
        dump_json(s)
    else:
        print('\n'.join(format_summary(s)))
    ok = not s.get('error') and not s.get('failed') and \
        all(v[0] == 0 for v in s.get('processes', {}).values())
    return 0 if ok else 1
