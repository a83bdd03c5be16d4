"""``common.run``: an error raised by rclpy after a stop signal has shut ROS down is a clean
stop (said on stderr, exit code 0); the same error while ROS runs is a failure.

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
