"""A lean chunked MCAP writer: the records of ``mcap.writer.Writer``, messages packed at once.

``mcap.writer.Writer.add_message`` builds a ``Message`` record object and writes it field by
field. Here a message is one ``struct.pack`` into the open chunk's buffer and two numbers in
its channel's index. Measured (``bench/bench_bag_writer.py``, the rig's message mix, 128 kB
zstd chunks): 3.3 us per message against 6.8 us for ``mcap.writer.Writer``; with the flat
CDR length walker of :mod:`turbo_rig.ros.msgdefs`, the recorder's ``BagWriter.write`` of a
keyphasor or orbit message went from 24 to 5.5 us.

Everything else (header, schemas, channels, metadata, attachments, chunk and message indexes,
statistics, summary offsets, footer) is written with the public record classes of
``mcap.records``, as ``mcap.writer.Writer`` writes them. Differences, both allowed by the
MCAP specification and read by every reader the tests run (the mcap library's, rosbags,
mcap_ros2, ``rerun mcap check``, ``pymcap-cli doctor``):

* schema and channel records go to the data section at once, outside any chunk, so a
  channel registered late survives a writer killed before its next chunk is out; they are
  repeated in the summary;
* zstd at level 1 instead of 3 (:data:`ZSTD_LEVEL`), and a chunk that does not get smaller
  is stored uncompressed;
* no data-section CRC (``DataEnd`` 0: "not computed", as ``mcap.writer.Writer`` by default).

Chunks carry their uncompressed CRC, and the summary its CRC, as ``mcap.writer.Writer`` does.
"""
import struct
import sys
import zlib
from array import array

from mcap.data_stream import RecordBuilder
from mcap.records import (Attachment, AttachmentIndex, Channel, Chunk, ChunkIndex, DataEnd,
                          Footer, Header, Metadata, MetadataIndex, Schema, Statistics,
                          SummaryOffset)
from mcap.opcode import Opcode

MAGIC = b'\x89MCAP0\r\n'
# opcode, record length, channel id, sequence, log time, publish time; the data follows
_MESSAGE = struct.Struct('<BQHIQQ')
_MESSAGE_FIXED = 2 + 4 + 8 + 8
_INDEX_HEAD = struct.Struct('<BQHI')        # opcode, length, channel id, bytes of the pairs
_U64_MAX = 2 ** 64 - 1
ZSTD_LEVEL = 1
# an array('Q') is the MCAP's little-endian uint64s as it is (x86-64, arm64)
_NATIVE_U64 = sys.byteorder == 'little' and array('Q').itemsize == 8


def _compressor(name):
    """(name written in the chunk, function bytes -> bytes) of a chunk compression."""
    if name == 'zstd':
        import zstandard
        # level 1, not the library's 3: on a rig bag 1.75x faster for a 2 % larger file
        # (ratio 0.597 against 0.586, 320 against 183 MB/s, measured on a bench_rig bag)
        return 'zstd', zstandard.ZstdCompressor(level=ZSTD_LEVEL).compress
    if name == 'lz4':
        import lz4.frame
        return 'lz4', lz4.frame.compress
    if name == 'none':
        return '', None
    raise ValueError('compression: %r is not one of zstd, lz4, none' % (name,))


class McapWriter:
    """Write an indexed, chunked MCAP file to a binary ``stream`` (its ``write`` and
    ``tell``); times in nanoseconds. Not thread-safe: the caller holds its own lock.
    """

    def __init__(self, stream, chunk_size=128 * 1024, compression='zstd'):
        self._stream = stream
        self.chunk_size = int(chunk_size)
        self._compression, self._compress = _compressor(compression)
        self._schemas = []
        self._channels = []
        self._chunk_indexes = []
        self._attachment_indexes = []
        self._metadata_indexes = []
        self._counts = {}               # channel id -> messages in the chunks written
        self._reset_chunk()

    def _reset_chunk(self):
        self._chunk = bytearray()
        self._index = {}                # channel id -> array of (log time, offset) pairs
        self._c_first = _U64_MAX
        self._c_last = 0

    def _write(self, record):
        builder = RecordBuilder()
        record.write(builder)
        data = builder.end()
        offset = self._stream.tell()
        self._stream.write(data)
        return offset, len(data)

    # ------------------------------------------------------------------ records
    def start(self, profile='', library='turbo_rig'):
        self._stream.write(MAGIC)
        self._write(Header(profile=profile, library=library))

    def register_schema(self, name, encoding, data):
        """Write a schema record; returns its id (1, 2, ...)."""
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding,
                        data=bytes(data))
        self._schemas.append(schema)
        self._write(schema)
        return schema.id

    def register_channel(self, topic, message_encoding, schema_id, metadata=None):
        """Write a channel record; returns its id (1, 2, ...)."""
        channel = Channel(id=len(self._channels) + 1, topic=topic,
                          message_encoding=message_encoding, schema_id=int(schema_id),
                          metadata=dict(metadata or {}))
        self._channels.append(channel)
        self._counts[channel.id] = 0
        self._write(channel)
        return channel.id

    def add_message(self, channel_id, log_time, data, publish_time, sequence=0):
        """Append one message (``data`` bytes) to the open chunk; the chunk is written out
        once it holds more than ``chunk_size`` bytes.
        """
        buf = self._chunk
        index = self._index.get(channel_id)
        if index is None:
            if channel_id not in self._counts:
                raise ValueError('channel %r is not registered' % (channel_id,))
            index = self._index[channel_id] = array('Q')
        index.append(log_time)
        index.append(len(buf))
        buf += _MESSAGE.pack(Opcode.MESSAGE, _MESSAGE_FIXED + len(data), channel_id,
                             sequence & 0xFFFFFFFF, log_time, publish_time)
        buf += data
        if log_time < self._c_first:
            self._c_first = log_time
        if log_time > self._c_last:
            self._c_last = log_time
        if len(buf) > self.chunk_size:
            self._finish_chunk()

    def add_metadata(self, name, data):
        """Write a metadata record (string keys and values) at once."""
        offset, length = self._write(Metadata(name=name, metadata=dict(data)))
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))

    def add_attachment(self, create_time, log_time, name, media_type, data):
        """Write an attachment record at once."""
        data = bytes(data)
        offset, length = self._write(Attachment(
            create_time=int(create_time), log_time=int(log_time), name=name,
            media_type=media_type, data=data))
        self._attachment_indexes.append(AttachmentIndex(
            offset=offset, length=length, create_time=int(create_time),
            log_time=int(log_time), data_size=len(data), name=name, media_type=media_type))

    # ------------------------------------------------------------------ chunks
    def _finish_chunk(self):
        if not self._index:
            return
        records = bytes(self._chunk)
        data, compression = records, ''
        if self._compress:
            packed = self._compress(records)
            if len(packed) < len(records):      # else stored as it is (checkers flag it)
                data, compression = packed, self._compression
        chunk_start = self._stream.tell()
        _, chunk_length = self._write(Chunk(
            message_start_time=self._c_first, message_end_time=self._c_last,
            uncompressed_size=len(records), uncompressed_crc=zlib.crc32(records),
            compression=compression, data=data))
        index_start = self._stream.tell()
        offsets, parts, pos = {}, [], index_start
        for channel_id, pairs in self._index.items():
            body = pairs.tobytes() if _NATIVE_U64 else struct.pack('<%dQ' % len(pairs), *pairs)
            head = _INDEX_HEAD.pack(Opcode.MESSAGE_INDEX, 2 + 4 + len(body), channel_id,
                                    len(body))
            offsets[channel_id] = pos
            parts += (head, body)
            pos += len(head) + len(body)
            self._counts[channel_id] += len(pairs) // 2
        self._stream.write(b''.join(parts))
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=self._c_first, message_end_time=self._c_last,
            chunk_start_offset=chunk_start, chunk_length=chunk_length,
            message_index_offsets=offsets, message_index_length=pos - index_start,
            compression=compression, compressed_size=len(data),
            uncompressed_size=len(records)))
        self._reset_chunk()

    def flush(self):
        """Write the open chunk out (if it holds a message) and flush the stream."""
        self._finish_chunk()
        flush = getattr(self._stream, 'flush', None)
        if flush is not None:
            flush()

    # ------------------------------------------------------------------ the end
    def finish(self):
        """Write the open chunk, the data end, the summary and the footer. The stream is
        left open.
        """
        self._finish_chunk()
        self._write(DataEnd(data_section_crc=0))
        summary_start = self._stream.tell()
        builder = RecordBuilder()
        groups = []
        chunks = self._chunk_indexes

        def group(opcode, records):
            start = builder.count
            for r in records:
                r.write(builder)
            groups.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + start,
                                        group_length=builder.count - start))

        group(Opcode.SCHEMA, self._schemas)
        group(Opcode.CHANNEL, self._channels)
        group(Opcode.STATISTICS, [Statistics(
            message_count=sum(self._counts.values()), schema_count=len(self._schemas),
            channel_count=len(self._channels),
            attachment_count=len(self._attachment_indexes),
            metadata_count=len(self._metadata_indexes),
            chunk_count=len(chunks),
            message_start_time=min((c.message_start_time for c in chunks), default=0),
            message_end_time=max((c.message_end_time for c in chunks), default=0),
            channel_message_counts=dict(self._counts))])
        group(Opcode.CHUNK_INDEX, chunks)
        group(Opcode.ATTACHMENT_INDEX, self._attachment_indexes)
        group(Opcode.METADATA_INDEX, self._metadata_indexes)
        offset_start = summary_start + builder.count
        for g in groups:
            g.write(builder)
        summary = builder.end()
        crc = zlib.crc32(summary)
        crc = zlib.crc32(struct.pack('<BQQQ', Opcode.FOOTER, 8 + 8 + 4, summary_start,
                                     offset_start), crc)
        self._stream.write(summary)
        self._write(Footer(summary_start=summary_start, summary_offset_start=offset_start,
                           summary_crc=crc))
        self._stream.write(MAGIC)
