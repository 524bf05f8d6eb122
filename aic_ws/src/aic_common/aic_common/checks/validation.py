"""Validation of incoming messages. No rclpy. Every check returns an error string (why the input is refused,
naming the field, the entry and the value) or None; callers log the error (throttled), count it and drop the
input (``aic_common.checks.rejects.RejectCounter``): bad input is never stored or applied, not even in part.

Messages are duck-typed (``name``, the arrays, ``header.stamp`` with ``sec`` and ``nanosec``), so the checks
run on plain stand-in objects without ROS.

Documented ranges (docs/architecture.md, "Bad input"), all bounds inclusive unless said otherwise:

- muscle length and target length (m): in (0, ``MAX_MUSCLE_LENGTH``];
- wire tension, measured or target (N): in [0, load-cell limit];
- module temperature (degC): in ``TEMPERATURE_RANGE``;
- motor current, measured or commanded (A): in [-max_current, +max_current];
- muscle stiffness (N/m): >= 0 and finite;
- muscle velocity (m/s), antagonist value s, joint velocity (rad/s): finite only;
- estimated joint angle (rad): in the description's joint range widened by ``JOINT_RANGE_MARGIN``;
- target joint angle (rad): in the joint range itself (a target outside it is a posture the robot cannot
  take);
- status (bitmask per module): empty or one entry per name, no flags beyond ``KNOWN_STATUS_FLAGS``;
- stamps: ``sec >= 0``, ``0 <= nanosec < 1e9``; per topic never older than the newest accepted (equal is a
  lockstep re-send and allowed).
"""

import math
from dataclasses import dataclass

import numpy as np

from aic_common.checks import validation_kernel
from aic_common.stamps import stamp_to_ns
from aic_interfaces.msg import MuscleState

_min, _max = np.minimum.reduce, np.maximum.reduce

MAX_MUSCLE_LENGTH = 2.0
"""Upper bound (m) of a plausible muscle length. Kengoro's wires are 0.03 to 0.54 m long over the whole joint
range (models/arm.yaml); no wire of a human-sized robot reaches 2 m, so a longer reading is an encoder or
calibration fault, not a posture."""

TEMPERATURE_RANGE = (-40.0, 150.0)
"""Plausible module temperature (degC): the operating range of the modules' temperature sensing
electronics. The driver derates its current from 60 degC and reaches the safe-hold current at 80 degC, so a
working module stays well inside; a reading outside is a broken or disconnected sensor."""

JOINT_RANGE_MARGIN = 0.1
"""Margin (rad, about 5.7 deg) by which an estimated joint angle may leave the description's joint range.
Our EKF clips into the range; the margin leaves room for an estimator that overshoots a stop slightly, while
an angle further out means the estimate is broken."""

STALE_AFTER = 1.0
"""Sim time (s) by which a rejected old stamp lies behind the newest one of its topic for the error to call it
stale (a replay or a restarted publisher) rather than out of order (a late delivery). Both are rejected; in
lockstep nothing arrives late at all, and in real time a sample is at most a few ticks (ms) late."""

KNOWN_STATUS_FLAGS = MuscleState.STATUS_SAFE_HOLD | MuscleState.STATUS_TENSION_LIMITED | MuscleState.STATUS_DERATED
"""Every flag of aic_interfaces/MuscleState.status. A bit beyond them is a driver of another protocol version or a
corrupt message."""

MUSCLE_STATE_FIELDS = ('length', 'velocity', 'tension', 'temperature', 'current')
"""The arrays of aic_interfaces/MuscleState that run parallel to ``name``."""

MUSCLE_STIFFNESS_FIELDS = ('stiffness', 'target_length', 's')
"""The arrays of aic_interfaces/MuscleStiffness that run parallel to ``name``."""


@dataclass(frozen=True)
class MuscleLimits:
    """Documented ranges of the per-muscle values of one robot (see the module docstring)."""

    load_cell_limit: float
    """Rated load (N) of the load cell: the largest tension it can report, and the largest target tension."""
    max_current: float
    """Driver current limit (A), either sign."""
    max_length: float = MAX_MUSCLE_LENGTH
    """Largest plausible muscle length (m); lengths must also be > 0."""
    temperature_range: tuple = TEMPERATURE_RANGE
    """Plausible module temperature (degC), (lowest, highest)."""

    @classmethod
    def from_module(cls, module) -> 'MuscleLimits':
        """The limits of a muscle module spec (kengoro_description ModuleSpec: load_cell_limit in N,
        max_current in A)."""
        return cls(load_cell_limit=float(module.load_cell_limit), max_current=float(module.max_current))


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
        known = set(expected)
        unknown = [n for n in names if n not in known]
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
        # NaN propagates into the extremes and an infinity is one of them: two reductions instead of an
        # elementwise test and its reduction, and no temporary array.
        if values.size and not (math.isfinite(_min(values)) and math.isfinite(_max(values))):
            return f'{key} has non-finite values'
    return None


def check_range(names, values, lower, upper, what='value') -> str:
    """Each value must lie in [lower, upper] (arrays aligned with names)."""
    for name, v, lo, hi in zip(names, values, lower, upper):
        if not (lo <= v <= hi) or math.isnan(v):
            return f'{what} of {name} = {v:.6g} outside [{lo:.6g}, {hi:.6g}]'
    return None


def check_interval(names, values, lower, upper, what, unit, lower_open=False) -> str:
    """Each value must lie in [lower, upper], or (lower, upper] with ``lower_open``; bounds are scalars or
    arrays aligned with ``names``; NaN is always outside. The error names the first entry outside, its value
    and the interval, in ``unit``."""
    values = np.asarray(values, dtype=float)
    if values.size and isinstance(lower, (int, float)) and isinstance(upper, (int, float)):
        # Scalar bounds (every per-tick check but the joint ranges): the extremes decide, and NaN propagates
        # into both, so a pass here is a pass of the elementwise test below, at a fraction of its cost on a
        # 116-muscle message; anything else takes that test, which names the entry.
        smallest, largest = _min(values), _max(values)
        if (smallest > lower if lower_open else smallest >= lower) and largest <= upper:
            return None
    lower = np.broadcast_to(np.asarray(lower, dtype=float), values.shape)
    upper = np.broadcast_to(np.asarray(upper, dtype=float), values.shape)
    above_lower = values > lower if lower_open else values >= lower
    outside = ~(above_lower & (values <= upper))
    if not outside.any():
        return None
    i = int(np.argmax(outside))
    opening = '(' if lower_open else '['
    return (f'{what} of {names[i]} = {values[i]:.6g} {unit} outside '
            f'{opening}{lower[i]:.6g}, {upper[i]:.6g}] {unit}')


def check_named_arrays(msg, names, fields, nonnegative=()) -> str:
    """Each of ``fields`` of ``msg`` has one entry per name of ``names`` and finite values; the fields in
    ``nonnegative`` must also be >= 0 (a stiffness, a wire tension). The names themselves are not looked
    at (``check_names``)."""
    error = check_arrays(len(names), **{field: getattr(msg, field) for field in fields})
    if error:
        return error
    for field in nonnegative:
        if np.any(np.asarray(getattr(msg, field), dtype=float) < 0.0):
            return f'negative {field}'
    return None


def check_named_message(msg, names, fields, nonnegative=()) -> str:
    """A message of named arrays must name exactly ``names``, in order, with each of ``fields`` of that
    size and finite; the fields in ``nonnegative`` must also be >= 0 (a stiffness, a wire tension)."""
    return check_names(msg.name, names) or check_named_arrays(msg, names, fields, nonnegative)


def check_status(names, status) -> str:
    """MuscleState.status: empty (the driver reports none) or one bitmask per name, with no flag beyond
    ``KNOWN_STATUS_FLAGS``."""
    if isinstance(status, (bytes, bytearray)):
        status = np.frombuffer(status, dtype=np.uint8)
    status = np.asarray(status)
    if status.size == 0:
        return None
    # The known flags are the low bits (0b111), so bitmasks in [0, KNOWN_STATUS_FLAGS] carry no other flag.
    if status.size == len(names) and _min(status) >= 0 and _max(status) <= KNOWN_STATUS_FLAGS:
        return None
    status = status.astype(np.int64)
    if status.size != len(names):
        return f'status has {status.size} entries for {len(names)} names'
    unknown = (status < 0) | ((status & ~KNOWN_STATUS_FLAGS) != 0)
    if unknown.any():
        i = int(np.argmax(unknown))
        return f'status of {names[i]} = {int(status[i])} has flags beyond the known {KNOWN_STATUS_FLAGS:#05b}'
    return None


def _floats(values):
    """``values`` as a float64 array for the compiled fast paths (no copy for one), or None when they are no
    numbers at all (the reference check then says so)."""
    if isinstance(values, np.ndarray) and values.dtype == np.float64:
        return values
    try:
        return np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        return None


def _flags(status):
    """MuscleState.status as an integer array for ``validation_kernel.flags_known``, or None."""
    if isinstance(status, (bytes, bytearray)):
        return np.frombuffer(status, dtype=np.uint8)
    status = np.asarray(status)
    return status if status.dtype.kind in 'iu' and status.ndim == 1 else None


def _all_within(msg, n, bounds) -> bool:
    """Whether each (field, lower, upper, lower_open) of ``bounds`` holds ``n`` finite values of ``msg``
    within its scalar bounds (validation_kernel.within): the fast pass of the checks below, which then need
    not run."""
    for field, lower, upper, lower_open in bounds:
        values = _floats(getattr(msg, field))
        if values is None or values.ndim != 1 or not validation_kernel.within(values, n, lower, upper,
                                                                                lower_open):
            return False
    return True


def _names_error(msg, names) -> str:
    """``check_names(msg.name, names)``, taken from a message the CDR decoder read (its ``names_error``, decided
    from the bytes for the names it expected) when those are ``names``."""
    expected = getattr(msg, 'expected_names', None)
    if expected is not None and (expected is names or expected == names):
        return msg.names_error
    return check_names(msg.name, names)


# Each message check below is check_names followed by a *_values check of everything else. The raw path
# (aic_common.wire.cdr_codec) decides the names from the bytes and runs the same *_values check, so both paths
# refuse the same message with the same text.

def check_muscle_states(msg, muscle_names, limits: MuscleLimits = None) -> str:
    """A /muscle_states message: the description's muscles in order, every array sized and finite, status
    empty or sized with known flags, and with ``limits`` every value in its documented range: length (m) in
    (0, max_length], tension (N) in [0, load_cell_limit], temperature (degC) in temperature_range, current
    (A) in [-max_current, max_current]; velocity (m/s) finite only."""
    return _names_error(msg, muscle_names) or check_muscle_state_values(msg, muscle_names, limits)


def check_muscle_state_values(msg, muscle_names, limits: MuscleLimits = None) -> str:
    """``check_muscle_states`` but for the names."""
    if limits is not None:
        arrays = [_floats(getattr(msg, field)) for field in MUSCLE_STATE_FIELDS]
        status = _flags(getattr(msg, 'status', ()))
        if (status is not None and all(a is not None and a.ndim == 1 for a in arrays)
                and validation_kernel.muscle_states_pass(
                    *arrays, status, len(muscle_names), limits.max_length, limits.load_cell_limit,
                    *limits.temperature_range, limits.max_current, KNOWN_STATUS_FLAGS)):
            return None
    error = check_named_arrays(msg, muscle_names, MUSCLE_STATE_FIELDS) or check_status(
        muscle_names, getattr(msg, 'status', ()))
    if error or limits is None:
        return error
    low_temperature, high_temperature = limits.temperature_range
    return (check_interval(muscle_names, msg.length, 0.0, limits.max_length, 'length', 'm', lower_open=True)
            or check_interval(muscle_names, msg.tension, 0.0, limits.load_cell_limit, 'tension', 'N')
            or check_interval(muscle_names, msg.temperature, low_temperature, high_temperature, 'temperature',
                              'degC')
            or check_interval(muscle_names, msg.current, -limits.max_current, limits.max_current, 'current',
                              'A'))


def check_muscle_stiffness(msg, muscle_names, max_length: float = MAX_MUSCLE_LENGTH) -> str:
    """A /muscle_stiffness message: the description's muscles in order, every array sized and finite,
    stiffness (N/m) >= 0, target length (m) in (0, max_length]; s (m/rad or m) finite only."""
    return _names_error(msg, muscle_names) or check_muscle_stiffness_values(msg, muscle_names, max_length)


def check_muscle_stiffness_values(msg, muscle_names, max_length: float = MAX_MUSCLE_LENGTH) -> str:
    """``check_muscle_stiffness`` but for the names."""
    n = len(muscle_names)
    if _all_within(msg, n, (('stiffness', 0.0, math.inf, False), ('target_length', 0.0, max_length, True),
                            ('s', -math.inf, math.inf, False))):
        return None
    return (check_named_arrays(msg, muscle_names, MUSCLE_STIFFNESS_FIELDS)
            or check_interval(muscle_names, msg.stiffness, 0.0, math.inf, 'stiffness', 'N/m')
            or check_interval(muscle_names, msg.target_length, 0.0, max_length, 'target_length', 'm',
                              lower_open=True))


def check_muscle_tensions(msg, muscle_names, load_cell_limit: float = math.inf) -> str:
    """A /muscle_tension_targets message: the description's muscles in order, tension (N) sized, finite and
    in [0, load_cell_limit]: a wire can only pull, and a target above the load cell's rated load could never
    be measured, let alone held."""
    return _names_error(msg, muscle_names) or check_muscle_tension_values(msg, muscle_names, load_cell_limit)


def check_muscle_tension_values(msg, muscle_names, load_cell_limit: float = math.inf) -> str:
    """``check_muscle_tensions`` but for the names."""
    if _all_within(msg, len(muscle_names), (('tension', 0.0, load_cell_limit, False),)):
        return None
    return (check_named_arrays(msg, muscle_names, ('tension',))
            or check_interval(muscle_names, msg.tension, 0.0, load_cell_limit, 'tension', 'N'))


def check_muscle_command(msg, muscle_names, max_current: float) -> str:
    """A /muscle_commands message: the description's muscles in order, current (A) sized, finite and in
    [-max_current, max_current] (the driver's limit)."""
    return _names_error(msg, muscle_names) or check_muscle_command_values(msg, muscle_names, max_current)


def check_muscle_command_values(msg, muscle_names, max_current: float) -> str:
    """``check_muscle_command`` but for the names."""
    if _all_within(msg, len(muscle_names), (('current', -max_current, max_current, False),)):
        return None
    return (check_named_arrays(msg, muscle_names, ('current',))
            or check_interval(muscle_names, msg.current, -max_current, max_current, 'current', 'A'))


def check_joint_states(msg, joint_names, fields=('position',), lower=None, upper=None,
                       margin: float = JOINT_RANGE_MARGIN) -> str:
    """A sensor_msgs/JointState naming exactly ``joint_names``, in order, with ``fields`` sized and
    finite; with ``lower`` and ``upper`` (rad, joint order) each position must also lie in
    [lower - margin, upper + margin]. Velocities (rad/s) are checked for finiteness only."""
    return _names_error(msg, joint_names) or check_joint_state_values(msg, joint_names, fields, lower, upper,
                                                                          margin)


def check_joint_state_values(msg, joint_names, fields=('position',), lower=None, upper=None,
                             margin: float = JOINT_RANGE_MARGIN) -> str:
    """``check_joint_states`` but for the names."""
    n = len(joint_names)
    ranged = lower is not None and 'position' in fields
    if _all_within(msg, n, [(field, -math.inf, math.inf, False) for field in fields
                            if not (ranged and field == 'position')]):
        if not ranged:
            return None
        positions = _floats(msg.position)
        if (positions is not None and positions.ndim == 1 and positions.shape[0] == n
                and validation_kernel.within_bounds(positions, np.asarray(lower, dtype=float) - margin,
                                                    np.asarray(upper, dtype=float) + margin)):
            return None
    error = check_named_arrays(msg, joint_names, fields)
    if error or lower is None or 'position' not in fields:
        return error
    return check_interval(joint_names, msg.position, np.asarray(lower, dtype=float) - margin,
                          np.asarray(upper, dtype=float) + margin, 'position', 'rad')


def check_posture(names, positions, joint_names, lower, upper) -> str:
    """A target posture (a /target_posture message or a service request): names unique and known (a subset
    of ``joint_names``), one position per name, each finite and inside the joint range [lower, upper] (rad,
    in ``joint_names`` order)."""
    names, positions = list(names), list(positions)
    if len(names) != len(positions):
        return f'{len(names)} names but {len(positions)} positions'
    if len(set(names)) != len(names):
        duplicates = sorted({n for n in names if names.count(n) > 1})
        return f'duplicate joint names: {duplicates}'
    index = {name: i for i, name in enumerate(joint_names)}
    unknown = [n for n in names if n not in index]
    if unknown:
        return f'unknown joint names: {unknown}'
    for name, value in zip(names, positions):
        value = float(value)
        if not math.isfinite(value):
            return f'position of {name} is not finite ({value})'
        i = index[name]
        if not lower[i] <= value <= upper[i]:
            return (f'position of {name} = {value:.6g} rad outside the joint range '
                    f'[{lower[i]:.6g}, {upper[i]:.6g}]')
    return None


def check_muscle_targets_answer(response, muscle_names, max_length: float = MAX_MUSCLE_LENGTH) -> str:
    """An answer of /geometric_model/get_muscle_targets: success, the description's muscles in order, and
    one finite target length (m) in (0, max_length] per muscle."""
    if not response.success:
        return f'refused: {response.message}'
    names = list(response.muscle_name)
    error = check_names(names, muscle_names) or check_arrays(len(muscle_names),
                                                             target_length=response.target_length)
    return error or check_interval(muscle_names, response.target_length, 0.0, max_length, 'target_length', 'm',
                                   lower_open=True)


def check_stamp(stamp) -> str:
    """A builtin_interfaces/Time as ROS normalises it: ``sec >= 0`` (sim time starts at 0) and
    ``0 <= nanosec < 1e9``."""
    if stamp.sec < 0:
        return f'negative stamp ({stamp.sec} s)'
    if not 0 <= stamp.nanosec < 1_000_000_000:
        return f'stamp nanosec {stamp.nanosec} outside [0, 1e9)'
    return None


def check_stamp_order(stamp_ns: int, newest_ns, stale_after: float = STALE_AFTER) -> str:
    """A stamp (ns) must not be older than ``newest_ns``, the newest stamp accepted on its topic (None
    before the first). The same stamp again is a lockstep re-send and passes. An older one is refused: as
    *stale* when it lies more than ``stale_after`` s (sim time; None: never) behind, otherwise as *out of
    order*."""
    if newest_ns is None or stamp_ns >= newest_ns:
        return None
    behind = (newest_ns - stamp_ns) * 1e-9
    kind = 'stale' if stale_after is not None and behind > stale_after else 'out-of-order'
    return f'{kind} stamp {stamp_ns} ns: {behind:.6g} s older than the newest accepted {newest_ns} ns'


class StampOrder:
    """The newest accepted stamp of one topic. ``check(stamp)`` returns why a builtin_interfaces/Time is
    refused (malformed, out of order or stale: ``check_stamp``, ``check_stamp_order``) or None;
    ``accept(stamp)`` records a stamp once the whole message has passed."""

    def __init__(self, stale_after: float = STALE_AFTER):
        self.stale_after = stale_after
        self.newest_ns = None

    def check(self, stamp) -> str:
        return check_stamp(stamp) or check_stamp_order(stamp_to_ns(stamp), self.newest_ns, self.stale_after)

    def accept(self, stamp) -> None:
        stamp_ns = stamp_to_ns(stamp)
        if self.newest_ns is None or stamp_ns > self.newest_ns:
            self.newest_ns = stamp_ns

