"""Both nodes in one process with a fake sim and a fake AIC: /muscle_commands answers every /muscle_states
stamp, a re-sent tick gets the cached command, and malformed input is dropped."""

import rclpy
from aic_common.qos import CONTROL_QOS
from aic_common.sync import ns_to_stamp, stamp_to_ns
from aic_interfaces.msg import MuscleCommand, MuscleState, MuscleStiffness
from kengoro_description import load_description
from rclpy.executors import SingleThreadedExecutor

from aic_msc.motor_current_controller import MotorCurrentController
from aic_msc.muscle_stiffness_controller import MuscleStiffnessController

NAMES = load_description('elbow').muscle_names
TPC = load_description('elbow').module.tension_per_current()


def states(ns, tension):
    m = MuscleState()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(NAMES)
    m.length = [0.20] * len(NAMES)
    m.velocity = [0.0] * len(NAMES)
    m.tension = list(tension)
    m.temperature = [25.0] * len(NAMES)
    m.current = [0.0] * len(NAMES)
    return m


def stiffness(ns, k, target_length):
    m = MuscleStiffness()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(NAMES)
    m.stiffness = list(k)
    m.target_length = list(target_length)
    m.s = [0.0] * len(NAMES)
    return m


def test_nodes_answer_every_tick_with_its_stamp():
    rclpy.init()
    try:
        msc, mcc = MuscleStiffnessController(), MotorCurrentController()
        fake = rclpy.create_node('fake_sim_and_aic')
        got = []
        fake.create_subscription(MuscleCommand, '/muscle_commands', got.append, CONTROL_QOS)
        pub_states = fake.create_publisher(MuscleState, '/muscle_states', CONTROL_QOS)
        pub_stiff = fake.create_publisher(MuscleStiffness, '/muscle_stiffness', CONTROL_QOS)
        ex = SingleThreadedExecutor()
        for n in (msc, mcc, fake):
            ex.add_node(n)
        for _ in range(200):   # discovery
            ex.spin_once(timeout_sec=0.02)
            if pub_states.get_subscription_count() == 2 and pub_stiff.get_subscription_count() == 1 \
                    and fake.count_publishers('/muscle_commands') == 1:
                break

        def tick(ns, k_stiff, tension):
            n_before = len(got)
            pub_states.publish(states(ns, tension))
            pub_stiff.publish(stiffness(ns, k_stiff, [0.19, 0.21, 0.20]))
            for _ in range(500):
                ex.spin_once(timeout_sec=0.01)
                if len(got) > n_before:
                    break
            return got[-1] if len(got) > n_before else None

        base = 5_000_000_000
        # first tick, measured tension = target: triceps 0.01 m longer than target with K=1000 -> 30 N
        first = tick(base, [1000.0, 1000.0, 0.0], [29.6133, 19.6133, 19.6133])
        assert first is not None and stamp_to_ns(first.header.stamp) == base
        assert list(first.name) == NAMES
        assert abs(first.current[0] - 29.6133 / TPC) < 1e-9   # first tick: no shaping, no integral
        assert abs(first.current[1] - 19.6133 / TPC) < 1e-9   # shorter than target: T_bias
        # re-sent tick: the cached command, unchanged
        again = tick(base, [5000.0, 5000.0, 5000.0], [0.0, 0.0, 0.0])
        assert again is not None and stamp_to_ns(again.header.stamp) == base
        assert list(again.current) == list(first.current)
        # next ticks carry their own stamps
        for k in range(1, 4):
            cmd = tick(base + k * 2_000_000, [1000.0, 1000.0, 0.0], [29.6133, 19.6133, 19.6133])
            assert cmd is not None and stamp_to_ns(cmd.header.stamp) == base + k * 2_000_000
        # malformed stiffness (negative) is dropped: no command for that tick
        bad = tick(base + 10_000_000, [-1.0, 0.0, 0.0], [20.0, 20.0, 20.0])
        assert bad is None
        assert msc.rejects.counts['/muscle_stiffness'] == 1
        for n in (msc, mcc, fake):
            n.destroy_node()
    finally:
        rclpy.try_shutdown()
