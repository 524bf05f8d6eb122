"""Property-based tests of aic_common.checks.validation: generated valid messages pass, and every kind of corruption
(NaN/inf at any index, mismatched lengths, unknown, duplicate, permuted or missing names, values outside the
documented ranges, bad status, malformed, out-of-order or stale stamps) is refused with an error that names
the problem. Messages are plain stand-ins (types.SimpleNamespace), no ROS needed."""

import math
from dataclasses import dataclass, field
from types import SimpleNamespace

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aic_common.checks.validation import (
    JOINT_RANGE_MARGIN,
    KNOWN_STATUS_FLAGS,
    MAX_MUSCLE_LENGTH,
    STALE_AFTER,
    TEMPERATURE_RANGE,
    MuscleLimits,
    StampOrder,
    check_joint_states,
    check_muscle_command,
    check_muscle_states,
    check_muscle_stiffness,
    check_muscle_targets_answer,
    check_muscle_tensions,
    check_posture,
    check_stamp,
    check_stamp_order,
)
from aic_common.stamps import ns_to_stamp

# Deterministic (the same examples on every run, no example database written) and quick.
PROPERTY = settings(max_examples=150, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])

LOAD_CELL_LIMIT = 539.3   # N, Kengoro's 55 kgf load cell
MAX_CURRENT = 10.0        # A
LIMITS = MuscleLimits(load_cell_limit=LOAD_CELL_LIMIT, max_current=MAX_CURRENT)
NON_FINITE = (math.nan, math.inf, -math.inf)

names_strategy = st.lists(st.text(alphabet='abcdefghijklmnopqrstuvwxyz_', min_size=1, max_size=10),
                          min_size=1, max_size=8, unique=True)


def stamp(ns):
    s = SimpleNamespace(sec=0, nanosec=0)
    ns_to_stamp(ns, s)
    return s


@dataclass
class Case:
    """One message kind: its names, the documented interval of each array (lower, upper per entry, lower
    bound open?) or None for finite-only, the attribute holding the names, other attributes, and its check."""

    kind: str
    names: list
    bounds: dict
    check: object
    names_attr: str = 'name'
    extra: dict = field(default_factory=dict)

    def message(self, arrays, names=None):
        msg = SimpleNamespace(header=SimpleNamespace(stamp=stamp(1_000_000)), **self.extra)
        setattr(msg, self.names_attr, list(self.names if names is None else names))
        for key, values in arrays.items():
            setattr(msg, key, list(values))
        return msg


def same(n, lower, upper, lower_open=False):
    return [lower] * n, [upper] * n, lower_open


KINDS = ('muscle_states', 'muscle_stiffness', 'muscle_tensions', 'muscle_command', 'joint_states',
         'targets_answer')


@st.composite
def cases(draw, kinds=KINDS, min_names=1):
    kind = draw(st.sampled_from(kinds))
    names = draw(names_strategy.filter(lambda names: len(names) >= min_names))
    n = len(names)
    if kind == 'muscle_states':
        status = draw(st.one_of(st.just([]), st.lists(st.integers(0, KNOWN_STATUS_FLAGS), min_size=n,
                                                      max_size=n)))
        return Case(kind, names, {
            'length': same(n, 0.0, MAX_MUSCLE_LENGTH, lower_open=True),
            'velocity': None,
            'tension': same(n, 0.0, LOAD_CELL_LIMIT),
            'temperature': same(n, *TEMPERATURE_RANGE),
            'current': same(n, -MAX_CURRENT, MAX_CURRENT),
        }, lambda msg: check_muscle_states(msg, names, LIMITS), extra={'status': status})
    if kind == 'muscle_stiffness':
        return Case(kind, names, {'stiffness': same(n, 0.0, math.inf),
                                  'target_length': same(n, 0.0, MAX_MUSCLE_LENGTH, lower_open=True),
                                  's': None}, lambda msg: check_muscle_stiffness(msg, names))
    if kind == 'muscle_tensions':
        return Case(kind, names, {'tension': same(n, 0.0, LOAD_CELL_LIMIT)},
                    lambda msg: check_muscle_tensions(msg, names, LOAD_CELL_LIMIT))
    if kind == 'muscle_command':
        return Case(kind, names, {'current': same(n, -MAX_CURRENT, MAX_CURRENT)},
                    lambda msg: check_muscle_command(msg, names, MAX_CURRENT))
    if kind == 'joint_states':
        lower = draw(st.lists(st.floats(-3.5, 3.0), min_size=n, max_size=n))
        upper = [lo + w for lo, w in zip(lower, draw(st.lists(st.floats(0.01, 3.0), min_size=n, max_size=n)))]
        widened = ([lo - JOINT_RANGE_MARGIN for lo in lower], [hi + JOINT_RANGE_MARGIN for hi in upper], False)
        return Case(kind, names, {'position': widened, 'velocity': None},
                    lambda msg: check_joint_states(msg, names, ('position', 'velocity'), lower, upper))
    return Case(kind, names, {'target_length': same(n, 0.0, MAX_MUSCLE_LENGTH, lower_open=True)},
                lambda msg: check_muscle_targets_answer(msg, names), names_attr='muscle_name',
                extra={'success': True, 'message': ''})


def inside(lower, upper, lower_open):
    upper = min(upper, 1e12)   # stiffness has no upper bound; keep the numbers printable
    return st.floats(lower, upper, exclude_min=lower_open, allow_nan=False)


def finite():
    return st.floats(-1e6, 1e6, allow_nan=False)


@st.composite
def valid_arrays(draw, case):
    arrays = {}
    for key, bound in case.bounds.items():
        if bound is None:
            arrays[key] = draw(st.lists(finite(), min_size=len(case.names), max_size=len(case.names)))
        else:
            lower, upper, lower_open = bound
            arrays[key] = [draw(inside(lo, hi, lower_open)) for lo, hi in zip(lower, upper)]
    return arrays


@st.composite
def valid_messages(draw, kinds=KINDS, min_names=1):
    case = draw(cases(kinds, min_names))
    return case, draw(valid_arrays(case))


@PROPERTY
@given(valid_messages())
def test_valid_messages_pass(generated):
    case, arrays = generated
    assert case.check(case.message(arrays)) is None


@PROPERTY
@given(valid_messages(), st.data())
def test_non_finite_value_at_any_index_is_refused(generated, data):
    case, arrays = generated
    key = data.draw(st.sampled_from(sorted(arrays)))
    index = data.draw(st.integers(0, len(case.names) - 1))
    arrays[key][index] = data.draw(st.sampled_from(NON_FINITE))
    assert case.check(case.message(arrays)) == f'{key} has non-finite values'


@PROPERTY
@given(valid_messages(), st.data())
def test_array_of_another_length_is_refused(generated, data):
    case, arrays = generated
    key = data.draw(st.sampled_from(sorted(arrays)))
    n = len(case.names)
    if n > 1 and data.draw(st.booleans()):
        del arrays[key][data.draw(st.integers(0, n - 1))]
    else:
        arrays[key] += data.draw(st.lists(finite(), min_size=1, max_size=3))
    assert case.check(case.message(arrays)) == f'{key} has {len(arrays[key])} entries for {n} names'


@PROPERTY
@given(valid_messages(), st.data())
def test_unknown_name_is_refused(generated, data):
    case, arrays = generated
    names = list(case.names)
    index = data.draw(st.integers(0, len(names) - 1))
    replaced = names[index]
    names[index] = data.draw(st.text(alphabet='abcdefghijklmnopqrstuvwxyz_', min_size=1, max_size=10).filter(
        lambda name: name not in case.names))
    error = case.check(case.message(arrays, names))
    assert error == f'name set differs from the description: unknown {[names[index]]}, missing {[replaced]}'


@PROPERTY
@given(valid_messages(min_names=2), st.data())
def test_duplicate_name_is_refused(generated, data):
    case, arrays = generated
    names = list(case.names)
    i, j = data.draw(st.lists(st.integers(0, len(names) - 1), min_size=2, max_size=2, unique=True))
    names[j] = names[i]
    assert case.check(case.message(arrays, names)) == f'duplicate names: {[names[i]]}'


@PROPERTY
@given(valid_messages(min_names=2), st.data())
def test_names_in_another_order_are_refused(generated, data):
    case, arrays = generated
    permuted = data.draw(st.permutations(case.names).filter(lambda p: list(p) != case.names))
    assert case.check(case.message(arrays, permuted)) == 'names are not in the description order'


@PROPERTY
@given(valid_messages(), st.data())
def test_missing_muscle_is_refused(generated, data):
    case, arrays = generated
    index = data.draw(st.integers(0, len(case.names) - 1))
    names = [name for i, name in enumerate(case.names) if i != index]
    arrays = {key: [v for i, v in enumerate(values) if i != index] for key, values in arrays.items()}
    error = case.check(case.message(arrays, names))
    assert error == f'name set differs from the description: unknown [], missing {[case.names[index]]}'


@st.composite
def outside(draw, lower, upper, lower_open):
    """A finite value outside [lower, upper] ((lower, upper] with lower_open): below or above."""
    sides = ['below'] + (['above'] if math.isfinite(upper) else [])
    # The first float outside, a value within a unit of the bound, or one far off: a bound drawn too
    # wide (a margin counted twice) or an open end taken as closed must show.
    if draw(st.sampled_from(sides)) == 'below':
        first = lower if lower_open else math.nextafter(lower, -math.inf)
        return draw(st.one_of(st.just(first), st.floats(lower - 1.0, first), st.floats(lower - 1e6, first)))
    first = math.nextafter(upper, math.inf)
    return draw(st.one_of(st.just(first), st.floats(first, upper + 1.0), st.floats(first, upper + 1e6)))


BOUNDED_FIELDS = [('muscle_states', 'length'), ('muscle_states', 'tension'), ('muscle_states', 'temperature'),
                  ('muscle_states', 'current'), ('muscle_stiffness', 'stiffness'),
                  ('muscle_stiffness', 'target_length'), ('muscle_tensions', 'tension'),
                  ('muscle_command', 'current'), ('joint_states', 'position'), ('targets_answer', 'target_length')]


@pytest.mark.parametrize('kind,key', BOUNDED_FIELDS)
@settings(PROPERTY, max_examples=60)
@given(data=st.data())
def test_value_outside_its_documented_range_is_refused(kind, key, data):
    case, arrays = data.draw(valid_messages(kinds=(kind,)))
    index = data.draw(st.integers(0, len(case.names) - 1))
    lower, upper, lower_open = case.bounds[key]
    value = data.draw(outside(lower[index], upper[index], lower_open))
    arrays[key][index] = value
    error = case.check(case.message(arrays))
    assert error is not None and error.startswith(f'{key} of {case.names[index]} = ') and ' outside ' in error


@PROPERTY
@given(cases())
def test_every_bounded_field_is_tested_for_its_range(case):
    """BOUNDED_FIELDS (the parameters above) lists every field with a documented range."""
    assert {key for key, bound in case.bounds.items() if bound is not None} == {
        key for kind, key in BOUNDED_FIELDS if kind == case.kind}


@PROPERTY
@given(valid_messages(kinds=('targets_answer',)), st.data())
def test_refused_answer_of_the_model_server_is_refused(generated, data):
    case, arrays = generated
    case.extra = {'success': False, 'message': data.draw(st.text(max_size=20))}
    assert case.check(case.message(arrays)) == f'refused: {case.extra["message"]}'


@st.composite
def muscle_states(draw):
    names = draw(names_strategy)
    n = len(names)
    case = Case('muscle_states', names, {
        'length': same(n, 0.0, MAX_MUSCLE_LENGTH, lower_open=True), 'velocity': None,
        'tension': same(n, 0.0, LOAD_CELL_LIMIT), 'temperature': same(n, *TEMPERATURE_RANGE),
        'current': same(n, -MAX_CURRENT, MAX_CURRENT)}, None)
    return names, draw(valid_arrays(case)), case


@PROPERTY
@given(valid_messages(), st.sampled_from(('lower', 'upper')))
def test_values_on_their_bounds_and_huge_finite_values_pass(generated, end):
    """Every entry on a closed bound of its interval passes, and so do finite-only arrays of values near the
    largest double (whose sum overflows: a check must not read that as a non-finite value)."""
    case, arrays = generated
    for key, bound in case.bounds.items():
        if bound is None:
            arrays[key] = [1.7e308 if i % 2 == 0 else 1.6e308 for i in range(len(case.names))]
            continue
        lower, upper, lower_open = bound
        on_bound = upper if end == 'upper' or lower_open else lower
        if not all(math.isfinite(v) for v in on_bound):
            on_bound = [1.7e308] * len(case.names)   # stiffness: no upper bound
        arrays[key] = list(on_bound)
    assert case.check(case.message(arrays)) is None


@PROPERTY
@given(valid_messages(kinds=('muscle_states', 'muscle_stiffness', 'targets_answer')), st.data())
def test_an_open_lower_bound_itself_is_refused(generated, data):
    """A length of exactly 0 m is refused (lengths lie in (0, max_length])."""
    case, arrays = generated
    open_keys = [key for key, bound in case.bounds.items() if bound is not None and bound[2]]
    key = data.draw(st.sampled_from(open_keys))
    index = data.draw(st.integers(0, len(case.names) - 1))
    arrays[key][index] = case.bounds[key][0][index]
    error = case.check(case.message(arrays))
    assert error is not None and error.startswith(f'{key} of {case.names[index]} = 0 m outside (0,')


@PROPERTY
@given(muscle_states(), st.data())
def test_status_of_another_length_is_refused(generated, data):
    names, arrays, case = generated
    n = len(names)
    length = data.draw(st.integers(1, n + 3).filter(lambda k: k != n))
    case.extra = {'status': data.draw(st.lists(st.integers(0, KNOWN_STATUS_FLAGS), min_size=length,
                                               max_size=length))}
    assert check_muscle_states(case.message(arrays), names, LIMITS) == f'status has {length} entries for {n} names'


@PROPERTY
@given(muscle_states(), st.data())
def test_status_with_unknown_flags_is_refused(generated, data):
    names, arrays, case = generated
    status = data.draw(st.lists(st.integers(0, KNOWN_STATUS_FLAGS), min_size=len(names), max_size=len(names)))
    index = data.draw(st.integers(0, len(names) - 1))
    status[index] = data.draw(st.integers(KNOWN_STATUS_FLAGS + 1, 255))
    case.extra = {'status': status}
    error = check_muscle_states(case.message(arrays), names, LIMITS)
    assert error == f'status of {names[index]} = {status[index]} has flags beyond the known 0b111'


@PROPERTY
@given(muscle_states())
def test_muscle_states_pass_with_the_status_as_bytes(generated):
    """rclpy hands uint8[] over as array('B'); bytes and lists of ints must be read alike."""
    names, arrays, case = generated
    case.extra = {'status': bytes([KNOWN_STATUS_FLAGS] * len(names))}
    assert check_muscle_states(case.message(arrays), names, LIMITS) is None


# --- target postures (a subset of the joints, positions parallel to the names) -------------------------------
@st.composite
def postures(draw):
    joints = draw(names_strategy)
    lower = draw(st.lists(st.floats(-3.5, 3.0), min_size=len(joints), max_size=len(joints)))
    upper = [lo + w for lo, w in zip(lower, draw(st.lists(st.floats(0.0, 3.0), min_size=len(joints),
                                                          max_size=len(joints))))]
    named = draw(st.lists(st.integers(0, len(joints) - 1), unique=True))
    names = [joints[i] for i in named]
    positions = [draw(st.floats(lower[i], upper[i])) for i in named]
    return joints, lower, upper, names, positions


@PROPERTY
@given(postures())
def test_valid_posture_passes(posture):
    joints, lower, upper, names, positions = posture
    assert check_posture(names, positions, joints, lower, upper) is None


@PROPERTY
@given(postures(), st.data())
def test_corrupt_posture_is_refused_with_the_reason(posture, data):
    joints, lower, upper, names, positions = posture
    corruption = data.draw(st.sampled_from(['non_finite', 'length', 'unknown', 'duplicate', 'outside']))
    if corruption in ('non_finite', 'duplicate', 'outside') and not names:
        names, positions = [joints[0]], [lower[0]]
    i = data.draw(st.integers(0, len(names) - 1)) if names else 0
    if corruption == 'non_finite':
        positions[i] = data.draw(st.sampled_from(NON_FINITE))
        expected = f'position of {names[i]} is not finite'
    elif corruption == 'length':
        positions = positions + [0.0]
        expected = f'{len(names)} names but {len(positions)} positions'
    elif corruption == 'unknown':
        unknown = data.draw(st.text(alphabet='ABC', min_size=1, max_size=5))
        names, positions = names + [unknown], positions + [0.0]
        expected = f'unknown joint names: {[unknown]}'
    elif corruption == 'duplicate':
        names, positions = names + [names[i]], positions + [positions[i]]
        expected = f'duplicate joint names: {[names[i]]}'
    else:
        j = joints.index(names[i])
        positions[i] = data.draw(outside(lower[j], upper[j], False))
        expected = f'position of {names[i]} = '
    error = check_posture(names, positions, joints, lower, upper)
    assert error is not None and error.startswith(expected)
    if corruption == 'outside':
        assert 'outside the joint range' in error


# --- stamps --------------------------------------------------------------------------------------------------
stamps_ns = st.integers(0, 10**12)


@PROPERTY
@given(st.lists(stamps_ns, min_size=1, max_size=30))
def test_stamp_order_accepts_exactly_the_stamps_not_older_than_the_newest(sequence):
    """Feeding any sequence: a stamp passes if and only if it is >= every stamp accepted before it
    (a repeat passes), and a refused one says how far behind it is."""
    order = StampOrder()
    newest = None
    for ns in sequence:
        error = order.check(stamp(ns))
        if newest is None or ns >= newest:
            assert error is None
            order.accept(stamp(ns))
            newest = ns
        else:
            kind = 'stale' if (newest - ns) * 1e-9 > STALE_AFTER else 'out-of-order'
            assert error.startswith(f'{kind} stamp {ns} ns: ') and f'newest accepted {newest} ns' in error
        assert order.newest_ns == newest


@PROPERTY
@given(stamps_ns)
def test_a_repeated_stamp_passes(ns):
    order = StampOrder()
    order.accept(stamp(ns))
    assert order.check(stamp(ns)) is None


@PROPERTY
@given(stamps_ns, st.integers(1, int(STALE_AFTER * 1e9)))
def test_a_slightly_older_stamp_is_out_of_order(older, behind):
    assert check_stamp_order(older + behind, older + behind) is None   # a repeat
    error = check_stamp_order(older, older + behind)
    assert error.startswith(f'out-of-order stamp {older} ns')


@PROPERTY
@given(stamps_ns, st.integers(int(STALE_AFTER * 1e9) + 1, 10**12))
def test_a_much_older_stamp_is_stale(older, behind):
    error = check_stamp_order(older, older + behind)
    assert error.startswith(f'stale stamp {older} ns')
    assert check_stamp_order(older, older + behind, stale_after=None).startswith('out-of-order')


@PROPERTY
@given(st.one_of(st.tuples(st.integers(-2**31, -1), st.integers(0, 999_999_999)),
                 st.tuples(st.integers(0, 2**31 - 1), st.integers(1_000_000_000, 2**32 - 1))))
def test_malformed_stamp_is_refused(sec_nanosec):
    sec, nanosec = sec_nanosec
    error = check_stamp(SimpleNamespace(sec=sec, nanosec=nanosec))
    assert error == (f'negative stamp ({sec} s)' if sec < 0 else f'stamp nanosec {nanosec} outside [0, 1e9)')
    assert StampOrder().check(SimpleNamespace(sec=sec, nanosec=nanosec)) == error


@PROPERTY
@given(st.integers(0, 2**31 - 1), st.integers(0, 999_999_999))
def test_well_formed_stamp_passes(sec, nanosec):
    assert check_stamp(SimpleNamespace(sec=sec, nanosec=nanosec)) is None


def test_stale_starts_just_beyond_the_documented_bound():
    bound_ns = int(STALE_AFTER * 1e9)
    assert check_stamp_order(0, bound_ns).startswith('out-of-order stamp 0 ns: 1 s older')
    assert check_stamp_order(0, bound_ns + 1).startswith('stale stamp 0 ns: 1 s older')
