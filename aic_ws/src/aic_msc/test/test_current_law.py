"""The current law, and the closed-loop check that justifies the default gains."""

import numpy as np
import pytest

from aic_msc.current_law import FALLBACK_KP, CurrentController, CurrentGains, feedforward_current
from kengoro_description import load_description

SPEC = load_description('elbow').module
TPC = SPEC.tension_per_current()


def gains(**kw):
    base = dict(tension_per_current=TPC, current_limit=SPEC.max_current, load_cell_limit=SPEC.load_cell_limit)
    base.update(kw)
    return CurrentGains(**base)


def test_tension_per_current_of_the_elbow_module():
    # 0.0255 N m/A * 29 * 0.8 / 0.006 m
    assert TPC == pytest.approx(98.6)


def test_feedforward_alone_gives_the_static_current():
    np.testing.assert_allclose(feedforward_current([98.6, 197.2, 0.0], TPC), [1.0, 2.0, 0.0])
    c = CurrentController(2, gains(kp=0.0, ki=0.0, kv=0.0, target_time_constant=0.0))
    np.testing.assert_allclose(c.update(0.0, [98.6, 49.3], [0.0, 0.0]), [1.0, 0.5])


def test_first_tick_has_no_integral_then_integrates_with_stamp_dt():
    c = CurrentController(1, gains(kp=0.0, ki=0.5, kv=0.0, target_time_constant=0.0))
    i0 = c.update(10.0, [100.0], [90.0])
    assert i0[0] == pytest.approx(100.0 / TPC)
    i1 = c.update(10.004, [100.0], [90.0])  # dt = 4 ms: I = 0.5 * 10 N * 0.004 s = 0.02 A
    assert i1[0] == pytest.approx(100.0 / TPC + 0.02)
    i2 = c.update(10.004, [100.0], [90.0])  # same time again: no integration
    assert i2[0] == pytest.approx(i1[0])


def test_antiwindup_at_the_current_limit():
    c = CurrentController(2, gains(kp=0.05, ki=1.0, kv=0.0, target_time_constant=0.0, current_limit=3.0))
    # muscle 0 asks for 250 N but reads 0 N: 2.54 A ff + 12.5 A P -> clamped at 3 A; muscle 1 normal.
    for k in range(50):
        out = c.update(0.002 * k, [250.0, 100.0], [0.0, 95.0])
    assert out[0] == pytest.approx(3.0)
    assert c.integral[0] == 0.0
    assert c.integral[1] == pytest.approx(1.0 * 5.0 * 0.002 * 49)
    # As soon as the tension arrives the output leaves the limit at once (nothing wound up).
    out = c.update(0.1, [250.0, 100.0], [250.0, 100.0])
    assert out[0] == pytest.approx(250.0 / TPC)
    # An error towards the inside of the limit still integrates.
    c2 = CurrentController(1, gains(kp=0.0, ki=1.0, kv=0.0, target_time_constant=0.0, current_limit=3.0))
    c2.integral[:] = 2.5
    c2.update(0.0, [100.0], [100.0])
    c2.update(0.002, [100.0], [200.0])   # unclamped 1.014 + 2.5 - 0.2 = 3.31 A > 3 A, but the step is downward
    assert c2.integral[0] == pytest.approx(2.5 - 0.2)


def test_no_upward_integration_while_the_load_cell_saturates():
    c = CurrentController(2, gains(kp=0.0, ki=1.0, kv=0.0, target_time_constant=0.0))
    limit = SPEC.load_cell_limit
    c.update(0.0, [600.0, 500.0], [limit, 510.0])
    c.update(0.002, [600.0, 500.0], [limit, 510.0])
    assert c.integral[0] == 0.0                              # reads 539.3 N (saturated): error unreliable
    assert c.integral[1] == pytest.approx(-10.0 * 0.002)     # below saturation: integrates normally
    c.update(0.004, [500.0, 500.0], [limit, 510.0])          # saturated but the error is negative: allowed
    assert c.integral[0] == pytest.approx(-39.3 * 0.002)


def test_output_is_clamped_both_ways():
    c = CurrentController(2, gains(kp=1.0, ki=0.0, kv=0.0, target_time_constant=0.0))
    np.testing.assert_allclose(c.update(0.0, [0.0, 500.0], [100.0, 0.0]), [-10.0, 10.0])


def test_velocity_damping_sign():
    c = CurrentController(1, gains(kp=0.0, ki=0.0, kv=3.0, target_time_constant=0.0))
    # winding in at 0.1 m/s (length shrinking) lowers the current by 0.3 A
    assert c.update(0.0, [98.6], [98.6], velocity=[-0.1])[0] == pytest.approx(1.0 - 0.3)


def simulate_step(k_wire=8e4, delay_ticks=1, t0=20.0, t1=200.0, control_period=0.002, substeps=20,
                  duration=0.3, step_time=0.01, g=None, seed=None, slack=0.0, tick_kp=None):
    """One module pulling a wire anchored to a fixed point (plain numpy). x (m) is the wire wound in
    (stretch of the wire), the reflected inertia m = rotor_inertia (gear/radius)^2 moves it with force
    tension_per_current * i against the wire tension k x + c xdot and the motor's viscous friction.
    The controller samples at 500 Hz and its command is applied ``delay_ticks`` ticks later, held (ZOH).
    ``slack`` (m) starts the wire that much slack; ``tick_kp`` is passed to every update (the fallback's
    proportional gain). Returns times (s), measured tension (N)."""
    m = SPEC.rotor_inertia * (SPEC.gear_ratio / SPEC.pulley_radius) ** 2
    b = SPEC.motor_viscous_friction * (SPEC.gear_ratio / SPEC.pulley_radius) ** 2
    c_wire = 2.0 * SPEC.wire_damping_ratio * np.sqrt(k_wire * m)
    ctrl = CurrentController(1, g or gains())
    rng = np.random.default_rng(seed) if seed is not None else None
    x, v = t0 / k_wire - slack, 0.0
    queue = [t0 / TPC] * delay_ticks
    h = control_period / substeps
    times, tensions = [], []
    for k in range(int(round(duration / control_period))):
        t = k * control_period
        tension = max(0.0, k_wire * x + c_wire * v) if x > 0.0 else 0.0
        reading = min(tension, SPEC.load_cell_limit)
        if rng is not None:
            reading += rng.normal(0.0, SPEC.load_cell_noise)
        target = t1 if t >= step_time - 1e-12 else t0
        queue.append(ctrl.update(t, [target], [reading], velocity=[-v], kp=tick_kp)[0])
        current = queue.pop(0)
        for _ in range(substeps):
            tension = max(0.0, k_wire * x + c_wire * v) if x > 0.0 else 0.0
            v += (TPC * current - tension - b * v) / m * h
            x += v * h
        times.append(t)
        tensions.append(max(0.0, k_wire * x + c_wire * v) if x > 0.0 else 0.0)
    return np.array(times), np.array(tensions)


def step_metrics(times, tensions, t0=20.0, t1=200.0, step_time=0.01):
    after = times >= step_time - 1e-12
    overshoot = (tensions[after].max() - t1) / (t1 - t0)
    outside = np.nonzero(after & (np.abs(tensions - t1) > 0.02 * (t1 - t0)))[0]
    settling = times[outside[-1]] + (times[1] - times[0]) - step_time if outside.size else 0.0
    return overshoot, settling


def test_reflected_inertia_is_about_28_kg():
    assert SPEC.rotor_inertia * (SPEC.gear_ratio / SPEC.pulley_radius) ** 2 == pytest.approx(28.0, rel=0.01)


def test_default_gains_settle_a_tension_step_without_overshoot():
    overshoot, settling = step_metrics(*simulate_step())
    assert overshoot < 0.10
    assert settling < 0.1
    # the numbers the defaults were chosen for: ~1 % overshoot, ~30 ms settling
    assert overshoot < 0.03 and settling < 0.05


@pytest.mark.parametrize('k_wire,delay', [(4e4, 0), (4e4, 1), (8e4, 0), (1.6e5, 0), (1.6e5, 1), (8e4, 2)])
def test_default_gains_are_robust_to_wire_stiffness_and_delay(k_wire, delay):
    # A short (stiff) or long (soft) wire and 0..2 ticks of delay: still stable and well damped.
    overshoot, settling = step_metrics(*simulate_step(k_wire=k_wire, delay_ticks=delay))
    assert overshoot < 0.15
    assert settling < 0.1


def test_with_load_cell_noise_the_tension_stays_within_2_percent():
    times, tensions = simulate_step(seed=3, duration=0.4)
    late = times > 0.1
    assert np.max(np.abs(tensions[late] - 200.0)) < 0.02 * 180.0


def test_a_controller_started_under_load_ramps_to_its_first_target():
    """A current controller (re)started while the wire holds 20 N, with a 200 N target from its first
    tick (the stiffness controller kept running while it was down): the shaped reference starts at the
    measured tension, so the first target is a step like any other. Stepping the reference straight to
    it overshoots like the bare loop (measured 38 %)."""
    overshoot, settling = step_metrics(*simulate_step(step_time=0.0), step_time=0.0)
    assert overshoot < 0.03 and settling < 0.06
    unshaped = CurrentController(1, gains())
    assert unshaped.update(0.0, [200.0], [20.0])[0] == pytest.approx(20.0 / TPC)   # holds what it reads


def test_without_shaping_or_damping_a_feedforward_step_overshoots():
    # Why the reference shaping and velocity damping exist: the bare loop overshoots by ~40 %.
    overshoot, _ = step_metrics(*simulate_step(g=gains(kv=0.0, target_time_constant=0.0)))
    assert overshoot > 0.3


def test_integral_removes_a_gear_efficiency_error():
    # The feed-forward assumes efficiency 0.8; with a controller believing 0.7 the static error is removed
    # by the integral.
    g = gains(tension_per_current=TPC * 0.7 / 0.8)
    times, tensions = simulate_step(g=g, duration=2.0)
    assert abs(tensions[-1] - 200.0) < 0.5
    gp = gains(tension_per_current=TPC * 0.7 / 0.8, ki=0.0)
    times, tensions_p = simulate_step(g=gp, duration=2.0)
    assert abs(tensions_p[-1] - 200.0) > 3.0


@pytest.mark.parametrize('delay', [1, 2])
def test_taking_up_slack_does_not_snap_the_wire(delay):
    # 30 mm of slack at T_bias (2 kgf): the PI winds in; the winding speed limit keeps the snap when the
    # wire goes taut to about 0.1 m/s * sqrt(k M) (~15 kgf on this 8e4 N/m wire), not the load cell's limit.
    kgf = 9.80665
    times, tensions = simulate_step(t0=2 * kgf, t1=2 * kgf, slack=0.03, duration=1.0, delay_ticks=delay)
    assert tensions[:5].max() == 0.0                         # it did start slack
    assert tensions.max() < 20.0 * kgf
    assert abs(tensions[-1] - 2 * kgf) < 0.5 * kgf           # and ends holding T_bias
    _, unlimited = simulate_step(t0=2 * kgf, t1=2 * kgf, slack=0.03, duration=1.0, delay_ticks=delay,
                                 g=gains(kw=0.0))
    assert unlimited.max() > 1.5 * tensions.max()



def on_a_locked_joint(rate_hz, delay, tick_kp=None):
    """A limp forearm on its stop: the wire pulls on a fixed anchor (the stiff 1.6e5 N/m wire), its tension
    disturbed to 0.5 kgf and then held at T_bias, sampled at ``rate_hz`` with ``delay`` ticks of delay.
    Returns times (s), tensions (kgf)."""
    kgf = 9.80665
    times, tensions = simulate_step(k_wire=1.6e5, delay_ticks=delay, t0=0.5 * kgf, t1=2 * kgf,
                                    control_period=1.0 / rate_hz, duration=3.0, step_time=0.05, tick_kp=tick_kp)
    return times, tensions / kgf


@pytest.mark.parametrize('rate_hz,delay', [(250, 2), (150, 1)])
def test_the_default_gains_limit_cycle_when_sampled_slowly(rate_hz, delay):
    # Why the fallback drops kp: sampled slowly and late, as in an overloaded real-time run, the delayed
    # proportional term swings the wire between slack and tens of kgf.
    times, tensions = on_a_locked_joint(rate_hz, delay)
    assert tensions[times > 2.0].min() < 0.5 and tensions[times > 2.0].max() > 10.0


@pytest.mark.parametrize('rate_hz,delay', [(500, 1), (250, 2), (150, 1), (150, 2), (100, 4), (50, 2)])
def test_the_fallback_holds_t_bias_however_slowly_it_is_sampled(rate_hz, delay):
    times, tensions = on_a_locked_joint(rate_hz, delay, tick_kp=FALLBACK_KP)
    assert np.max(np.abs(tensions[times > 2.0] - 2.0)) < 0.05
    assert tensions.max() < 3.5                    # a 1.5 kgf step overshoots by at most 1 kgf
