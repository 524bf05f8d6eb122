"""config/<node>.yaml, the files `ros2 run ... --params-file` takes: every parameter a file sets is one its
node declares (rclpy ignores an undeclared one without a word: a typo would leave the default running),
and the node runs with the file's value."""

import importlib
from pathlib import Path

import pytest
import rclpy
import yaml

ROOT = Path(__file__).resolve().parents[1]
NODE_CLASSES = {
    'muscle_driver_sim': 'kengoro_sim.muscle_driver_sim_node:MuscleDriverSimNode',
    'joint_angle_ekf': 'aic_estimator.joint_angle_ekf_node:JointAngleEkfNode',
    'geometric_model_server': 'aic_controller.geometric_model_server_node:GeometricModelServer',
    'antagonist_inhibition': 'aic_controller.antagonist_inhibition_node:AntagonistInhibitionNode',
    'joint_space_controller': 'aic_controller.joint_space_controller_node:JointSpaceControllerNode',
    'muscle_stiffness_controller': 'aic_msc.muscle_stiffness_controller:MuscleStiffnessController',
    'motor_current_controller': 'aic_msc.motor_current_controller:MotorCurrentController',
    'mcap_recorder': 'aic_tools.mcap_recorder_node:McapRecorder',
}
CONFIG_FILES = sorted((ROOT / 'config').glob('*.yaml'))


def node_class(path: str):
    module, name = path.split(':')
    return getattr(importlib.import_module(module), name)


def test_every_node_has_its_file_and_every_file_its_node():
    assert {path.stem for path in CONFIG_FILES} == set(NODE_CLASSES)


@pytest.mark.parametrize('config', CONFIG_FILES, ids=lambda path: path.stem)
def test_every_parameter_of_a_config_file_is_declared_and_used(config, tmp_path):
    (name, section), = yaml.safe_load(config.read_text()).items()
    assert name == config.stem
    settings = section['ros__parameters'] or {}
    args = ['--ros-args', '--params-file', str(config)]
    if name == 'mcap_recorder':
        args += ['-p', f'output:={tmp_path / "bag.mcap"}']
    rclpy.init(args=args)
    node = None
    try:
        node = node_class(NODE_CLASSES[name])()
        for key, value in settings.items():
            assert node.has_parameter(key), f'{config.name}: {key} is not a parameter of {name}'
            assert node.get_parameter(key).value == value
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
