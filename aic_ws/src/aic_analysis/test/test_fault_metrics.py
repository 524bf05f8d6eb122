"""Fault-scenario metrics on synthetic records (no rclpy)."""

import numpy as np
import pytest

from aic_analysis.fault_metrics import Series, outage_metrics, recovery_metrics
from aic_common.constants import KGF

SAFE = 2 * KGF
HOLD = 1


def test_outage_reports_reaction_time_end_state_and_driver_hold():
    """Three modules at 300 N until the kill at t = 10 s; they fall to T_bias 0.5 s later, one bounces to
    110 N at 11.0 s (a limp joint hitting its stop), and the driver reports safe hold from 10.6 s."""
    t = np.arange(9.0, 13.0, 0.002)
    tension = np.full((t.size, 3), 300.0)
    tension[t >= 10.5] = SAFE
    tension[(t >= 11.0) & (t < 11.01), 0] = 110.0
    status = np.zeros((t.size, 3))
    status[t >= 10.6] = HOLD
    m = outage_metrics(Series(t, tension), Series(t, status), kill_time=10.0, restart_time=13.0,
                       safe_tension=SAFE, safe_tolerance=4.0, safe_hold_flag=HOLD)
    assert m['safe_tension_after_s'] == pytest.approx(0.5, abs=0.003)
    assert m['tension_end_of_outage_kgf'] == [2.0, 2.0, 2.0]
    assert m['peak_tension_kgf'] == pytest.approx(300.0 / KGF)
    assert m['driver_safe_hold'] is True
    assert m['sim_rate_hz'] == pytest.approx(500.0, rel=0.01)


def test_outage_without_reaching_t_bias_and_without_driver_status():
    t = np.arange(0.0, 2.0, 0.01)
    tension = np.full((t.size, 2), 100.0)
    m = outage_metrics(Series(t, tension), Series(np.zeros(0), np.zeros((0, 0))), 0.5, 2.0, SAFE, 4.0, HOLD)
    assert m['safe_tension_after_s'] is None
    assert m['driver_safe_hold'] is False


def test_recovery_times_from_the_restart():
    t = np.arange(0.0, 10.0, 0.01)
    angle = np.where(t < 6.0, 0.0, -0.8)[:, None]          # back at the target 6 s in
    m = recovery_metrics([1.0, 2.0, 4.5, 4.6], Series(t, angle), restart_time=4.0, target_angle=-0.78,
                         tolerance=0.1)
    assert m['output_back_s'] == pytest.approx(0.5)
    assert m['posture_back_s'] == pytest.approx(2.0, abs=0.011)
    assert m['final_angle'] == pytest.approx(-0.8)
    never = recovery_metrics([1.0], Series(t, np.zeros((t.size, 1))), 4.0, -0.78, 0.1)
    assert never['output_back_s'] is None and never['posture_back_s'] is None


def test_sim_speed_tells_a_stalled_sim_from_an_observer_that_missed_states():
    """Kill at 10 s, restart at 14 s. An observer that took only every 10th state of a sim at real time
    sees 10 % of the rate but a sim speed of 1; a sim that stood still for 2 s of the 4 (the stamps stop
    advancing) shows a speed of about 0.5 although every state it sent arrived."""
    period = 0.004                                                  # 250 Hz
    wall = np.arange(9.0, 14.0, period)
    tension = np.full((wall.size, 1), SAFE)
    sampled = slice(None, None, 10)
    missed = outage_metrics(Series(wall[sampled], tension[sampled]), Series(np.zeros(0), np.zeros((0, 0))),
                            10.0, 14.0, SAFE, 4.0, HOLD, Series(wall[sampled], wall[sampled, None] - 9.0))
    assert missed['sim_rate_hz'] == pytest.approx(25.0, rel=0.02)
    assert missed['sim_speed'] == pytest.approx(1.0, abs=1e-9)
    # Stalled from 11 to 13 s: no state sent then, the sim time resumes where it stopped.
    sent = (wall < 11.0) | (wall >= 13.0)
    sim_time = np.where(wall < 11.0, wall - 9.0, wall - 9.0 - 2.0)[sent]
    stalled = outage_metrics(Series(wall[sent], tension[sent]), Series(np.zeros(0), np.zeros((0, 0))),
                             10.0, 14.0, SAFE, 4.0, HOLD, Series(wall[sent], sim_time[:, None]))
    assert stalled['sim_speed'] == pytest.approx(2.0 / 4.0, abs=0.01)
    assert outage_metrics(Series(wall, tension), Series(np.zeros(0), np.zeros((0, 0))), 10.0, 14.0, SAFE, 4.0,
                          HOLD)['sim_speed'] is None
