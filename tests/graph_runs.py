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
from aic_analysis.bag import NAMED_ARRAY_FIELDS, read_bag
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


def run_experiment(experiment: Path, output: Path, controllers=None, timeout=300, video=False, layout=None):
    """Run an experiment file through the real graph (lockstep) and return its summary.json. With
    ``video`` the run renders its video and stills, as a user's does; the tests that do not look at them
    skip it (the short body run would take a minute more). ``layout``: run_experiment's --layout (composed
    or separate; None: the launcher's default, or $AIC_LAYOUT)."""
    command = [str(RUN_EXPERIMENT), '--experiment', str(experiment), '--output', str(output)]
    if controllers:
        command += ['--controllers', *controllers]
    if layout:
        command += ['--layout', layout]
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
    stamp both hold, names and every array field, and both hold at least 95 % of the other's stamps (and
    ``min_ticks``). /diagnostics (wall-clock rates) and the camera stand-in are left out.

    Compared at the stamps both bags hold: the recorder is not in the lockstep loop, and on a loaded machine
    it lost the oldest messages of its queue once (a bag starting at 0.002 s; fresh clone of 2026-12-19)."""
    a, b = read_bag(first), read_bag(second)
    for topic in NAMED_ARRAY_FIELDS:
        if not (a.has(topic) or b.has(topic)):
            continue
        x, y = a[topic], b[topic]
        common, in_x, in_y = np.intersect1d(x.t, y.t, return_indices=True)
        assert len(common) >= 0.95 * max(len(x), len(y)) and len(common) >= min(min_ticks, len(x)), \
            (topic, len(x), len(y), len(common))
        assert x.names == y.names, topic
        for field in x.fields:
            np.testing.assert_array_equal(x.fields[field][in_x], y.fields[field][in_y], err_msg=f'{topic} {field}')
    common_clock = np.intersect1d(a.clock, b.clock)
    assert len(common_clock) >= 0.95 * max(len(a.clock), len(b.clock))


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
