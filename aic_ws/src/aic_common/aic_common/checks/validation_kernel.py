"""Compiled (numba) fast paths of aic_common.checks.validation's per-tick checks: whether a message passes, in one
call and one pass over its arrays. A message that passes here passes the reference check (the numpy code of
validation.py, which stays the one that says why a message is refused); anything else is handed to it.
test_validation_kernel.py holds the two to the same verdict on generated messages.

Measured on a 2-core machine (a 116-muscle /muscle_states; `cdr_bench`): the reference's twenty numpy
reductions take 48 us a message, which the graph pays three times a tick (EKF, MSC, current controller);
one call here takes about 3 us.

Each value must be finite; NaN compares false with every bound, so it fails every test below."""

import math

import numba


@numba.njit(cache=True)
def within(values, n, lower, upper, lower_open):
    """Whether ``values`` has ``n`` entries, each finite and in [lower, upper] ((lower, upper] with
    ``lower_open``)."""
    if values.shape[0] != n:
        return False
    for value in values:
        if not math.isfinite(value) or value > upper:
            return False
        if value <= lower if lower_open else value < lower:
            return False
    return True


@numba.njit(cache=True)
def within_bounds(values, lower, upper):
    """Whether ``values`` has one entry per bound, each finite and in [lower[i], upper[i]]."""
    if values.shape[0] != lower.shape[0]:
        return False
    for i in range(values.shape[0]):
        value = values[i]
        if not (math.isfinite(value) and lower[i] <= value <= upper[i]):
            return False
    return True


@numba.njit(cache=True)
def flags_known(status, n, known_flags):
    """Whether ``status`` is empty or has ``n`` bitmasks, none with a flag beyond ``known_flags``."""
    if status.shape[0] == 0:
        return True
    if status.shape[0] != n:
        return False
    for flags in status:
        if flags < 0 or flags & ~known_flags:
            return False
    return True


@numba.njit(cache=True)
def muscle_states_pass(length, velocity, tension, temperature, current, status, n, max_length, load_cell_limit,
                       lowest_temperature, highest_temperature, max_current, known_flags):
    """Whether the arrays of a /muscle_states message of ``n`` muscles pass ``check_muscle_state_values``
    with limits: length (m) in (0, max_length], velocity (m/s) finite, tension (N) in [0, load_cell_limit],
    temperature (degC) in [lowest, highest], current (A) in [-max_current, max_current], status known."""
    return (within(length, n, 0.0, max_length, True) and within(velocity, n, -math.inf, math.inf, False)
            and within(tension, n, 0.0, load_cell_limit, False)
            and within(temperature, n, lowest_temperature, highest_temperature, False)
            and within(current, n, -max_current, max_current, False) and flags_known(status, n, known_flags))
