"""Compiled (numba) physics substep of the muscle modules: ``MuscleModules.substep_reference`` (numpy, the
reference it is tested against in test_muscle_kernel.py) in one loop over the muscles, without temporaries.

Every operation is elementwise, so the kernel does the reference's IEEE operations in the reference's order and
gets its numbers bit for bit, with numpy's rules for NaN and signed zeros (np.clip keeps the value where it
equals a bound, np.maximum/np.minimum return their second argument where the two are equal, all three pass a
NaN through). The two
"any muscle ..." decisions of the reference (safe hold, derating) apply to every muscle at once, as there: a
first pass finds them. No fastmath: no reassociation, no FMA contraction.

``state`` rows (MuscleModules._state): paid_out, paid_out_rate, temperature, applied_current,
commanded_current, hold_tension, hold_reference, hold_integral, tension, safe_current, wire_stiffness,
wire_damping.
"""

import numba

from aic_interfaces.msg import MuscleState

(PAID_OUT, PAID_OUT_RATE, TEMPERATURE, APPLIED_CURRENT, COMMANDED_CURRENT, HOLD_TENSION, HOLD_REFERENCE,
 HOLD_INTEGRAL, TENSION, SAFE_CURRENT, WIRE_STIFFNESS, WIRE_DAMPING) = range(12)
ROWS = 12

# The driver's status flags, as the message defines them (numba takes them as compile-time constants).
STATUS_SAFE_HOLD = int(MuscleState.STATUS_SAFE_HOLD)
STATUS_TENSION_LIMITED = int(MuscleState.STATUS_TENSION_LIMITED)
STATUS_DERATED = int(MuscleState.STATUS_DERATED)


@numba.njit(cache=True)
def _clip(a, lo, hi):
    # np.clip keeps a where it equals a bound (a signed zero stays) and a NaN.
    if a < lo:
        a = lo
    if a > hi:
        a = hi
    return a


@numba.njit(cache=True)
def substep(state, holding, status, path_lengths, path_rates, noise, dt, params, ctrl):
    """One substep of ``dt`` (s) with the path at L, dL/dt; ``noise``: the firmware's load-cell noise (N) of
    this substep. Updates ``state`` and ``status`` in place; the tension is state[TENSION]; writes -tension
    into ``ctrl`` when it has the muscles' length (MuJoCo's actuator controls), else leaves it."""
    (load_cell_limit, max_current, tension_per_current, reflected_mass, reflected_friction, hold_ramp_rate,
     hold_integral_gain, hold_integral_limit, hold_gain, hold_damping, hold_winding_brake, hold_winding_speed,
     derating_start, derating_end, tension_limit, limiter_gain, ambient, heating, exp_factor) = params
    n = state.shape[1]
    x, v, temperature = state[PAID_OUT], state[PAID_OUT_RATE], state[TEMPERATURE]
    current, commanded = state[APPLIED_CURRENT], state[COMMANDED_CURRENT]
    hold_tension, reference, integral = state[HOLD_TENSION], state[HOLD_REFERENCE], state[HOLD_INTEGRAL]
    tension, safe = state[TENSION], state[SAFE_CURRENT]
    k, c = state[WIRE_STIFFNESS], state[WIRE_DAMPING]
    any_holding = False
    any_derated = False
    derating_span = derating_end - derating_start
    for i in range(n):
        any_holding = any_holding or holding[i]
        any_derated = any_derated or (derating_end - temperature[i]) / derating_span < 1.0
    step = hold_ramp_rate * dt
    integral_step = dt * hold_integral_gain
    velocity_mass = reflected_mass + dt * reflected_friction
    for i in range(n):
        # wire_tension: max(0, k (L - x) + c (dL/dt - v)) while taut, 0 when slack.
        stretch = path_lengths[i] - x[i]
        t = k[i] * stretch
        t = t + c[i] * (path_rates[i] - v[i])
        if not (t > 0.0 or t != t):
            t = 0.0                            # np.maximum(t, 0.0): 0.0 where equal, NaN kept
        t = t * (1.0 if stretch > 0.0 else 0.0)
        tension[i] = t
        measured = _clip(t + noise[i], 0.0, load_cell_limit)
        if any_holding:
            # _firmware_current (its results are used where the module holds).
            ref = reference[i] + _clip(hold_tension[i] - reference[i], -step, step)
            reference[i] = ref
            error = ref - measured
            new_integral = _clip(integral[i] + integral_step * error, -hold_integral_limit, hold_integral_limit)
            if holding[i]:
                integral[i] = new_integral
            wanted = (ref + hold_gain * error + integral[i]) / tension_per_current
            wanted += hold_damping * v[i]
            brake = v[i] + hold_winding_speed
            wanted += hold_winding_brake * (0.0 if 0.0 < brake else brake)   # np.minimum(0.0, brake)
            wanted = _clip(wanted, -max_current, max_current)
            if holding[i]:
                current[i] = wanted
                status[i] |= STATUS_SAFE_HOLD
            else:
                current[i] = commanded[i]
        else:
            current[i] = commanded[i]
        # _protect: derating (every module's current clipped to its limit once any module is derated),
        # then tension limiting.
        a = current[i]
        if any_derated:
            fraction = (derating_end - temperature[i]) / derating_span
            limit = safe[i] + _clip(fraction, 0.0, 1.0) * (max_current - safe[i])
            a = _clip(a, -limit, limit)
            if fraction < 1.0:
                status[i] |= STATUS_DERATED
        cut = (tension_limit - limiter_gain * (measured - tension_limit)) / tension_per_current
        if a > cut:
            a = cut
            status[i] |= STATUS_TENSION_LIMITED
        current[i] = a
        force = a * tension_per_current
        # M (v' - v) / dt = T - F - b v' (motor friction implicit), x += dt v'.
        rate = v[i] * reflected_mass
        rate += dt * (t - force)
        rate /= velocity_mass
        v[i] = rate
        x[i] += dt * rate
        # _heat: exact first-order step with the heating of this substep's current.
        steady = ambient + a * a * heating
        temp = temperature[i] - steady
        temp *= exp_factor
        temperature[i] = temp + steady
        if len(ctrl) == n:
            ctrl[i] = -t
