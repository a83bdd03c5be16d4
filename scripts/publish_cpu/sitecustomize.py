"""Per-topic CPU of ``Publisher.publish`` in every rig node (a measuring aid, not imported
by turbo_rig).

Put this directory first on PYTHONPATH of a rig run; each node process then times every
publish with its thread's CPU clock and writes, at exit, one report per node into
$PUBLISH_CPU_DIR (default /tmp/publish_cpu)::

    PYTHONPATH=scripts/publish_cpu .venv/bin/python bench/bench_rig.py --duration 4 \
        --reduction 2
    cat /tmp/publish_cpu/*.txt

Only processes started as ``python -m turbo_rig.ros.node NAME`` are instrumented;
``PUBLISH_CPU_TOP`` (default 8) topics per node are listed, the costliest first.
"""
import atexit
import os
import sys
import time

_argv = list(getattr(sys, 'orig_argv', sys.argv))
if 'turbo_rig.ros.node' in _argv:
    import rclpy.publisher

    _node = _argv[_argv.index('turbo_rig.ros.node') + 1] \
        if _argv.index('turbo_rig.ros.node') + 1 < len(_argv) else 'node'
    _original = rclpy.publisher.Publisher.publish
    _stats = {}

    def _timed_publish(self, msg):
        t0 = time.thread_time_ns()
        try:
            return _original(self, msg)
        finally:
            s = _stats.setdefault(self.topic_name, [0, 0])
            s[0] += 1
            s[1] += time.thread_time_ns() - t0

    rclpy.publisher.Publisher.publish = _timed_publish

    def _report():
        out = os.environ.get('PUBLISH_CPU_DIR', '/tmp/publish_cpu')
        os.makedirs(out, exist_ok=True)
        n = sum(s[0] for s in _stats.values())
        ns = sum(s[1] for s in _stats.values())
        lines = ['%s: %d publishes, %.3f s thread CPU, %.1f us each'
                 % (_node, n, ns / 1e9, ns / 1e3 / max(n, 1))]
        top = int(os.environ.get('PUBLISH_CPU_TOP', '8'))
        for topic, (k, t) in sorted(_stats.items(), key=lambda kv: -kv[1][1])[:top]:
            lines.append('  %-48s %6d  %7.1f us' % (topic, k, t / 1e3 / k))
        with open(os.path.join(out, '%s_%d.txt' % (_node, os.getpid())), 'w') as f:
            f.write('\n'.join(lines) + '\n')

    atexit.register(_report)
