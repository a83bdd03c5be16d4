"""The lean MCAP writer (turbo_rig.ros.mcap_writer) against the mcap library's own writer and
the MCAP specification's indexes, read back by the mcap library's readers.
"""
import io
import zlib

import pytest

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.reader import NonSeekingReader, SeekingReader
from mcap.records import Chunk, Message, MessageIndex
from mcap.stream_reader import get_chunk_data_stream
from mcap.writer import CompressionType, Writer

from turbo_rig.ros.mcap_writer import McapWriter

TOPICS = ['/a', '/b/keyphasor', '/c/late']


def _script(writer, n=3000):
    """The same calls on either writer: schemas and channels registered between messages
    (one channel only after many chunks), sizes from 0 to 300 bytes, metadata and
    attachments in between. Returns the messages written, in order.
    """
    written = []
    s1 = writer.register_schema('pkg/msg/A', 'ros2msg', b'float64 x\n')
    s2 = writer.register_schema('pkg/msg/B', 'ros2msg', b'string s\n')
    ch = {TOPICS[0]: writer.register_channel(TOPICS[0], 'cdr', s1, {'k': 'v'}),
          TOPICS[1]: writer.register_channel(TOPICS[1], 'cdr', s2)}
    writer.add_metadata('start', {'a': '1'})
    for i in range(n):
        if i == 2000:
            ch[TOPICS[2]] = writer.register_channel(TOPICS[2], 'cdr', s1, {})
            writer.add_attachment(create_time=5, log_time=6, name='c.yaml',
                                  media_type='application/yaml', data=b'x: 1\n')
        topic = TOPICS[i % 3] if i >= 2000 else TOPICS[i % 2]
        data = bytes((i * 7 + k) % 256 for k in range(i % 301))
        # log times not monotonic within a topic: indexes must not assume order
        log_time = 10 ** 9 + 1000 * i + (37 * i) % 5000
        writer.add_message(ch[topic], log_time, data, log_time + 3, sequence=i)
        written.append((topic, log_time, log_time + 3, i, data))
    writer.add_metadata('end', {'b': '2'})
    return written


def _write(kind, compression='zstd', chunk_size=4096):
    buf = io.BytesIO()
    if kind == 'lean':
        w = McapWriter(buf, chunk_size=chunk_size, compression=compression)
    else:
        w = Writer(buf, chunk_size=chunk_size, compression={
            'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
            'none': CompressionType.NONE}[compression])
    w.start(profile='ros2', library='test')
    written = _script(w)
    w.finish()
    return buf.getvalue(), written


def _messages(reader):
    return [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
            for _, c, m in reader.iter_messages(log_time_order=False)]


@pytest.mark.parametrize('compression', ['zstd', 'lz4', 'none'])
def test_reads_back_as_the_mcap_writers_file(compression):
    """Every message (topic, times, sequence, bytes), schema, channel, metadata and
    attachment as written, read back by the seeking (summary and chunk indexes) and the
    streaming reader, and the same as what mcap's own writer's file reads back as.
    """
    data, written = _write('lean', compression)
    ref, _ = _write('mcap', compression)
    for reader_cls in (SeekingReader, NonSeekingReader):
        got = _messages(reader_cls(io.BytesIO(data), validate_crcs=True))
        assert got == written
        assert got == _messages(reader_cls(io.BytesIO(ref), validate_crcs=True))
    lean, mc = SeekingReader(io.BytesIO(data)), SeekingReader(io.BytesIO(ref))
    a, b = lean.get_summary(), mc.get_summary()
    assert {k: (c.topic, c.schema_id, c.metadata) for k, c in a.channels.items()} == \
        {k: (c.topic, c.schema_id, c.metadata) for k, c in b.channels.items()}
    assert {k: (s.name, s.data) for k, s in a.schemas.items()} == \
        {k: (s.name, s.data) for k, s in b.schemas.items()}
    sa, sb = a.statistics, b.statistics
    for field in ('message_count', 'schema_count', 'channel_count', 'attachment_count',
                  'metadata_count', 'message_start_time', 'message_end_time',
                  'channel_message_counts'):
        assert getattr(sa, field) == getattr(sb, field), field
    assert sa.message_count == len(written) and sa.chunk_count == len(a.chunk_indexes) > 10
    assert [(m.name, m.metadata) for m in lean.iter_metadata()] == \
        [(m.name, m.metadata) for m in mc.iter_metadata()]
    assert [(x.name, x.data, x.log_time) for x in lean.iter_attachments()] == \
        [(x.name, x.data, x.log_time) for x in mc.iter_attachments()]
    assert lean.get_header().profile == 'ros2'


def test_chunk_and_message_indexes_point_at_their_messages():
    """The specification's indexes, checked record by record: each chunk index gives the
    chunk's offset, length, time span and sizes, and each message index entry
    (log time, offset into the uncompressed chunk) lands on a message of its channel with
    that log time; every message is indexed once.
    """
    data, written = _write('lean', 'zstd')
    summary = SeekingReader(io.BytesIO(data)).get_summary()
    seen = []
    for ci in summary.chunk_indexes:
        stream = ReadDataStream(io.BytesIO(data[ci.chunk_start_offset:
                                                ci.chunk_start_offset + ci.chunk_length]))
        assert stream.read1() == Opcode.CHUNK
        chunk = Chunk.read(ReadDataStream(io.BytesIO(stream.read(stream.read8()))))
        assert (chunk.message_start_time, chunk.message_end_time) == \
            (ci.message_start_time, ci.message_end_time)
        assert ci.compressed_size == len(chunk.data)
        assert ci.uncompressed_size == chunk.uncompressed_size
        records = get_chunk_data_stream(chunk, validate_crc=True)[0]
        raw = records.read(chunk.uncompressed_size)
        assert zlib.crc32(raw) == chunk.uncompressed_crc
        times, index_bytes = [], 0
        end = ci.chunk_start_offset + ci.chunk_length
        assert min(ci.message_index_offsets.values()) == end
        for channel_id, off in ci.message_index_offsets.items():
            s = ReadDataStream(io.BytesIO(data[off:]))
            assert s.read1() == Opcode.MESSAGE_INDEX
            n = s.read8()
            index_bytes += 9 + n
            mi = MessageIndex.read(ReadDataStream(io.BytesIO(s.read(n))))
            assert mi.channel_id == channel_id
            for log_time, offset in mi.records:
                r = ReadDataStream(io.BytesIO(raw[offset:]))
                assert r.read1() == Opcode.MESSAGE
                n = r.read8()
                msg = Message.read(ReadDataStream(io.BytesIO(r.read(n))), n)
                assert (msg.channel_id, msg.log_time) == (channel_id, log_time)
                seen.append(msg.sequence)
                times.append(log_time)
        assert (min(times), max(times)) == (ci.message_start_time, ci.message_end_time)
        # the message indexes follow the chunk, back to back, and nothing else does
        assert index_bytes == ci.message_index_length
    assert sorted(seen) == [w[3] for w in written]


def test_a_file_cut_before_its_summary_keeps_every_written_chunk():
    """A writer that dies after ``flush`` (as the recorder's periodic flush does): the
    streaming reader reads every message of the chunks written so far, schemas and the
    late channel included.
    """
    buf = io.BytesIO()
    w = McapWriter(buf, chunk_size=1 << 20)
    w.start()
    written = _script(w, n=2500)
    w.flush()
    w.add_message(1, 1, b'lost: still in the open chunk', 1)
    cut = buf.getvalue()
    got = []
    try:
        for _, c, m in NonSeekingReader(io.BytesIO(cut)).iter_messages(
                log_time_order=False):
            got.append((c.topic, m.log_time, m.publish_time, m.sequence, m.data))
    except Exception:       # the end of a truncated file
        pass
    assert got == written


def test_bad_input_is_refused_in_one_line():
    with pytest.raises(ValueError, match='compression'):
        McapWriter(io.BytesIO(), compression='brotli')
    w = McapWriter(io.BytesIO())
    w.start()
    with pytest.raises(ValueError, match='channel 7 is not registered'):
        w.add_message(7, 1, b'', 1)


def test_a_chunk_that_does_not_compress_is_stored_as_it_is():
    """Random bytes do not get smaller: that chunk is written without compression (an
    MCAP checker warns about a compressed chunk that is not smaller), the others with zstd,
    and every message reads back.
    """
    import os
    buf = io.BytesIO()
    w = McapWriter(buf, chunk_size=1000)
    w.start()
    ch = w.register_channel('/x', 'cdr', w.register_schema('s', 'ros2msg', b''))
    noise, zeros = os.urandom(3000), bytes(3000)
    for i, data in enumerate((noise, zeros)):
        w.add_message(ch, 10 + i, data, 10 + i)
    w.finish()
    r = SeekingReader(io.BytesIO(buf.getvalue()), validate_crcs=True)
    assert [ci.compression for ci in r.get_summary().chunk_indexes] == ['', 'zstd']
    assert [m.data for _, _, m in r.iter_messages()] == [noise, zeros]
    assert [m.data for _, _, m in NonSeekingReader(io.BytesIO(buf.getvalue()),
                                                   validate_crcs=True).iter_messages()] == \
        [noise, zeros]
