#!/usr/bin/env python3
"""Start a node executable N times and stop it with SIGINT / SIGTERM (alternating) at delays
spread over [0, SPAN] s after the start; print every run that did not exit 0 within 20 s.

    .venv/bin/python scripts/signal_stop_loop.py sweep 20 2.0

Uses the ament layout in the venv (``lib/turbo_rig/<node>``, ``share/turbo_rig/config``)
and DDS on loopback with a domain of its own. A signal in the first 0.2-0.3 s (Python still
importing) ends the process the default way (exit status -2 or -15; docs/reliability.md).
"""
import argparse
import os
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('node', choices=['sweep', 'simulator', 'analyzer', 'recorder'])
    ap.add_argument('n', type=int)
    ap.add_argument('span', type=float, help='the latest signal, s after the start')
    ap.add_argument('--domain', default='64')
    a = ap.parse_args()
    exe = os.path.join(sys.prefix, 'lib', 'turbo_rig', a.node)
    rig = os.path.join(sys.prefix, 'share', 'turbo_rig', 'config', 'rig.yaml')
    xml = os.path.join(ROOT, 'config', 'fastdds_localhost.xml')
    env = dict(os.environ, ROS_DOMAIN_ID=a.domain, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               FASTDDS_DEFAULT_PROFILES_FILE=xml, FASTRTPS_DEFAULT_PROFILES_FILE=xml)
    bad = 0
    for k in range(a.n):
        p = subprocess.Popen([exe, '--ros-args', '--params-file', rig], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             start_new_session=True, cwd='/')
        delay = a.span * k / max(1, a.n - 1)
        time.sleep(delay)
        sig = signal.SIGINT if k % 2 == 0 else signal.SIGTERM
        os.killpg(p.pid, sig)
        try:
            out, _ = p.communicate(timeout=20)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            out, _ = p.communicate()
            rc = 'none (did not exit within 20 s)'
        if rc != 0:
            bad += 1
            print('run %d: %s after %.2f s: exit %s\n%s'
                  % (k, signal.Signals(sig).name, delay, rc, out[-400:]))
    print('%s: %d of %d runs did not exit 0' % (a.node, bad, a.n))
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
