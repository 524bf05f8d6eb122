"""Muscle-module physics with a fixed (or prescribed) wire path: no MuJoCo."""

import dataclasses
import math

import numpy as np
import pytest

from aic_common.constants import KGF
from kengoro_description import load_description
from kengoro_sim.muscle_module import STATUS_DERATED, STATUS_SAFE_HOLD, STATUS_TENSION_LIMITED, MuscleModules

DT = 0.0005


@pytest.fixture(scope='module')
def spec():
    return load_description('elbow').module


@pytest.fixture(scope='module')
def unlimited(spec):
    """The module without its tension limiter (an infinite limit): the plain physics."""
    return dataclasses.replace(spec, tension_limit=math.inf)


def make(spec, n=1, rest=0.16, tension=2 * KGF, seed=0):
    modules = MuscleModules(spec, rest_lengths=np.full(n, rest), calibration_lengths=np.full(n, 0.15),
                            seed=seed)
    modules.calibrate(np.full(n, rest), np.zeros(n), tension)
    return modules


def run(modules, path, seconds, rate=None):
    rate = np.zeros(modules.n) if rate is None else rate
    for _ in range(int(round(seconds / DT))):
        modules.substep(path, rate, DT)
    modules.sample_sensors()


def test_derived_constants(spec):
    m = make(spec)
    assert m.tension_per_current == pytest.approx(0.0255 * 29 * 0.8 / 0.006)  # 98.6 N/A
    assert m.reflected_mass == pytest.approx(1.2e-6 * (29 / 0.006) ** 2)      # 28.03 kg
    assert m.wire_stiffness[0] == pytest.approx(2.0e4 / 0.16)
    assert m.wire_damping[0] == pytest.approx(2 * 0.3 * np.sqrt(2.0e4 / 0.16 * m.reflected_mass))


def test_static_tension_per_current(spec):
    """Against a fixed path, a constant current holds current * tension_per_current (98.6 N/A)."""
    m = make(spec, n=3)
    m.command_currents(np.array([0.5, 2.0, 4.0]))
    path = np.full(3, 0.16)
    run(m, path, 3.0)
    np.testing.assert_allclose(m.tension, [49.3, 197.2, 394.4], rtol=1e-6)
    # The wire has stretched by T / k under the load.
    np.testing.assert_allclose(path - m.paid_out, m.tension / m.wire_stiffness, rtol=1e-9)


def test_current_is_clamped(unlimited):
    m = make(unlimited)
    m.command_currents(np.array([25.0]))
    run(m, np.array([0.16]), 3.0)
    assert m.current_reading[0] == pytest.approx(10.0)
    assert m.tension[0] == pytest.approx(986.0, rel=1e-6)


def test_settles_at_physics_timestep(spec):
    """A wire released from 200 N onto a module holding 19.6 N rings down (the integration is stable and
    damped at 0.5 ms): after 1 s the tension is back to the commanded value."""
    m = make(spec)
    m.command_currents(np.array([2 * KGF / m.tension_per_current]))
    m.paid_out -= 180.0 / m.wire_stiffness           # extra stretch: 200 N in the wire
    path = np.array([0.16])
    peak = []
    for _ in range(200):                             # 0.1 s
        peak.append(m.substep(path, np.zeros(1), DT)[0])
    assert max(peak) == pytest.approx(199.6, abs=1.0)
    run(m, path, 1.0)
    assert m.tension[0] == pytest.approx(2 * KGF, abs=0.01)


def test_pull_only_slack_wire_has_no_tension(spec):
    """Paying out (negative current) against a fixed path lets the wire go slack: 0 N, not a push."""
    m = make(spec)
    m.command_currents(np.array([-1.0]))
    path = np.array([0.16])
    run(m, path, 0.5)
    assert m.paid_out[0] > path[0] + 1e-3            # more wire paid out than the path needs
    assert m.tension[0] == 0.0
    assert m.load_cell[0] == 0.0                     # the cell is clipped at 0 despite noise
    # A path that shortens fast makes a slack wire even slacker: still exactly 0.
    assert m.wire_tension(np.array([0.15]), np.array([-1.0]))[0] == 0.0


def test_load_cell_saturates_at_55_kgf(unlimited):
    m = make(unlimited)
    m.command_currents(np.array([8.0]))              # 788.8 N in the wire
    run(m, np.array([0.16]), 3.0)
    assert m.tension[0] == pytest.approx(788.8, rel=1e-6)
    assert m.load_cell[0] == pytest.approx(539.3)
    assert 539.3 == pytest.approx(55 * KGF, abs=0.1)


def test_load_cell_noise_is_seeded(spec):
    readings = []
    for seed in (3, 3, 4):
        m = make(spec, seed=seed)
        samples = []
        for _ in range(2000):
            m.sample_sensors()
            samples.append(m.load_cell[0])
        readings.append(np.array(samples))
    np.testing.assert_array_equal(readings[0], readings[1])
    assert not np.array_equal(readings[0], readings[2])
    assert readings[0].mean() == pytest.approx(2 * KGF, abs=0.05)
    assert readings[0].std() == pytest.approx(0.5, rel=0.1)


def test_encoder_reads_geometric_length_at_calibration_and_misses_stretch(spec):
    m = make(spec)
    assert m.encoder_length[0] == 0.15               # the geometric model's length, exactly
    m.command_currents(np.array([4.0]))              # 394.4 N: the wire stretches by 3.0 mm more
    path = np.array([0.16])
    run(m, path, 3.0)
    extra_stretch = (394.4 - 2 * KGF) / m.wire_stiffness[0]
    # The encoder reads the pulley: the path did not move, yet it reports a muscle shorter by the stretch.
    assert m.encoder_length[0] == pytest.approx(0.15 - extra_stretch, abs=spec.encoder_resolution)
    assert extra_stretch == pytest.approx(3.0e-3, abs=1e-5)
    counts = (m.encoder_length[0] - 0.15) / spec.encoder_resolution
    assert counts == pytest.approx(round(counts), abs=1e-6)   # quantised to whole counts


def test_encoder_follows_path_change(spec):
    m = make(spec)
    m.command_currents(np.array([2 * KGF / m.tension_per_current]))
    run(m, np.array([0.17]), 3.0)                    # the path lengthened by 10 mm at the same tension
    assert m.encoder_length[0] == pytest.approx(0.16, abs=spec.encoder_resolution)
    assert m.velocity_reading[0] == pytest.approx(0.0, abs=1e-6)


def test_thermal_rise_below_and_above_30_kgf(spec):
    """120 s sustained: 10 kgf rises 0.65 K, 40 kgf 10.4 K (first-order model, tau 300 s)."""
    m = make(spec, n=2)
    tensions = np.array([10 * KGF, 40 * KGF])
    m.command_currents(tensions / m.tension_per_current)
    run(m, np.full(2, 0.16), 120.0)
    rise = m.temperature_reading - spec.ambient_temperature
    expected = (tensions / m.tension_per_current) ** 2 * 1.0 * 2.0 * (1 - np.exp(-120.0 / 300.0))
    np.testing.assert_allclose(rise, expected, rtol=1e-3)
    assert rise[0] == pytest.approx(0.652, abs=0.01)
    assert rise[1] == pytest.approx(10.43, abs=0.05)
    np.testing.assert_allclose(m.steady_temperature_rise(np.array([10, 20, 30, 40]) * KGF),
                               [1.98, 7.91, 17.80, 31.65], atol=0.01)


def test_safe_hold_reaches_tension_against_a_moving_path(spec):
    """The firmware PI holds T_bias while the path moves slowly (a limb swinging)."""
    m = make(spec, n=2, tension=5.0)
    m.hold(np.array([2 * KGF, 10 * KGF]))
    t = 0.0
    errors = []
    for k in range(int(4.0 / DT)):
        t = k * DT
        path = np.full(2, 0.16 + 0.005 * np.sin(2 * np.pi * 0.5 * t))
        rate = np.full(2, 0.005 * 2 * np.pi * 0.5 * np.cos(2 * np.pi * 0.5 * t))
        tension = m.substep(path, rate, DT)
        if t > 1.0:
            errors.append(tension - np.array([2 * KGF, 10 * KGF]))
    errors = np.abs(np.array(errors))
    assert errors.max() < 3.0                        # N, against 15.7 mm/s of path motion
    assert errors.mean() < 1.0
    assert m.applied_current[1] == pytest.approx(10 * KGF / m.tension_per_current, rel=0.05)


def test_tension_limiting_holds_the_limit(spec):
    """8 A would hold 789 N: the driver cuts the current so the wire holds its 50 kgf limit (490 N), and
    says so; a command under the limit is left alone."""
    m = make(spec, n=2)
    m.command_currents(np.array([8.0, 3.0]))
    run(m, np.full(2, 0.16), 2.0)
    assert m.tension[0] == pytest.approx(spec.tension_limit, abs=3.0)
    assert m.current_reading[0] == pytest.approx(spec.tension_limit / m.tension_per_current, abs=0.05)
    assert m.tension[1] == pytest.approx(3.0 * m.tension_per_current, rel=1e-3)
    assert m.status.tolist() == [STATUS_TENSION_LIMITED, 0]


def test_a_stretching_joint_is_yielded_to_at_the_limit(spec):
    """The joint side pulls the wire out at 5 cm/s while the command asks for 8 A: the motor pays out, the
    tension stays near the limit instead of growing with the stretch (1.25e5 N/m: 6 kN for 5 cm)."""
    m = make(spec)
    m.command_currents(np.array([8.0]))
    run(m, np.array([0.16]), 1.0)
    for i in range(int(1.0 / DT)):
        m.substep(np.array([0.16 + 0.05 * i * DT]), np.array([0.05]), DT)
    assert m.tension[0] == pytest.approx(spec.tension_limit, abs=10.0)
    assert m.paid_out_rate[0] == pytest.approx(0.05, rel=0.05)       # the motor follows the joint


def test_derating_lowers_the_current_limit_with_temperature(unlimited):
    """At 70 degC (halfway from 60 to 80) the limit is halfway between the safe-hold current and 10 A; at
    85 degC the module only holds its safe tension. Below 60 degC nothing is derated."""
    safe = 2 * KGF / 98.6
    for temperature, expected, flags in ((50.0, 4.0, 0), (70.0, safe + 0.5 * (10.0 - safe), STATUS_DERATED),
                                         (85.0, safe, STATUS_DERATED)):
        m = make(unlimited)
        m.temperature[:] = temperature
        m.command_currents(np.array([4.0 if temperature < 60 else 10.0]))
        m.substep(np.array([0.16]), np.zeros(1), DT)
        m.sample_sensors()
        assert m.current_reading[0] == pytest.approx(expected, rel=0.01), temperature
        assert m.status[0] == flags


def test_safe_hold_is_flagged_until_the_first_command(spec):
    m = make(spec)
    run(m, np.array([0.16]), 0.01)
    assert m.status[0] == STATUS_SAFE_HOLD
    m.command_currents(np.array([0.2]))
    run(m, np.array([0.16]), 0.01)
    assert m.status[0] == 0
