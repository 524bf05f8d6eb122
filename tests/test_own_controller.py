"""README, "Your own controller": the graph started with the README's own command line, without the
antagonist inhibition, and a user's controller written on the TickNode base in its place. Here the user's
node is plain muscle stiffness control written out (every muscle stiff, the geometric model's target lengths
for -60 deg): the elbow must get there and stay. Without the user's stiffness the muscle stiffness controller
would hold every muscle at T_bias and the forearm would hang."""

import gc
import math
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import rclpy
from graph_runs import ROOT, suite_layout, wait_for
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState

from aic_common.checks.validation import check_joint_states
from aic_common.node.robot_node import TickNode
from aic_common.stamps import stamp_to_ns
from aic_interfaces.msg import MuscleStiffness
from kengoro_description import GeometricModel

TARGET = math.radians(-60.0)
STIFFNESS = 9806.65
"""N/m, the paper's k = 10 (kgf/cm)."""


def readme_command(section: str, index: int = 0) -> str:
    """The code block ``index`` of the README's ``section``, joined over its backslash-continued lines."""
    text = (ROOT / 'README.md').read_text()
    body = text.split(f'## {section}\n', 1)[1].split('\n## ', 1)[0]
    block = re.findall(r'```\n(.*?)```', body, re.S)[index]
    return block.replace('\\\n', ' ')


class UserStiffnessController(TickNode):
    """A user's controller as the README describes it: K = STIFFNESS for every muscle, the target lengths of
    the geometric model at TARGET."""

    def __init__(self, **node_options):
        super().__init__('user_stiffness_controller', 'chooses the input QoS', **node_options)
        self.truth = None
        self.tick_output(MuscleStiffness, '/muscle_stiffness')
        self.output.stiffness[:] = STIFFNESS        # the same every tick: written once
        self.output.target_length[:] = GeometricModel(self.description).muscle_lengths([TARGET])
        self.tick_input(JointState, '/estimated_joint_states', self.on_estimate)
        self.create_subscription(JointState, '/ground_truth/joint_states', self.on_truth, qos_profile_sensor_data)

    def on_estimate(self, msg):
        error = check_joint_states(msg, self.joint_names, lower=self.description.joint_lower,
                                   upper=self.description.joint_upper)
        if not self.admit_input('/estimated_joint_states', msg, error):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        if self.admit_tick(stamp_ns):
            self.update(stamp_ns, msg)

    def update(self, stamp_ns, estimate):
        self.publish_tick(stamp_ns)

    def on_truth(self, msg):
        self.truth = msg.position[0]


def test_a_user_controller_replaces_the_antagonist_inhibition(tmp_path):
    command = readme_command('Your own controller')
    assert '--nodes' in command and 'antagonist_inhibition' not in command
    env = dict(os.environ, AIC_LOG_DIR=str(tmp_path / 'logs'))
    launcher = subprocess.Popen(['bash', '-c', 'exec ' + command], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, start_new_session=True)
    # The user's node runs in the test process, which carries the heap of every test before it. A garbage
    # collection over it stops the node's answers; past the muscle stiffness controller's watchdog
    # (stiffness_timeout, 0.1 s) every muscle gets T_bias and the forearm falls: 14.4 deg out in one fresh
    # `make test`, 16.3 deg with 8 million objects added to this test's process alone (a full collection of
    # those: 0.56 s here), 2.7 deg with them frozen. A user's own process has no such heap; freezing it
    # keeps what is there out of the collections while the graph runs.
    gc.freeze()
    rclpy.init()
    node = UserStiffnessController()
    try:
        assert wait_for(node, lambda: node.truth is not None and node.gate.last_stamp_ns is not None, 60.0), \
            'the graph never reached the user controller'
        band = math.radians(8.0)
        assert wait_for(node, lambda: abs(node.truth - TARGET) < band, 60.0), \
            f'elbow at {math.degrees(node.truth):.1f} deg'
        # The step's swing first: the band is first reached on the way through (once 8.4 deg out again
        # right after, in real time), and "stays" is about the ticks after it.
        settled = node.diagnostics.ticks + 500
        assert wait_for(node, lambda: node.diagnostics.ticks > settled, 30.0), 'the user controller stopped answering'
        worst = {'deg': 0.0}

        def answered_500_more_ticks(start=node.diagnostics.ticks):
            worst['deg'] = max(worst['deg'], abs(math.degrees(node.truth - TARGET)))
            return node.diagnostics.ticks > start + 500
        assert wait_for(node, answered_500_more_ticks, 30.0), 'the user controller stopped answering'
        assert worst['deg'] < 8.0, f'the elbow left -60 deg by {worst["deg"]:.1f} deg'
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        gc.unfreeze()
        os.killpg(launcher.pid, signal.SIGTERM)
        output = launcher.communicate(timeout=60)[0].decode(errors='replace')
    assert launcher.returncode == 0, output


class Truth(Node):
    """The test's eyes on the elbow: the sim's ground truth."""

    def __init__(self):
        super().__init__('own_node_test_truth')
        self.angle = None
        self.create_subscription(JointState, '/ground_truth/joint_states', self.on_truth, qos_profile_sensor_data)

    def on_truth(self, msg):
        self.angle = msg.position[0]


def test_a_user_controller_composed_into_the_controllers_process_holds_the_elbow(tmp_path):
    # The README's second command: the user's class in the container of the controllers (--own-node),
    # here this module's UserStiffnessController, found on the PYTHONPATH as a user's package is.
    command = readme_command('Your own controller', 1)
    assert '--own-node' in command and 'antagonist_inhibition' not in command
    command = re.sub(r'--own-node \S+', f'--own-node {Path(__file__).stem}:UserStiffnessController', command)
    env = dict(os.environ, AIC_LOG_DIR=str(tmp_path / 'logs'))
    launcher = subprocess.Popen(['bash', '-c', 'exec ' + command], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, start_new_session=True)
    rclpy.init()
    node = Truth()
    try:
        band = math.radians(8.0)
        assert wait_for(node, lambda: node.angle is not None and abs(node.angle - TARGET) < band, 90.0), \
            f'elbow at {node.angle if node.angle is None else math.degrees(node.angle)} (rad -> deg)'
        # The step's swing first, as above: the band is first reached on the way through (9.4 deg out again
        # right after, in a fresh make test), and "holds" is about the seconds after it.
        wait_for(node, lambda: False, 2.0)
        worst = {'deg': 0.0}
        samples = {'n': 0}

        end = time.monotonic() + 3.0

        def three_more_seconds():
            worst['deg'] = max(worst['deg'], abs(math.degrees(node.angle - TARGET)))
            samples['n'] += 1
            return time.monotonic() > end
        wait_for(node, three_more_seconds, 10.0)
        assert samples['n'] > 100 and worst['deg'] < 8.0, f'the elbow left -60 deg by {worst["deg"]:.1f} deg'
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        os.killpg(launcher.pid, signal.SIGTERM)
        output = launcher.communicate(timeout=60)[0].decode(errors='replace')
    # Composed, the user's node is in the controllers' container; with every node alone (AIC_LAYOUT=separate),
    # it runs alone in a container of its own.
    started = [line for line in output.splitlines() if line.startswith('launch_graph: started ')]
    if suite_layout() == 'composed':
        assert any('container of joint_angle_ekf' in line and 'own_node_1' in line for line in started), output
    else:
        assert any(line.startswith('launch_graph: started own_node_1 ') for line in started), output
    assert launcher.returncode == 0, output
