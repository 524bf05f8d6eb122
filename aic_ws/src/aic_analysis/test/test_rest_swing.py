"""The rest-swing analysis: its signal measures on sines, and its joint loop against a hand calculation (a
spring and damper) and on the unstable joint it was made for."""

import numpy as np
import pytest

from aic_analysis.rest_swing import JointLoop, lag_behind, peak_to_peak_and_period, simulate_loop
from aic_bags.reader import NamedSeries, columns, common_ticks

K = 9806.65


def test_swing_period_and_lag_of_sines():
    t = np.arange(0.0, 3.0, 0.002)
    leader = 0.3 * np.sin(2 * np.pi * t / 0.8)
    swing, period = peak_to_peak_and_period(t, leader)
    assert swing == pytest.approx(0.6, rel=1e-4) and period == pytest.approx(0.8, abs=0.002)
    assert lag_behind(t, leader, 0.1 * np.sin(2 * np.pi * (t - 0.1) / 0.8)) == pytest.approx(0.1, abs=0.005)
    assert lag_behind(t, leader, -0.1 * np.sin(2 * np.pi * (t + 0.05) / 0.8)) == pytest.approx(-0.05, abs=0.005)
    assert np.isnan(peak_to_peak_and_period(t, np.full_like(t, 0.2))[1])


def test_without_flips_the_loop_is_the_spring_and_damper_of_its_muscles():
    """Two muscles that stay on, moment arms +-0.03 m/rad, both stretched 2 cm (their constant pulls cancel,
    and the max never clips over the swing), no gravity: I x'' + c x' + K x = 0 with K = 2 k 0.03^2 =
    17.65 N m/rad, c = K damping_time + 0.1 = 0.983 N m s/rad (the bearing), I = 0.4 kg m^2. The damped period is
    2 pi / sqrt(K / I - (c / 2 I)^2) = 2 pi / sqrt(44.13 - 1.51) = 0.962 s by hand."""
    loop = JointLoop(joint='j', centre=0.0, target=0.0, estimate_offset=0.0, inertia=0.4,
                     gravity_torque=lambda angle: 0.0, bearing_damping=0.1, moment_arm=np.array([0.03, -0.03]),
                     stretch=np.array([0.02, 0.02]), always_on=np.array([True, True]),
                     flipping=np.array([False, False]), stiffness=K, bias_tension=19.6, damping_time=0.05)
    stiffness = 2 * K * 0.03 ** 2
    damping = stiffness * 0.05 + 0.1
    expected = 2 * np.pi / np.sqrt(stiffness / 0.4 - (damping / 0.8) ** 2)
    assert expected == pytest.approx(0.962, abs=0.001)
    t, angle = simulate_loop(loop, duration=4.0, dt=2e-4, start_offset=0.05)
    crossings = t[1:][(angle[1:] < 0) & (angle[:-1] >= 0)]       # downward zero crossings, one per period
    assert np.mean(np.diff(crossings)) == pytest.approx(expected, rel=0.01)
    assert loop.on_stiffness == pytest.approx(stiffness)


def unstable_loop():
    """A joint that gravity topples (-9 N m/rad, the raised arm's shoulder flexion) held by one muscle that
    stays on (7 N m/rad) and by a flexor and an extensor that the decision switches, each 2 cm too short
    for the target (stretched there: the pair a model error makes pull against each other)."""
    arms = np.array([np.sqrt(7.0 / K), -0.04, 0.04])
    return JointLoop(joint='j', centre=0.0, target=0.0, estimate_offset=0.0, inertia=0.38,
                     gravity_torque=lambda angle: 9.0 * np.sin(angle), bearing_damping=0.1, moment_arm=arms,
                     stretch=np.array([0.0, 0.02, 0.02]), always_on=np.array([True, False, False]),
                     flipping=np.array([False, True, True]), stiffness=K, bias_tension=19.6, ramp_time=1.0)


def test_the_paper_rule_swings_an_unstable_joint_and_the_predicted_error_rests_it():
    loop = unstable_loop()
    assert loop.gravity_stiffness() == pytest.approx(-9.0, rel=1e-6)
    t, angle = simulate_loop(loop, prediction_time=0.0, duration=12.0)
    swing, period = peak_to_peak_and_period(t[t > 8.0], angle[t > 8.0])
    assert np.degrees(swing) > 10.0 and 0.3 < period < 3.0
    t, angle = simulate_loop(loop, prediction_time=0.5 * loop.ramp_time, duration=12.0)
    assert np.degrees(np.ptp(angle[t > 8.0])) < 0.1


def test_common_ticks_and_columns_align_topics_by_stamp_and_name():
    """Two topics with different ticks and column orders: the stamps both hold within [0.004, 0.010] s
    (ends included), each topic's row for them, and columns in the order asked for."""
    a = NamedSeries(t=np.array([0.002, 0.004, 0.006, 0.008, 0.010]), names=['x', 'y'],
                    fields={'v': np.arange(10.0).reshape(5, 2)})
    b = NamedSeries(t=np.array([0.004, 0.008, 0.010, 0.012]), names=['y', 'x'],
                    fields={'v': np.arange(8.0).reshape(4, 2)})
    stamps, (rows_a, rows_b) = common_ticks([a, b], 0.004, 0.010)
    np.testing.assert_array_equal(stamps, [4_000_000, 8_000_000, 10_000_000])
    np.testing.assert_array_equal(rows_a, [1, 3, 4])
    np.testing.assert_array_equal(rows_b, [0, 1, 2])
    np.testing.assert_array_equal(columns(b, 'v', ['x', 'y'])[rows_b], [[1.0, 0.0], [3.0, 2.0], [5.0, 4.0]])
