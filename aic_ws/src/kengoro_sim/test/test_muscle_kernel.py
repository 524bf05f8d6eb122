"""The compiled muscle-module substep (muscle_kernel, MuscleModules.substep) against the numpy reference
(MuscleModules.substep_reference): the same numbers bit for bit, every operation being elementwise, in every
regime (taut and slack wires, safe hold with its ramp and integral limits, current control, derating, tension
limiting), for several numbers of muscles."""

import dataclasses

import numpy as np
import pytest

from kengoro_description import load_description
from kengoro_sim.muscle_module import MuscleModules
from kengoro_sim.simulation import MuscleRobotSim

FIELDS = ('paid_out', 'paid_out_rate', 'temperature', 'applied_current', 'commanded_current', 'hold_tension',
          'hold_reference', 'hold_integral', 'tension', 'safe_current', 'holding', '_status')


def pair(n, seed):
    spec = dataclasses.replace(load_description('elbow').module, derating_start_temperature=30.0,
                               derating_end_temperature=40.0)
    rng = np.random.default_rng(seed)
    rest = rng.uniform(0.2, 0.5, n)
    modules = [MuscleModules(spec, rest, rest + 0.01, seed=seed) for _ in range(2)]
    for m in modules:
        m.calibrate(rest, np.zeros(n), spec.bias_tension)
    return modules, rest, rng


@pytest.mark.parametrize('n', [1, 3, 18, 116])
def test_compiled_substep_is_the_reference_bit_for_bit(n):
    (fast, reference), rest, rng = pair(n, seed=n)
    dt = 0.0005
    seen = 0
    for k in range(600):
        if k == 100:
            currents = rng.uniform(-8.0, 8.0, n)                      # some beyond the limit: clamped
            for m in (fast, reference):
                m.command_currents(currents)
        if k == 300:
            mask = rng.random(n) < 0.5
            for m in (fast, reference):
                m.hold(30.0, mask)                                    # part safe hold, part current control
        if k == 400:
            for m in (fast, reference):
                m.temperature[:] = np.linspace(25.0, 45.0, n)         # below, inside and past derating
        # Path lengths around the calibration: wires slack and taut, fast and slow.
        lengths = rest + 0.004 * np.sin(0.05 * k + np.arange(n)) + rng.normal(0.0, 1e-4, n)
        rates = rng.normal(0.0, 0.3, n)
        a = fast.substep(lengths, rates, dt)
        b = reference.substep_reference(lengths, rates, dt)
        np.testing.assert_array_equal(a, b)
        for field in FIELDS:
            np.testing.assert_array_equal(getattr(fast, field), getattr(reference, field), err_msg=field)
        if k % 4 == 3:
            for m in (fast, reference):
                m.sample_sensors()
            np.testing.assert_array_equal(fast.load_cell, reference.load_cell)
            np.testing.assert_array_equal(fast.status, reference.status)
            seen |= int(np.bitwise_or.reduce(fast.status))
    assert seen == 7 or n < 18, seen   # safe hold, tension limiting and derating all happened


def test_the_tick_s_noise_in_one_draw_is_the_per_substep_draws():
    (a, b), rest, _ = pair(5, seed=1)
    together = a.draw_firmware_noise(4)
    for k in range(4):
        np.testing.assert_array_equal(together[k], b._firmware_rng.normal(0.0, b.spec.load_cell_noise, 5))


def test_sim_step_writes_the_controls_and_repeats():
    d = load_description('elbow')
    sims = [MuscleRobotSim(d) for _ in range(2)]
    for k in range(200):
        currents = None if k < 20 else np.full(3, 0.3 + 0.001 * k)
        for sim in sims:
            sim.step(currents)
        np.testing.assert_array_equal(sims[0].data.ctrl, -sims[0].true_tension)
        np.testing.assert_array_equal(sims[0].joint_positions, sims[1].joint_positions)
        np.testing.assert_array_equal(sims[0].muscle_tension, sims[1].muscle_tension)
