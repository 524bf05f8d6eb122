"""The graph on two hosts (scripts/two_hosts.sh): the sim in one network namespace, the controllers, the
recorder and the experiment runner in another, joined by a veth pair. In lockstep the sim steps only on a
command that crossed the link, and the PC records only what crossed the other way."""

import json
import os
import re
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from graph_runs import ROOT, suite_layout
from mcap.reader import make_reader

from aic_bags.reader import read_bag

EXPERIMENT = ROOT / 'tests/experiments/short_elbow.yaml'
CONTROL_RATE = 500.0
"""Hz, the sim's control tick rate (config/muscle_driver_sim.yaml)."""
ROBOT_NODES = {'muscle_driver_sim'}
CONTROLLERS = {'joint_angle_ekf', 'geometric_model_server', 'antagonist_inhibition', 'muscle_stiffness_controller',
               'motor_current_controller'}
# The PC's processes by executable: the controllers each alone, or in one component_container (composed).
PC_NODES = {'mcap_recorder', 'run_experiment'} | (
    {'component_container'} if suite_layout() == 'composed' else CONTROLLERS)
SIM_TOPICS = ('/muscle_states', '/ground_truth/joint_states', '/clock')
"""What the sim publishes: every sample of these the PC recorded came in through its eth0."""


PROBE = ROOT / 'scripts/netns_probe.sh'


def netns_unavailable():
    """Why network namespaces cannot be made here, or None: scripts/netns_probe.sh tries to make one, as
    two_hosts.sh does first. Only its "cannot" (exit 1: not root, or root without the capabilities, as in a
    default Docker container) is a reason to skip. A probe that cannot run, or a missing `ip` where
    namespaces can be made, is not: set-up installs iproute2, so the test then fails on it."""
    probe = subprocess.run([str(PROBE)], capture_output=True, text=True)
    if probe.returncode == 1:
        return probe.stdout.strip() or probe.stderr.strip() or f'{PROBE.name} exited with 1'
    return None


# Issue 14 asks for this skip (`make test` must pass for a developer without root) and issue 28 for it to
# follow what the OS allows, not the user id: root in a default Docker container cannot make namespaces
# either. The reason is printed (run_tests.sh passes -rs); CI has the capabilities and runs it.
SKIP_REASON = netns_unavailable()
pytestmark = pytest.mark.skipif(SKIP_REASON is not None, reason=str(SKIP_REASON))


def netns_inode(path) -> int:
    return os.stat(path).st_ino


def our_processes(marker: str) -> dict:
    """pid -> node name of the graph's processes started for this test (``marker`` in their environment,
    as AIC_LOG_DIR, or in their command line, as run_experiment's --output)."""
    found = {}
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            command = (entry / 'cmdline').read_bytes().decode(errors='replace').split('\0')
            environment = (entry / 'environ').read_bytes().decode(errors='replace')
        except OSError:
            continue  # gone
        if marker not in environment and marker not in ' '.join(command):
            continue
        for word in command[:2]:  # python3 <install>/lib/<package>/<executable>
            match = re.search(r'/lib/[a-z_]+/([a-z_]+)$', word)
            if match and match.group(1) in ROBOT_NODES | PC_NODES:
                found[int(entry.name)] = match.group(1)
    return found


def ip_json(*args):
    return json.loads(subprocess.run(['ip', '-j', *args], check=True, capture_output=True, text=True).stdout)


def remove_namespace(name: str):
    """The test's own clean-up when the script left a namespace behind: stop what runs in it, delete it."""
    pids = subprocess.run(['ip', 'netns', 'pids', name], capture_output=True, text=True).stdout.split()
    for pid in pids:
        try:
            os.kill(int(pid), signal.SIGKILL)
        except ProcessLookupError:
            pass
    subprocess.run(['ip', 'netns', 'del', name], capture_output=True)


def test_graph_runs_with_the_sim_and_the_controllers_on_two_hosts(tmp_path):
    output = tmp_path / 'out'
    script = subprocess.Popen([str(ROOT / 'scripts/two_hosts.sh'), '--experiment', str(EXPERIMENT),
                               '--controller', 'jaic', '--output', str(output)],
                              cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              start_new_session=True)
    lines = []
    reader = threading.Thread(target=lambda: lines.extend(script.stdout), daemon=True)
    reader.start()
    namespaces = []
    try:
        deadline = time.monotonic() + 120.0
        while not namespaces and time.monotonic() < deadline and script.poll() is None:
            time.sleep(0.1)
            for line in list(lines):
                match = re.match(r'two_hosts: robot (\S+) \((\S+),.*PC (\S+) \((\S+),', line)
                if match:
                    namespaces = [match.group(1), match.group(3)]
                    robot_ip = match.group(2)
        assert namespaces, 'two_hosts.sh never reported its namespaces:\n' + ''.join(lines)
        robot_netns, pc_netns = namespaces

        # Every node of both hosts is up (they run from start-up to the stop, many seconds).
        processes = {}
        while time.monotonic() < deadline and script.poll() is None:
            processes = our_processes(str(output))
            if set(processes.values()) == ROBOT_NODES | PC_NODES:
                break
            time.sleep(0.1)
        assert set(processes.values()) == ROBOT_NODES | PC_NODES, ''.join(lines)
        # The sim runs in the robot's network namespace, everything else in the PC's; neither is this one's.
        robot, pc = netns_inode(f'/run/netns/{robot_netns}'), netns_inode(f'/run/netns/{pc_netns}')
        assert len({robot, pc, netns_inode('/proc/self/ns/net')}) == 3
        where = {name: netns_inode(f'/proc/{pid}/ns/net') for pid, name in processes.items()}
        assert {name for name, netns in where.items() if netns == robot} == ROBOT_NODES, where
        assert {name for name, netns in where.items() if netns == pc} == PC_NODES, where
        # The PC reaches the robot only over its end of the veth: no other link, no default route.
        links = {link['ifname']: link for link in ip_json('-d', '-n', pc_netns, 'link', 'show')}
        assert set(links) == {'lo', 'eth0'}
        assert links['eth0']['linkinfo']['info_kind'] == 'veth'
        routes = ip_json('-n', pc_netns, 'route', 'show')
        assert routes and all(route['dev'] == 'eth0' and route['dst'] != 'default' for route in routes), routes
        assert [route['dev'] for route in ip_json('-n', pc_netns, 'route', 'get', robot_ip)] == ['eth0']

        script.wait(timeout=240.0)
    finally:
        if script.poll() is None:
            script.send_signal(signal.SIGINT)  # the script stops the graph and deletes its namespaces
            try:
                script.wait(timeout=60.0)
            except subprocess.TimeoutExpired:
                script.kill()
                script.wait()
        reader.join(timeout=10.0)
        left_behind = [name for name in namespaces if Path(f'/run/netns/{name}').exists()]
        for name in left_behind:
            remove_namespace(name)
        leftover_processes = our_processes(str(output))
        for pid in leftover_processes:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    log = ''.join(lines)
    assert script.returncode == 0, log
    assert left_behind == [], log
    assert leftover_processes == {}, log

    bag_path = output / 'jaic.mcap'
    bag = read_bag(bag_path)
    states, commands, truth = bag['/muscle_states'], bag['/muscle_commands'], bag['/ground_truth/joint_states']
    duration = json.loads((output / 'summary.json').read_text())['duration']
    # Recorded on the PC: one tick per control period from 0 to the end of the experiment (read_bag keeps
    # one message per stamp), each one stepped by the PC's command of the tick before it.
    assert len(states) >= round(duration * CONTROL_RATE)
    np.testing.assert_allclose(np.diff(states.t), 1.0 / CONTROL_RATE, atol=1e-9)
    n = len(commands)
    assert n >= len(states) - 1
    np.testing.assert_array_equal(commands.t, states.t[:n])
    # The elbow followed the move from 0 to -90 deg.
    elbow = np.degrees(truth.column('position', 'elbow_pitch'))
    assert elbow[0] == 0.0
    assert abs(elbow[-1] - -90.0) < 5.0
    # Every sample of the sim that the PC recorded came in through the PC's eth0.
    received = re.search(r"PC's eth0 received (\d+) bytes in (\d+) packets", log)
    assert received, log
    with open(bag_path, 'rb') as f:
        samples = [m for _, channel, m in make_reader(f).iter_messages(topics=list(SIM_TOPICS))]
    assert int(received.group(2)) >= len(samples)
    assert int(received.group(1)) >= sum(len(m.data) for m in samples)
