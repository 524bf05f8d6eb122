"""Serialized (CDR) per-tick messages read and written without rclpy's message conversion. No rclpy.

rclpy hands a subscription created with ``raw=True`` the serialized bytes of each message and publishes
``bytes`` as they are (``Publisher.publish`` takes exactly ``bytes``, not a bytearray). The wire format is the
same, so nothing changes for the other nodes, the recorder or Foxglove; what is saved is rclpy's conversion
of every string and float into Python objects and back.

The per-tick messages all are ``std_msgs/Header header; string[] name;`` and float64 arrays (MuscleState
ends with ``uint8[] status``). Their layout, as Fast DDS serializes them for rclpy (XCDR1, little endian,
checked byte for byte against ``rclpy.serialization.serialize_message`` in test_cdr_codec.py):

- 4 bytes of encapsulation: ``00 01`` (CDR little endian) and two option bytes;
- every alignment is relative to the payload after those 4 bytes (an offset ``o`` of the payload is byte
  ``4 + o`` of the message): a uint32 to 4, a float64 to 8;
- header: int32 sec, uint32 nanosec, frame_id as a string: uint32 length including the NUL, the UTF-8
  bytes, the NUL;
- string[]: uint32 count, then each string, its length field aligned to 4;
- float64[]: uint32 count, then (only when the count is not 0) the doubles aligned to 8;
- uint8[]: uint32 count and the bytes, no padding after (a MuscleState may end on any byte).

Padding bytes carry whatever was in the serializer's buffer (``serialize_message`` leaves them
uninitialised; a typed publisher's wire bytes had them 0), so no check relies on a padding byte: the names
section is compared in one ``startswith`` and, only when that fails, once more with its padding masked.
``serialize_message`` also returns up to 4 unused bytes per float64 array after the end (its size
estimate), which the decoder accepts (``CdrMessageType.max_trailing``); the wire carries the exact length,
which is what the encoder writes.

Types of the same layout cannot be told apart by their bytes: MuscleTension and MuscleCommand (one float64
array), MuscleStiffness and JointState (three). The topic's DDS type keeps them apart.

A node builds one ``CdrDecoder`` per input topic and one ``CdrEncoder`` for its output, each for the
description's name list, once. Per tick: ``decoder.decode(data)`` (raises ``CdrError`` for malformed
bytes) gives a ``DecodedMessage`` whose arrays are read-only numpy views into ``data``; the ``check_*``
functions of this module then run the checks of ``aic_common.checks.validation`` on it with the same error text
as on a typed message; the encoder's writable views are filled in place, ``set_stamp`` called and
``encoder.to_bytes()`` published.
"""

import struct
from dataclasses import dataclass

import numpy as np

from aic_common.checks import validation
from aic_common.checks.validation import MuscleLimits

ENCAPSULATION_CDR_LE = b'\x00\x01'
"""Representation id of XCDR1 little endian, the first two bytes of every message Fast DDS writes here."""

ENCAPSULATION_SIZE = 4
"""Bytes before the payload: representation id and options."""

PAYLOAD_PADDING = 3
"""Bytes after a message's end that pad the serialized payload to a multiple of 4 (RTPS allows it; Fast DDS
sends none)."""

_UINT32 = struct.Struct('<I')
_HEADER = struct.Struct('<iII')
"""stamp.sec, stamp.nanosec, frame_id length."""


class CdrError(ValueError):
    """Bytes that are not a serialized message of the decoder's type; the text says why."""


@dataclass(frozen=True)
class CdrMessageType:
    """What the codec needs to know of a message type: a header, ``string[] name``, the float64 arrays in
    order and, for MuscleState, a uint8 array at the end."""

    type_name: str
    float64_fields: tuple
    uint8_field: str = None

    @property
    def fields(self) -> tuple:
        return self.float64_fields + ((self.uint8_field,) if self.uint8_field else ())

    @property
    def max_trailing(self) -> int:
        """Bytes after the message's end that are accepted. ``serialize_message`` sizes its buffer as if
        every float64 array needed 4 bytes of alignment and returns the unused ones at the end (measured: 0
        to 4 per array); add the payload padding. More is another type or a corrupt message."""
        return 4 * len(self.float64_fields) + PAYLOAD_PADDING


MUSCLE_STATE = CdrMessageType('aic_interfaces/msg/MuscleState', validation.MUSCLE_STATE_FIELDS, 'status')
MUSCLE_STIFFNESS = CdrMessageType('aic_interfaces/msg/MuscleStiffness', validation.MUSCLE_STIFFNESS_FIELDS)
MUSCLE_TENSION = CdrMessageType('aic_interfaces/msg/MuscleTension', ('tension',))
MUSCLE_COMMAND = CdrMessageType('aic_interfaces/msg/MuscleCommand', ('current',))
JOINT_STATE = CdrMessageType('sensor_msgs/msg/JointState', ('position', 'velocity', 'effort'))
MESSAGE_TYPES = {t.type_name: t for t in (MUSCLE_STATE, MUSCLE_STIFFNESS, MUSCLE_TENSION, MUSCLE_COMMAND,
                                          JOINT_STATE)}
"""The per-tick types by ROS type name (``pkg/msg/Name``)."""


def _align(offset: int, alignment: int) -> int:
    """``offset`` (byte of the message) moved up to the next multiple of ``alignment`` of the payload."""
    payload = offset - ENCAPSULATION_SIZE
    return ENCAPSULATION_SIZE + (payload + alignment - 1) // alignment * alignment


def _encode_string(text: str, offset: int) -> tuple:
    """(padding, length field, bytes and NUL) of a CDR string whose padding starts at ``offset``, and the
    offset after it."""
    raw = text.encode('utf-8')
    start = _align(offset, 4)
    chunk = bytes(start - offset) + _UINT32.pack(len(raw) + 1) + raw + b'\x00'
    return chunk, offset + len(chunk)


def _encode_names(names, offset: int) -> tuple:
    """The names section (count, strings, with the padding of ``offset``) and a mask that is 0 on its
    padding bytes and 0xff elsewhere; ``offset`` must be 4-aligned."""
    chunks, masks = [_UINT32.pack(len(names))], [b'\xff' * 4]
    position = offset + 4
    for name in names:
        chunk, after = _encode_string(name, position)
        padding = _align(position, 4) - position
        chunks.append(chunk)
        masks.append(bytes(padding) + b'\xff' * (len(chunk) - padding))
        position = after
    return b''.join(chunks), b''.join(masks)


class _Stamp:
    __slots__ = ('sec', 'nanosec')

    def __init__(self, sec: int, nanosec: int):
        self.sec = sec
        self.nanosec = nanosec


class _Header:
    __slots__ = ('stamp', 'frame_id')

    def __init__(self, stamp: _Stamp, frame_id: str):
        self.stamp = stamp
        self.frame_id = frame_id


class DecodedMessage:
    """A message read from its bytes, with the attributes of the typed message the checks of
    ``aic_common.checks.validation`` read: ``header.stamp.sec``/``nanosec`` (s, ns), ``header.frame_id``,
    ``name`` and one read-only numpy array per field (float64 in SI units, status uint8), views into the
    bytes (valid as long as the bytes object lives; copy what is kept past the callback).

    ``names_error`` is ``check_names(name, expected)``, decided by the decoder: None when the names section
    equals the expected one (``name`` is then the expected list itself, never decoded)."""

    def __init__(self, msg_type: CdrMessageType, expected_names, stamp: _Stamp, frame_id: str, names,
                 names_error, arrays: dict):
        self.msg_type = msg_type
        self.expected_names = expected_names
        self.header = _Header(stamp, frame_id)
        self.name = names
        self.names_error = names_error
        self.arrays = arrays
        for field, values in arrays.items():
            setattr(self, field, values)

    def stamp_ns(self) -> int:
        """header.stamp as integer nanoseconds."""
        return self.header.stamp.sec * 1_000_000_000 + self.header.stamp.nanosec


@dataclass(frozen=True)
class _Layout:
    """Where the fields of a message lie when its names section starts at ``names_at``: names bytes as
    expected and every float64 array the expected size. Computed once per names offset (the frame_id's
    length moves it)."""

    names_at: int
    names_bytes: bytes
    names_mask: np.ndarray
    names_masked: np.ndarray
    count_offsets: tuple
    """Byte offset of each float64 array's count, in field order."""
    data_offsets: tuple
    counts: tuple
    uint8_count_at: int
    end: int
    """Byte after the last float64 array (and after the uint8 count when there is one)."""


class CdrDecoder:
    """Reads the serialized messages of one type whose names should be ``expected_names`` (in order).

    ``filled_fields``: the float64 arrays expected to have one entry per name; the others are expected
    empty (a JointState of positions and velocities has no effort). A message of another shape is decoded
    too, more slowly, so that the checks can say what is wrong with it."""

    def __init__(self, msg_type: CdrMessageType, expected_names, filled_fields=None):
        self.msg_type = msg_type
        self.expected_names = list(expected_names)
        filled = msg_type.float64_fields if filled_fields is None else tuple(filled_fields)
        unknown = set(filled) - set(msg_type.float64_fields)
        if unknown:
            raise ValueError(f'{msg_type.type_name} has no float64 arrays {sorted(unknown)}')
        n = len(self.expected_names)
        self._expected_counts = tuple(n if field in filled else 0 for field in msg_type.float64_fields)
        # The expected list's own verdict (its duplicates), the answer for every message that names it.
        self._expected_names_error = validation.check_names(self.expected_names, self.expected_names)
        self._layouts = {}

    def _layout(self, names_at: int) -> _Layout:
        layout = self._layouts.get(names_at)
        if layout is None:
            names_bytes, mask = _encode_names(self.expected_names, names_at)
            position = names_at + len(names_bytes)
            count_offsets, data_offsets = [], []
            for count in self._expected_counts:
                position = _align(position, 4)
                count_offsets.append(position)
                position += 4
                if count:
                    position = _align(position, 8)
                data_offsets.append(position)
                position += 8 * count
            uint8_count_at = None
            if self.msg_type.uint8_field:
                uint8_count_at = _align(position, 4)
                position = uint8_count_at + 4
            names_mask = np.frombuffer(mask, dtype=np.uint8)
            layout = self._layouts[names_at] = _Layout(
                names_at, names_bytes, names_mask, np.frombuffer(names_bytes, dtype=np.uint8) & names_mask,
                tuple(count_offsets), tuple(data_offsets), self._expected_counts, uint8_count_at, position)
        return layout

    def _refuse(self, reason: str):
        raise CdrError(f'not a serialized {self.msg_type.type_name}: {reason}')

    def _need(self, data, offset: int, size: int, what: str) -> None:
        if offset + size > len(data):
            self._refuse(f'{what} needs bytes {offset}..{offset + size} of a message of {len(data)} bytes')

    def decode(self, data) -> DecodedMessage:
        """The message of ``data`` (bytes as a raw subscription gets them); raises ``CdrError`` when the
        bytes are not a message of this type (too short, a count beyond the end, bytes after the end, a
        string without its NUL or not UTF-8, another encoding)."""
        if not isinstance(data, bytes):
            data = bytes(data)  # views into a bytes object are read-only; a bytearray could change under them
        self._need(data, 0, ENCAPSULATION_SIZE + _HEADER.size, 'the header')
        if data[:2] != ENCAPSULATION_CDR_LE:
            self._refuse(f'encapsulation {data[:2].hex()} is not CDR little endian (0001)')
        sec, nanosec, frame_length = _HEADER.unpack_from(data, ENCAPSULATION_SIZE)
        frame_at = ENCAPSULATION_SIZE + _HEADER.size
        frame_id = self._string(data, frame_at, frame_length, 'frame_id')
        names_at = _align(frame_at + frame_length, 4)
        layout = self._layout(names_at)
        stamp = _Stamp(sec, nanosec)
        if data.startswith(layout.names_bytes, names_at) or self._names_equal_but_padding(data, layout):
            arrays = self._fixed_arrays(data, layout)
            if arrays is not None:
                return DecodedMessage(self.msg_type, self.expected_names, stamp, frame_id, self.expected_names,
                                      self._expected_names_error, arrays)
        names, arrays = self._parse(data, names_at)
        names_error = validation.check_names(names, self.expected_names)
        return DecodedMessage(self.msg_type, self.expected_names, stamp, frame_id,
                              self.expected_names if names_error is None else names, names_error, arrays)

    @staticmethod
    def _names_equal_but_padding(data: bytes, layout: _Layout) -> bool:
        """Whether the names section equals the expected one on every byte but padding (a serializer that
        leaves garbage in its padding, as ``serialize_message`` does)."""
        if layout.names_at + len(layout.names_bytes) > len(data):
            return False
        section = np.frombuffer(data, dtype=np.uint8, count=len(layout.names_bytes), offset=layout.names_at)
        return bool(np.array_equal(section & layout.names_mask, layout.names_masked))

    def _fixed_arrays(self, data: bytes, layout: _Layout):
        """The arrays at the layout's offsets, or None when a count is not the expected one or the bytes end
        elsewhere (the general parse then decides)."""
        size = len(data)
        if layout.end > size:
            return None
        arrays = {}
        for field, count_at, data_at, count in zip(self.msg_type.float64_fields, layout.count_offsets,
                                                    layout.data_offsets, layout.counts):
            if _UINT32.unpack_from(data, count_at)[0] != count:
                return None
            arrays[field] = np.frombuffer(data, dtype='<f8', count=count, offset=data_at)
        end = layout.end
        if self.msg_type.uint8_field:
            count = _UINT32.unpack_from(data, layout.uint8_count_at)[0]
            if end + count > size:
                return None
            arrays[self.msg_type.uint8_field] = np.frombuffer(data, dtype=np.uint8, count=count, offset=end)
            end += count
        if size - end > self.msg_type.max_trailing:
            return None
        return arrays

    def _string(self, data: bytes, at: int, length: int, what: str) -> str:
        """The string whose length field (``length``, NUL included) precedes byte ``at``."""
        self._need(data, at, length, what)
        if length == 0:
            return ''  # Fast CDR writes '' as length 1 and a NUL, but reads length 0 as '' too
        if data[at + length - 1] != 0:
            self._refuse(f'{what} (bytes {at}..{at + length}) does not end with a NUL')
        try:
            return data[at:at + length - 1].decode('utf-8')
        except UnicodeDecodeError as error:
            self._refuse(f'{what} is not UTF-8 ({error.reason} at byte {at + error.start})')

    def _count(self, data: bytes, at: int, what: str, item_size: int) -> int:
        self._need(data, at, 4, f'the count of {what}')
        count = _UINT32.unpack_from(data, at)[0]
        # Checked before any loop: a corrupt count of 4e9 must not cost 4e9 iterations.
        if at + 4 + count * item_size > len(data):
            self._refuse(f'{what} counts {count} entries of at least {item_size} bytes from byte {at + 4}, '
                         f'beyond the end of a message of {len(data)} bytes')
        return count

    def _parse(self, data: bytes, names_at: int) -> tuple:
        """(names, arrays) of a message of any shape, read field after field."""
        names = []
        count = self._count(data, names_at, 'name', 4)
        position = names_at + 4
        for i in range(count):
            at = _align(position, 4)
            self._need(data, at, 4, f'the length of name {i}')
            length = _UINT32.unpack_from(data, at)[0]
            names.append(self._string(data, at + 4, length, f'name {i}'))
            position = at + 4 + length
        arrays = {}
        for field in self.msg_type.float64_fields:
            at = _align(position, 4)
            count = self._count(data, at, field, 8)
            position = at + 4
            if count:
                position = _align(position, 8)
                self._need(data, position, 8 * count, field)
            arrays[field] = np.frombuffer(data, dtype='<f8', count=count, offset=position)
            position += 8 * count
        if self.msg_type.uint8_field:
            field = self.msg_type.uint8_field
            at = _align(position, 4)
            count = self._count(data, at, field, 1)
            position = at + 4
            arrays[field] = np.frombuffer(data, dtype=np.uint8, count=count, offset=position)
            position += count
        if len(data) - position > self.msg_type.max_trailing:
            self._refuse(f'{len(data) - position} bytes after the end of the message (byte {position}); '
                         f'at most {self.msg_type.max_trailing} may follow')
        return names, arrays


class CdrEncoder:
    """Writes messages of one type for a fixed name list into one preallocated buffer. The arrays are
    writable numpy views into it, attributes named as the fields (``encoder.current[:] = amperes``);
    the float64 arrays of ``filled_fields`` (default: all) have one entry per name, the others none;
    MuscleState's status has one entry per name unless ``status=False``.

    Per message: fill the views, ``set_stamp``, publish ``to_bytes()``."""

    def __init__(self, msg_type: CdrMessageType, names, frame_id: str = '', filled_fields=None,
                 status: bool = True):
        self.msg_type = msg_type
        self.names = list(names)
        filled = msg_type.float64_fields if filled_fields is None else tuple(filled_fields)
        n = len(self.names)
        frame_chunk, position = _encode_string(frame_id, ENCAPSULATION_SIZE + 8)
        names_at = _align(position, 4)
        names_bytes, _ = _encode_names(self.names, names_at)
        chunks = [ENCAPSULATION_CDR_LE + b'\x00\x00', bytes(8), frame_chunk, bytes(names_at - position),
                  names_bytes]
        position = names_at + len(names_bytes)
        offsets = {}
        for field in msg_type.float64_fields:
            count = n if field in filled else 0
            at = _align(position, 4)
            chunks.append(bytes(at - position) + _UINT32.pack(count))
            position = at + 4
            if count:
                at = _align(position, 8)
                chunks.append(bytes(at - position + 8 * count))
                position = at
            offsets[field] = (position, count, '<f8')
            position += 8 * count
        if msg_type.uint8_field:
            count = n if status else 0
            at = _align(position, 4)
            chunks.append(bytes(at - position) + _UINT32.pack(count) + bytes(count))
            offsets[msg_type.uint8_field] = (at + 4, count, np.uint8)
        self.buffer = bytearray(b''.join(chunks))
        self.arrays = {}
        for field, (offset, count, dtype) in offsets.items():
            view = np.frombuffer(self.buffer, dtype=dtype, count=count, offset=offset)
            self.arrays[field] = view
            setattr(self, field, view)

    def set_stamp(self, sec: int, nanosec: int) -> None:
        """header.stamp: ``sec`` (s, int32) and ``nanosec`` (ns, uint32)."""
        struct.pack_into('<iI', self.buffer, ENCAPSULATION_SIZE, sec, nanosec)

    def set_stamp_ns(self, stamp_ns: int) -> None:
        """header.stamp from integer nanoseconds."""
        self.set_stamp(*divmod(int(stamp_ns), 1_000_000_000))

    def to_bytes(self) -> bytes:
        """The message as it stands, as ``Publisher.publish`` takes it (a copy: the buffer is reused)."""
        return bytes(self.buffer)


def check_muscle_states(msg: DecodedMessage, limits: MuscleLimits = None) -> str:
    """``validation.check_muscle_states`` of a decoded MuscleState, against its decoder's names."""
    return msg.names_error or validation.check_muscle_state_values(msg, msg.expected_names, limits)


def check_muscle_stiffness(msg: DecodedMessage, max_length: float = validation.MAX_MUSCLE_LENGTH) -> str:
    """``validation.check_muscle_stiffness`` of a decoded MuscleStiffness, against its decoder's names."""
    return msg.names_error or validation.check_muscle_stiffness_values(msg, msg.expected_names, max_length)


def check_muscle_tensions(msg: DecodedMessage, load_cell_limit: float = float('inf')) -> str:
    """``validation.check_muscle_tensions`` of a decoded MuscleTension, against its decoder's names."""
    return msg.names_error or validation.check_muscle_tension_values(msg, msg.expected_names, load_cell_limit)


def check_muscle_command(msg: DecodedMessage, max_current: float) -> str:
    """``validation.check_muscle_command`` of a decoded MuscleCommand, against its decoder's names."""
    return msg.names_error or validation.check_muscle_command_values(msg, msg.expected_names, max_current)


def check_joint_states(msg: DecodedMessage, fields=('position',), lower=None, upper=None,
                       margin: float = validation.JOINT_RANGE_MARGIN) -> str:
    """``validation.check_joint_states`` of a decoded JointState, against its decoder's names."""
    return msg.names_error or validation.check_joint_state_values(msg, msg.expected_names, fields, lower, upper,
                                                                  margin)
