"""
CPU per recorded message of the recorder's bag writer, against the mcap library's writer.

Run: .venv/bin/python bench/bench_bag_writer.py [--messages 40000]
The rig's message mix at 30,000 rpm (per simulated second about 4,000 keyphasor and orbit
messages, 1,800 analysis results, 50 waveform blocks): each message is trimmed to its exact
CDR length and appended to a zstd-chunked MCAP in a temporary directory. Printed: CPU per
message of ``BagWriter.write`` (trim, lock, lean writer), of the lean writer alone, and of
``mcap.writer.Writer.add_message`` on the same bytes in the same run (the baseline), and
their ratio.
"""
import argparse
import io
import os
import tempfile
import time

import numpy as np

from mcap.writer import CompressionType, Writer

from turbo_rig.ros import cdr
from turbo_rig.ros.bag import BagWriter
from turbo_rig.ros.mcap_writer import McapWriter


def mix():
    """(topic, type, bytes, share) of the rig's messages."""
    rng = np.random.default_rng(0)
    return [
        ('/rig/turbine/journal/keyphasor', 'geometry_msgs/msg/PointStamped',
         cdr.point_stamped(1, 2, 'turbine_housing', 1e-6, 2e-6), 2000),
        ('/rig/turbine/journal/orbit', 'geometry_msgs/msg/PolygonStamped',
         cdr.polygon_stamped(1, 2, 'turbine_housing', rng.normal(size=(41, 2))), 2000),
        ('/rig/analysis/turbine/journal/sync_amplitude', 'std_msgs/msg/Float64',
         cdr.float64(1e-6), 1800),
        ('/rig/waveform', 'std_msgs/msg/Float64MultiArray',
         cdr.float64_multi_array([('samples@20000Hz', 401, 401 * 30), ('channels', 30, 30)],
                                 rng.normal(size=401 * 30)), 50),
    ]


def cpu_per_message(fn, messages):
    t0 = time.process_time()
    fn()
    return (time.process_time() - t0) / messages * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument('--messages', type=int, default=40000)
    args = ap.parse_args()
    kinds = mix()
    total = sum(k[3] for k in kinds)
    order = [k for k in kinds for _ in range(max(1, round(args.messages * k[3] / total)))]
    np.random.default_rng(1).shuffle(order)
    n = len(order)

    def bag_writer():
        with tempfile.TemporaryDirectory() as d:
            bw = BagWriter(os.path.join(d, 'bench'))
            for topic, msgtype, _, _ in kinds:
                bw.add_topic(topic, msgtype)
            for i, (topic, _, data, _) in enumerate(order):
                bw.write(topic, data, 1000 + i)
            bw.close()

    def writer(lean, comp='zstd'):
        def run():
            buf = io.BytesIO()
            w = McapWriter(buf, compression=comp) if lean else Writer(
                buf, chunk_size=128 * 1024, compression={
                    'zstd': CompressionType.ZSTD, 'none': CompressionType.NONE}[comp])
            w.start()
            s = w.register_schema('s', 'ros2msg', b'')
            ch = {k[0]: w.register_channel(k[0], 'cdr', s) for k in kinds}
            for i, (topic, _, data, _) in enumerate(order):
                w.add_message(ch[topic], 1000 + i, data, 1000 + i, i)
            w.finish()
        return run

    rows = []
    for _ in range(3):      # best of three: the machine is shared
        rows.append((cpu_per_message(bag_writer, n), cpu_per_message(writer(True), n),
                     cpu_per_message(writer(False), n),
                     cpu_per_message(writer(True, 'none'), n),
                     cpu_per_message(writer(False, 'none'), n)))
    bag, lean, base, lean_raw, base_raw = (min(r[k] for r in rows) for k in range(5))
    print('%d messages in the rig mix (keyphasor, orbit, analysis result, waveform block), '
          'zstd chunks of 128 kB, best of 3' % n)
    print('  BagWriter.write (trim + lock + lean writer)  %6.2f us per message' % bag)
    print('  lean McapWriter.add_message alone            %6.2f us per message' % lean)
    print('  baseline mcap.writer.Writer.add_message      %6.2f us per message' % base)
    print('  without compression: lean %.2f, baseline %.2f us per message (%.2fx); zstd '
          'itself about %.2f us per message, mostly the waveform blocks'
          % (lean_raw, base_raw, base_raw / lean_raw, lean - lean_raw))
    print('  lean writer / baseline: %.2fx faster; at 7,000 messages per simulated second '
          'the BagWriter costs %.3f CPU-s per simulated s' % (base / lean, bag * 7000e-6))


if __name__ == '__main__':
    main()
