"""The component container as a process (aic_common.node.component_container): its nodes keep their own names
and parameters, a callback that raises stops it whole, and nodes that ask for different scheduling are
refused."""

import subprocess
import time
from pathlib import Path

import pytest
import rclpy
from composable_test_nodes import FAILURE_TEXT, RAISE_TOPIC
from rcl_interfaces.srv import GetParameters
from rclpy.qos import QoSDurabilityPolicy, QoSProfile, QoSReliabilityPolicy
from std_msgs.msg import Empty

ROOT = Path(__file__).resolve().parents[4]
CONTAINER = ROOT / 'aic_ws/install/aic_common/lib/aic_common/component_container'
START_TIMEOUT = 60.0
"""Wall s for a container's nodes to come up (imports, descriptions, DDS discovery on a loaded machine)."""


def start_container(tmp_path, *words):
    log = open(tmp_path / 'container.log', 'w+')
    process = subprocess.Popen([str(CONTAINER), *words], stdout=log, stderr=subprocess.STDOUT, text=True)
    return process, log


def output(log) -> str:
    log.flush()
    log.seek(0)
    return log.read()


def stop(process):
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


@pytest.fixture
def client_node():
    rclpy.init()
    node = rclpy.create_node('container_test_client')
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def get_parameters(node, target: str, names: list) -> list:
    """The values of ``names`` of node ``target``, through its parameter service."""
    client = node.create_client(GetParameters, f'/{target}/get_parameters')
    try:
        assert client.wait_for_service(timeout_sec=START_TIMEOUT), f'{target} has no parameter service'
        future = client.call_async(GetParameters.Request(names=names))
        rclpy.spin_until_future_complete(node, future, timeout_sec=10.0)
        assert future.done(), f'{target} did not answer'
        values = future.result().values
        return [getattr(v, {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value'}[v.type])
                for v in values]
    finally:
        node.destroy_client(client)


def test_each_node_takes_its_own_section_of_a_shared_params_file_and_its_own_parameters(tmp_path, client_node):
    # One file with a section per node, given to both (as `--ros-args --params-file` to each node alone),
    # and a -p of one node that the other must not see.
    params = tmp_path / 'params.yaml'
    params.write_text('muscle_stiffness_controller:\n  ros__parameters:\n    stiffness_timeout: 0.25\n'
                      'motor_current_controller:\n  ros__parameters:\n    target_time_constant: 0.03\n')
    process, log = start_container(
        tmp_path,
        '--node', 'muscle_stiffness_controller', '--ros-args', '--params-file', str(params), '-p', 'damping_time:=0.2',
        '--',
        '--node', 'motor_current_controller', '--ros-args', '--params-file', str(params), '-r', '__node:=current_b')
    try:
        msc = get_parameters(client_node, 'muscle_stiffness_controller',
                             ['stiffness_timeout', 'damping_time'])
        current = get_parameters(client_node, 'current_b', ['target_time_constant'])
        assert msc == [0.25, 0.2], output(log)
        # The file's section for motor_current_controller does not apply to a node renamed current_b: a
        # params file applies by the node's name, as for the node alone.
        from aic_msc.current_law import DEFAULT_TARGET_TIME_CONSTANT
        assert current == [DEFAULT_TARGET_TIME_CONSTANT], output(log)
        names = {name for name, _ in client_node.get_node_names_and_namespaces()}
        assert {'muscle_stiffness_controller', 'current_b'} <= names
        assert process.poll() is None, output(log)
    finally:
        stop(process)
    assert process.returncode == 0, output(log)


def test_a_callback_that_raises_stops_the_whole_container_and_names_the_node(tmp_path, client_node):
    process, log = start_container(
        tmp_path, '--node', 'composable_test_nodes:RaisingNode',
        '--node', 'muscle_stiffness_controller', '--ros-args', '-p', 'robot_model:=elbow')
    try:
        # The sibling is up (its parameter service answers) before the failure.
        assert get_parameters(client_node, 'muscle_stiffness_controller', ['robot_model']) == ['elbow']
        publisher = client_node.create_publisher(Empty, RAISE_TOPIC, QoSProfile(
            depth=1, reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.VOLATILE))
        deadline = time.monotonic() + START_TIMEOUT
        while process.poll() is None and time.monotonic() < deadline:
            publisher.publish(Empty())
            rclpy.spin_once(client_node, timeout_sec=0.1)
        assert process.poll() == 1, output(log)
    finally:
        stop(process)
    text = output(log)
    assert FAILURE_TEXT in text and 'raising_node' in text
    assert 'every node of this container stops' in text
    # The sibling went down with it: no node of the container is left in the graph.
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline and 'muscle_stiffness_controller' in {
            n for n, _ in client_node.get_node_names_and_namespaces()}:
        rclpy.spin_once(client_node, timeout_sec=0.1)
    assert 'muscle_stiffness_controller' not in {n for n, _ in client_node.get_node_names_and_namespaces()}


def test_nodes_that_ask_for_different_cpus_are_refused_before_the_container_spins(tmp_path):
    # CPU affinity needs no privilege, so the refusal is the conflict's, not a permission's.
    process, log = start_container(
        tmp_path, '--node', 'muscle_stiffness_controller', '--ros-args', '-p', 'cpu_affinity:=0-1', '--',
        '--node', 'motor_current_controller', '--ros-args', '-p', 'cpu_affinity:=1-1')
    try:
        process.wait(timeout=START_TIMEOUT)
    finally:
        stop(process)
    text = output(log)
    assert process.returncode == 1, text
    assert 'node motor_current_controller asks for' in text and 'node muscle_stiffness_controller' in text


def test_an_unknown_component_is_refused_with_exit_status_2(tmp_path):
    process, log = start_container(tmp_path, '--node', 'no_such_node')
    process.wait(timeout=START_TIMEOUT)
    assert process.returncode == 2 and "'no_such_node' is not registered" in output(log)
