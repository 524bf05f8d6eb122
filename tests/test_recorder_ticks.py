"""What the recorder keeps of the ticks, and what it says it kept:

- in lockstep it loses none on a machine busy with something else (a process per core that keeps it busy:
  a lab machine that builds or runs a second job, or this suite on a loaded CI runner), even when it stops
  for seconds (SIGSTOP, as a recorder starved of CPU or blocked on a slow disk): the sim holds the graph a
  window ahead of it until it goes on; the short elbow flexion, JAIC;
- in real time (it is not in the loop) every tick a topic lacks is counted, in the bag's metadata and in its
  /diagnostics, and agrees with a count from the bag's own messages."""

import json
import multiprocessing
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from graph_runs import ROOT, RUN_EXPERIMENT, assert_every_tick_recorded, run_experiment, tick_stamps
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages

from aic_common.constants import PER_TICK_TOPICS
from aic_common.ros_domain import isolated_ros_environment


def _spin(stop) -> None:
    while not stop.is_set():
        sum(range(10_000))


@pytest.fixture
def busy_cores():
    """One busy process per core, at the graph's own priority, for as long as the test runs."""
    stop = multiprocessing.Event()
    burners = [multiprocessing.Process(target=_spin, args=(stop,), daemon=True) for _ in range(os.cpu_count())]
    for burner in burners:
        burner.start()

    def cpu_seconds() -> list:
        """Each busy process's CPU time so far (s), from /proc/<pid>/stat (utime + stime)."""
        ticks_per_s = os.sysconf('SC_CLK_TCK')
        fields = [open(f'/proc/{b.pid}/stat').read().rsplit(')', 1)[1].split() for b in burners]
        return [(int(f[11]) + int(f[12])) / ticks_per_s for f in fields]

    yield cpu_seconds
    stop.set()
    for burner in burners:
        burner.join(timeout=5.0)
        if burner.is_alive():
            burner.kill()


def test_in_real_time_every_lost_tick_is_counted_per_topic(tmp_path):
    summary = run_experiment(ROOT / 'tests/experiments/short_elbow.yaml', tmp_path, controllers=['jaic'],
                             mode='realtime')
    bag = tmp_path / 'jaic.mcap'
    with open(bag, 'rb') as f:
        record = {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}['aic_recorder']
    assert record['lockstep'] == 'false'
    # The recorder's CPU time over its wall time: a share of one core, measured.
    assert 0.0 < float(record['cpu_share']) < 1.0
    # Count from the bag: a topic's ticks are its distinct stamps, one control period (the elbow's 500 Hz)
    # apart, from the sim's first state to the topic's newest; a tick without a message is missing.
    stamps = tick_stamps(bag)
    period_ns = 2_000_000
    first = min(stamps['/muscle_states'])
    for topic in PER_TICK_TOPICS:
        expected = (max(stamps[topic]) - min(first, min(stamps[topic]))) // period_ns + 1
        assert record[f'missing {topic}'] == str(expected - len(stamps[topic])), (topic, record)
        assert record[f'ticks {topic}'] == str(len(stamps[topic])), (topic, record)
    # /diagnostics (recorded too) carried the same counters while it ran, never more than at the end.
    reported = {}
    for message in read_ros2_messages(str(bag), topics=['/diagnostics']):
        for status in message.ros_msg.status:
            if status.name.endswith('mcap_recorder'):
                reported.update({v.key: v.value for v in status.values if v.key.startswith('missing ')})
    assert set(reported) == {f'missing {topic}' for topic in PER_TICK_TOPICS}
    assert all(int(reported[key]) <= int(record[key]) for key in reported), (reported, record)
    assert summary['controllers']['jaic']['recorder']['lockstep'] is False


def recorder_pid(bag: Path) -> int:
    """The pid of the recorder writing ``bag`` (its command line names the file), or 0."""
    for entry in os.listdir('/proc'):
        try:
            with open(f'/proc/{entry}/cmdline', 'rb') as f:
                argv = f.read().decode(errors='replace').split('\0')
        except (OSError, ValueError):
            continue
        if any('mcap_recorder' in a for a in argv) and any(str(bag) in a for a in argv):
            return int(entry)
    return 0


def sim_counters(bag: Path) -> dict:
    """The sim's last /diagnostics counters in ``bag``."""
    counters = {}
    for message in read_ros2_messages(str(bag), topics=['/diagnostics']):
        for status in message.ros_msg.status:
            if status.name.endswith('muscle_driver_sim'):
                counters = {v.key: v.value for v in status.values}
    return counters


def test_a_recorder_stopped_for_seconds_on_a_busy_machine_holds_the_lockstep_graph_and_loses_no_tick(
        busy_cores, tmp_path):
    """Both cores busy with other work, and the recorder stopped for 4 s of wall time once the sim is 0.2 s
    (100 ticks) into the run: the sim runs on to 200 ticks past what the recorder holds and waits there;
    when the recorder goes on it takes the queued ticks and the run completes with every tick of every
    topic."""
    bag = tmp_path / 'jaic.mcap'
    command = [str(RUN_EXPERIMENT), '--experiment', str(ROOT / 'tests/experiments/short_elbow.yaml'),
               '--output', str(tmp_path), '--controllers', 'jaic', '--no-video']
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    start_wall, start_cpu = time.monotonic(), busy_cores()
    with isolated_ros_environment(env):
        runner = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True)
        try:
            lines = []
            for line in runner.stdout:
                lines.append(line)
                progress = re.search(r'\[jaic\] sim\s+([\d.]+) /', line)
                if progress and float(progress.group(1)) >= 0.2:
                    break
            pid = recorder_pid(bag)
            assert pid, ''.join(lines[-20:])
            os.kill(pid, signal.SIGSTOP)
            try:
                time.sleep(4.0)
            finally:
                os.kill(pid, signal.SIGCONT)
            lines += runner.stdout.readlines()
            assert runner.wait(timeout=300) == 0, ''.join(lines[-30:])
        finally:
            if runner.poll() is None:
                runner.send_signal(signal.SIGINT)
                runner.wait(timeout=60)
    wall = time.monotonic() - start_wall
    burned = [end - start for end, start in zip(busy_cores(), start_cpu)]
    summary = json.loads((tmp_path / 'summary.json').read_text())
    assert summary['controllers']['jaic']['complete'] and summary['controllers']['jaic']['missing_ticks'] == {}
    assert assert_every_tick_recorded(bag, summary['duration']) >= 1850
    counters = sim_counters(bag)
    # The sim held its tick for the part of the 4 s left after it got 200 ticks ahead (at 100-500 ticks/s).
    assert int(counters['recorder_holds']) >= 1, counters
    assert float(counters['recorder_wait_s']) > 1.0, counters
    # The load was there: each busy process had at least a quarter of a core over the whole run.
    assert min(burned) > 0.25 * wall, (burned, wall)
