"""rosbag2-compatible MCAP bags, written and read without rosbag2.

A bag is a directory holding ``metadata.yaml`` (rosbag2 format version 9) and
``<name>_0.mcap``: MCAP profile ``ros2``, ``ros2msg`` schemas with the full definition text,
``cdr`` messages, ``offered_qos_profiles`` and ``topic_type_hash`` on every channel, a
metadata record ``rosbag2`` mirroring ``metadata.yaml`` and the run's config as attachment.

:class:`BagWriter` takes raw CDR bytes (from ``raw=True`` subscriptions) and trims the
trailing padding ``serialize_message``/the middleware may add. :func:`read_bag` iterates the
messages back (raw bytes, or decoded with rclpy).
"""
import os
import threading
import time

import yaml
from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Chunk, Message

from turbo_rig.config.errors import ConfigError
from turbo_rig.ros import msgdefs
from turbo_rig.ros.mcap_writer import McapWriter

FORMAT_VERSION = 9
INFINITE = {'sec': 9223372036, 'nsec': 854775807}
ZERO = {'sec': 0, 'nsec': 0}


def qos_dict(history='keep_last', depth=10, reliability='reliable', durability='volatile',
             liveliness='automatic'):
    """One offered QoS profile as rosbag2 v9 writes it (names in lower case)."""
    return {
        'history': history, 'depth': int(depth), 'reliability': reliability,
        'durability': durability, 'deadline': dict(INFINITE), 'lifespan': dict(INFINITE),
        'liveliness': liveliness, 'liveliness_lease_duration': dict(INFINITE),
        'avoid_ros_namespace_conventions': False,
    }


def _duration(d):
    sec = int(getattr(d, 'nanoseconds', 0) // 1_000_000_000)
    nsec = int(getattr(d, 'nanoseconds', 0) % 1_000_000_000)
    if getattr(d, 'nanoseconds', 0) >= 2 ** 63 - 1 or sec >= INFINITE['sec']:
        return dict(INFINITE)
    return {'sec': sec, 'nsec': nsec}


def qos_from_rclpy(profile):
    """Convert an ``rclpy.qos.QoSProfile`` (e.g. from ``get_publishers_info_by_topic``)."""
    def name(enum_value):
        return enum_value.name.lower()
    return {
        'history': name(profile.history), 'depth': int(profile.depth),
        'reliability': name(profile.reliability), 'durability': name(profile.durability),
        'deadline': _duration(profile.deadline), 'lifespan': _duration(profile.lifespan),
        'liveliness': name(profile.liveliness),
        'liveliness_lease_duration': _duration(profile.liveliness_lease_duration),
        'avoid_ros_namespace_conventions': bool(profile.avoid_ros_namespace_conventions),
    }


def bag_metadata(file_name, topics, t_min, t_max, custom_data=None):
    """The ``rosbag2_bagfile_information`` dictionary of ``metadata.yaml``.

    ``topics``: topic -> dict(type, qos (list of dicts), hash, count); times in ns.
    """
    start = t_min or 0
    duration = (t_max - t_min) if t_min is not None else 0
    count = sum(v['count'] for v in topics.values())
    return {
        'version': FORMAT_VERSION,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': int(duration)},
        'starting_time': {'nanoseconds_since_epoch': int(start)},
        'message_count': int(count),
        'topics_with_message_count': [
            {'topic_metadata': {
                'name': topic, 'type': v['type'], 'serialization_format': 'cdr',
                'offered_qos_profiles': v['qos'], 'type_description_hash': v['hash']},
             'message_count': int(v['count'])}
            for topic, v in topics.items()],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [file_name],
        'files': [{'path': file_name,
                   'starting_time': {'nanoseconds_since_epoch': int(start)},
                   'duration': {'nanoseconds': int(duration)},
                   'message_count': int(count)}],
        'custom_data': dict(custom_data or {}) or None,
        'ros_distro': os.environ.get('ROS_DISTRO', 'jazzy'),
    }


def write_metadata_file(bag, info):
    """Write ``metadata.yaml`` atomically (a temporary file, then a rename)."""
    tmp = os.path.join(bag, 'metadata.yaml.tmp')
    with open(tmp, 'w', encoding='utf-8') as f:
        yaml.safe_dump({'rosbag2_bagfile_information': info}, f, default_flow_style=False,
                       sort_keys=False)
    os.replace(tmp, os.path.join(bag, 'metadata.yaml'))


class _Unbuffered:
    """A file whose writes go to the OS at once (the mcap Writer would wrap a raw file in a
    BufferedWriter of its own, which only its ``finish`` empties).
    """

    def __init__(self, path):
        self._f = open(path, 'wb', buffering=0)

    def write(self, data):
        view = memoryview(data)
        while view:                     # a raw write may be partial
            view = view[self._f.write(view):]
        return len(data)

    def tell(self):
        return self._f.tell()

    def flush(self):
        pass

    def fileno(self):
        return self._f.fileno()

    def close(self):
        self._f.close()


# name of the MCAP metadata record written when a bag is opened (custom data, start time):
# what ``turbo-rig bag recover`` needs besides the channels when the writer was killed
START_RECORD = 'turbo_rig_bag'


class BagWriter:
    """Write a rosbag2 (v9) MCAP bag directory. Thread-safe; call :meth:`close` once.

    Crash safety: the config attachment and a ``turbo_rig_bag`` metadata record (custom
    data, start time) are written when the bag is opened; the file is unbuffered and the
    open chunk is written out when it reaches ``chunk_size`` bytes or is ``flush_period``
    wall seconds old (:meth:`write`, :meth:`flush_if_due`). A writer killed with SIGKILL
    loses at most the open chunk: ``flush_period`` s of messages and never more than
    ``chunk_size`` bytes plus one message; ``turbo-rig bag recover`` rebuilds the rest.
    """

    def __init__(self, path, config_text=None, config_name='config.yaml',
                 chunk_size=128 * 1024, compression='zstd', custom_data=None,
                 flush_period=0.5, start_record=True, file_name=None):
        self.path = os.path.abspath(path).rstrip('/')
        self.name = os.path.basename(self.path)
        self.file_name = file_name or '%s_0.mcap' % self.name
        for f in ('metadata.yaml', self.file_name):
            if os.path.exists(os.path.join(self.path, f)):
                raise FileExistsError('a bag exists already in %s' % self.path)
        os.makedirs(self.path, exist_ok=True)
        # unbuffered: a finished chunk is in the OS (and survives a SIGKILL) at once
        self._stream = _Unbuffered(os.path.join(self.path, self.file_name))
        self._writer = McapWriter(self._stream, chunk_size=chunk_size, compression=compression)
        self._writer.start(profile='ros2', library='turbo_rig bag writer')
        self._lock = threading.Lock()
        self._schemas = {}
        self._topics = {}       # topic -> dict(channel, type, qos, hash, count)
        self._t_min = None
        self._t_max = None
        self._closed = False
        self._custom_data = dict(custom_data or {})
        self._attachments = 0
        self.flush_period = float(flush_period)
        self._flushed_at = time.monotonic()
        self._seq = 0
        if start_record:
            self._writer.add_metadata(START_RECORD, {
                'started_ns': str(time.time_ns()), 'file': self.file_name,
                'ros_distro': os.environ.get('ROS_DISTRO', 'jazzy'),
                'custom_data': yaml.safe_dump(self._custom_data)})
        if config_text is not None:
            self.attach(config_name, config_text, 'application/yaml')

    # ------------------------------------------------------------------ topics
    def add_topic(self, topic, msgtype, qos_profiles=None):
        """Register ``topic`` of ``msgtype`` (``pkg/msg/Type``); returns nothing."""
        msgtype = msgdefs.normalise_type(msgtype)
        self.register(topic, msgtype, msgdefs.full_definition(msgtype).encode('utf-8'),
                      list(qos_profiles) if qos_profiles else [qos_dict()],
                      msgdefs.type_hash(msgtype))

    def register(self, topic, msgtype, schema_data, qos_profiles, type_hash):
        """Register ``topic`` with a given ``ros2msg`` schema text (bytes), offered QoS
        (list of dicts) and RIHS01 hash, as they came, e.g. from a bag being recovered.
        """
        with self._lock:
            if topic in self._topics:
                return
            if msgtype not in self._schemas:
                self._schemas[msgtype] = self._writer.register_schema(
                    name=msgtype, encoding='ros2msg', data=bytes(schema_data))
            qos_text = yaml.safe_dump(qos_profiles, default_flow_style=False, sort_keys=False)
            channel = self._writer.register_channel(
                topic=topic, message_encoding='cdr', schema_id=self._schemas[msgtype],
                metadata={'offered_qos_profiles': qos_text.strip(),
                          'topic_type_hash': type_hash})
            self._topics[topic] = {'channel': channel, 'type': msgtype, 'qos': qos_profiles,
                                   'hash': type_hash, 'count': 0}

    @property
    def topics(self):
        """topic -> message type of every registered topic."""
        return {k: v['type'] for k, v in self._topics.items()}

    def count(self, topic):
        """Number of messages written on ``topic``."""
        return self._topics[topic]['count']

    # ---------------------------------------------------------------- messages
    def write(self, topic, data, log_time_ns=None, publish_time_ns=None, trim=True):
        """Write the CDR bytes ``data`` of one message on a registered topic.

        ``trim``: cut trailing padding beyond the exact CDR length (needs the installed
        message type; off for bytes copied from a bag as they are).
        """
        if log_time_ns is None:
            log_time_ns = time.time_ns()
        if publish_time_ns is None:
            publish_time_ns = log_time_ns
        with self._lock:
            if self._closed:
                return False
            entry = self._topics[topic]
            payload = msgdefs.trim_cdr(entry['type'], data) if trim else bytes(data)
            self._writer.add_message(channel_id=entry['channel'], log_time=int(log_time_ns),
                                     data=payload, publish_time=int(publish_time_ns),
                                     sequence=self._seq)
            self._seq += 1
            entry['count'] += 1
            t = int(log_time_ns)
            self._t_min = t if self._t_min is None else min(self._t_min, t)
            self._t_max = t if self._t_max is None else max(self._t_max, t)
            self._flush_if_due()
            return True

    def write_message(self, topic, msg, log_time_ns=None):
        """Serialise an rclpy message and write it (registers the topic if needed)."""
        from rclpy.serialization import serialize_message
        if topic not in self._topics:
            self.add_topic(topic, msgdefs.type_name_of(type(msg)))
        return self.write(topic, serialize_message(msg), log_time_ns)

    def flush_if_due(self):
        """Write the open chunk out if it is ``flush_period`` s old (call it periodically)."""
        with self._lock:
            if not self._closed:
                self._flush_if_due()

    def _flush_if_due(self):
        now = time.monotonic()
        if now - self._flushed_at >= self.flush_period:
            self._writer.flush()
            self._flushed_at = now

    # ----------------------------------------------------------------- closing
    def metadata(self):
        """The ``rosbag2_bagfile_information`` dictionary of ``metadata.yaml``."""
        return bag_metadata(self.file_name, self._topics, self._t_min, self._t_max,
                            self._custom_data)

    def set_custom_data(self, key, value):
        """A string key/value stored in ``custom_data`` of ``metadata.yaml``."""
        self._custom_data[str(key)] = str(value)

    def attach(self, name, data, media_type='application/octet-stream', create_time=None,
               log_time=None):
        """Add an attachment (e.g. a plot or the model summary); written at once."""
        if isinstance(data, str):
            data = data.encode('utf-8')
        now = time.time_ns()
        with self._lock:
            if not self._closed:
                self._writer.add_attachment(
                    create_time=now if create_time is None else int(create_time),
                    log_time=now if log_time is None else int(log_time), name=name,
                    media_type=media_type, data=data)
                self._attachments += 1

    def add_metadata(self, name, data):
        """Add an MCAP metadata record (string keys and values); written at once."""
        with self._lock:
            if not self._closed:
                self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    @property
    def closed(self):
        return self._closed

    def close(self):
        """Finalise the MCAP file (summary, indexes) and write ``metadata.yaml``."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            info = self.metadata()
            text = yaml.safe_dump(info, default_flow_style=False, sort_keys=False)
            self._writer.add_metadata('rosbag2', {'serialized_metadata': text,
                                                  'ROS_DISTRO': info['ros_distro']})
            if not self._attachments:   # checkers flag an MCAP without any attachment
                now = time.time_ns()
                self._writer.add_attachment(create_time=now, log_time=now,
                                            name='config.yaml', media_type='application/yaml',
                                            data=b'# no config\n')
            self._writer.finish()
            self._stream.flush()
            os.fsync(self._stream.fileno())
            self._stream.close()
            write_metadata_file(self.path, info)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# -------------------------------------------------------------------- reading
class BagError(ConfigError):
    """A bag that cannot be read: names the bag (or its file) and what is wrong, in one line."""


MAX_METADATA_BYTES = 16 * 2 ** 20      # a metadata.yaml is a few kB; refuse anything huge


def read_metadata(bag):
    """``rosbag2_bagfile_information`` of ``metadata.yaml``, checked (raises BagError)."""
    meta = os.path.join(bag, 'metadata.yaml')
    try:
        if os.path.getsize(meta) > MAX_METADATA_BYTES:
            raise BagError(meta, 'larger than %d bytes' % MAX_METADATA_BYTES,
                           'a rosbag2 metadata.yaml')
        with open(meta, 'rb') as f:
            info = yaml.safe_load(f.read().decode('utf-8'))
    except (OSError, UnicodeDecodeError, yaml.YAMLError, RecursionError) as exc:
        raise BagError(meta, 'unreadable: %s' % ' '.join(str(exc).split()),
                       'a rosbag2 metadata.yaml') from None
    if not isinstance(info, dict) or not isinstance(
            info.get('rosbag2_bagfile_information'), dict):
        raise BagError(meta, 'no rosbag2_bagfile_information mapping',
                       'a rosbag2 metadata.yaml')
    info = info['rosbag2_bagfile_information']
    paths = info.get('relative_file_paths')
    if not isinstance(paths, list) or not paths or \
            not all(isinstance(p, str) and p for p in paths):
        raise BagError(meta + ': relative_file_paths', 'missing or not a list of file names',
                       'the bag files, relative to the bag directory')
    return info


def _inside(bag, rel):
    """``bag/rel`` if it stays inside the bag directory (no ``..``, absolute or symlinked
    way out), else BagError.
    """
    root = os.path.realpath(bag)
    full = os.path.realpath(os.path.join(root, rel))
    if os.path.isabs(rel) or os.path.commonpath([root, full]) != root:
        raise BagError(os.path.join(bag, 'metadata.yaml') + ': relative_file_paths',
                       'file %r is outside the bag directory' % rel,
                       'file names inside %s' % bag)
    return full


def mcap_path(bag, trust_metadata=True):
    """The ``.mcap`` file of a bag directory (or ``bag`` itself if it is a file).

    Taken from ``metadata.yaml`` (confined to the bag directory) or, without one (or with
    ``trust_metadata`` False when it is unreadable), the only ``.mcap`` file in the
    directory. Raises :class:`BagError` in one line otherwise.
    """
    if os.path.isfile(bag):
        return bag
    if not os.path.isdir(bag):
        raise BagError(bag, 'not found', 'a bag directory or an .mcap file')
    if os.path.isfile(os.path.join(bag, 'metadata.yaml')):
        try:
            path = _inside(bag, read_metadata(bag)['relative_file_paths'][0])
            if not os.path.isfile(path):
                raise BagError(bag, 'metadata.yaml names %s, which does not exist'
                               % os.path.basename(path), 'a complete bag directory')
            return path
        except BagError:
            if trust_metadata:
                raise
    files = sorted(f for f in os.listdir(bag) if f.endswith('.mcap'))
    if not files:
        raise BagError(bag, 'no metadata.yaml and no .mcap file', 'a bag directory')
    if len(files) > 1:
        raise BagError(bag, 'no metadata.yaml and %d .mcap files (%s)'
                       % (len(files), ', '.join(files)), 'one .mcap file')
    return os.path.join(bag, files[0])


def open_reader(bag):
    """(open file, mcap reader, summary) of a bag, or BagError saying why it cannot be read:
    an empty, truncated or foreign file, or an MCAP whose writer was killed before the
    summary (then ``turbo-rig bag recover`` makes it readable).
    """
    path = mcap_path(bag)
    f = open(path, 'rb')
    try:
        head = f.read(8)
        if head != b'\x89MCAP0\r\n':
            what = 'empty' if not head else 'no MCAP magic'
            raise BagError(path, 'not an MCAP file (%s)' % what,
                           'a bag written by turbo-rig or rosbag2 (MCAP storage)')
        f.seek(0)
        reader = make_reader(f)
        try:
            summary = reader.get_summary()
        except Exception as exc:
            summary, why = None, '%s: %s' % (type(exc).__name__, exc)
        else:
            why = 'no summary'
        if summary is None:
            raise BagError(path, 'not finalised (%s: the writer was killed or the file is '
                           'truncated)' % why, 'run `turbo-rig bag recover %s` first'
                           % (bag if os.path.isdir(bag) else os.path.dirname(path) or '.'))
        return f, reader, summary
    except BaseException:
        f.close()
        raise


class SkipCount:
    """What a read skipped (damaged chunks), for the caller to report."""

    def __init__(self):
        self.bad_chunks = 0
        self.errors = []


def iter_messages(f, summary, topics=None, skipped=None):
    """Yield (schema, channel, message) of the open MCAP file ``f`` in log-time order.

    Chunks are read through the summary's chunk index and merged by log time (a message is
    yielded once every chunk that starts before it is loaded). A damaged chunk (CRC,
    decompression or record error) is skipped and recorded in ``skipped`` (a
    :class:`SkipCount`) instead of ending the iteration; without ``skipped`` it raises
    :class:`BagError`.
    """
    import heapq
    from mcap.stream_reader import breakup_chunk
    want = None
    if topics is not None:
        want = {cid for cid, ch in summary.channels.items() if ch.topic in topics}
    idxs = sorted(summary.chunk_indexes, key=lambda c: (c.message_start_time,
                                                        c.chunk_start_offset))
    if not idxs and summary.statistics and summary.statistics.message_count:
        raise BagError(getattr(f, 'name', 'bag'), 'messages outside chunks',
                       'a chunked MCAP file as rosbag2 and turbo-rig write')
    heap, i, n = [], 0, 0
    while i < len(idxs) or heap:
        while i < len(idxs) and (not heap or idxs[i].message_start_time <= heap[0][0]):
            idx = idxs[i]
            i += 1
            if want is not None and idx.message_index_offsets and \
                    not set(idx.message_index_offsets) & want:
                continue
            try:
                f.seek(idx.chunk_start_offset + 9)      # opcode and record length
                records = breakup_chunk(Chunk.read(ReadDataStream(f)), validate_crc=True)
            except Exception as exc:
                text = 'damaged chunk at byte %d (log time %d..%d ns): %s: %s' % (
                    idx.chunk_start_offset, idx.message_start_time, idx.message_end_time,
                    type(exc).__name__, exc)
                if skipped is None:
                    raise BagError(getattr(f, 'name', 'bag'), text, 'an intact bag '
                                   '(turbo-rig bag recover skips damaged chunks)') from None
                skipped.bad_chunks += 1
                skipped.errors.append(text)
                continue
            for r in records:
                if isinstance(r, Message) and (want is None or r.channel_id in want):
                    heapq.heappush(heap, (r.log_time, n, r))
                    n += 1
        if heap:
            m = heapq.heappop(heap)[2]
            ch = summary.channels.get(m.channel_id)
            if ch is not None:
                yield summary.schemas.get(ch.schema_id), ch, m


def read_bag(bag, topics=None, decode=False, skipped=None):
    """Yield ``(topic, msgtype, log_time_ns, data)`` in log-time order.

    ``data`` is the raw CDR ``bytes``, or the rclpy message when ``decode`` is True (only
    for types of :data:`turbo_rig.ros.msgdefs.KNOWN_PACKAGES`, else BagError). A damaged
    chunk raises BagError unless ``skipped`` (a :class:`SkipCount`) collects it.
    """
    deserialize = None
    if decode:
        from rclpy.serialization import deserialize_message
        deserialize = deserialize_message
    classes = {}
    f, reader, summary = open_reader(bag)
    with f:
        for schema, channel, message in iter_messages(f, summary, topics, skipped):
            msgtype = schema.name if schema else ''
            data = message.data
            if decode:
                if msgtype not in classes:
                    try:
                        classes[msgtype] = msgdefs.message_class(msgtype)
                    except (ValueError, ImportError, AttributeError) as exc:
                        raise BagError(channel.topic, 'cannot decode %r: %s'
                                       % (msgtype, exc), 'installed ROS 2 message types')
                data = deserialize(data, classes[msgtype])
            yield channel.topic, msgtype, message.log_time, data


def bag_topics(bag):
    """topic -> (msgtype, message count) from the MCAP summary."""
    f, _, summary = open_reader(bag)
    f.close()
    out = {}
    counts = summary.statistics.channel_message_counts if summary.statistics else {}
    for cid, ch in summary.channels.items():
        schema = summary.schemas.get(ch.schema_id)
        out[ch.topic] = (schema.name if schema else '', int(counts.get(cid, 0)))
    return out


def read_attachment(bag, name):
    """Bytes of the attachment called ``name`` (e.g. ``config.yaml``), or None."""
    f, reader, _ = open_reader(bag)
    with f:
        for att in reader.iter_attachments():
            if att.name == name:
                return att.data
    return None
