"""Helpers of the cross-package tests: they run the built graph (scripts/, aic_ws/install)."""

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import rclpy
import yaml

from aic_bags.reader import NAMED_ARRAY_FIELDS, read_bag
from aic_common.constants import PER_TICK_TOPICS
from aic_common.ros_domain import isolated_ros_environment

ROOT = Path(__file__).resolve().parents[1]
RUN_EXPERIMENT = ROOT / 'aic_ws/install/aic_experiments/lib/aic_experiments/run_experiment'


def wait_for(node, predicate, timeout: float) -> bool:
    """Spin ``node`` until ``predicate()`` holds (True) or ``timeout`` s of wall time pass (False)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
        if predicate():
            return True
    return False


def run_experiment(experiment: Path, output: Path, controllers=None, timeout=300, video=False, layout=None,
                   mode='lockstep'):
    """Run an experiment file through the real graph (lockstep, or ``mode`` realtime) and return its
    summary.json. With
    ``video`` the run renders its video and stills, as a user's does; the tests that do not look at them
    skip it (the short body run would take a minute more). ``layout``: run_experiment's --layout (composed
    or separate; None: the launcher's default, or $AIC_LAYOUT)."""
    command = [str(RUN_EXPERIMENT), '--experiment', str(experiment), '--output', str(output)]
    if controllers:
        command += ['--controllers', *controllers]
    if layout:
        command += ['--layout', layout]
    if mode != 'lockstep':
        command += ['--mode', mode]
    if not video:
        command.append('--no-video')
    # Module-scoped fixtures call this before any test's own domain exists: the run takes a domain too.
    env = dict(os.environ)
    with isolated_ros_environment(env):
        return _run(command, env, output, timeout)


def _run(command, env, output: Path, timeout: float) -> dict:
    runner = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True)
    try:
        stdout, stderr = runner.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        # Ctrl-C lets the runner stop its graph; killed outright, it would leave the graph running.
        runner.send_signal(signal.SIGINT)
        try:
            stdout, stderr = runner.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            runner.kill()
            stdout, stderr = runner.communicate()
        raise AssertionError(f'run_experiment still running after {timeout} s:\n{stdout[-3000:]}\n'
                             f'{stderr[-3000:]}\n{node_log_tails(output)}') from None
    assert runner.returncode == 0, (f'run_experiment failed:\n{stdout[-3000:]}\n{stderr[-3000:]}\n'
                                    f'{node_log_tails(output)}')
    return json.loads((output / 'summary.json').read_text())


def suite_layout(environ=os.environ) -> str:
    """The layout the suite's graphs run in: $AIC_LAYOUT, else launch_graph.sh's default, composed."""
    return environ.get('AIC_LAYOUT', 'composed')


def other_layout(environ=os.environ) -> str:
    """The layout the suite does not run its graphs in."""
    return 'separate' if suite_layout(environ) == 'composed' else 'composed'


def assert_bags_equal_tick_by_tick(first: Path, second: Path, min_ticks: int) -> None:
    """Every per-tick topic and /target_posture of two lockstep bags hold bitwise the same values at every
    stamp, names and every array field, and the same stamps up to the end of the shorter recording (at least
    ``min_ticks``): the recorder is in the lockstep handshake and loses none. /diagnostics (wall-clock rates)
    and the camera stand-in are left out."""
    a, b = read_bag(first), read_bag(second)
    for topic in NAMED_ARRAY_FIELDS:
        if not (a.has(topic) or b.has(topic)):
            continue
        x, y = a[topic], b[topic]
        end = min(x.t.max(), y.t.max())
        common, in_x, in_y = np.intersect1d(x.t, y.t, return_indices=True)
        assert len(common) == np.count_nonzero(x.t <= end) == np.count_nonzero(y.t <= end), \
            (topic, len(x), len(y), len(common))
        assert len(common) >= min(min_ticks, len(x)), (topic, len(common))
        assert x.names == y.names, topic
        for field in x.fields:
            np.testing.assert_array_equal(x.fields[field][in_x], y.fields[field][in_y], err_msg=f'{topic} {field}')
    end = min(a.clock.max(), b.clock.max())
    np.testing.assert_array_equal(np.unique(a.clock[a.clock <= end]), np.unique(b.clock[b.clock <= end]))


def tick_stamps(bag_path: Path) -> dict:
    """Per per-tick topic of a bag, its distinct stamps (ns), decoded with mcap_ros2 from the file's own
    schemas: a count of what the bag holds that shares no code with the recorder or the analysis."""
    from mcap_ros2.reader import read_ros2_messages

    stamps = {}
    for message in read_ros2_messages(str(bag_path), topics=list(PER_TICK_TOPICS)):
        time = message.ros_msg.clock if message.channel.topic == '/clock' else message.ros_msg.header.stamp
        stamps.setdefault(message.channel.topic, set()).add(time.sec * 1_000_000_000 + time.nanosec)
    return stamps


def assert_every_tick_recorded(bag_path: Path, end_s: float, topics=PER_TICK_TOPICS,
                               keep_every: int = 1) -> int:
    """In a lockstep bag, each of ``topics`` holds every tick the sim published (its /muscle_states stamps,
    one period apart, or ``keep_every`` periods where the recorder keeps every n-th tick) up to the
    experiment's end ``end_s`` (s; run_experiment stops the graph once the recorder holds it, the graph's
    tail after it may be cut), and the recorder's own accounting (the bag's metadata: every tick received,
    none missing) agrees. Returns the number of the sim's ticks up to the end."""
    from mcap.reader import make_reader

    stamps = tick_stamps(bag_path)
    ticks = sorted(stamps['/muscle_states'])
    answered = {t for t in ticks if t <= round(end_s * 1e9)}
    period = min(np.diff(ticks))
    assert np.all(np.diff(ticks) == period), f'{bag_path}: the sim\'s own stamps have gaps'
    with open(bag_path, 'rb') as f:
        record = {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}['aic_recorder']
    for topic in topics:
        lost = sorted(answered - stamps.get(topic, set()))
        assert not lost, f'{bag_path}: {len(lost)} of {len(answered)} ticks of {topic} not recorded, first {lost[:5]}'
        assert record[f'missing {topic}'] == '0', (topic, record)
        # The recorder keeps a topic's 1st, (n+1)-th, ... tick of those it received.
        assert -(-int(record[f'ticks {topic}']) // keep_every) == len(stamps[topic]), (topic, record)
    return len(answered)


def node_log_tails(output: Path, lines: int = 8, pattern: str = 'logs/*/*.log') -> str:
    """The last lines of every node log of a run (``pattern`` under ``output``: run_experiment's
    logs/<controller>/<node>.log by default)."""
    parts = []
    for log in sorted(output.glob(pattern)):
        tail = log.read_text(errors='replace').splitlines()[-lines:]
        parts.append(f'--- {log.relative_to(output)}\n' + '\n'.join(tail))
    return '\n'.join(parts)


def write_experiment(tmp_path: Path, base: str, name: str, **overrides) -> Path:
    """A copy of tests/experiments/<base>.yaml with top-level or sim_parameters overrides."""
    data = yaml.safe_load((ROOT / 'tests/experiments' / f'{base}.yaml').read_text())
    data['name'] = name
    for key, value in overrides.items():
        if key in ('model_error_scale',):
            data['sim_parameters'][key] = value
        else:
            data[key] = value
    path = tmp_path / f'{name}.yaml'
    path.write_text(yaml.safe_dump(data))
    return path
