"""The graph's topics and their message types (ROS type names, ``pkg/msg/Name``). No rclpy."""

import importlib

from aic_bags.msg_definition import split_type_name

TOPIC_TYPES = {
    '/muscle_states': 'aic_interfaces/msg/MuscleState',
    '/ground_truth/joint_states': 'sensor_msgs/msg/JointState',
    '/estimated_joint_states': 'sensor_msgs/msg/JointState',
    '/target_posture': 'sensor_msgs/msg/JointState',
    '/muscle_stiffness': 'aic_interfaces/msg/MuscleStiffness',
    '/muscle_tension_targets': 'aic_interfaces/msg/MuscleTension',
    '/muscle_commands': 'aic_interfaces/msg/MuscleCommand',
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/vision/joint_states': 'sensor_msgs/msg/JointState',
    '/muscle_model': 'aic_interfaces/msg/MuscleModel',
}
"""Every topic the recorder knows, with its type."""

DEFAULT_RECORDED_TOPICS = list(TOPIC_TYPES)

RECORDER_PROGRESS_TOPIC = '/mcap_recorder/recorded'
"""builtin_interfaces/Time: the newest tick the recorder holds on every per-tick topic (lockstep; the sim's
``recorder_progress_topic``)."""

LATCHED_TOPICS = {'/target_posture', '/muscle_model'}
"""Topics published transient local: the recorder subscribes transient local to catch latched messages."""


def import_message_type(type_name: str):
    """The Python class of a message type, e.g. 'sensor_msgs/msg/JointState' -> JointState."""
    package, name = split_type_name(type_name)
    return getattr(importlib.import_module(f'{package}.msg'), name)
