"""Message definitions, type hashes and exact CDR lengths from the installed ROS 2 interfaces.

Everything here reads what the ROS 2 install ships (``share/<pkg>/msg/<Type>.msg`` and
``.json``, and the Python message classes' ``SLOT_TYPES``): nothing is hard-coded per type.

* :func:`full_definition` -- the ``ros2msg`` schema text rosbag2 writes: the main ``.msg``
  text, then every dependency once after a line of 80 ``=`` and ``MSG: pkg/Type``.
* :func:`type_hash` -- the RIHS01 type description hash (``topic_type_hash`` on MCAP channels).
* :func:`cdr_length` -- the exact length of one CDR-encoded message; ``serialize_message`` and
  the middleware may hand over a few bytes of trailing padding that strict readers reject.
"""
import functools
import importlib
import json
import os
import re
import struct
import sys

PRIMITIVES = {
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring',
}
SEPARATOR = '=' * 80

# Message packages whose Python modules may be imported for a type name that came from a
# bag or from DDS discovery (untrusted): the ROS 2 common interfaces and the core packages.
# A name like ``this/msg/Foo`` must not import the module ``this``.
KNOWN_PACKAGES = frozenset({
    'action_msgs', 'actionlib_msgs', 'builtin_interfaces', 'diagnostic_msgs', 'geometry_msgs',
    'lifecycle_msgs', 'nav_msgs', 'rcl_interfaces', 'rosgraph_msgs', 'sensor_msgs',
    'service_msgs',
    'shape_msgs', 'statistics_msgs', 'std_msgs', 'stereo_msgs', 'tf2_msgs',
    'trajectory_msgs', 'type_description_interfaces', 'unique_identifier_msgs',
    'visualization_msgs',
})
_PKG = re.compile(r'[a-z][a-z0-9_]*\Z')
_NAME = re.compile(r'[A-Z][A-Za-z0-9]*\Z')


def _share_dirs():
    dirs = []
    try:
        from ament_index_python.packages import get_search_paths
        dirs += [os.path.join(p, 'share') for p in get_search_paths()]
    except Exception:  # pragma: no cover - ament_index not importable
        pass
    for prefix in (sys.prefix, os.path.dirname(os.path.dirname(sys.executable))):
        dirs.append(os.path.join(prefix, 'share'))
    seen, out = set(), []
    for d in dirs:
        if d not in seen and os.path.isdir(d):
            seen.add(d)
            out.append(d)
    return out


def split_type(msgtype):
    """``'sensor_msgs/msg/JointState'`` or ``'sensor_msgs/JointState'`` -> (pkg, name)."""
    parts = str(msgtype).split('/')
    if len(parts) == 3 and parts[1] == 'msg':
        parts = [parts[0], parts[2]]
    if len(parts) != 2 or not _PKG.match(parts[0]) or not _NAME.match(parts[1]):
        raise ValueError('not a ROS 2 message type name: %r' % (str(msgtype)[:200],))
    return parts[0], parts[1]


def _interface_file(pkg, name, ext):
    for share in _share_dirs():
        path = os.path.join(share, pkg, 'msg', name + ext)
        if os.path.isfile(path):
            return path
    raise FileNotFoundError('no %s%s for %s/msg/%s in %s' % (name, ext, pkg, name, _share_dirs()))


@functools.lru_cache(maxsize=None)
def msg_text(msgtype):
    """The installed ``.msg`` text of ``msgtype``."""
    pkg, name = split_type(msgtype)
    with open(_interface_file(pkg, name, '.msg'), encoding='utf-8') as f:
        return f.read()


def _dependencies(pkg, text):
    deps = []
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        if len(tokens) < 2:
            continue
        if '=' in tokens[1] or (len(tokens) > 2 and tokens[2].startswith('=')):
            continue  # constant
        ftype = tokens[0].split('[', 1)[0].split('<=', 1)[0]
        if ftype in PRIMITIVES:
            continue
        if '/' in ftype:
            dpkg, dname = split_type(ftype)
        elif ftype == 'Header':
            dpkg, dname = 'std_msgs', 'Header'
        else:
            dpkg, dname = pkg, ftype
        deps.append('%s/%s' % (dpkg, dname))
    return deps


@functools.lru_cache(maxsize=None)
def full_definition(msgtype):
    """The ``ros2msg`` schema text of ``msgtype`` with all its dependencies, as rosbag2 writes."""
    pkg, name = split_type(msgtype)
    main = msg_text(msgtype)
    parts = [main.rstrip('\n')]
    seen = set()
    queue = _dependencies(pkg, main)
    while queue:
        dep = queue.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text = msg_text(dep)
        parts.append('%s\nMSG: %s\n%s' % (SEPARATOR, dep, text.rstrip('\n')))
        queue.extend(_dependencies(split_type(dep)[0], text))
    return '\n'.join(parts) + '\n'


@functools.lru_cache(maxsize=None)
def type_hash(msgtype):
    """RIHS01 hash of ``msgtype`` from the installed type description (``<Type>.json``)."""
    pkg, name = split_type(msgtype)
    with open(_interface_file(pkg, name, '.json'), encoding='utf-8') as f:
        desc = json.load(f)
    full = '%s/msg/%s' % (pkg, name)
    for entry in desc.get('type_hashes', []):
        if entry.get('type_name') == full:
            return entry['hash_string']
    raise KeyError('no type hash for %s' % full)


def normalise_type(msgtype):
    """Always ``pkg/msg/Type``."""
    pkg, name = split_type(msgtype)
    return '%s/msg/%s' % (pkg, name)


def message_class(msgtype):
    """The Python message class of ``msgtype``, imported only from :data:`KNOWN_PACKAGES`
    (ValueError otherwise: type names from bags and DDS are untrusted).
    """
    pkg, name = split_type(msgtype)
    if pkg not in KNOWN_PACKAGES:
        raise ValueError('message package %r is not a known message package (%s)'
                         % (pkg, ', '.join(sorted(KNOWN_PACKAGES))))
    cls = getattr(importlib.import_module(pkg + '.msg'), name, None)
    if not isinstance(cls, type) or not hasattr(cls, 'SLOT_TYPES'):
        raise ValueError('no message type %s in %s.msg' % (name, pkg))
    return cls


def type_name_of(cls):
    """``pkg/msg/Type`` of a message class."""
    mod = cls.__module__.split('.')
    return '%s/msg/%s' % (mod[0], cls.__name__)


# ---------------------------------------------------------------- exact CDR length
_SIZES = {
    'boolean': 1, 'octet': 1, 'char': 1, 'uint8': 1, 'int8': 1, 'wchar': 2,
    'int16': 2, 'uint16': 2, 'int32': 4, 'uint32': 4, 'float': 4,
    'int64': 8, 'uint64': 8, 'double': 8, 'long double': 16,
}


# One message type as a flat tuple of skip operations (nested messages inlined, runs of
# fixed fields merged), walked by one loop: a PointStamped is three operations. The
# recursive closures this replaced cost 9.5 us per message in the recorder, this 2 us.
_FIXED, _STRING, _FIXED_SEQ, _SEQ, _ARRAY = range(5)


def _append(ops, op):
    """Append ``op``, merging a fixed run into the fixed run before it when its padding is
    known: a run aligned to ``a1`` of ``s1`` bytes, then one aligned to ``a2`` dividing
    ``a1``, is one run of ``s1 + pad + s2`` bytes aligned to ``a1``.
    """
    if op[0] == _FIXED and ops and ops[-1][0] == _FIXED and ops[-1][1] % op[1] == 0:
        _, a1, s1 = ops[-1]
        ops[-1] = (_FIXED, a1, s1 + (-s1) % op[1] + op[2])
    else:
        ops.append(op)


def _element_ops(t):
    """(skip operations, (align, size) or None) of one element of an array or sequence of
    rosidl type ``t``: the pair when the element is one fixed run of a size its alignment
    divides, so that elements follow each other unpadded.
    """
    sub = []
    _slot_ops(t, sub)
    if len(sub) == 1 and sub[0][0] == _FIXED and sub[0][2] % sub[0][1] == 0:
        return tuple(sub), sub[0][1:]
    return tuple(sub), None


def _slot_ops(t, ops):
    """Append the skip operations of one value of rosidl type ``t`` to ``ops``."""
    from rosidl_parser import definition as d

    if isinstance(t, d.BasicType):
        size = _SIZES[t.typename]
        _append(ops, (_FIXED, min(size, 8), size))
    elif isinstance(t, (d.UnboundedString, d.BoundedString)):
        ops.append((_STRING, 1))
    elif isinstance(t, (d.UnboundedWString, d.BoundedWString)):
        ops.append((_STRING, 4))
    elif isinstance(t, d.NamespacedType):
        for op in _message_ops('%s/%s' % (t.namespaces[0], t.name)):
            _append(ops, op)
    elif isinstance(t, d.Array):
        sub, fixed = _element_ops(t.value_type)
        if fixed:
            _append(ops, (_FIXED, fixed[0], fixed[1] * t.size))
        else:
            ops.append((_ARRAY, t.size, sub))
    elif isinstance(t, d.AbstractSequence):
        sub, fixed = _element_ops(t.value_type)
        if fixed:       # e.g. float64[], Point32[] (12 bytes aligned to 4), Point[] (24, 8)
            ops.append((_FIXED_SEQ, fixed[1], fixed[0]))
        else:
            ops.append((_SEQ, sub))
    else:
        raise TypeError('unsupported field type %r' % (t,))


@functools.lru_cache(maxsize=None)
def _message_ops(msgtype):
    """The flat skip operations of message type ``pkg/Type`` (or ``pkg/msg/Type``)."""
    cls = message_class(msgtype)
    ops = []
    for t in cls.SLOT_TYPES:
        _slot_ops(t, ops)
    if not ops:                     # empty message: one uint8 placeholder
        ops.append((_FIXED, 1, 1))
    return tuple(ops)


@functools.lru_cache(maxsize=None)
def _ops_of(msgtype):
    """:func:`_message_ops` of a type name in any spelling (the name's parse cached too)."""
    return _message_ops(normalise_type(msgtype))


def _walk(ops, buf, pos):
    """Position after the value described by ``ops`` that starts at ``pos`` (offsets count
    from after the 4-byte encapsulation header).
    """
    unpack = struct.unpack_from
    for op in ops:
        kind = op[0]
        if kind == _FIXED:
            pos += (-pos) % op[1] + op[2]
        elif kind == _STRING:
            pos += (-pos) % 4
            pos += 4 + op[1] * unpack('<I', buf, 4 + pos)[0]
        elif kind == _FIXED_SEQ:
            pos += (-pos) % 4
            n = unpack('<I', buf, 4 + pos)[0]
            pos += 4
            if n:
                pos += (-pos) % op[2] + n * op[1]
        elif kind == _SEQ:
            pos += (-pos) % 4
            n = unpack('<I', buf, 4 + pos)[0]
            pos += 4
            for _ in range(n):
                pos = _walk(op[1], buf, pos)
        else:
            for _ in range(op[1]):
                pos = _walk(op[2], buf, pos)
    return pos


def cdr_length(msgtype, data):
    """Exact length (bytes, with the 4-byte encapsulation header) of one CDR message.

    Only little-endian plain CDR (what rmw_fastrtps writes) is walked; anything else is
    returned unchanged.
    """
    if len(data) < 4 or data[1] != 0x01:
        return len(data)
    return 4 + _walk(_ops_of(msgtype), data, 0)


def trim_cdr(msgtype, data):
    """``data`` without trailing padding beyond the message's exact CDR length."""
    n = cdr_length(msgtype, data)
    if n > len(data):
        raise ValueError('truncated CDR message of type %s: %d < %d bytes'
                         % (msgtype, len(data), n))
    if n == len(data) and type(data) is bytes:
        return data
    return bytes(data[:n])
