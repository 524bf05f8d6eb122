"""antagonist_inhibition, geometric_model_server and joint_space_controller in one process with a fake
estimator/sim: the stamp rule of targets, the deferral of ticks while the service answer is out, the ramp,
re-sent ticks and rejected targets. Then the AIC and JSC nodes alone, their callbacks driven directly:
bad estimates, muscle states and targets are counted and never paired, scheduled or applied."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState

from aic_common.node.qos import CONTROL_QOS
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.testing import nodes_alone
from aic_controller.antagonist_inhibition_node import AntagonistInhibitionNode
from aic_controller.geometric_model_server_node import GeometricModelServer
from aic_controller.joint_space import joint_torque_from_tensions
from aic_controller.joint_space_controller_node import JointSpaceControllerNode
from aic_interfaces.msg import MuscleState, MuscleStiffness, MuscleTension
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
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=true'])   # the stamp rules under test are lockstep's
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
        pub_target = fake.create_publisher(JointState, '/target_posture', 10)
        ex = SingleThreadedExecutor()
        for n in nodes:
            ex.add_node(n)

        def spin_until(condition, cycles=300):
            for _ in range(cycles):
                if condition():
                    return True
                ex.spin_once(timeout_sec=0.01)
            return condition()

        # JAIC (the default mode) does not take /muscle_states: only MAIC's s needs the lengths.
        # A client's default QoS: each node's volatile subscription (the latched twin is on its own topic).
        assert spin_until(lambda: pub_est.get_subscription_count() == 2 and pub_target.get_subscription_count() == 2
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
        assert pub_ms.get_subscription_count() == 0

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


@pytest.fixture
def controllers():
    """The AIC (MAIC, the mode that pairs /muscle_states) and JSC nodes alone (no service, no DDS peers),
    their callbacks driven directly."""
    with nodes_alone(AntagonistInhibitionNode, JointSpaceControllerNode,
                     args=['--ros-args', '-p', 'mode:=maic', '-p', 'lockstep:=true']) as nodes:
        yield nodes


def test_controllers_drop_bad_estimates_states_and_targets(controllers):
    aic, jsc = controllers
    t1, t2 = 1_000_000_000, 1_010_000_000
    for node in (aic, jsc):
        node.on_estimate(estimate(t1, -0.5))
    aic.on_muscle_states(muscle_states(t1, -0.5))
    assert len(aic.published) == 1 and len(jsc.published) == 1

    # elbow_pitch range [-2.5307, 0.0873] rad, widened by 0.1 rad for estimates
    bad_estimates = [(estimate(t2, -2.64), 'position of elbow_pitch = -2.64 rad outside [-2.6307, 0.1873] rad'),
                     (estimate(t2, 0.19), 'position of elbow_pitch = 0.19 rad outside'),
                     (estimate(t2, math.nan), 'position has non-finite values'),
                     (estimate(t1 - 10_000_000, -0.5), 'out-of-order stamp 990000000 ns')]
    wrong_joint = estimate(t2, -0.5)
    wrong_joint.name = ['shoulder_pitch']
    bad_estimates.append((wrong_joint, "unknown ['shoulder_pitch'], missing ['elbow_pitch']"))
    for node in (aic, jsc):
        for count, (msg, fragment) in enumerate(bad_estimates, start=1):
            node.on_estimate(msg)
            assert node.rejects.counts['/estimated_joint_states'] == count
            assert fragment in node.rejects.last_reason['/estimated_joint_states']
    fast = estimate(t2, -0.5)
    fast.velocity = [math.inf]
    jsc.on_estimate(fast)     # JSC uses the velocity, AIC does not
    assert jsc.rejects.last_reason['/estimated_joint_states'] == 'velocity has non-finite values'

    slack = muscle_states(t2, -0.5)
    slack.tension = [BIAS, -2.0, BIAS]
    aic.on_muscle_states(slack)
    assert aic.rejects.last_reason['/muscle_states'].startswith('tension of brachialis = -2 N outside')
    aic.on_estimate(estimate(t2, -2.6))      # inside the widened range: valid, waits for its muscle states
    assert len(aic.published) == 1           # the refused states of t2 were not paired
    aic.on_muscle_states(muscle_states(t2, -0.5))
    assert len(aic.published) == 2 and stamp_to_ns(aic.published[1].header.stamp) == t2
    assert len(jsc.published) == 1

    for node in (aic, jsc):
        node.on_target(target(5 * 10**9, -1.0))
        node.on_target(target(3 * 10**9, -0.5))
        late = node.rejects.last_reason['/target_posture']
        assert late.startswith('target out-of-order stamp 3000000000 ns') and 'time order' in late
        malformed = target(4 * 10**9, -0.5)
        malformed.header.stamp.nanosec = 2_000_000_000
        node.on_target(malformed)
        assert node.rejects.last_reason['/target_posture'] == 'stamp nanosec 2000000000 outside [0, 1e9)'
        assert node.rejects.counts['/target_posture'] == 2
        assert [t.posture[0] for t in node.schedule.pending] == [-1.0]


def test_model_server_counts_refused_requests():
    rclpy.init(args=['--ros-args', '-p', 'lockstep:=true'])
    try:
        server = GeometricModelServer()
        for names, positions in [(['wrist'], [0.0]), (['elbow_pitch'], [math.inf])]:
            request = SimpleNamespace(joint_name=names, joint_position=positions)
            response = server.on_request(request, SimpleNamespace())
            assert response.success is False
        assert server.requests == 2
        assert server.rejects.counts == {'/geometric_model/get_muscle_targets': 2}
        assert server.rejects.last_reason['/geometric_model/get_muscle_targets'] == \
            'position of elbow_pitch is not finite (inf)'
        server.destroy_node()
    finally:
        rclpy.try_shutdown()


def learned_model_in_force(aic, lengths):
    """Make the AIC's model a learned one whose lengths are ``lengths(posture, exact_lengths)`` (m); returns
    the model's own (exact) length function."""
    model = aic.polynomial
    exact = model.lengths
    model.lengths = lambda posture: lengths(posture, np.array(exact(posture)))
    model.learned = {'stretch_compliance': [0.0] * len(MUSCLES)}
    return exact


def command(aic, ns, angle):
    """Send the AIC a target and the geometric service's answer for it."""
    aic.on_target(target(ns, angle))
    answer = SimpleNamespace(success=True, message='', muscle_name=list(MUSCLES),
                             target_length=GEOMETRIC.muscle_lengths([angle]).tolist())
    aic.on_answer(aic.unsent[0], SimpleNamespace(result=lambda: answer))


def test_a_learned_length_the_msc_would_refuse_is_never_sent():
    """A learned model whose brachialis length is negative beyond 0.5 rad of flexion (as a polynomial can be
    far from its data): at a target there the geometric model's length goes out for that muscle (the
    service's answer), the others keep the learned ones, and the refusal is counted."""
    brachialis = MUSCLES.index('brachialis')
    with nodes_alone(AntagonistInhibitionNode, args=['--ros-args', '-p', 'lockstep:=true']) as (aic,):
        def wrong_beyond(posture, lengths):
            if posture[0] < -0.5:
                lengths[brachialis] = -0.01
            return lengths
        exact = learned_model_in_force(aic, wrong_beyond)
        t0, dt = 1_000_000_000, 10_000_000
        for k, angle in enumerate((-0.3, -0.6)):
            command(aic, t0 + k * dt, angle)
            aic.on_estimate(estimate(t0 + k * dt, 0.0))
        first, second = (np.array(m.target_length) for m in aic.published)
        np.testing.assert_allclose(first, exact([-0.3]), atol=1e-12)
        assert second[brachialis] == pytest.approx(GEOMETRIC.muscle_lengths([-0.6])[brachialis], abs=1e-12)
        others = [i for i in range(len(MUSCLES)) if i != brachialis]
        np.testing.assert_allclose(second[others], exact([-0.6])[others], atol=1e-12)
        assert aic.rejects.counts == {'learned lengths': 1}
        assert 'target_length of brachialis = -0.01 m outside' in aic.rejects.last_reason['learned lengths']


@pytest.mark.parametrize('source', ['model_in_force', 'geometric_model'])
def test_target_lengths_from_the_learned_or_the_geometric_model(source):
    """With a learned model in force (here the elbow's polynomial 5 mm longer for every muscle), the default
    sends its lengths at the target; ``target_lengths:=geometric_model`` (a learning run) sends the geometric
    service's answer, while the Jacobian at the estimate, and so K, still come from the model in force."""
    args = ['--ros-args', '-p', 'lockstep:=true', '-p', f'target_lengths:={source}']
    with nodes_alone(AntagonistInhibitionNode, args=args) as (aic,):
        exact = learned_model_in_force(aic, lambda posture, lengths: lengths + 0.005)
        t0, angle = 1_000_000_000, -0.8
        command(aic, t0, angle)
        aic.on_estimate(estimate(t0, -0.2))
        aic.on_estimate(estimate(t0 + 2 * 10**9, -0.2))    # past the ramp t_k = 1 s: K is k or 0
        sent = np.array(aic.published[-1].target_length)
        expected = exact([angle]) + 0.005 if source == 'model_in_force' else GEOMETRIC.muscle_lengths([angle])
        np.testing.assert_allclose(sent, expected, atol=1e-12)
        # Flexing (the target is below the estimate): a muscle the model shortens with flexion is an agonist.
        flexors = aic.polynomial.jacobian(np.array([-0.2]))[:, 0] > 0
        assert flexors.any() and not flexors.all()
        assert np.array(aic.published[-1].stiffness)[flexors] == pytest.approx(K)
        assert not aic.rejects.counts


def test_jaic_predict_refuses_an_estimate_whose_velocity_is_not_finite():
    """jaic_predict decides on the estimate's velocity as well: a non-finite one is refused like a bad
    position, and the tick goes out once a finite estimate of it comes (the other modes ignore the velocity:
    test_controllers_drop_bad_estimates_states_and_targets)."""
    with nodes_alone(AntagonistInhibitionNode, args=['--ros-args', '-p', 'mode:=jaic_predict',
                                                     '-p', 'lockstep:=true']) as (predict,):
        fast = estimate(1_000_000_000, -0.5)
        fast.velocity = [math.nan]
        predict.on_estimate(fast)
        assert predict.rejects.last_reason['/estimated_joint_states'] == 'velocity has non-finite values'
        assert predict.rejects.counts['/estimated_joint_states'] == 1 and not predict.published
        predict.on_estimate(estimate(1_000_000_000, -0.5))
        assert len(predict.published) == 1
