"""aic_common.wire.cdr_codec against rclpy's own serializer, the independent source of every expected byte.

``serialize_message`` leaves the padding bytes of its buffer uninitialised (garbage from the heap) and
returns up to 4 unused bytes per float64 array at the end (its size estimate). For a byte-for-byte
comparison the reference serializer runs in a subprocess whose heap hands out zeroed memory (glibc:
perturb=255 fills every malloc with 0x00, tcache off so that no allocation bypasses it); the encoder's
bytes must then equal the reference up to that zeroed unused end. In this process the reference bytes keep
their garbage, which the decoder must read through.
"""

import array
import math
import os
import pickle
import struct
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from aic_common.checks import validation
from aic_common.checks.validation import MuscleLimits, StampOrder
from aic_common.wire import cdr_codec
from aic_common.wire.cdr_codec import (
    JOINT_STATE,
    MUSCLE_COMMAND,
    MUSCLE_STATE,
    MUSCLE_STIFFNESS,
    MUSCLE_TENSION,
    CdrDecoder,
    CdrEncoder,
    CdrError,
)
from aic_interfaces.msg import MuscleCommand, MuscleState, MuscleStiffness, MuscleTension

TYPES = {MUSCLE_STATE: MuscleState, MUSCLE_STIFFNESS: MuscleStiffness, MUSCLE_TENSION: MuscleTension,
         MUSCLE_COMMAND: MuscleCommand, JOINT_STATE: JointState}
SIZES = (0, 1, 3, 116)
FRAME_IDS = ('', 'a', 'abc', 'abcd', 'world_frame')
"""Lengths 0 to 11: the names section then starts at every offset mod 8 the header allows."""


def names_of(count: int, shift: int = 0) -> list:
    """``count`` unique names of 1 to 13 characters, so that every string ends at every offset mod 4."""
    return [f'm{i}' + 'x' * ((i + shift) % 12) for i in range(count)]


def content(spec, names, frame_id='', stamp=(12, 345_678_901), lengths=None, status_count=None, seed=0):
    """The fields of a message: header, names, and float64 arrays of ``lengths`` (field -> count; default
    one entry per name) holding distinct values; status (MuscleState) of ``status_count`` entries."""
    rng = np.random.default_rng(seed)
    n = len(names)
    lengths = lengths or {}
    fields = {field: (rng.normal(size=lengths.get(field, n)) * 10.0).tolist() for field in spec.float64_fields}
    if spec.uint8_field:
        fields[spec.uint8_field] = bytes(rng.integers(0, 8, n if status_count is None else status_count,
                                                      dtype=np.uint8))
    return {'sec': stamp[0], 'nanosec': stamp[1], 'frame_id': frame_id, 'name': list(names), 'fields': fields}


def typed(spec, fields: dict):
    """The rclpy message of ``content``."""
    msg = TYPES[spec]()
    msg.header.stamp.sec, msg.header.stamp.nanosec = fields['sec'], fields['nanosec']
    msg.header.frame_id = fields['frame_id']
    msg.name = fields['name']
    for field, values in fields['fields'].items():
        setattr(msg, field, values if isinstance(values, bytes) else array.array('d', values))
    return msg


def encode(spec, fields: dict) -> bytes:
    """The codec's bytes of ``content`` (every float64 array empty or one entry per name)."""
    n = len(fields['name'])
    filled = [field for field in spec.float64_fields if len(fields['fields'][field]) == n and n]
    status = bool(spec.uint8_field and len(fields['fields'][spec.uint8_field]))
    encoder = CdrEncoder(spec, fields['name'], fields['frame_id'], filled_fields=filled, status=status)
    for field, view in encoder.arrays.items():
        view[:] = np.frombuffer(fields['fields'][field], dtype=np.uint8) if view.dtype == np.uint8 else \
            fields['fields'][field]
    encoder.set_stamp(fields['sec'], fields['nanosec'])
    return encoder.to_bytes()


REFERENCE_SERVER = textwrap.dedent('''
    import array, pickle, struct, sys
    from rclpy.serialization import serialize_message
    from aic_interfaces.msg import MuscleCommand, MuscleState, MuscleStiffness, MuscleTension
    from sensor_msgs.msg import JointState
    classes = {c.__name__: c for c in (MuscleCommand, MuscleState, MuscleStiffness, MuscleTension, JointState)}
    source, sink = sys.stdin.buffer, sys.stdout.buffer
    while True:
        head = source.read(4)
        if len(head) < 4:
            break
        class_name, fields = pickle.loads(source.read(struct.unpack('<I', head)[0]))
        msg = classes[class_name]()
        msg.header.stamp.sec, msg.header.stamp.nanosec = fields['sec'], fields['nanosec']
        msg.header.frame_id = fields['frame_id']
        msg.name = fields['name']
        for field, values in fields['fields'].items():
            setattr(msg, field, values if isinstance(values, bytes) else array.array('d', values))
        data = serialize_message(msg)
        sink.write(struct.pack('<I', len(data)) + data)
        sink.flush()
''')


class ZeroedHeapSerializer:
    """``serialize_message`` in a subprocess whose padding and unused bytes are all 0."""

    def __init__(self):
        env = dict(os.environ, GLIBC_TUNABLES='glibc.malloc.tcache_count=0:glibc.malloc.perturb=255')
        self.process = subprocess.Popen([sys.executable, '-c', REFERENCE_SERVER], env=env, stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE)

    def __call__(self, spec, fields: dict) -> bytes:
        request = pickle.dumps((TYPES[spec].__name__, fields))
        self.process.stdin.write(struct.pack('<I', len(request)) + request)
        self.process.stdin.flush()
        size = struct.unpack('<I', self.process.stdout.read(4))[0]
        return self.process.stdout.read(size)

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=10)


@pytest.fixture(scope='module')
def reference():
    serializer = ZeroedHeapSerializer()
    yield serializer
    serializer.close()


def assert_same_bytes(spec, ours: bytes, theirs: bytes) -> None:
    """``theirs`` (zeroed heap) is ``ours`` followed by the serializer's unused zero bytes: 0 to 4 per
    float64 array, in steps of 4."""
    unused = len(theirs) - len(ours)
    assert 0 <= unused <= 4 * len(spec.float64_fields) and unused % 4 == 0, (len(ours), len(theirs))
    assert ours == theirs[:len(ours)], f'\nours   {ours.hex(" ")}\ntheirs {theirs.hex(" ")}'
    assert theirs[len(ours):] == bytes(unused)


def assert_decoded_as(decoded, msg) -> None:
    """Every field of ``decoded`` equals the typed ``msg`` bit for bit (NaN payloads and -0.0 too)."""
    assert (decoded.header.stamp.sec, decoded.header.stamp.nanosec) == (msg.header.stamp.sec,
                                                                        msg.header.stamp.nanosec)
    assert decoded.header.frame_id == msg.header.frame_id
    assert list(decoded.name) == list(msg.name)
    for field in decoded.msg_type.float64_fields:
        view = getattr(decoded, field)
        assert not view.flags.writeable
        assert view.tobytes() == np.asarray(getattr(msg, field), dtype='<f8').tobytes(), field
    if decoded.msg_type.uint8_field:
        assert getattr(decoded, decoded.msg_type.uint8_field).tobytes() == bytes(msg.status)


# --- byte for byte against serialize_message / deserialize_message ------------------------------------------

@pytest.mark.parametrize('spec', TYPES, ids=lambda spec: spec.type_name.rsplit('/', 1)[1])
@pytest.mark.parametrize('count', SIZES)
def test_encoder_writes_the_bytes_of_serialize_message(reference, spec, count):
    for frame_id in FRAME_IDS:
        for shift in (0, 5):
            fields = content(spec, names_of(count, shift), frame_id, seed=count + shift)
            if spec is JOINT_STATE:  # as the estimate and the ground truth: no effort
                fields['fields']['effort'] = []
            ours = encode(spec, fields)
            assert_same_bytes(spec, ours, reference(spec, fields))
            assert_decoded_as(CdrDecoder(spec, fields['name']).decode(ours), deserialize_message(ours, TYPES[spec]))


@pytest.mark.parametrize('spec', TYPES, ids=lambda spec: spec.type_name.rsplit('/', 1)[1])
@pytest.mark.parametrize('count', SIZES)
def test_decoder_reads_serialize_message_with_its_garbage_padding(spec, count):
    for frame_id in FRAME_IDS:
        fields = content(spec, names_of(count, len(frame_id)), frame_id, seed=count)
        msg = typed(spec, fields)
        decoded = CdrDecoder(spec, fields['name']).decode(serialize_message(msg))
        assert decoded.names_error is None
        assert decoded.name is not None and list(decoded.name) == fields['name']
        assert_decoded_as(decoded, msg)


def test_empty_status_and_joint_state_shapes_round_trip(reference):
    """Empty arrays take no alignment: a JointState of positions only, of nothing, MuscleState without
    status."""
    names = names_of(3)
    cases = [(JOINT_STATE, {'velocity': 0, 'effort': 0}, None), (JOINT_STATE, {'position': 0, 'velocity': 0,
                                                                               'effort': 0}, None),
             (JOINT_STATE, {}, None), (MUSCLE_STATE, {}, 0)]
    for spec, lengths, status_count in cases:
        fields = content(spec, names, 'base', lengths=lengths, status_count=status_count)
        ours = encode(spec, fields)
        assert_same_bytes(spec, ours, reference(spec, fields))
        filled = [field for field in spec.float64_fields if lengths.get(field, 3)]
        decoded = CdrDecoder(spec, names, filled_fields=filled).decode(ours)
        assert_decoded_as(decoded, deserialize_message(ours, TYPES[spec]))


def test_any_array_length_is_decoded_as_the_typed_deserializer_reads_it():
    """A message whose arrays are not one per name (another shape than the decoder expects) is still read,
    field by field, so that the checks can name the wrong length."""
    names = names_of(3)
    for lengths in ({'position': 2}, {'velocity': 5}, {'effort': 1}, {'position': 0, 'velocity': 4}):
        msg = typed(JOINT_STATE, content(JOINT_STATE, names, 'x', lengths=lengths))
        decoded = CdrDecoder(JOINT_STATE, names, filled_fields=('position', 'velocity')).decode(
            serialize_message(msg))
        assert_decoded_as(decoded, msg)
        assert decoded.names_error is None


def test_encoder_bytes_are_the_wire_bytes_of_a_typed_publisher():
    """What a raw subscription receives from a typed publisher, to the byte and to the length."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from aic_common import ros_domain

    names = names_of(3)
    fields = content(MUSCLE_STATE, names, 'w')
    received = []
    with ros_domain.isolated_ros_environment():
        context = Context()
        rclpy.init(context=context)
        try:
            node = rclpy.create_node('cdr_codec_wire_test', context=context)
            node.create_subscription(MuscleState, '/wire', received.append, 10, raw=True)
            publisher = node.create_publisher(MuscleState, '/wire', 10)
            executor = SingleThreadedExecutor(context=context)
            executor.add_node(node)
            for _ in range(100):
                if publisher.get_subscription_count():
                    break
                executor.spin_once(timeout_sec=0.05)
            publisher.publish(typed(MUSCLE_STATE, fields))
            publisher.publish(encode(MUSCLE_STATE, fields))
            for _ in range(100):
                if len(received) == 2:
                    break
                executor.spin_once(timeout_sec=0.05)
            node.destroy_node()
        finally:
            rclpy.try_shutdown(context=context)
    assert len(received) == 2
    assert received[0] == received[1] == encode(MUSCLE_STATE, fields)


# --- hypothesis -----------------------------------------------------------------------------------------------

name_text = st.text(st.characters(codec='utf-8', exclude_characters='\x00'), max_size=12)
float64 = st.floats(allow_nan=True, allow_infinity=True, width=64)


@st.composite
def messages(draw, shape='encodable'):
    """(spec, content) of any per-tick type: names of any length (unique or not), any float64 including
    NaN, inf and -0.0, any stamp. ``encodable``: each array empty or one per name; otherwise any length."""
    spec = draw(st.sampled_from(list(TYPES)))
    names = draw(st.lists(name_text, max_size=8))
    n = len(names)
    fields = {}
    for field in spec.float64_fields:
        count = draw(st.sampled_from((0, n)) if shape == 'encodable' else st.integers(0, n + 2))
        fields[field] = draw(st.lists(float64, min_size=count, max_size=count))
    if spec.uint8_field:
        count = draw(st.sampled_from((0, n)) if shape == 'encodable' else st.integers(0, n + 2))
        fields[spec.uint8_field] = bytes(draw(st.lists(st.integers(0, 255), min_size=count, max_size=count)))
    return spec, {'sec': draw(st.integers(-2**31, 2**31 - 1)), 'nanosec': draw(st.integers(0, 2**32 - 1)),
                  'frame_id': draw(name_text), 'name': names, 'fields': fields}


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(messages())
def test_hypothesis_encoder_matches_serialize_message(reference, message):
    spec, fields = message
    ours = encode(spec, fields)
    assert_same_bytes(spec, ours, reference(spec, fields))


@settings(max_examples=300, deadline=None)
@given(messages(shape='any'))
def test_hypothesis_decoder_matches_deserialize_message(message):
    spec, fields = message
    msg = typed(spec, fields)
    data = serialize_message(msg)
    decoded = CdrDecoder(spec, fields['name']).decode(data)
    assert_decoded_as(decoded, msg)
    assert decoded.names_error == validation.check_names(fields['name'], fields['name'])
    # Expecting other names: the names are decoded and judged as check_names judges them.
    other = CdrDecoder(spec, ['other'] + fields['name']).decode(data)
    assert_decoded_as(other, msg)
    assert other.names_error == validation.check_names(fields['name'], ['other'] + fields['name'])


@settings(max_examples=300, deadline=None)
@given(messages(shape='any'), st.data())
def test_hypothesis_corrupted_bytes_are_decoded_or_refused_with_cdr_error(message, data):
    """Any byte changed, any cut, any appended bytes: decode returns or raises CdrError, nothing else."""
    spec, fields = message
    raw = bytearray(encode(spec, fields) if all(len(v) in (0, len(fields['name'])) for v in
                                                 fields['fields'].values()) else serialize_message(typed(spec, fields)))
    for _ in range(data.draw(st.integers(1, 4))):
        raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
    raw = raw[:data.draw(st.integers(0, len(raw)))] + bytes(data.draw(st.lists(st.integers(0, 255), max_size=12)))
    try:
        CdrDecoder(spec, fields['name']).decode(bytes(raw))
    except CdrError as error:
        assert str(error).startswith(f'not a serialized {spec.type_name}: ')


# --- malformed bytes ------------------------------------------------------------------------------------------

@pytest.mark.parametrize('spec', TYPES, ids=lambda spec: spec.type_name.rsplit('/', 1)[1])
def test_every_truncation_is_refused_as_the_typed_deserializer_refuses_it(spec):
    names = names_of(3)
    fields = content(spec, names, 'ab')
    data = encode(spec, fields)
    decoder = CdrDecoder(spec, names)
    for cut in range(len(data)):
        with pytest.raises(RuntimeError):   # rclpy raises its RMWError, a RuntimeError
            deserialize_message(data[:cut], TYPES[spec])
        with pytest.raises(CdrError, match=f'^not a serialized {spec.type_name}: .*'):
            decoder.decode(data[:cut])


def test_refusals_say_why():
    names = names_of(3)
    decoder = CdrDecoder(MUSCLE_STATE, names)
    data = encode(MUSCLE_STATE, content(MUSCLE_STATE, names))
    at_name_count = 4 + 8 + 4 + 4  # encapsulation, stamp, frame_id '' (length 1, NUL, padding 3)
    cases = {
        'truncated header': (data[:10], r'the header needs bytes 0\.\.16 of a message of 10 bytes'),
        'big endian': (b'\x00\x00' + data[2:], 'encapsulation 0000 is not CDR little endian'),
        'name count beyond the end': (data[:at_name_count] + struct.pack('<I', 10**9) + data[at_name_count + 4:],
                                      'name counts 1000000000 entries'),
        'frame_id without NUL': (data[:16] + b'x' + data[17:], r'frame_id \(bytes 16\.\.17\) does not end with a NUL'),
        'bytes after the end': (data + bytes(24), '24 bytes after the end of the message'),
        'not UTF-8': (data[:28] + b'\xff' + data[29:], 'name 0 is not UTF-8'),
    }
    assert data[28:30] == b'm0'
    for _case, (bad, reason) in cases.items():
        with pytest.raises(CdrError, match=reason):
            decoder.decode(bad)


def test_wrong_counts_are_refused_or_reported_as_the_typed_checks_report_them():
    names = names_of(3)
    decoder = CdrDecoder(MUSCLE_TENSION, names)
    data = bytearray(encode(MUSCLE_TENSION, content(MUSCLE_TENSION, names)))
    # The tension count, 4 bytes of padding, the three doubles: names end at payload byte 45, the count sits
    # at 48, the doubles at 56 (8-aligned).
    count_at = len(data) - 3 * 8 - 4 - 4
    assert struct.unpack_from('<I', data, count_at)[0] == 3
    struct.pack_into('<I', data, count_at, 4)  # one more than the bytes hold
    with pytest.raises(CdrError, match='tension counts 4 entries of at least 8 bytes'):
        decoder.decode(bytes(data))
    # A shorter tension array as serialize_message writes it: decoded and refused by the check, same text.
    short = typed(MUSCLE_TENSION, content(MUSCLE_TENSION, names, lengths={'tension': 2}))
    assert cdr_codec.check_muscle_tensions(decoder.decode(serialize_message(short))) == \
        validation.check_muscle_tensions(short, names) == 'tension has 2 entries for 3 names'


SAME_LAYOUT = ({MUSCLE_TENSION, MUSCLE_COMMAND}, {MUSCLE_STIFFNESS, JOINT_STATE})
"""Types whose bytes cannot be told apart: a header, names and as many float64 arrays. Only the topic's
DDS type separates them (and, between muscles and joints, the names)."""


@pytest.mark.parametrize('effort', (0, 3))
def test_bytes_of_another_type_are_refused(effort):
    names = names_of(3)
    for spec in TYPES:
        data = encode(spec, content(spec, names, 'f', lengths={'effort': effort}))
        for other in TYPES:
            if other is spec or {spec, other} in SAME_LAYOUT:
                continue
            with pytest.raises(CdrError):
                CdrDecoder(other, names).decode(data)


# --- the same error text as the typed checks ------------------------------------------------------------------

LIMITS = MuscleLimits(load_cell_limit=539.0, max_current=10.0)


def valid_content(spec, names):
    fields = content(spec, names, stamp=(3, 0))
    for key, values in fields['fields'].items():
        if not isinstance(values, bytes):
            fields['fields'][key] = [0.25] * len(values)  # inside every documented range
        else:
            fields['fields'][key] = bytes(len(values))
    return fields


def bad_messages():
    """(spec, description, change of a valid content) pairs covering every check."""
    def set_value(field, index, value):
        def change(fields):
            fields['fields'][field][index] = value
        return change

    def set_names(names):
        def change(fields):
            fields['name'] = names
        return change

    def resize(field, count):
        def change(fields):
            values = fields['fields'][field]
            fields['fields'][field] = (values * 3)[:count] if not isinstance(values, bytes) else bytes(count)
        return change

    def set_status(values):
        def change(fields):
            fields['fields']['status'] = bytes(values)
        return change

    return [
        (MUSCLE_STATE, 'NaN length', set_value('length', 1, math.nan)),
        (MUSCLE_STATE, 'inf current', set_value('current', 2, math.inf)),
        (MUSCLE_STATE, 'negative tension', set_value('tension', 0, -1.0)),
        (MUSCLE_STATE, 'tension above the load cell', set_value('tension', 2, 600.0)),
        (MUSCLE_STATE, 'zero length', set_value('length', 0, 0.0)),
        (MUSCLE_STATE, 'hot module', set_value('temperature', 1, 200.0)),
        (MUSCLE_STATE, 'current above the limit', set_value('current', 0, -11.0)),
        (MUSCLE_STATE, 'short velocity', resize('velocity', 2)),
        (MUSCLE_STATE, 'long temperature', resize('temperature', 4)),
        (MUSCLE_STATE, 'status of 2', resize('status', 2)),
        (MUSCLE_STATE, 'unknown flag', set_status([0, 8, 0])),
        (MUSCLE_STATE, 'names reordered', set_names(['m1x', 'm0', 'm2xx'])),
        (MUSCLE_STATE, 'unknown name', set_names(['m0', 'm1x', 'other'])),
        (MUSCLE_STATE, 'missing name', set_names(['m0', 'm1x'])),
        (MUSCLE_STATE, 'duplicate name', set_names(['m0', 'm0', 'm1x'])),
        (MUSCLE_STATE, 'no names', set_names([])),
        (MUSCLE_STIFFNESS, 'negative stiffness', set_value('stiffness', 1, -5.0)),
        (MUSCLE_STIFFNESS, 'zero target length', set_value('target_length', 2, 0.0)),
        (MUSCLE_STIFFNESS, 'NaN s', set_value('s', 0, math.nan)),
        (MUSCLE_STIFFNESS, 'short s', resize('s', 1)),
        (MUSCLE_TENSION, 'negative tension', set_value('tension', 1, -0.5)),
        (MUSCLE_TENSION, 'tension above the load cell', set_value('tension', 1, 540.0)),
        (MUSCLE_TENSION, 'unknown name', set_names(['m0', 'm1x', 'm9'])),
        (MUSCLE_COMMAND, 'current above the limit', set_value('current', 2, 10.5)),
        (MUSCLE_COMMAND, 'inf current', set_value('current', 0, -math.inf)),
        (MUSCLE_COMMAND, 'empty current', resize('current', 0)),
        (JOINT_STATE, 'position outside the range', set_value('position', 1, 3.0)),
        (JOINT_STATE, 'NaN velocity', set_value('velocity', 2, math.nan)),
        (JOINT_STATE, 'no velocity', resize('velocity', 0)),
        (JOINT_STATE, 'names reordered', set_names(['m0', 'm2xx', 'm1x'])),
    ]


def both_checks(spec, msg, data, names):
    """(typed error, raw error) of the same message."""
    lower, upper = [-1.0] * len(names), [1.0] * len(names)
    decoded = CdrDecoder(spec, names, filled_fields=('position', 'velocity') if spec is JOINT_STATE else None
                         ).decode(data)
    if spec is MUSCLE_STATE:
        return (validation.check_muscle_states(msg, names, LIMITS), cdr_codec.check_muscle_states(decoded, LIMITS))
    if spec is MUSCLE_STIFFNESS:
        return validation.check_muscle_stiffness(msg, names), cdr_codec.check_muscle_stiffness(decoded)
    if spec is MUSCLE_TENSION:
        return (validation.check_muscle_tensions(msg, names, LIMITS.load_cell_limit),
                cdr_codec.check_muscle_tensions(decoded, LIMITS.load_cell_limit))
    if spec is MUSCLE_COMMAND:
        return (validation.check_muscle_command(msg, names, LIMITS.max_current),
                cdr_codec.check_muscle_command(decoded, LIMITS.max_current))
    fields = ('position', 'velocity')
    return (validation.check_joint_states(msg, names, fields, lower, upper),
            cdr_codec.check_joint_states(decoded, fields, lower, upper))


@pytest.mark.parametrize('spec, case, change', bad_messages(), ids=[case[1] for case in bad_messages()])
def test_raw_checks_give_the_typed_checks_error_text(spec, case, change):
    names = names_of(3)
    fields = valid_content(spec, names)
    if spec is JOINT_STATE:
        fields['fields']['effort'] = []
    assert both_checks(spec, typed(spec, fields), serialize_message(typed(spec, fields)), names) == (None, None)
    change(fields)
    msg = typed(spec, fields)
    typed_error, raw_error = both_checks(spec, msg, serialize_message(msg), names)
    assert typed_error is not None
    assert raw_error == typed_error


def test_typed_check_texts_are_the_documented_ones():
    """A few texts spelled out, so that a change of the shared text is seen here too."""
    names = names_of(3)
    fields = valid_content(MUSCLE_STATE, names)
    fields['fields']['tension'][1] = -2.0
    msg = typed(MUSCLE_STATE, fields)
    decoded = CdrDecoder(MUSCLE_STATE, names).decode(serialize_message(msg))
    assert cdr_codec.check_muscle_states(decoded, LIMITS) == 'tension of m1x = -2 N outside [0, 539] N'
    fields = valid_content(MUSCLE_STATE, names)
    fields['name'] = ['m0', 'm1x', 'zz']
    decoded = CdrDecoder(MUSCLE_STATE, names).decode(serialize_message(typed(MUSCLE_STATE, fields)))
    assert cdr_codec.check_muscle_states(decoded, LIMITS) == \
        "name set differs from the description: unknown ['zz'], missing ['m2xx']"


@pytest.mark.parametrize('stamp, newest, text', [
    ((-1, 0), None, 'negative stamp (-1 s)'),
    ((1, 1_000_000_000), None, 'stamp nanosec 1000000000 outside [0, 1e9)'),
    ((1, 0), (1, 500), 'out-of-order stamp 1000000000 ns: 5e-07 s older than the newest accepted 1000000500 ns'),
    ((1, 0), (5, 0), 'stale stamp 1000000000 ns: 4 s older than the newest accepted 5000000000 ns'),
])
def test_stamp_checks_on_the_decoded_header_give_the_typed_text(stamp, newest, text):
    names = names_of(2)
    fields = valid_content(MUSCLE_COMMAND, names)
    fields['sec'], fields['nanosec'] = stamp
    msg = typed(MUSCLE_COMMAND, fields)
    decoded = CdrDecoder(MUSCLE_COMMAND, names).decode(serialize_message(msg))
    typed_order, raw_order = StampOrder(), StampOrder()
    if newest is not None:
        newest_fields = dict(fields, sec=newest[0], nanosec=newest[1])
        typed_order.accept(typed(MUSCLE_COMMAND, newest_fields).header.stamp)
        raw_order.accept(CdrDecoder(MUSCLE_COMMAND, names).decode(
            serialize_message(typed(MUSCLE_COMMAND, newest_fields))).header.stamp)
    assert typed_order.check(msg.header.stamp) == raw_order.check(decoded.header.stamp) == text
    assert validation.check_stamp(decoded.header.stamp) == validation.check_stamp(msg.header.stamp)
    assert decoded.stamp_ns() == stamp[0] * 1_000_000_000 + stamp[1]


def test_encoder_views_write_in_place_and_stamp_from_ns():
    names = names_of(116)
    encoder = CdrEncoder(MUSCLE_COMMAND, names)
    currents = np.linspace(-2.0, 2.0, 116)
    encoder.current[:] = currents
    encoder.set_stamp_ns(7_000_000_123)
    msg = deserialize_message(encoder.to_bytes(), MuscleCommand)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (7, 123)
    assert list(msg.name) == names
    np.testing.assert_array_equal(np.asarray(msg.current), currents)
    encoder.current[3] = 9.5  # the buffer is reused: the next message carries the change only
    assert deserialize_message(encoder.to_bytes(), MuscleCommand).current[3] == 9.5
    assert msg.current[3] == currents[3]
