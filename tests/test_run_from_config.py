"""Every node of the elbow's JAIC graph started on its own from its config file, as the README says
(`ros2 run <package> <executable> --ros-args --params-file config/<node>.yaml`; here the same executable
from the install space): one real-time graph. A default-QoS client commands a posture and the elbow reaches
it; the EKF is then SIGKILLed and every muscle ends at T_bias (the stale-input fallbacks are on because no
node is in lockstep)."""

import math
import signal
import subprocess
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from graph_runs import ROOT, node_log_tails, wait_for
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState

from aic_common.constants import KGF
from aic_interfaces.msg import MuscleState

GRAPH = [('kengoro_sim', 'muscle_driver_sim'), ('aic_estimator', 'joint_angle_ekf'),
         ('aic_controller', 'geometric_model_server'), ('aic_controller', 'antagonist_inhibition'),
         ('aic_msc', 'muscle_stiffness_controller'), ('aic_msc', 'motor_current_controller')]
"""(package, executable) of the JAIC graph; each executable's config file is config/<executable>.yaml."""
T_BIAS_BAND = 0.3 * KGF
"""N: a muscle at T_bias (2 kgf) reads within this band (load-cell noise 0.05 kgf, the hold loop's ripple)."""


def start(package, executable, log_dir):
    command = [str(ROOT / f'aic_ws/install/{package}/lib/{package}/{executable}'), '--ros-args',
               '--params-file', str(ROOT / f'config/{executable}.yaml')]
    log = open(log_dir / f'{executable}.log', 'w')
    return subprocess.Popen(command, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def logs(log_dir):
    return node_log_tails(log_dir, pattern='*.log')


def test_nodes_started_from_their_config_files_close_the_loop_and_fall_back_to_t_bias(tmp_path):
    processes = {exe: start(pkg, exe, tmp_path) for pkg, exe in GRAPH}
    rclpy.init()
    node = rclpy.create_node('run_from_config_test')
    latest = {}
    # What a user's node would do: the sensor-data profile on the per-tick topics (their real-time writers
    # are best effort, as the README says), rclpy's default QoS (reliable, volatile, depth 10) on the others.
    for topic, message_type, key, qos in (
            ('/ground_truth/joint_states', JointState, 'truth', qos_profile_sensor_data),
            ('/muscle_states', MuscleState, 'states', qos_profile_sensor_data),
            ('/estimated_joint_states', JointState, 'estimate', qos_profile_sensor_data),
            ('/diagnostics', DiagnosticArray, 'diagnostics', 10)):
        node.create_subscription(message_type, topic, lambda m, key=key: latest.__setitem__(key, m), qos)

    def held_for(condition, seconds):
        since = {'t': time.monotonic()}

        def check():
            if not condition():
                since['t'] = time.monotonic()
            return time.monotonic() - since['t'] > seconds
        return check
    try:
        assert wait_for(node, lambda: 'truth' in latest, 60.0), 'the sim never published\n' + logs(tmp_path)
        client = node.create_publisher(JointState, '/target_posture', 10)      # rclpy's default QoS
        assert wait_for(node, lambda: client.get_subscription_count() >= 1, 30.0), logs(tmp_path)
        target = math.radians(-45.0)
        client.publish(JointState(name=['elbow_pitch'], position=[target]))
        near = held_for(lambda: abs(latest['truth'].position[0] - target) < math.radians(6.0), 2.0)
        assert wait_for(node, near, 60.0), \
            f'elbow at {math.degrees(latest["truth"].position[0]):.1f} deg\n' + logs(tmp_path)
        assert wait_for(node, lambda: {'estimate', 'diagnostics'} <= latest.keys(), 10.0), sorted(latest)

        processes['joint_angle_ekf'].send_signal(signal.SIGKILL)
        processes['joint_angle_ekf'].wait(timeout=10)
        at_bias = held_for(lambda: np.all(np.abs(np.asarray(latest['states'].tension) - 2.0 * KGF) < T_BIAS_BAND),
                           1.0)
        assert wait_for(node, at_bias, 20.0), \
            f'tensions {np.round(np.asarray(latest["states"].tension) / KGF, 2)} kgf\n' + logs(tmp_path)
        alive = {exe: p.poll() is None for exe, p in processes.items() if exe != 'joint_angle_ekf'}
        assert all(alive.values()), f'{alive}\n' + logs(tmp_path)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        for process in processes.values():
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        for process in processes.values():
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
