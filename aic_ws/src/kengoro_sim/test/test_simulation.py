"""MuscleRobotSim on the elbow: the MuJoCo skeleton with the muscle modules."""

import numpy as np
import pytest

from aic_common.constants import KGF
from kengoro_description import GeometricModel, load_description
from kengoro_sim.simulation import MuscleRobotSim

TICK = 0.002


@pytest.fixture(scope='module')
def description():
    return load_description('elbow')


def test_calibration_readings(description):
    sim = MuscleRobotSim(description, sensor_seed=1)
    geometric = GeometricModel(description).muscle_lengths(description.calibration_vector())
    np.testing.assert_array_equal(sim.muscle_length, geometric)
    np.testing.assert_allclose(sim.true_tension, 2 * KGF, rtol=1e-12)
    np.testing.assert_allclose(sim.muscle_tension, 2 * KGF, atol=2.5)    # load-cell noise 0.5 N
    np.testing.assert_array_equal(sim.joint_positions, [0.0])
    assert sim.time == 0.0
    # The MuJoCo joint limits are the description's (rad).
    np.testing.assert_allclose(sim.model.jnt_range[0], description.joints[0].range)


def test_safe_hold_keeps_the_elbow_hanging(description):
    """Safe hold at 2 kgf on every muscle: the forearm hangs near straight down (0 rad). The triceps'
    larger moment arm tilts it into extension, onto the +5 deg (0.087 rad) joint limit, not past it."""
    sim = MuscleRobotSim(description)
    for _ in range(2000):                    # 4 s: the slow pendulum swing has died down
        sim.step(None, TICK)
    q = sim.joint_positions[0]
    assert abs(q) < 0.1
    assert q < description.joints[0].range[1] + 0.002   # the limit is a stiff constraint, not a wall
    assert abs(sim.joint_velocities[0]) < 0.01   # rad/s; load-cell noise in the hold loop jitters it
    np.testing.assert_allclose(sim.true_tension, 2 * KGF, atol=1.0)
    assert sim.time == pytest.approx(4.0, abs=1e-12)


def test_pulling_the_flexors_flexes_the_elbow(description):
    """Brachialis and biceps at 6 kgf against a triceps at 2 kgf flex the elbow (negative angle)."""
    sim = MuscleRobotSim(description)
    names = description.muscle_names
    currents = np.full(len(names), 2 * KGF / sim.modules.tension_per_current)
    currents[names.index('brachialis')] *= 3.0
    currents[names.index('biceps_brachii')] *= 3.0
    for _ in range(250):                     # 0.5 s
        sim.step(currents, TICK)
    assert sim.joint_positions[0] < -0.5
    assert sim.joint_velocities[0] < 0.0     # still flexing
    # The flexors shorten, the triceps lengthens (encoder).
    length0 = GeometricModel(description).muscle_lengths(description.calibration_vector())
    change = sim.muscle_length - length0
    assert change[names.index('brachialis')] < -0.005
    assert change[names.index('biceps_brachii')] < -0.005
    assert change[names.index('triceps_brachii')] > 0.005


def test_same_inputs_same_readings(description):
    """Two runs with the same inputs and seed give bitwise identical readings; another seed differs only
    in the load-cell noise."""
    def run(seed):
        sim = MuscleRobotSim(description, sensor_seed=seed)
        rng = np.random.default_rng(11)
        log = []
        for k in range(300):
            currents = None if k < 50 else rng.uniform(0.0, 1.0, 3)
            sim.step(currents, TICK)
            log.append(np.concatenate([sim.muscle_length, sim.muscle_velocity, sim.muscle_tension,
                                       sim.muscle_temperature, sim.muscle_current, sim.joint_positions,
                                       sim.joint_velocities]))
        return np.array(log)
    a, b, c = run(5), run(5), run(6)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_step_rounds_to_substeps(description):
    sim = MuscleRobotSim(description, timestep=0.0005)
    assert sim.substeps_for(0.002) == 4
    sim.step(None, 0.002)
    sim.step(None, 0.002)
    assert sim.substeps_done == 8
    assert sim.time_ns == 4_000_000


def test_safe_hold_of_a_moving_loaded_elbow_goes_limp_without_snaps(description):
    """The controller dies while the elbow flexes under a 2-3 A co-contraction (200-300 N per wire): in
    safe hold the forearm falls limp onto its +5 deg stop and the wires end at 2 kgf. The firmware damps
    the modules' reflected inertia and brakes fast winding-in: without that (measured) the forearm swung
    between its stops with wire tensions up to 144 kgf and stayed flexed at -109 deg."""
    sim = MuscleRobotSim(description)
    for _ in range(150):                     # 0.3 s flexing
        sim.step(np.array([2.0, 3.0, 3.0]), TICK)
    assert sim.joint_positions[0] < -0.3
    peak = 0.0
    for _ in range(1500):                    # 3 s of safe hold
        sim.step(None, TICK)
        peak = max(peak, sim.true_tension.max())
    assert peak < 35 * KGF                   # measured 27.6 kgf: the fall's end on the stop
    assert sim.joint_positions[0] == pytest.approx(description.joints[0].range[1], abs=0.03)
    np.testing.assert_allclose(sim.true_tension, 2 * KGF, atol=2.0)
