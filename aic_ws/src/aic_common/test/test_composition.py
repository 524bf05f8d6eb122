"""A component container's command line and where its nodes' classes come from (aic_common.node.composition),
without rclpy."""

import pytest

from aic_common.node.composition import (
    ComponentSpec,
    CompositionError,
    parse_container_arguments,
    registered_components,
    resolve_component,
)


def test_each_node_gets_the_ros_args_that_follow_it_and_the_process_the_ones_before():
    words = ['--ros-args', '--log-level', 'warn', '--',
             '--node', 'joint_angle_ekf', '--ros-args', '--params-file', 'ekf.yaml', '-p', 'lockstep:=true', '--',
             '--node', 'pkg.module:Class',
             '--node', 'muscle_stiffness_controller', '--ros-args', '-r', '__node:=msc_2']
    process_args, specs = parse_container_arguments(words)
    assert process_args == ['--ros-args', '--log-level', 'warn']
    assert specs == [ComponentSpec('joint_angle_ekf', ['--ros-args', '--params-file', 'ekf.yaml', '-p',
                                                       'lockstep:=true']),
                     ComponentSpec('pkg.module:Class', []),
                     ComponentSpec('muscle_stiffness_controller', ['--ros-args', '-r', '__node:=msc_2'])]


def test_two_ros_args_blocks_of_one_node_are_one():
    _, specs = parse_container_arguments(['--node', 'a', '--ros-args', '-p', 'x:=1', '--', '--ros-args', '-p',
                                          'y:=2'])
    assert specs[0].cli_args == ['--ros-args', '-p', 'x:=1', '-p', 'y:=2']


@pytest.mark.parametrize('words, message', [
    ([], 'no --node'),
    (['--ros-args', '-p', 'x:=1'], 'no --node'),
    (['--node'], 'needs a component'),
    (['--node', '--ros-args'], 'needs a component'),
    (['joint_angle_ekf'], "unexpected argument 'joint_angle_ekf'"),
    (['--node', 'a', 'b'], "unexpected argument 'b'"),
])
def test_a_wrong_command_line_is_refused_with_what_is_wrong(words, message):
    with pytest.raises(CompositionError, match=message):
        parse_container_arguments(words)


def test_every_node_executable_of_the_graph_is_a_registered_component():
    # The installed packages' entry points, read back from their metadata: the names launch_graph.sh gives.
    registry = registered_components()
    for name in ('muscle_driver_sim', 'joint_angle_ekf', 'muscle_model_learner', 'geometric_model_server',
                 'antagonist_inhibition', 'joint_space_controller', 'muscle_stiffness_controller',
                 'motor_current_controller', 'mcap_recorder', 'bench_relay'):
        assert name in registry, name
    from aic_msc.muscle_stiffness_controller import MuscleStiffnessController
    assert resolve_component('muscle_stiffness_controller', registry) is MuscleStiffnessController


def test_a_class_not_registered_is_found_by_its_module_path():
    from aic_msc.motor_current_controller import MotorCurrentController
    assert resolve_component('aic_msc.motor_current_controller:MotorCurrentController') is MotorCurrentController


@pytest.mark.parametrize('component, message', [
    ('no_such_node', "'no_such_node' is not registered"),
    ('aic_msc.no_such_module:Node', 'No module named'),
    ('aic_msc.motor_current_controller:NoSuchClass', 'NoSuchClass'),
])
def test_an_unknown_component_is_refused_by_name(component, message):
    with pytest.raises(CompositionError, match=message):
        resolve_component(component)
