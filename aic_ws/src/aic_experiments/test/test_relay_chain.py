"""The relay chain baseline: real bench_relay processes from the install tree (or their nodes in one
component_container), driven in lockstep. Only that every tick comes back intact and that no relay outlives
the call; never how fast (that is the benchmark's)."""

import os
import sys
from pathlib import Path

import pytest
import rclpy

from aic_experiments import relay_chain
from aic_experiments.relay_chain import differences, measure_relay_chain, muscle_state, relay_commands, summarise

TICKS = 300
WARMUP = 20


@pytest.fixture
def started_relays(monkeypatch):
    """The Popen objects of every relay the chain started, collected when it stops them."""
    collected = []
    stop = relay_chain._Relays.stop

    def recording_stop(self, *args, **kwargs):
        collected.extend(self.processes)
        stop(self, *args, **kwargs)

    monkeypatch.setattr(relay_chain._Relays, 'stop', recording_stop)
    return collected


def relay_children() -> list:
    """Processes of this test's that run bench_relay, from /proc (zombies included: not reaped is not gone)."""
    found = []
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            parent = int((entry / 'stat').read_text().rsplit(')', 1)[1].split()[1])
            command = (entry / 'cmdline').read_bytes()
        except (FileNotFoundError, ProcessLookupError, IndexError):
            continue
        if parent == os.getpid() and relay_chain.RELAY_EXECUTABLE.encode() in command:
            found.append(int(entry.name))
    return found


def assert_relays_gone(processes, count):
    assert len(processes) == count
    assert all(process.returncode is not None for process in processes)
    assert relay_children() == []


@pytest.mark.parametrize('hops, muscles, callers_node, raw, composed', [
    (2, 3, False, False, False), (2, 116, True, False, False), (5, 3, True, False, False),
    (5, 116, False, False, False), (2, 3, True, True, False), (5, 116, False, True, False),
    (5, 3, True, False, True), (5, 116, False, True, True)])
def test_every_tick_comes_back_intact(started_relays, hops, muscles, callers_node, raw, composed):
    if callers_node:
        rclpy.init()
        node = rclpy.create_node('relay_chain_test')
        try:
            result = measure_relay_chain(hops, muscles, ticks=TICKS, warmup=WARMUP, node=node, raw=raw,
                                         composed=composed)
            # The caller's context stays up, the driver's endpoints are gone from its node.
            assert rclpy.ok()
            endpoints = [e.topic_name for e in (*node.publishers, *node.subscriptions)]
            assert [t for t in endpoints if t.startswith(relay_chain.TOPIC_PREFIX)] == []
        finally:
            node.destroy_node()
            rclpy.shutdown()
    else:
        result = measure_relay_chain(hops, muscles, ticks=TICKS, warmup=WARMUP, raw=raw, composed=composed)
        assert not rclpy.ok()  # no default context left behind
    assert set(result) == {'hops', 'muscles', 'ticks', 'ticks_per_s', 'round_trip_ms', 'raw', 'composed',
                           'relay_cpu_ms_per_tick'}
    # No relay, no relay CPU; /proc counts in clock ticks (10 ms), so a short chain may read 0 too.
    assert result['relay_cpu_ms_per_tick'] == 0.0 if hops == 1 else result['relay_cpu_ms_per_tick'] >= 0.0
    assert (result['hops'], result['muscles'], result['ticks'], result['raw'], result['composed']) == (
        hops, muscles, TICKS, raw, composed)
    assert result['ticks_per_s'] > 0
    trip = result['round_trip_ms']
    assert 0 < trip['p50'] <= trip['p99'] <= trip['max']
    assert_relays_gone(started_relays, 1 if composed else hops - 1)   # composed: one process for every relay


def test_composed_chain_is_one_container_of_relays_each_with_its_own_name_and_topics(tmp_path):
    for package, executable in (('aic_experiments', 'bench_relay'), ('aic_common', 'component_container')):
        path = tmp_path / package / 'lib' / package / executable
        path.parent.mkdir(parents=True)
        path.write_text('#!/bin/sh\n')
        path.chmod(0o755)
    environ = {'AIC_INSTALL_DIR': str(tmp_path)}
    separate = relay_commands(4, raw=True, environ=environ)
    (description, command), = relay_commands(4, raw=True, composed=True, environ=environ)
    assert description == 'the container of relays 1-3 (/bench/hop0 -> /bench/hop3)'
    assert command[0] == str(tmp_path / 'aic_common' / 'lib' / 'aic_common' / 'component_container')
    # Each relay's arguments as it gets them alone, behind --node bench_relay and closed by --.
    assert command[1:] == [word for _, alone in separate for word in ('--node', 'bench_relay', *alone[1:], '--')]
    assert [alone[1:] for _, alone in separate][2] == [
        '--ros-args', '-r', '__node:=bench_relay_3', '-p', 'input_topic:=/bench/hop2',
        '-p', 'output_topic:=/bench/hop3', '-p', 'raw:=true']
    assert [d for d, _ in separate] == [f'relay {i} (/bench/hop{i - 1} -> /bench/hop{i})' for i in (1, 2, 3)]


def test_timeout_raises_and_stops_the_relays(started_relays):
    with pytest.raises(RuntimeError, match='relay chain of 3 hops was not up'):
        measure_relay_chain(3, 3, ticks=10, warmup=0, timeout=0.01)
    assert_relays_gone(started_relays, 2)


def fake_relay(install_dir: Path, script: str) -> None:
    """An install tree under ``install_dir`` whose bench_relay is ``script``."""
    executable = install_dir / 'aic_experiments' / 'lib' / 'aic_experiments' / 'bench_relay'
    executable.parent.mkdir(parents=True)
    executable.write_text(script)
    executable.chmod(0o755)


CUTTING_RELAY = f"""#!{sys.executable}
# The real relay, but every MuscleState leaves it one name short.
from rclpy.publisher import Publisher
from aic_interfaces.msg import MuscleState
from aic_experiments import relay_chain_node

publish = Publisher.publish


def cut(self, message):
    if isinstance(message, MuscleState):
        message.name = message.name[:-1]
    publish(self, message)


Publisher.publish = cut
relay_chain_node.main()
"""


def test_altered_message_is_reported(started_relays, monkeypatch, tmp_path):
    fake_relay(tmp_path, CUTTING_RELAY)
    monkeypatch.setenv('AIC_INSTALL_DIR', str(tmp_path))
    with pytest.raises(RuntimeError, match='tick 0 came back altered: name'):
        measure_relay_chain(2, 3, ticks=10, warmup=5)
    assert_relays_gone(started_relays, 1)


FLIPPING_RELAY = f"""#!{sys.executable}
# The real relay in raw mode, but one bit in the middle of every serialized message flipped.
from rclpy.publisher import Publisher
from aic_experiments import relay_chain_node

publish = Publisher.publish


def flip(self, message):
    if isinstance(message, bytes):
        middle = len(message) // 2
        message = message[:middle] + bytes([message[middle] ^ 1]) + message[middle + 1:]
    publish(self, message)


Publisher.publish = flip
relay_chain_node.main()
"""


def test_altered_bytes_are_reported_by_the_raw_chain(started_relays, monkeypatch, tmp_path):
    fake_relay(tmp_path, FLIPPING_RELAY)
    monkeypatch.setenv('AIC_INSTALL_DIR', str(tmp_path))
    with pytest.raises(RuntimeError, match='tick 0 came back altered: the serialized bytes'):
        measure_relay_chain(2, 3, ticks=10, warmup=5, raw=True)
    assert_relays_gone(started_relays, 1)


def test_relay_that_exits_is_reported(started_relays, monkeypatch, tmp_path):
    fake_relay(tmp_path, '#!/bin/sh\necho cannot start\nexit 3\n')
    monkeypatch.setenv('AIC_INSTALL_DIR', str(tmp_path))
    with pytest.raises(RuntimeError, match=r'(?s)relay [12] \(/bench/hop[01] -> /bench/hop[12]\) exited with '
                                           r'status 3.*cannot start'):
        measure_relay_chain(3, 3, ticks=10, warmup=0, timeout=20.0)
    assert_relays_gone(started_relays, 2)


def test_container_that_exits_is_reported(started_relays, monkeypatch, tmp_path):
    container = tmp_path / 'aic_common' / 'lib' / 'aic_common' / 'component_container'
    container.parent.mkdir(parents=True)
    container.write_text('#!/bin/sh\necho "no component $2"\nexit 2\n')
    container.chmod(0o755)
    monkeypatch.setenv('AIC_INSTALL_DIR', str(tmp_path))
    with pytest.raises(RuntimeError, match=r'(?s)the container of relays 1-2 \(/bench/hop0 -> /bench/hop2\) '
                                           r'exited with status 2.*no component bench_relay'):
        measure_relay_chain(3, 3, ticks=10, warmup=0, timeout=20.0, composed=True)
    assert_relays_gone(started_relays, 1)


def test_unbuilt_relay_is_reported(monkeypatch, tmp_path):
    monkeypatch.setenv('AIC_INSTALL_DIR', str(tmp_path))
    with pytest.raises(RuntimeError, match='is not built'):
        measure_relay_chain(2, 3)
    with pytest.raises(RuntimeError, match='component_container is not built'):
        measure_relay_chain(2, 3, composed=True)


def test_differences_names_every_altered_field():
    sent = muscle_state(4)
    assert differences(sent, muscle_state(4)) == []
    assert len(sent.name) == 4 and all(len(getattr(sent, f)) == 4 for f in relay_chain.ARRAY_FIELDS)
    assert sent.name[0] == 'muscle_000'
    received = muscle_state(4)
    received.name = received.name[:3]
    received.tension[2] += 1.0
    received.status = [0, 0, 0, 0]
    received.header.stamp.nanosec = 7
    assert differences(sent, received) == ['header', 'name', 'tension', 'status']


def test_summarise_counts_and_percentiles():
    result = summarise(5, 3, [0.001] * 99 + [0.011], elapsed=0.5)
    assert result['ticks'] == 100 and result['ticks_per_s'] == pytest.approx(200.0)
    assert result['round_trip_ms']['p50'] == pytest.approx(1.0)
    assert result['round_trip_ms']['max'] == pytest.approx(11.0)
    assert result['round_trip_ms']['p50'] <= result['round_trip_ms']['p99'] <= result['round_trip_ms']['max']
