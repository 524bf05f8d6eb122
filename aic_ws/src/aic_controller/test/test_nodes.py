"""antagonist_inhibition, geometric_model_server and joint_space_controller in one process with a fake
estimator/sim: the stamp rule of targets, the deferral of ticks while the service answer is out, the ramp,
re-sent ticks and rejected targets."""

import math

import numpy as np
import rclpy
from aic_common.qos import COMMAND_QOS, CONTROL_QOS
from aic_common.sync import ns_to_stamp, stamp_to_ns
from aic_interfaces.msg import MuscleState, MuscleStiffness, MuscleTension
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState

from aic_controller.antagonist_inhibition_node import AntagonistInhibitionNode
from aic_controller.geometric_model_server_node import GeometricModelServer
from aic_controller.joint_space import joint_torque_from_tensions
from aic_controller.joint_space_controller_node import JointSpaceControllerNode
from kengoro_description import GeometricModel, load_description

DESCRIPTION = load_description('elbow')
GEOMETRIC = GeometricModel(DESCRIPTION)
MUSCLES, JOINTS = DESCRIPTION.muscle_names, DESCRIPTION.joint_names
K = 9806.65
BIAS = 19.6133


def estimate(ns, theta):
    m = JointState()
    ns_to_stamp(ns, m.header.stamp)
    m.name, m.position, m.velocity = list(JOINTS), [theta], [0.0]
    return m


def muscle_states(ns, theta):
    m = MuscleState()
    ns_to_stamp(ns, m.header.stamp)
    n = len(MUSCLES)
    m.name = list(MUSCLES)
    m.length = GEOMETRIC.muscle_lengths([theta]).tolist()
    m.velocity, m.tension, m.temperature, m.current = [0.0] * n, [BIAS] * n, [25.0] * n, [0.0] * n
    return m


def target(ns, theta):
    m = JointState()
    ns_to_stamp(ns, m.header.stamp)
    m.name, m.position = list(JOINTS), [theta]
    return m


def test_aic_and_jsc_nodes():
    rclpy.init()
    nodes = []
    try:
        aic, jsc = AntagonistInhibitionNode(), JointSpaceControllerNode()
        fake = rclpy.create_node('fake_estimator')
        nodes += [aic, jsc, fake]
        stiffness, tensions = {}, {}
        fake.create_subscription(MuscleStiffness, '/muscle_stiffness',
                                 lambda m: stiffness.setdefault(stamp_to_ns(m.header.stamp), []).append(m),
                                 CONTROL_QOS)
        fake.create_subscription(MuscleTension, '/muscle_tension_targets',
                                 lambda m: tensions.setdefault(stamp_to_ns(m.header.stamp), []).append(m),
                                 CONTROL_QOS)
        pub_est = fake.create_publisher(JointState, '/estimated_joint_states', CONTROL_QOS)
        pub_ms = fake.create_publisher(MuscleState, '/muscle_states', CONTROL_QOS)
        pub_target = fake.create_publisher(JointState, '/target_posture', COMMAND_QOS)
        ex = SingleThreadedExecutor()
        for n in nodes:
            ex.add_node(n)

        def spin_until(condition, cycles=300):
            for _ in range(cycles):
                if condition():
                    return True
                ex.spin_once(timeout_sec=0.01)
            return condition()

        assert spin_until(lambda: pub_est.get_subscription_count() == 2 and pub_ms.get_subscription_count() == 1
                          and pub_target.get_subscription_count() == 2
                          and fake.count_publishers('/muscle_stiffness') == 1
                          and fake.count_publishers('/muscle_tension_targets') == 1)

        def tick(ns, theta=0.0):
            pub_est.publish(estimate(ns, theta))
            pub_ms.publish(muscle_states(ns, theta))

        t0 = 1_000_000_000
        flex = -math.pi / 6
        pub_target.publish(target(t0, flex))
        assert spin_until(lambda: len(aic.schedule.pending) == 1 and len(jsc.schedule.pending) == 1)
        tick(t0 - 10_000_000)
        assert spin_until(lambda: t0 - 10_000_000 in stiffness and t0 - 10_000_000 in tensions)
        before = stiffness[t0 - 10_000_000][0]
        assert list(before.stiffness) == [0.0] * 3 and list(before.s) == [0.0] * 3   # no target yet
        assert list(tensions[t0 - 10_000_000][0].tension) == [BIAS] * 3

        # tick at the target's stamp: the service is not up, so the AIC tick is deferred; JSC needs no service
        tick(t0)
        assert spin_until(lambda: t0 in tensions)
        spin_until(lambda: False, cycles=30)
        assert t0 not in stiffness
        jsc_out = np.array(tensions[t0][0].tension)
        jac = aic.polynomial.jacobian(np.array([0.0]))
        np.testing.assert_allclose(joint_torque_from_tensions(jac, jsc_out), [20.0 * flex], atol=1e-3)
        assert np.all(jsc_out >= BIAS)

        server = GeometricModelServer()
        nodes.append(server)
        ex.add_node(server)
        assert spin_until(lambda: t0 in stiffness, cycles=1000)
        first = stiffness[t0][0]
        # flexion: triceps antagonist (inhibited), brachialis/biceps agonists ramping at k / t_k
        np.testing.assert_allclose(first.stiffness, [0.0, K * 0.01, K * 0.01], rtol=1e-9)
        assert first.s[0] > 0 and first.s[1] < 0 and first.s[2] < 0
        np.testing.assert_allclose(first.target_length, GEOMETRIC.muscle_lengths([flex]), atol=1e-12)

        tick(t0 + 10_000_000)
        assert spin_until(lambda: t0 + 10_000_000 in stiffness)
        np.testing.assert_allclose(stiffness[t0 + 10_000_000][0].stiffness, [0.0, K * 0.02, K * 0.02])
        tick(t0 + 10_000_000)   # re-sent tick: the cached output again
        assert spin_until(lambda: len(stiffness[t0 + 10_000_000]) == 2)
        assert list(stiffness[t0 + 10_000_000][1].stiffness) == list(stiffness[t0 + 10_000_000][0].stiffness)

        pub_target.publish(target(0, float('nan')))
        pub_target.publish(target(0, -3.0))
        assert spin_until(lambda: aic.rejects.counts.get('/target_posture') == 2
                          and jsc.rejects.counts.get('/target_posture') == 2)
        assert aic.schedule.pending == [] and aic.schedule.active.posture[0] == flex
    finally:
        for n in nodes:
            n.destroy_node()
        rclpy.try_shutdown()
