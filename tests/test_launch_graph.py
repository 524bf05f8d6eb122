"""The shell launcher in real time: start the graph, command a posture with send_posture.sh, watch the
ground truth follow, stop with SIGTERM and find every node gone."""

import math
import os
import signal
import subprocess
import time

import rclpy
from graph_runs import ROOT, wait_for
from rclpy.node import Node
from sensor_msgs.msg import JointState

from aic_common.constants import KGF
from aic_common.node.qos import OBSERVER_QOS
from aic_interfaces.msg import MuscleState


def test_launcher_runs_the_graph_in_real_time_and_stops_every_node(tmp_path):
    env = dict(os.environ, AIC_LOG_DIR=str(tmp_path / 'logs'))
    launcher = subprocess.Popen([str(ROOT / 'scripts/launch_graph.sh'), '--model', 'elbow', '--controller',
                                 'jaic'], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                start_new_session=True)
    rclpy.init()
    node = Node('launch_graph_test')
    latest = {}
    peak = {'kgf': 0.0, 'where': ''}

    def on_states(msg):
        latest['states'] = msg
        if max(msg.tension) / KGF > peak['kgf']:
            muscle = max(range(len(msg.name)), key=lambda i: msg.tension[i])
            peak.update(kgf=max(msg.tension) / KGF, where=f'{msg.name[muscle]} at sim time '
                        f'{msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9:.3f} s')

    node.create_subscription(MuscleState, '/muscle_states', on_states, OBSERVER_QOS)
    node.create_subscription(JointState, '/ground_truth/joint_states',
                             lambda m: latest.__setitem__('truth', m), OBSERVER_QOS)
    try:
        assert wait_for(node, lambda: 'truth' in latest, 60.0), 'the graph never published'
        sent = subprocess.run([str(ROOT / 'scripts/send_posture.sh'), 'elbow_pitch=-45'], cwd=ROOT,
                              capture_output=True, text=True, timeout=60)
        assert sent.returncode == 0, sent.stdout + sent.stderr
        target = math.radians(-45.0)

        band = math.radians(6.0)
        outside = {'since': time.monotonic()}

        def settled_for_two_seconds():
            # A 45 deg step rings for a few seconds (the inhibited antagonist adds no stiffness); the elbow
            # must then stay within 6 deg of the target.
            if abs(latest['truth'].position[0] - target) > band:
                outside['since'] = time.monotonic()
            return time.monotonic() - outside['since'] > 2.0
        assert wait_for(node, settled_for_two_seconds, 60.0), \
            f'elbow at {math.degrees(latest["truth"].position[0]):.1f} deg'
        # A 45 deg step (not a ramp): the agonists' stiffness ramps in over t_k, so the tension stays low
        # (measured 6-8 kgf on a quiet machine). A tension loop that lags behind the sim lets wires go slack
        # and snap taut: it reached the 55 kgf load-cell limit before the real-time QoS and the winding
        # speed limit, and still 43.5 kgf with two test suites sharing the two cores. The bound is the
        # stiffness controller's 50 kgf tension limit, with a margin.
        assert peak['kgf'] < 45.0, f'peak {peak["kgf"]:.1f} kgf: {peak["where"]}'

        # Any ROS 2 client: rclpy's default publisher (reliable, volatile, depth 10), as `ros2 topic pub`,
        # rqt or a user's node publish. Unstamped (apply now), then stamped 0.2 s ahead of the sim's clock.
        client = node.create_publisher(JointState, '/target_posture', 10)
        assert wait_for(node, lambda: client.get_subscription_count() >= 1, 30.0), 'no subscription matched'
        for degrees, ahead in ((-20.0, None), (-60.0, 0.2)):
            command = JointState(name=['elbow_pitch'], position=[math.radians(degrees)])
            if ahead is not None:
                now = latest['truth'].header.stamp
                when = now.sec + now.nanosec * 1e-9 + ahead
                command.header.stamp.sec, command.header.stamp.nanosec = int(when), int(when % 1.0 * 1e9)
            client.publish(command)
            target = math.radians(degrees)
            outside['since'] = time.monotonic()
            assert wait_for(node, settled_for_two_seconds, 60.0), \
                f'commanded {degrees} deg by a default-QoS publisher, elbow at ' \
                f'{math.degrees(latest["truth"].position[0]):.1f} deg'
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        launcher.send_signal(signal.SIGTERM)
        output = launcher.communicate(timeout=60)[0].decode(errors='replace')
    assert launcher.returncode == 0, output
    # Every node of this launch is gone (they run from this checkout's install space with our log dir).
    leftovers = subprocess.run(['pgrep', '-f', str(ROOT / 'aic_ws/install')], capture_output=True, text=True)
    assert [pid for pid in leftovers.stdout.split() if started_here(pid, tmp_path)] == []


def started_here(pid: str, marker) -> bool:
    try:
        with open(f'/proc/{pid}/environ', 'rb') as f:
            return str(marker) in f.read().decode(errors='replace')
    except OSError:
        return False  # already gone


def test_the_launcher_refuses_a_wrong_layout_before_it_starts_a_node(tmp_path):
    env = dict(os.environ, AIC_LOG_DIR=str(tmp_path / 'logs'))
    cases = [
        (['--container', 'ctl=joint_angle_ekf,no_such_node'], "--container: unknown node or group 'no_such_node'"),
        (['--container', 'a=joint_angle_ekf', '--container', 'b=controllers'],
         '--container: joint_angle_ekf is in a and b'),
        (['--container', 'joint_angle_ekf=joint_angle_ekf'], "'joint_angle_ekf' is a node's name"),
        (['--container', 'a=joint_angle_ekf', '--container', 'a=motor_current_controller'],
         '--container a given twice'),
        (['--container', 'joint_angle_ekf'], '--container needs NAME=NODE,NODE,...'),
        (['--layout', 'mixed'], "--layout (and AIC_LAYOUT) must be composed or separate, not 'mixed'"),
    ]
    for arguments, message in cases:
        result = subprocess.run([str(ROOT / 'scripts/launch_graph.sh'), '--model', 'elbow', '--controller', 'jaic',
                                 *arguments], cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)
        assert result.returncode == 2 and message in result.stderr, (arguments, result.stdout, result.stderr)
        assert 'started' not in result.stdout, arguments
