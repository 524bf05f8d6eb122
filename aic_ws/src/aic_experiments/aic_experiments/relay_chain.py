"""relay_chain: the transport's baseline for the graph's lockstep ticks per second.

    relay_chain [--hops 5] [--muscles 3] [--ticks 2000] [--warmup 200] [--timeout 30] [--raw] [--composed]

The graph passes each tick through 5 DDS hops (sim -> EKF -> AIC -> MSC -> current controller -> sim) before
the sim publishes the next one. Here the same number of hops is made of bare rclpy relays (``bench_relay``,
one process each) that republish MuscleState messages unchanged: /bench/hop0 -> relay 1 -> /bench/hop1 ->
... -> /bench/hop{hops-1}, back to the calling process, which plays the sim: it publishes tick k on
/bench/hop0 and sends tick k+1 only once tick k has come back. What the graph loses against this is the
nodes' own work. With ``--raw`` every hop passes the serialized bytes (``raw=True`` subscriptions, bytes
published), as the graph's nodes pass their per-tick topics: the chain the graph's transport now pays.
With ``--composed`` the relays are nodes of one process instead (aic_common's ``component_container``, one
executor, each relay its own name and topics), as launch_graph.sh's composed layout runs the controllers:
the hops between them stay DDS hops, delivered inside the process. Prints the result as JSON: ticks per
second and the round trip's percentiles."""

import argparse
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import rclpy

from aic_common.node.qos import CONTROL_QOS
from aic_common.node.spin import make_executor
from aic_common.ros_domain import graph_domain
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.timing.scheduling import process_cpu_seconds
from aic_common.wire import cdr_codec
from aic_interfaces.msg import MuscleState

RELAY_PACKAGE = 'aic_experiments'
RELAY_EXECUTABLE = 'bench_relay'
"""The relay's executable, and its component's registered name (component_container --node bench_relay)."""
CONTAINER_PACKAGE = 'aic_common'
CONTAINER_EXECUTABLE = 'component_container'
TOPIC_PREFIX = '/bench/hop'
DRIVER_NODE = 'bench_driver'
ARRAY_FIELDS = ('length', 'velocity', 'tension', 'temperature', 'current', 'status')
"""MuscleState's per-muscle arrays besides ``name``."""
POLL_PERIOD = 0.05
"""Wall time (s) between checks while the chain comes up."""
PROBE_PERIOD = 0.2
"""Wall time (s) between probes sent through a chain whose every topic is discovered, until one comes back."""
WAKE_PERIOD = 0.1
"""Wall time (s) a tick waits at most before it looks whether the relays still run."""
STOP_TIMEOUT = 3.0
"""Wall time (s) the relays get to stop after SIGINT before SIGKILL."""


def hop_topic(index: int) -> str:
    return f'{TOPIC_PREFIX}{index}'


def installed_executable(package: str, executable: str, environ=os.environ) -> Path:
    """An installed executable: under $AIC_INSTALL_DIR, else $AIC_ROOT/aic_ws/install (as launch_graph.sh)."""
    install_dir = environ.get('AIC_INSTALL_DIR') or (
        str(Path(environ['AIC_ROOT']) / 'aic_ws' / 'install') if environ.get('AIC_ROOT') else '')
    if not install_dir:
        raise RuntimeError('neither AIC_INSTALL_DIR nor AIC_ROOT is set (source scripts/env.sh)')
    path = Path(install_dir) / package / 'lib' / package / executable
    if not os.access(path, os.X_OK):
        raise RuntimeError(f'{path} is not built (make setup)')
    return path


def relay_arguments(index: int, raw: bool = False) -> list:
    """The ``--ros-args`` of relay ``index`` (1 ...): its own name, hop{index-1} -> hop{index}."""
    return ['--ros-args', '-r', f'__node:={RELAY_EXECUTABLE}_{index}',
            '-p', f'input_topic:={hop_topic(index - 1)}', '-p', f'output_topic:={hop_topic(index)}',
            '-p', f'raw:={str(raw).lower()}']


def relay_commands(hops: int, raw: bool = False, composed: bool = False, environ=os.environ) -> list:
    """(description, command) of each process of a chain of ``hops`` hops: one per relay (``relay i
    (/bench/hop{i-1} -> /bench/hop{i})``), or with ``composed`` one component_container holding them all."""
    indices = range(1, hops)
    if not composed:
        executable = str(installed_executable(RELAY_PACKAGE, RELAY_EXECUTABLE, environ))
        return [(f'relay {i} ({hop_topic(i - 1)} -> {hop_topic(i)})', [executable, *relay_arguments(i, raw)])
                for i in indices]
    command = [str(installed_executable(CONTAINER_PACKAGE, CONTAINER_EXECUTABLE, environ))]
    for index in indices:
        command += ['--node', RELAY_EXECUTABLE, *relay_arguments(index, raw), '--']
    return [(f'the container of relays 1-{hops - 1} ({hop_topic(0)} -> {hop_topic(hops - 1)})', command)]


def muscle_state(muscles: int) -> MuscleState:
    """A MuscleState of ``muscles`` modules (muscle_000, ...) with every array filled, values distinct per
    module so that a reordered or cut array shows. The stamp is left for the tick number."""
    message = MuscleState()
    message.header.frame_id = 'bench'
    message.name = [f'muscle_{i:03d}' for i in range(muscles)]
    message.length = [0.3 + 1e-4 * i for i in range(muscles)]           # m
    message.velocity = [1e-3 * (i % 7 - 3) for i in range(muscles)]    # m/s
    message.tension = [20.0 + 0.5 * i for i in range(muscles)]          # N
    message.temperature = [30.0 + 0.01 * i for i in range(muscles)]    # degC
    message.current = [0.1 + 0.01 * i for i in range(muscles)]         # A
    message.status = [i % 8 for i in range(muscles)]
    return message


def muscle_state_bytes(message: MuscleState) -> cdr_codec.CdrEncoder:
    """``message`` as the raw chain sends it: an encoder holding its serialized bytes, the stamp settable."""
    encoder = cdr_codec.CdrEncoder(cdr_codec.MUSCLE_STATE, message.name, frame_id=message.header.frame_id)
    for field in ARRAY_FIELDS:
        encoder.arrays[field][:] = getattr(message, field)
    return encoder


def raw_stamp_ns(data: bytes) -> int:
    """header.stamp (ns) of a serialized message with a std_msgs/Header first."""
    sec, nanosec = struct.unpack_from('<iI', data, cdr_codec.ENCAPSULATION_SIZE)
    return sec * 1_000_000_000 + nanosec


def differences(sent, received) -> list:
    """Fields of ``received`` that differ from ``sent`` (header, name and the arrays); [] when intact."""
    fields = [] if (sent.header.frame_id == received.header.frame_id
                    and stamp_to_ns(sent.header.stamp) == stamp_to_ns(received.header.stamp)) else ['header']
    if list(sent.name) != list(received.name):
        fields.append('name')
    return fields + [field for field in ARRAY_FIELDS if list(getattr(sent, field)) != list(getattr(received, field))]


def summarise(hops: int, muscles: int, round_trips, elapsed: float) -> dict:
    """The result of a run: ``round_trips`` (s) of the timed ticks, ``elapsed`` (s) the wall time of all of
    them, from sending the first to receiving the last. Ticks per second in 1/s, round trips in ms."""
    milliseconds = np.asarray(round_trips, dtype=float) * 1e3
    return {'hops': hops, 'muscles': muscles, 'ticks': int(milliseconds.size),
            'ticks_per_s': float(milliseconds.size / elapsed),
            'round_trip_ms': {'p50': float(np.percentile(milliseconds, 50)),
                              'p99': float(np.percentile(milliseconds, 99)), 'max': float(milliseconds.max())}}


class _Relays:
    """The relay processes of a chain, each with its output in a temporary file (shown when one fails)."""

    def __init__(self):
        self.processes = []
        self._descriptions = []
        self._logs = []

    def start(self, commands: list, domain_id: int) -> None:
        """Start each (description, command) of ``relay_commands``."""
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
        for description, command in commands:
            log = tempfile.TemporaryFile()
            self._logs.append(log)
            self._descriptions.append(description)
            # A session of its own: a Ctrl-C on the terminal reaches only the caller, which stops each relay once.
            self.processes.append(subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log,
                                                   stderr=subprocess.STDOUT, env=env, start_new_session=True))

    def cpu_seconds(self) -> float:
        """CPU time (s, every thread) the relay processes have used so far."""
        return sum(process_cpu_seconds(process.pid) or 0.0 for process in self.processes)

    def check(self) -> None:
        """Raise RuntimeError if a relay process has exited."""
        for position, process in enumerate(self.processes):
            if process.poll() is not None:
                raise RuntimeError(f'{self._descriptions[position]} exited with status {process.returncode}; '
                                   f'its output:\n{self._tail(position)}')

    def _tail(self, position: int, size: int = 2000) -> str:
        log = self._logs[position]
        log.seek(0)
        return log.read().decode(errors='replace')[-size:]

    def stop(self, timeout: float = STOP_TIMEOUT) -> None:
        """SIGINT to every relay at once, SIGKILL to those still running ``timeout`` s later; all reaped."""
        for process in self.processes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + timeout
        for process in self.processes:
            try:
                process.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        for log in self._logs:
            log.close()


class _Driver:
    """The caller's end of the chain: publishes on /bench/hop0, takes what comes back on the last topic."""

    def __init__(self, node, hops: int, muscles: int, relays: _Relays, raw: bool = False):
        self.node = node
        self.hops = hops
        self.relays = relays
        self.raw = raw
        self.message = muscle_state(muscles)
        self.encoder = muscle_state_bytes(self.message) if raw else None
        self.reply = None
        self.publisher = node.create_publisher(MuscleState, hop_topic(0), CONTROL_QOS)
        self.subscription = node.create_subscription(MuscleState, hop_topic(hops - 1), self._on_reply, CONTROL_QOS,
                                                     raw=raw)
        # An executor of our own with the node added once: rclpy.spin_once adds and removes the node on every
        # call, and rebuilding the wait set each time would be measured as the transport's.
        self.previous_executor = node.executor
        self.executor = make_executor(context=node.context)
        self.executor.add_node(node)

    def _on_reply(self, message):
        self.reply = message

    def _send(self, stamp_ns: int) -> None:
        if self.raw:
            self.encoder.set_stamp_ns(stamp_ns)
            self.publisher.publish(self.encoder.to_bytes())
        else:
            ns_to_stamp(stamp_ns, self.message.header.stamp)
            self.publisher.publish(self.message)

    def _reply_stamp_ns(self) -> int:
        return raw_stamp_ns(self.reply) if self.raw else stamp_to_ns(self.reply.header.stamp)

    def close(self) -> None:
        self.executor.remove_node(self.node)
        self.executor.shutdown(timeout_sec=0)
        if self.previous_executor is not None:
            self.previous_executor.add_node(self.node)
        if self.node.context.ok():  # a Ctrl-C may have shut the caller's context down already
            self.node.destroy_subscription(self.subscription)
            self.node.destroy_publisher(self.publisher)

    def _gaps(self) -> list:
        """Topics of the chain that do not yet show exactly one publisher and one subscriber, and the driver's
        own endpoints not yet matched; [] when the whole chain is discovered."""
        gaps = []
        for index in range(self.hops):
            topic = hop_topic(index)
            publishers, subscribers = self.node.count_publishers(topic), self.node.count_subscribers(topic)
            if (publishers, subscribers) != (1, 1):
                gaps.append(f'{topic} ({publishers} publishers, {subscribers} subscribers; 1 and 1 expected)')
        if self.publisher.get_subscription_count() < 1:
            gaps.append(f'{hop_topic(0)}: the driver\'s publisher not matched')
        if self.subscription.get_publisher_count() < 1:
            gaps.append(f'{hop_topic(self.hops - 1)}: the driver\'s subscription not matched')
        return gaps

    def wait_until_up(self, timeout: float) -> None:
        """Until every topic is discovered, then until a probe (negative stamp) has come back: the graph shows
        discovery, not whether relay i's writer and relay i+1's reader have matched, and a reliable volatile
        writer drops what it publishes before that. A probe that made it through proves every hop."""
        deadline = time.monotonic() + timeout
        while gaps := self._gaps():
            self.relays.check()
            if time.monotonic() > deadline:
                raise RuntimeError(f'the relay chain of {self.hops} hops was not up after {timeout:.1f} s: '
                                   + ', '.join(gaps))
            self.executor.spin_once(timeout_sec=POLL_PERIOD)
        probe, probe_sent = 0, float('-inf')
        while not (self.reply is not None and self._reply_stamp_ns() < 0):
            self.relays.check()
            now = time.monotonic()
            if now > deadline:
                raise RuntimeError(f'every topic of the relay chain of {self.hops} hops is discovered, but no '
                                   f'probe came back through it in {timeout:.1f} s ({-probe} sent)')
            if now - probe_sent >= PROBE_PERIOD:
                probe -= 1
                self._send(probe)
                probe_sent = now
            self.executor.spin_once(timeout_sec=POLL_PERIOD)
        self.reply = None

    def tick(self, tick: int, timeout: float) -> tuple:
        """Send tick ``tick``, wait until it comes back; (the reply, the send time (s, perf_counter))."""
        sent = time.perf_counter()
        self._send(tick)
        deadline = sent + timeout
        while True:
            self.executor.spin_once(timeout_sec=WAKE_PERIOD)
            reply = self.reply
            if reply is not None:
                stamp = self._reply_stamp_ns()
                self.reply = None
                if stamp == tick:
                    return reply, sent
                if stamp >= 0:  # a negative one is a probe still in flight from the start-up
                    raise RuntimeError(f'tick {stamp} came back while tick {tick} was awaited')
                continue
            now = time.perf_counter()
            if now - sent > WAKE_PERIOD:
                self.relays.check()
            if now > deadline:
                raise RuntimeError(f'tick {tick} did not come back through the relay chain of {self.hops} hops '
                                   f'within {timeout:.1f} s')

    def check_intact(self, reply, tick: int) -> None:
        if self.raw:
            self.encoder.set_stamp_ns(tick)
            sent = self.encoder.to_bytes()
            # The middleware pads a payload to a multiple of 4 bytes; the padding comes back with it.
            intact = bytes(reply[:len(sent)]) == sent and len(reply) - len(sent) < 4
            altered = [] if intact else ['the serialized bytes']
        else:
            altered = differences(self.message, reply)
        if altered:
            raise RuntimeError(f'tick {tick} came back altered: {", ".join(altered)}')


def measure_relay_chain(hops: int, muscles: int, ticks: int = 2000, warmup: int = 200, timeout: float = 30.0,
                        node=None, raw: bool = False, composed: bool = False) -> dict:
    """Lockstep ticks per second through ``hops`` DDS hops of bare rclpy relays (``hops - 1`` relay processes
    and the caller), MuscleState messages of ``muscles`` modules. ``warmup`` untimed ticks first, then
    ``ticks`` timed ones. ``timeout`` (s): for the chain to come up, and for each tick to come back.

    Returns {'hops', 'muscles', 'ticks', 'ticks_per_s' (1/s), 'round_trip_ms': {'p50', 'p99', 'max'} (ms),
    'raw', 'composed', 'relay_cpu_ms_per_tick' (ms of CPU of the relay processes per timed tick, every
    thread)}.
    The warm-up replies and the last timed one are checked to be the message sent (the others are not, to
    keep the check out of the timing). Raises RuntimeError on a timeout, a relay that exits or a message
    altered; the relays are stopped whatever happens.

    ``node``: an rclpy node of the caller's, used for the driver's publisher and subscription (removed
    afterwards), its context left up; it must not be spun elsewhere meanwhile. Without it the function runs
    in an rclpy context of its own, shut down at the end. The relays run on the node's domain.

    ``raw``: every hop passes serialized bytes (the driver checks the bytes that come back instead).
    ``composed``: the ``hops - 1`` relays are nodes of one component_container process."""
    if hops < 1 or muscles < 0 or ticks < 1 or warmup < 0 or timeout <= 0:
        raise ValueError(f'need hops >= 1, muscles >= 0, ticks >= 1, warmup >= 0, timeout > 0; got hops={hops}, '
                         f'muscles={muscles}, ticks={ticks}, warmup={warmup}, timeout={timeout}')
    commands = relay_commands(hops, raw, composed) if hops > 1 else []
    context = None
    if node is None:
        # A context of our own, not the default one: a caller with rclpy initialised keeps it untouched.
        context = rclpy.Context()
        rclpy.init(context=context)
    relays = _Relays()
    driver = None
    try:
        if context is not None:
            node = rclpy.create_node(DRIVER_NODE, context=context)
        relays.start(commands, node.context.get_domain_id())
        driver = _Driver(node, hops, muscles, relays, raw)
        driver.wait_until_up(timeout)
        for tick in range(warmup):
            reply, _ = driver.tick(tick, timeout)
            driver.check_intact(reply, tick)
        round_trips = []
        cpu_before = relays.cpu_seconds()
        for tick in range(warmup, warmup + ticks):
            reply, sent = driver.tick(tick, timeout)
            received = time.perf_counter()
            round_trips.append(received - sent)
            if tick == warmup:
                started = sent
        relay_cpu_ms_per_tick = (relays.cpu_seconds() - cpu_before) * 1e3 / ticks
        driver.check_intact(reply, tick)
        return {**summarise(hops, muscles, round_trips, received - started), 'raw': raw, 'composed': composed,
                'relay_cpu_ms_per_tick': relay_cpu_ms_per_tick}
    finally:
        relays.stop()
        if driver is not None:
            driver.close()
        if context is not None:
            if node is not None:
                node.destroy_node()
            rclpy.try_shutdown(context=context)


def build_parser():
    parser = argparse.ArgumentParser(prog='relay_chain', description=__doc__.split('\n\n')[0])
    parser.add_argument('--hops', type=int, default=5, help='DDS hops per tick (the graph has 5)')
    parser.add_argument('--muscles', type=int, default=3, help='muscles per MuscleState message')
    parser.add_argument('--ticks', type=int, default=2000, help='timed ticks')
    parser.add_argument('--warmup', type=int, default=200, help='untimed ticks first')
    parser.add_argument('--timeout', type=float, default=30.0,
                        help='wall seconds for the chain to come up and for each tick to come back')
    parser.add_argument('--raw', action='store_true', help='relay serialized bytes instead of message objects')
    parser.add_argument('--composed', action='store_true',
                        help='run the relays as nodes of one component_container process, not one process each')
    return parser


def main(args=None):
    options = build_parser().parse_args(args)
    try:
        # The user's ROS_DOMAIN_ID, else a reserved one: two benchmarks on one machine must not share topics.
        with graph_domain():
            result = measure_relay_chain(options.hops, options.muscles, options.ticks, options.warmup,
                                         options.timeout, raw=options.raw, composed=options.composed)
    except (RuntimeError, ValueError) as error:
        print(f'relay_chain: {error}', file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        print('relay_chain: interrupted', file=sys.stderr)
        sys.exit(130)
    print(json.dumps(result))


if __name__ == '__main__':
    main()
