"""``common.run``: an error raised by rclpy after a stop signal has shut ROS down is a clean
stop (said on stderr, exit code 0); the same error while ROS runs is a failure. A stop
signal is taken in the main thread, also when its KeyboardInterrupt is swallowed while the
node is built, and a second one is ignored while the node finishes.

Seen once in a rig run: the sweep exited 1 with a pybind11 "Unable to convert call
argument" while the rig stopped it with SIGINT after the recorder had been killed.
"""
import os
import subprocess
import sys

import pytest

pytest.importorskip('rclpy')

NODE = r'''
import sys
import rclpy
from rclpy.node import Node
from turbo_rig.ros.common import run


class Probe(Node):
    def __init__(self):
        super().__init__('run_stop_probe')
        self.k = 0

    def poll(self):
        self.k += 1
        if self.k == 3:
            if sys.argv[1] == 'after_stop':
                rclpy.shutdown()          # what the signal handler does on SIGINT
            raise RuntimeError('Unable to convert call argument 0 to Python object')


sys.exit(run(lambda: Probe(), None, 'probe'))
'''


def _run(mode):
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get('ROS_DOMAIN_ID', '0'))
    return subprocess.run([sys.executable, '-c', NODE, mode], capture_output=True, text=True,
                          timeout=60, env=env)


def test_an_error_after_the_stop_is_a_clean_stop():
    p = _run('after_stop')
    assert p.returncode == 0, p.stderr
    assert 'turbo-rig-probe: stopping; ignored: RuntimeError: Unable to convert' in p.stderr


def test_the_same_error_while_running_fails():
    p = _run('running')
    assert p.returncode == 1
    assert 'Traceback' in p.stderr and 'Unable to convert' in p.stderr


SIGNALLED = r'''
import os
import signal
import sys
import time
import rclpy
from rclpy.node import Node
from turbo_rig.ros.common import run


class Probe(Node):
    """Signals itself while being built, from inside a try that swallows the interrupt, as a
    callback from C does (llvmlite loading numba's cache), then again while finishing.
    """

    def __init__(self):
        super().__init__('run_signal_probe')
        try:
            os.kill(os.getpid(), getattr(signal, sys.argv[1]))
            time.sleep(1.0)
        except KeyboardInterrupt:
            print('swallowed', flush=True)

    def finish(self):
        os.kill(os.getpid(), signal.SIGTERM)     # a rig escalating: ignored while stopping
        time.sleep(0.2)
        print('finished, context ok: %s' % rclpy.ok(), flush=True)


sys.exit(run(lambda: Probe(), None, 'probe'))
'''


@pytest.mark.parametrize('sig', ['SIGINT', 'SIGTERM'])
def test_a_signal_swallowed_while_the_node_is_built_still_stops_it_cleanly(sig):
    """The handler's flag ends the spin even when its KeyboardInterrupt never arrives; the
    context is already down when the node finishes; a second signal is ignored: exit 0.
    Without the flag the node spins until the timeout (mutation tried). It stops in about
    1.5 s; 30 s is for a loaded machine.
    """
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get('ROS_DOMAIN_ID', '0'))
    p = subprocess.run([sys.executable, '-c', SIGNALLED, sig], capture_output=True,
                       text=True, timeout=30, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.split() == ['swallowed', 'finished,', 'context', 'ok:', 'False']


def test_rclpy_init_failing_on_bad_ros_arguments_is_a_failure():
    """A params file that does not exist: rclpy.init's error, exit 1 (not a quiet 0: the
    context was never up, so this is no stop).
    """
    code = ('import sys\nfrom rclpy.node import Node\nfrom turbo_rig.ros.common import run\n'
            'sys.exit(run(lambda: Node("bad_args_probe"), sys.argv, "probe"))\n')
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get('ROS_DOMAIN_ID', '0'))
    p = subprocess.run([sys.executable, '-c', code, '--ros-args', '--params-file',
                        '/nonexistent/params.yaml'], capture_output=True, text=True,
                       timeout=60, env=env)
    assert p.returncode == 1, p.stdout + p.stderr
    assert "Couldn't parse params file" in p.stderr


EARLY = r'''
import os
import signal
import sys
from turbo_rig.ros import stop_signals
stop_signals.catch_early()                  # what turbo_rig.ros.node does first
os.kill(os.getpid(), getattr(signal, sys.argv[1]))   # a stop while the node still imports
from turbo_rig.ros.sweep_node import main   # noqa: E402
sys.exit(main())
'''


@pytest.mark.parametrize('sig', ['SIGINT', 'SIGTERM'])
def test_a_stop_signal_while_the_node_imports_is_a_clean_stop(sig):
    """Noted by the launcher's early handler, it ends the node at the start of run(): exit
    0 (without the early handler, SIGINT there is a traceback and exit -2, SIGTERM -15).
    """
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get('ROS_DOMAIN_ID', '0'))
    p = subprocess.run([sys.executable, '-c', EARLY, sig], capture_output=True, text=True,
                       timeout=60, env=env)
    assert p.returncode == 0, p.stdout + p.stderr
    assert 'turbo-rig-sweep: stopped before it started' in p.stderr


def test_the_launcher_refuses_an_unknown_node():
    p = subprocess.run([sys.executable, '-m', 'turbo_rig.ros.node', 'no_such_node'],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert 'usage: python -m turbo_rig.ros.node {sweep,simulator,analyzer,recorder,player}' \
        in p.stderr
