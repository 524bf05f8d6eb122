"""The motor current controller when its target tensions stop (real time): every muscle is regulated to the
fallback tension (T_bias) instead of the last targets, and fresh targets resume control. Callbacks are
driven directly (no DDS delivery involved)."""

import numpy as np
import pytest

from aic_common.stamps import ns_to_stamp
from aic_common.testing import nodes_alone
from aic_interfaces.msg import MuscleState, MuscleTension
from aic_msc.motor_current_controller import MotorCurrentController
from kengoro_description import load_description

DESCRIPTION = load_description('elbow')
NAMES = DESCRIPTION.muscle_names
TPC = DESCRIPTION.module.tension_per_current()
TICK_NS = 2_000_000


def states(ns, tension):
    m = MuscleState()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(NAMES)
    m.length = [0.20] * len(NAMES)
    m.velocity = [0.0] * len(NAMES)
    m.tension = [float(tension)] * len(NAMES)
    m.temperature = [25.0] * len(NAMES)
    m.current = [0.0] * len(NAMES)
    return m


def targets(ns, tension):
    m = MuscleTension()
    ns_to_stamp(ns, m.header.stamp)
    m.name = list(NAMES)
    m.tension = [float(tension)] * len(NAMES)
    return m


def commands(node) -> list:
    """The currents (A) of every command the node published, in order."""
    return [np.array(msg.current) for msg in node.published]


@pytest.fixture
def controller():
    with nodes_alone(MotorCurrentController,
                     args=['--ros-args', '-p', 'lockstep:=false', '-p', 'target_timeout:=0.1']) as (node,):
        yield node


def test_stale_targets_fall_back_to_t_bias_and_fresh_ones_resume(controller):
    """The modules are modelled as tracking the controller's shaped reference one tick late (an ideal
    tension loop), so the command is the feed-forward of the tension the node regulates to."""
    node = controller
    fallback = node.bias_tension                    # T_bias: the description's module.bias_tension
    assert fallback == DESCRIPTION.module.bias_tension == pytest.approx(2 * 9.80665)

    def run(first_tick, last_tick):
        for k in range(first_tick, last_tick):
            measured = 19.6 if node.controller.reference is None else node.controller.reference[0]
            node.on_states(states(k * TICK_NS, measured))

    run(0, 1)
    assert commands(node) == []                     # no target yet: nothing commanded, the driver holds
    node.on_targets(targets(0, 200.0))
    run(1, 51)                                     # up to 0.1 s after the (only) target: still fresh
    assert node.stale_ticks == 0
    # 200 N's feed-forward, 2.03 A, give or take the integral the one-tick-late ramp up from the 19.6 N
    # the wires held at the first tick left (0.035 A).
    np.testing.assert_allclose(commands(node)[-1], 200.0 / TPC, atol=0.05)
    run(51, 200)                                   # 0.3 s more without a new target
    assert node.stale_ticks == 149
    np.testing.assert_allclose(node.controller.reference, fallback, rtol=1e-6)
    # 2.03 A before; now the fallback's feed-forward, 0.20 A, give or take the integral the one-tick-late
    # ramp down left (0.04 A).
    np.testing.assert_allclose(commands(node)[-1], fallback / TPC, atol=0.05)
    node.on_targets(targets(200 * TICK_NS, 150.0))
    run(200, 240)                                  # within 0.1 s of the new target
    np.testing.assert_allclose(commands(node)[-1], 150.0 / TPC, atol=0.05)   # as above, the integral
    assert node.stale_ticks == 149
