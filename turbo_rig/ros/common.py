"""Shared node plumbing: ranged parameter declaration, file resolution, the main() idiom."""
import os
import signal
import sys
import threading
import time

import rclpy
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterType, SetParametersResult)
from rclpy._rclpy_pybind11 import RCLError
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter

from turbo_rig.config.errors import ConfigError
from turbo_rig.ros import stop_signals

_TYPES = {bool: ParameterType.PARAMETER_BOOL, int: ParameterType.PARAMETER_INTEGER,
          float: ParameterType.PARAMETER_DOUBLE, str: ParameterType.PARAMETER_STRING}


class ParameterError(ConfigError):
    """A node parameter outside its allowed range (names the parameter and the range)."""


def declare(node, name, default, description, lo=None, hi=None, choices=None,
            read_only=None, on_set=None, validate=None):
    """Declare a parameter with a descriptor and range; return its validated value.

    Raises :class:`ParameterError` naming the parameter and the allowed range when the value
    (default or override) is out of range or not one of ``choices``.

    A parameter is live or read-only, never silently ignored: with ``on_set``, a value set
    while running (``ros2 param set``, the SetParameters service) is checked against the
    range (rclpy) and ``choices`` (here), then ``on_set(value)`` applies it (the node uses
    it from its next chunk or window); ``validate(value)`` may return a reason to refuse
    it. Without ``on_set`` the parameter is declared read-only, so a set is refused
    ("Trying to set a read-only parameter").
    """
    if read_only is None:
        read_only = on_set is None
    ptype = _TYPES[type(default)]
    desc = ParameterDescriptor(name=name, type=ptype, description=description,
                               read_only=read_only)
    allowed = None
    if lo is not None or hi is not None:
        allowed = '[%s, %s]' % ('-inf' if lo is None else lo, 'inf' if hi is None else hi)
        desc.additional_constraints = 'range ' + allowed
        if ptype == ParameterType.PARAMETER_DOUBLE:
            big = sys.float_info.max
            desc.floating_point_range = [FloatingPointRange(
                from_value=float(-big if lo is None else lo),
                to_value=float(big if hi is None else hi), step=0.0)]
        elif ptype == ParameterType.PARAMETER_INTEGER:
            desc.integer_range = [IntegerRange(
                from_value=int(-2 ** 63 if lo is None else lo),
                to_value=int(2 ** 63 - 1 if hi is None else hi), step=1)]
    if choices:
        allowed = 'one of ' + ', '.join(map(str, choices))
        desc.additional_constraints = allowed
    overrides = getattr(node, '_parameter_overrides', None)
    if ptype == ParameterType.PARAMETER_DOUBLE and isinstance(overrides, dict) and \
            name in overrides and overrides[name].type_ == Parameter.Type.INTEGER:
        # 10000 in a YAML file or on the command line means 10000.0 for a double parameter
        overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(overrides[name].value))
    try:
        value = node.declare_parameter(name, default, desc).value
    except Exception as exc:  # wrong type of override
        raise ParameterError('parameter %s' % name, str(exc),
                             allowed or 'type %s' % type(default).__name__)
    if ptype == ParameterType.PARAMETER_DOUBLE and isinstance(value, int):
        value = float(value)
    if lo is not None and value < lo or hi is not None and value > hi:
        raise ParameterError('parameter %s' % name, 'value %r out of range' % (value,), allowed)
    if choices and value not in choices:
        raise ParameterError('parameter %s' % name, 'value %r not allowed' % (value,), allowed)
    if on_set is not None and not read_only:
        _live(node)[name] = (on_set, choices, allowed, ptype, validate)
    return value


def _live(node):
    """The node's live parameters, {name: (on_set, choices, allowed, type, validate)};
    installs the validating on-set and the applying post-set callbacks on first use.
    """
    live = getattr(node, '_turbo_live', None)
    if live is None:
        live = node._turbo_live = {}

        def check(params):
            for p in params:
                spec = live.get(p.name)
                if spec is None:
                    continue
                if spec[1] and p.value not in spec[1]:
                    return SetParametersResult(
                        successful=False, reason='parameter %s: value %r not allowed '
                        '(allowed: %s)' % (p.name, p.value, spec[2]))
                why = spec[4](p.value) if spec[4] else None
                if why:
                    return SetParametersResult(
                        successful=False, reason='parameter %s: %s' % (p.name, why))
            return SetParametersResult(successful=True)

        def apply(params):
            for p in params:
                spec = live.get(p.name)
                if spec is not None:
                    value = p.value
                    if spec[3] == ParameterType.PARAMETER_DOUBLE:
                        value = float(value)
                    spec[0](value)
                    node.get_logger().info('parameter %s set to %r' % (p.name, value))

        node.add_on_set_parameters_callback(check)
        node.add_post_set_parameters_callback(apply)
    return live


def live_parameters(node):
    """Names of the node's parameters that take effect when set while running."""
    return sorted(getattr(node, '_turbo_live', {}))


class QuietEndpoints:
    """Node mixin: publishers and subscriptions without rclpy's default QoS event handlers.

    rclpy gives every endpoint two event handlers (incompatible QoS, incompatible type),
    and the executor adds each to its wait set on every pass: with the analyzer's 40
    publishers a ``spin_once`` cost 718 us, without them 137 us (measured with 40
    publishers and 10 subscriptions). A subscriber with a mismatched QoS still reports it
    on its own side. Pass ``event_callbacks`` explicitly to keep handlers on one endpoint.
    """

    def create_publisher(self, *args, **kwargs):
        from rclpy.event_handler import PublisherEventCallbacks
        kwargs.setdefault('event_callbacks',
                          PublisherEventCallbacks(use_default_callbacks=False))
        return super().create_publisher(*args, **kwargs)

    def create_subscription(self, *args, **kwargs):
        from rclpy.event_handler import SubscriptionEventCallbacks
        kwargs.setdefault('event_callbacks',
                          SubscriptionEventCallbacks(use_default_callbacks=False))
        return super().create_subscription(*args, **kwargs)


def node_list(text):
    """``'turbo_rig_analyzer, turbo_rig_recorder'`` -> list of node names."""
    return [n.strip().lstrip('/') for n in str(text).split(',') if n.strip()]


def subscribers(node, topic):
    """Names of the nodes subscribed to ``topic`` (from the ROS graph)."""
    return {i.node_name for i in node.get_subscriptions_info_by_topic(topic)}


def missing_subscribers(node, wanted, topics_=None):
    """Nodes of ``wanted`` with no subscription to any of ``topics_`` (default: every topic
    ``node`` publishes), and the (topic, node) subscriptions found, for a stability check.
    """
    if topics_ is None:
        topics_ = [t for t, _ in node.get_publisher_names_and_types_by_node(
            node.get_name(), node.get_namespace())]
    found = {(t, n) for t in topics_ for n in subscribers(node, t) if n in wanted}
    return [n for n in wanted if n not in {f[1] for f in found}], found


def unmatched(node, wanted, publishers):
    """What still keeps ``publishers`` from reaching the ``wanted`` nodes: a list of
    ``(topic, why)``, empty once every wanted node subscribes to every topic (from the ROS
    graph) and each publisher has matched as many readers as the graph lists (DDS matching
    runs after discovery: a reader the graph shows may not receive yet). With ``wanted``
    empty only the matching is checked.
    """
    out = []
    for pub in publishers:
        infos = node.get_subscriptions_info_by_topic(pub.topic_name)
        names = {i.node_name for i in infos}
        missing = [n for n in wanted if n not in names]
        if missing:
            out.append((pub.topic_name, 'no subscription of %s' % ', '.join(missing)))
        elif pub.get_subscription_count() < len(infos):
            out.append((pub.topic_name, '%d of %d subscriptions matched'
                        % (pub.get_subscription_count(), len(infos))))
    return out


def wait_matched(node, wanted, publishers, timeout):
    """Block until :func:`unmatched` is empty, at most ``timeout`` s (wall); returns what
    is still unmatched (empty = ready).
    """
    end = time.monotonic() + timeout
    left = unmatched(node, wanted, publishers)
    while left and time.monotonic() < end and node.context.ok():
        time.sleep(0.02)
        left = unmatched(node, wanted, publishers)
    return left


def flush_publishers(node, timeout=3.0):
    """Wait (up to ``timeout`` s in all) until the subscribers have acknowledged everything
    ``node`` published, so nothing is lost when the process exits and its publishers are
    destroyed (a recorder in another process may still be behind). False on a timeout.
    """
    from rclpy.duration import Duration
    if not node.context.ok():
        return False
    end = time.monotonic() + timeout
    for pub in list(node.publishers):
        left = end - time.monotonic()
        try:
            if left <= 0 or not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
                return False
        except Exception:           # shut down meanwhile
            return False
    return True


def take_waiting(sub, limit):
    """Up to ``limit`` messages waiting on subscription ``sub``, taken without the executor:
    [(message, info)] (message as bytes on a raw subscription; ``info`` holds the
    middleware's ``received_timestamp``). The executor's ``spin_once`` rebuilds its wait set
    for each message it hands to a callback (about 0.1 ms idle, 1.5 ms on a loaded
    machine); a direct take costs a few microseconds.
    """
    out = []
    with sub.handle:
        while len(out) < limit:
            got = sub.handle.take_message(sub.msg_type, sub.raw)
            if got is None:
                break
            out.append(got)
    return out


def set_sim_time(kwargs, default=True):
    """Add ``use_sim_time`` to the parameter overrides unless the caller set it."""
    overrides = list(kwargs.pop('parameter_overrides', []) or [])
    if not any(p.name == 'use_sim_time' for p in overrides):
        overrides.append(Parameter('use_sim_time', Parameter.Type.BOOL, default))
    kwargs['parameter_overrides'] = overrides
    return kwargs


def repo_config_dir():
    """``config/`` of the source tree, or ``share/turbo_rig/config`` of an install."""
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    cand = [os.path.join(here, 'config')]
    try:
        from ament_index_python.packages import get_package_share_directory
        cand.append(os.path.join(get_package_share_directory('turbo_rig'), 'config'))
    except Exception:
        pass
    cand.append(os.path.join(sys.prefix, 'share', 'turbo_rig', 'config'))
    for c in cand:
        if os.path.isdir(c):
            return c
    return cand[0]


def resolve_config(path, param='config', base=None):
    """Resolve a config path.

    Absolute paths and paths with a directory part are taken relative to the working
    directory; a bare file name is looked up in ``base`` (e.g. the rig file's folder), then in
    the package config dir, then in the working directory.
    """
    if not path:
        raise ParameterError('parameter %s' % param, 'empty', 'a YAML file path')
    path = os.path.expanduser(str(path))
    if os.path.isabs(path) or os.path.dirname(path):
        cands = [path]
    else:
        cands = ([os.path.join(base, path)] if base else []) + \
            [os.path.join(repo_config_dir(), path), path]
    for cand in cands:
        if os.path.isfile(cand):
            return os.path.abspath(cand)
    raise ParameterError('parameter %s' % param, 'file not found: %s' % path,
                         'a YAML file (a path, or a name in %s)' % repo_config_dir())


def _stopped(holder):
    """A stop signal came, or the context that was initialised has been shut down."""
    return bool(holder.get('stopping')) or (holder.get('initialised', False)
                                            and not rclpy.ok())


def _ignored(name, exc):
    if not isinstance(exc, RCLError):
        print('turbo-rig-%s: stopping; ignored: %s: %s' % (name, type(exc).__name__, exc),
              file=sys.stderr)


def run(node_factory, args=None, name='node', drain_on_signal=False):
    """The ROS 2 demo main(): init, build the node, spin, clean up, try_shutdown.

    ``node_factory()`` returns the node; the node may define ``finish()`` (called once on
    the way out: after the sweep ends, Ctrl-C or SIGTERM), ``done`` (spin stops when it
    becomes True) and ``poll()`` (called after every spin step, at least every 0.1 s of wall
    time) and ``exit_code`` (non-zero when the node failed). Ctrl-C and SIGTERM are a clean
    stop (exit code 0), also while the node is being built.
    Returns the process exit code.

    SIGINT and SIGTERM are handled in Python, in the main thread (rclpy's own handlers are
    not installed): the signal raises KeyboardInterrupt between two spin steps, the context
    is shut down there, then the node is finished and destroyed; later signals are ignored
    while it finishes. rclpy's C++ handler shuts the context down from a thread of its own,
    which could race with the node's construction or the executor's first pass (a sweep was
    seen to die of SIGSEGV on a SIGINT right after its start-up line).

    ``drain_on_signal`` (the recorder): the first SIGINT / SIGTERM sets
    ``node.stop_requested`` instead, so the node can take what DDS already delivered to it
    and end by ``done``; a second signal stops at once.
    """
    from rclpy.signals import SignalHandlerOptions
    holder = {}

    def on_signal(signum, frame):
        if holder.get('stopping'):
            return                  # already stopping: finish() runs to its end
        n = holder.get('node')
        if drain_on_signal and n is not None and not getattr(n, 'stop_requested', False):
            n.stop_requested = True
            return
        holder['stopping'] = True
        raise KeyboardInterrupt
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, on_signal)
        signal.signal(signal.SIGTERM, on_signal)
    if stop_signals.requested():
        # stopped while the process was still importing (turbo_rig.ros.node): a clean stop
        print('turbo-rig-%s: stopped before it started' % name, file=sys.stderr)
        return 0
    node = None
    code = 0
    executor = None
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        holder['initialised'] = True
        executor = SingleThreadedExecutor()
        node = node_factory()
        holder['node'] = node
        executor.add_node(node)
        poll = getattr(node, 'poll', None)
        # the flag as well as the exception: a KeyboardInterrupt raised inside a callback
        # from C (llvmlite loading numba's cache while the node is built) is printed and
        # swallowed there, and the node would otherwise run on with its signals ignored
        while rclpy.ok() and not getattr(node, 'done', False) and not holder.get('stopping'):
            try:
                executor.spin_once(timeout_sec=0.1)
                if poll is not None:
                    poll()
            except Exception as exc:
                if not _stopped(holder):
                    raise
                # a stop signal, or the context shut down by another thread, under a wait
                # or a callback: a clean stop. rclpy's C++ layer can then fail in ways of
                # its own (a signal that lands while pybind11 converts an argument becomes
                # "Unable to convert call argument '0' to Python object"): said on stderr,
                # not an exit code
                _ignored(name, exc)
                break
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ConfigError as exc:
        print('turbo-rig-%s: %s' % (name, exc), file=sys.stderr)
        code = 2
    except Exception as exc:
        if not _stopped(holder):
            raise                   # e.g. bad --ros-args: rclpy.init's own error, exit 1
        _ignored(name, exc)         # stopped while the node was being built: clean too
    finally:
        if holder.get('stopping'):
            # as rclpy's handler did, but here in the main thread: the context goes down
            # first, so finish() does not wait for acknowledgements from peers that are
            # stopping too
            rclpy.try_shutdown()
        if node is not None:
            try:
                if hasattr(node, 'finish'):
                    node.finish()
                # a node that failed (not a clean end nor a stop) says so in its exit code
                code = code or int(getattr(node, 'exit_code', 0) or 0)
            finally:
                if executor is not None:
                    executor.shutdown(timeout_sec=1.0)
                node.destroy_node()
        rclpy.try_shutdown()
    return code
