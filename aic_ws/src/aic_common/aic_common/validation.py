"""Validation of incoming named arrays. No rclpy. Every function returns an error string (why the input is
refused) or None; callers log the error (throttled), count it and drop the input."""

import math

import numpy as np


def check_names(names, expected=None, allow_subset=False) -> str:
    """Names must be unique; with ``expected`` they must equal it (same set and order), or with
    ``allow_subset`` be a subset of it."""
    names = list(names)
    if len(set(names)) != len(names):
        seen, dup = set(), []
        for n in names:
            if n in seen:
                dup.append(n)
            seen.add(n)
        return f'duplicate names: {sorted(set(dup))}'
    if expected is None:
        return None
    expected = list(expected)
    if allow_subset:
        unknown = [n for n in names if n not in set(expected)]
        return f'unknown names: {unknown}' if unknown else None
    if names != expected:
        unknown = sorted(set(names) - set(expected))
        missing = sorted(set(expected) - set(names))
        if unknown or missing:
            return f'name set differs from the description: unknown {unknown}, missing {missing}'
        return 'names are not in the description order'
    return None


def check_arrays(n: int, **arrays) -> str:
    """Every array must have length ``n`` and finite values."""
    for key, values in arrays.items():
        if len(values) != n:
            return f'{key} has {len(values)} entries for {n} names'
        values = np.asarray(values, dtype=float)
        if values.size and not np.all(np.isfinite(values)):
            return f'{key} has non-finite values'
    return None


def check_range(names, values, lower, upper, what='value') -> str:
    """Each value must lie in [lower, upper] (arrays aligned with names)."""
    for name, v, lo, hi in zip(names, values, lower, upper):
        if not (lo <= v <= hi) or math.isnan(v):
            return f'{what} of {name} = {v:.6g} outside [{lo:.6g}, {hi:.6g}]'
    return None


MUSCLE_STATE_FIELDS = ('length', 'velocity', 'tension', 'temperature', 'current')
"""The arrays of aic_interfaces/MuscleState that run parallel to ``name``."""


def check_named_message(msg, names, fields, nonnegative=()) -> str:
    """A message of named arrays must name exactly ``names``, in order, with each of ``fields`` of that
    size and finite; the fields in ``nonnegative`` must also be >= 0 (a stiffness, a wire tension)."""
    error = check_names(msg.name, names) or check_arrays(
        len(names), **{field: getattr(msg, field) for field in fields})
    if error:
        return error
    for field in nonnegative:
        if np.any(np.asarray(getattr(msg, field), dtype=float) < 0.0):
            return f'negative {field}'
    return None


def check_muscle_states(msg, muscle_names) -> str:
    """A /muscle_states message: the description's muscles in order, every array sized and finite."""
    return check_named_message(msg, muscle_names, MUSCLE_STATE_FIELDS)


def check_joint_states(msg, joint_names, fields=('position',)) -> str:
    """A sensor_msgs/JointState naming exactly ``joint_names``, in order, with ``fields`` sized and
    finite."""
    return check_named_message(msg, joint_names, fields)
