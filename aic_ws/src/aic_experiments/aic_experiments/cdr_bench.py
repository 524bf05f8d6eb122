"""Micro-benchmark of one tick's message handling for 116 muscles, typed against raw (aic_common.wire.cdr_codec).

Typed: deserialize_message of a MuscleState, check_muscle_states, fill a MuscleCommand, serialize_message.
Raw: CdrDecoder.decode of the same bytes, cdr_codec.check_muscle_states, fill the CdrEncoder's view,
to_bytes. Prints the median time per message (us) of a few short repeats. Run with the project's
environment sourced:  cdr_bench [--muscles 116] [--repeats 5] [--number 2000]
"""

import argparse
import array
import timeit

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message

from aic_common.checks import validation
from aic_common.checks.validation import MuscleLimits
from aic_common.wire import cdr_codec
from aic_interfaces.msg import MuscleCommand, MuscleState


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--muscles', type=int, default=116)
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--number', type=int, default=2000, help='messages per repeat')
    options = parser.parse_args()

    names = [f'muscle_{i:03d}_' + 'x' * (i % 7) for i in range(options.muscles)]
    limits = MuscleLimits(load_cell_limit=539.0, max_current=10.0)
    n = len(names)
    state = MuscleState()
    state.header.stamp.sec, state.header.stamp.nanosec = 12, 500_000_000
    state.name = names
    state.length = array.array('d', np.full(n, 0.3))
    state.velocity = array.array('d', np.zeros(n))
    state.tension = array.array('d', np.full(n, 20.0))
    state.temperature = array.array('d', np.full(n, 30.0))
    state.current = array.array('d', np.full(n, 0.5))
    state.status = bytes(n)
    # serialize_message leaves its padding bytes uninitialised; a typed publisher's wire bytes have them 0
    # (test_cdr_codec's wire test), as the encoder writes them. The names of garbage-padded bytes take the
    # decoder's masked comparison, timed separately below.
    garbage_padded = serialize_message(state)
    wire_encoder = cdr_codec.CdrEncoder(cdr_codec.MUSCLE_STATE, names)
    for field, view in wire_encoder.arrays.items():
        view[:] = getattr(state, field)
    wire_encoder.set_stamp(12, 500_000_000)
    data = wire_encoder.to_bytes()
    assert deserialize_message(data, MuscleState) == state
    gain = 0.01  # A/N: a stand-in for the controller, the same arithmetic on both paths

    command = MuscleCommand()
    command.name = names

    def typed_tick():
        msg = deserialize_message(data, MuscleState)
        if validation.check_muscle_states(msg, names, limits) is not None:
            raise AssertionError('the benchmark message must pass')
        command.header.stamp = msg.header.stamp
        command.current = array.array('d', np.asarray(msg.tension) * gain)
        return serialize_message(command)

    decoder = cdr_codec.CdrDecoder(cdr_codec.MUSCLE_STATE, names)
    encoder = cdr_codec.CdrEncoder(cdr_codec.MUSCLE_COMMAND, names)

    def raw_tick():
        msg = decoder.decode(data)
        if cdr_codec.check_muscle_states(msg, limits) is not None:
            raise AssertionError('the benchmark message must pass')
        encoder.set_stamp(msg.header.stamp.sec, msg.header.stamp.nanosec)
        np.multiply(msg.tension, gain, out=encoder.current)
        return encoder.to_bytes()

    assert deserialize_message(raw_tick(), MuscleCommand) == deserialize_message(typed_tick(), MuscleCommand)

    def decode_only():
        decoder.decode(data)

    def decode_garbage_padded():
        decoder.decode(garbage_padded)

    decoded = decoder.decode(data)

    def check_only():
        cdr_codec.check_muscle_states(decoded, limits)

    def typed_decode_only():
        deserialize_message(data, MuscleState)

    deserialized = deserialize_message(data, MuscleState)

    def typed_check_only():
        validation.check_muscle_states(deserialized, names, limits)

    print(f'{n} muscles, MuscleState of {len(data)} bytes; median of {options.repeats} x {options.number} '
          f'messages, us per message')
    for label, function in (('typed tick (deserialize + check + serialize)', typed_tick),
                            ('raw tick (decode + check + encode)', raw_tick),
                            ('  typed deserialize_message', typed_decode_only),
                            ('  typed check_muscle_states', typed_check_only),
                            ('  raw decode', decode_only),
                            ('  raw decode, garbage padding (masked names)', decode_garbage_padded),
                            ('  raw check_muscle_states', check_only)):
        times = timeit.repeat(function, repeat=options.repeats, number=options.number)
        print(f'{label:48s} {np.median(times) / options.number * 1e6:8.1f}')


if __name__ == '__main__':
    main()
