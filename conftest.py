"""Shared by every test under this directory (aic_ws/src/*/test and tests/): each test runs on a ROS domain
of its own (aic_common/ros_domain.py), with discovery limited to this host. In-process rclpy contexts and the
processes a test starts read it from the environment.

Every process a test starts carries the test's marker in its environment, and whatever still runs when the
test ends is stopped (SIGTERM, then SIGKILL), with a warning that names it. The graph tools start their
graphs in sessions of their own (so that Ctrl-C reaches the tool, not the nodes), so a tool killed at a
test's timeout leaves its nodes behind; the marker finds them. A left-over graph took the CPU from every
later test: CI stop 23 hung at test_faults for the rest of its 90 minutes.

A test that runs something once more (``record_retry``) names the reason, and the suite's summary lists every
retry with it, and says how many there were: a retry that passes must not keep its first failure out of
sight (issue 28: a stall the fault test's retry hid was the graph's own)."""

import os
import signal
import time
import uuid
import warnings
from pathlib import Path

import pytest

from aic_common.ros_domain import isolated_ros_environment
from aic_common.timing.scheduling import alive

TEST_MARKER_VARIABLE = 'AIC_TEST_MARKER'
RETRIES = pytest.StashKey[list]()
"""(test id, reason) of every retry of this session, in order."""
STOP_GRACE_S = 3.0
"""How long left-over processes get to stop on SIGTERM before SIGKILL (s): a node's clean shutdown takes
well under a second; launch_graph.sh's own stop waits longer, but it is stopped with its nodes."""


def pytest_configure(config):
    config.stash[RETRIES] = []


@pytest.fixture
def record_retry(request):
    """``record_retry(reason)``: the test is about to run something once more because of ``reason``."""
    return lambda reason: request.config.stash[RETRIES].append((request.node.nodeid, reason))


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    # Printed when there were none too, so that a summary without this line is not read as "no retries".
    retries = config.stash.get(RETRIES, [])
    terminalreporter.write_sep('=', f'{len(retries)} {"retry" if len(retries) == 1 else "retries"} in this run')
    for test_id, reason in retries:
        terminalreporter.write_line(f'RETRY {test_id}: {reason}')


@pytest.fixture(autouse=True)
def ros_domain():
    """The ROS domain id reserved for this test."""
    with isolated_ros_environment() as domain_id:
        yield domain_id


def processes_marked(marker: str) -> dict:
    """pid -> command line of the processes whose environment holds ``TEST_MARKER_VARIABLE=marker``."""
    needle = f'{TEST_MARKER_VARIABLE}={marker}'.encode()
    found = {}
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            if needle in (entry / 'environ').read_bytes().split(b'\0'):
                found[int(entry.name)] = (entry / 'cmdline').read_bytes().replace(b'\0', b' ').decode(
                    errors='replace').strip()
        except OSError:     # exited meanwhile, or not ours to read
            continue
    return found


def _signal_all(pids, signum) -> None:
    for pid in pids:
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass


@pytest.fixture(autouse=True)
def stop_left_over_processes(monkeypatch):
    """Mark the processes this test starts; stop those that outlive it."""
    marker = uuid.uuid4().hex
    monkeypatch.setenv(TEST_MARKER_VARIABLE, marker)
    yield
    left = {pid: command for pid, command in processes_marked(marker).items() if alive(pid)}
    if not left:
        return
    _signal_all(left, signal.SIGTERM)
    deadline = time.monotonic() + STOP_GRACE_S
    while time.monotonic() < deadline and any(alive(pid) for pid in processes_marked(marker)):
        time.sleep(0.1)
    _signal_all(processes_marked(marker), signal.SIGKILL)
    warnings.warn(f'{len(left)} processes outlived the test and were stopped: '
                  + '; '.join(f'{pid}: {command[:120]}' for pid, command in sorted(left.items())), stacklevel=2)

