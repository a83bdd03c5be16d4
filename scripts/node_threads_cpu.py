"""CPU of every thread of the running rig's node processes over a few seconds (Linux /proc).

Run while a rig runs, e.g. 5 s after ``bench/bench_rig.py --duration 8`` has started its
simulator::

    .venv/bin/python scripts/node_threads_cpu.py 5 simulator analyzer recorder sweep

Prints per node its CPU seconds in the interval, split by thread: ``main`` (the node's
main thread: its executor, and all of the analyzer's and the recorder's work), other Python
threads as ``python:TID`` (the simulator's integrating thread and its publish thread: the
integration is the larger), the Fast DDS threads (``dds.shm.*``: shared-memory reception,
``dds.ev.*``: events) and rerun's (``ChunkBatcher``, ``file_writer``). py-spy does not see
the native threads.
"""
import os
import subprocess
import sys
import time


def snapshot(pid):
    """{tid: (thread name, CPU seconds)} of process ``pid``."""
    out = {}
    tick = os.sysconf('SC_CLK_TCK')
    for tid in os.listdir('/proc/%d/task' % pid):
        try:
            with open('/proc/%d/task/%s/stat' % (pid, tid)) as f:
                stat = f.read()
            with open('/proc/%d/task/%s/comm' % (pid, tid)) as f:
                name = f.read().strip()
        except OSError:
            continue
        fields = stat[stat.rindex(')') + 2:].split()
        out[tid] = (name, (int(fields[11]) + int(fields[12])) / tick)
    return out


def node_pid(name):
    res = subprocess.run(['pgrep', '-f', 'turbo_rig.ros.node %s' % name],
                         capture_output=True, text=True)
    pids = res.stdout.split()
    if not pids:
        sys.exit('no running node %r (started as python -m turbo_rig.ros.node %s)'
                 % (name, name))
    return int(pids[0])


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    span, names = float(sys.argv[1]), sys.argv[2:]
    pids = {n: node_pid(n) for n in names}
    before = {n: snapshot(p) for n, p in pids.items()}
    time.sleep(span)
    after = {n: snapshot(p) for n, p in pids.items()}
    for n, pid in pids.items():
        per = {}
        for tid, (name, cpu) in after[n].items():
            key = 'main' if tid == str(pid) else \
                ('python:%s' % tid if name == 'python' else name)
            per[key] = per.get(key, 0.0) + cpu - before[n].get(tid, (name, 0.0))[1]
        rows = sorted(per.items(), key=lambda kv: -kv[1])
        print('%-10s %.2f CPU-s in %.1f s: %s' % (n, sum(per.values()), span, ', '.join(
            '%s %.2f' % kv for kv in rows if kv[1] >= 0.005)))


if __name__ == '__main__':
    main()
