"""Stop signals that arrive while a node process is still importing (no rclpy here).

Importing a node module (rclpy, numpy, numba, the message packages) takes about 0.3 s.
A SIGINT in that time would end the process with a traceback (exit status -2) and a
SIGTERM would kill it (-15); a rig stopped at that moment then reports a node that did not
end cleanly. The node launchers (:mod:`turbo_rig.ros.node`) call :func:`catch_early` before
they import the node, and :func:`turbo_rig.ros.common.run` ends at once with exit status 0
when :func:`requested` says a stop came, after it has installed its own handlers.
"""
import signal

_received = []


def _note(signum, frame):
    _received.append(signum)


def catch_early():
    """From now on, note SIGINT and SIGTERM instead of dying of them (main thread only)."""
    signal.signal(signal.SIGINT, _note)
    signal.signal(signal.SIGTERM, _note)


def requested():
    """True when a stop signal was noted by :func:`catch_early`'s handler."""
    return bool(_received)
