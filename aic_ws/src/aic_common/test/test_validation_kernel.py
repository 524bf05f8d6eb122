"""The compiled fast paths of the per-tick checks (aic_common.checks.validation_kernel) give the reference's verdict:
on generated messages, values on and around every bound, NaN, infinities, arrays one entry short or long
and unknown status flags, a check passes with the fast paths exactly when it passes with them switched off
(the numpy reference alone). The fast paths only ever say "passes"; a refusal's text is the reference's."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aic_common.checks import validation, validation_kernel
from aic_common.checks.validation import (
    KNOWN_STATUS_FLAGS,
    MAX_MUSCLE_LENGTH,
    MuscleLimits,
    check_joint_states,
    check_muscle_command,
    check_muscle_states,
    check_muscle_stiffness,
    check_muscle_tensions,
)

PROPERTY = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])
LIMITS = MuscleLimits(load_cell_limit=539.3, max_current=10.0)
NAMES = ['a', 'b', 'c', 'd']
JOINTS = ['j0', 'j1', 'j2']
LOWER, UPPER = [-1.0, -2.0, 0.0], [1.0, 0.5, 2.5]


def values_near(*bounds):
    """Floats on, just inside and just outside each bound, ordinary values, NaN and both infinities."""
    special = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1.0, -1.0]
    for bound in bounds:
        special += [bound, math.nextafter(bound, math.inf), math.nextafter(bound, -math.inf)]
    return st.one_of(st.sampled_from(special), st.floats(allow_nan=True, allow_infinity=True))


def arrays(n, *bounds):
    """Lists of n entries mostly, sometimes one short or long."""
    return st.integers(min_value=max(n - 1, 0), max_value=n + 1).flatmap(
        lambda size: st.lists(values_near(*bounds), min_size=size, max_size=size))


def both_verdicts(check, *args, **kwargs):
    """(passes with the fast paths, passes with the reference alone)."""
    fast = check(*args, **kwargs) is None
    with pytest.MonkeyPatch.context() as patch:
        for name in ('within', 'within_bounds', 'flags_known', 'muscle_states_pass'):
            patch.setattr(validation_kernel, name, lambda *_: False)
        reference = check(*args, **kwargs) is None
    return fast, reference


@PROPERTY
@given(st.data())
def test_muscle_states(data):
    n = len(NAMES)
    msg = SimpleNamespace(name=list(NAMES),
                          length=data.draw(arrays(n, 0.0, MAX_MUSCLE_LENGTH)),
                          velocity=data.draw(arrays(n, 0.0)),
                          tension=data.draw(arrays(n, 0.0, LIMITS.load_cell_limit)),
                          temperature=data.draw(arrays(n, *LIMITS.temperature_range)),
                          current=data.draw(arrays(n, -LIMITS.max_current, LIMITS.max_current)),
                          status=data.draw(st.one_of(st.just([]), st.lists(
                              st.integers(0, 255), min_size=n - 1, max_size=n + 1))))
    fast, reference = both_verdicts(check_muscle_states, msg, NAMES, LIMITS)
    assert fast == reference


@PROPERTY
@given(st.data())
def test_muscle_stiffness_tensions_and_commands(data):
    n = len(NAMES)
    stiffness = SimpleNamespace(name=list(NAMES), stiffness=data.draw(arrays(n, 0.0)),
                                target_length=data.draw(arrays(n, 0.0, MAX_MUSCLE_LENGTH)),
                                s=data.draw(arrays(n, 0.0)))
    fast, reference = both_verdicts(check_muscle_stiffness, stiffness, NAMES)
    assert fast == reference
    tensions = SimpleNamespace(name=list(NAMES), tension=data.draw(arrays(n, 0.0, LIMITS.load_cell_limit)))
    fast, reference = both_verdicts(check_muscle_tensions, tensions, NAMES, LIMITS.load_cell_limit)
    assert fast == reference
    command = SimpleNamespace(name=list(NAMES), current=data.draw(arrays(n, -10.0, 10.0)))
    fast, reference = both_verdicts(check_muscle_command, command, NAMES, 10.0)
    assert fast == reference


@PROPERTY
@given(st.data(), st.booleans())
def test_joint_states_in_their_ranges_or_finite_only(data, ranged):
    margin = validation.JOINT_RANGE_MARGIN
    n = len(JOINTS)
    edges = [b + sign * margin for b in LOWER + UPPER for sign in (-1, 1)]
    msg = SimpleNamespace(name=list(JOINTS), position=data.draw(arrays(n, *edges)),
                          velocity=data.draw(arrays(n, 0.0)))
    kwargs = {'fields': ('position', 'velocity')}
    if ranged:
        kwargs.update(lower=LOWER, upper=UPPER)
    fast, reference = both_verdicts(check_joint_states, msg, JOINTS, **kwargs)
    assert fast == reference


def test_a_message_read_from_its_bytes_passes_the_same_way():
    # The decoder's arrays are read-only views into the bytes, not aligned to 8 bytes (the CDR arrays start
    # 4 bytes past the encapsulation): the kernels take them as they are.
    data = bytearray(4 + 8 * 4)
    view = np.frombuffer(bytes(data), dtype='<f8', count=4, offset=4)
    assert not view.flags.writeable and not view.flags.aligned
    assert validation_kernel.within(view, 4, -1.0, 1.0, False)
    assert not validation_kernel.within(view, 4, 0.0, 1.0, True)        # 0 is outside (0, 1]
    status = np.frombuffer(bytes([0, 1, 7, KNOWN_STATUS_FLAGS + 1]), dtype=np.uint8)
    assert validation_kernel.flags_known(status[:3], 3, KNOWN_STATUS_FLAGS)
    assert not validation_kernel.flags_known(status, 4, KNOWN_STATUS_FLAGS)
