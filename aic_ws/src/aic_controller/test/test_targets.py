"""Target posture validation, merging and the stamp schedule."""

import dataclasses
import math

import numpy as np
import pytest

from aic_controller.targets import APPLY_NOW, TargetSchedule, merge_posture, validate_posture
from kengoro_description import load_description
from kengoro_description.description import parse_description

TWO_JOINT = {
    'name': 'two_joint',
    'calibration_posture': {'a': 0.2},
    'bodies': [
        {'name': 'upper', 'parent': 'world', 'pos': [0, 0, 0], 'mass': 1.0, 'com': [0, 0, -0.1],
         'inertia': [0.01, 0.01, 0.001], 'joints': [{'name': 'a', 'axis': [0, 1, 0], 'range': [-1.0, 1.0]}]},
        {'name': 'lower', 'parent': 'upper', 'pos': [0, 0, -0.3], 'mass': 1.0, 'com': [0, 0, -0.1],
         'inertia': [0.01, 0.01, 0.001], 'joints': [{'name': 'b', 'axis': [1, 0, 0], 'range': [-0.5, 1.5]}]},
    ],
    'muscles': [
        {'name': 'mono', 'joints': ['a'], 'route': [{'body': 'world', 'pos': [0.03, 0, 0.1]},
                                                    {'body': 'upper', 'pos': [0.02, 0, -0.1]}]},
        {'name': 'bi', 'joints': ['a', 'b'], 'route': [{'body': 'world', 'pos': [0.03, 0.02, 0.1]},
                                                       {'body': 'lower', 'pos': [0.0, 0.03, -0.05]}]},
    ],
    'module': dataclasses.asdict(load_description('elbow').module),
}


@pytest.fixture
def elbow():
    return load_description('elbow')


@pytest.mark.parametrize('names,positions,fragment', [
    (['shoulder'], [0.0], 'unknown'),
    (['elbow_pitch', 'elbow_pitch'], [0.0, -0.1], 'duplicate'),
    (['elbow_pitch'], [0.0, -0.1], '1 names but 2'),
    (['elbow_pitch'], [math.nan], 'not finite'),
    (['elbow_pitch'], [math.inf], 'not finite'),
    (['elbow_pitch'], [-3.0], 'outside'),
    (['elbow_pitch'], [0.1], 'outside'),
])
def test_rejected_with_reason(elbow, names, positions, fragment):
    error = validate_posture(elbow, names, positions)
    assert error is not None and fragment in error
    merged, error = merge_posture(elbow, np.array([-0.5]), names, positions)
    np.testing.assert_array_equal(merged, [-0.5])  # rejected, not clamped: nothing changes


def test_valid_and_range_ends(elbow):
    assert validate_posture(elbow, ['elbow_pitch'], [-2.5307]) is None
    assert validate_posture(elbow, [], []) is None
    merged, error = merge_posture(elbow, np.array([-0.5]), ['elbow_pitch'], [-1.0])
    assert error is None and merged[0] == -1.0


def test_unnamed_joints_keep_previous_target():
    description = parse_description(TWO_JOINT)
    schedule = TargetSchedule(description)
    np.testing.assert_array_equal(schedule.last_received, [0.2, 0.0])  # calibration posture
    t1, _ = schedule.receive(['b'], [1.0], 0)
    np.testing.assert_array_equal(t1.posture, [0.2, 1.0])
    t2, _ = schedule.receive(['a'], [-0.5], 0)
    np.testing.assert_array_equal(t2.posture, [-0.5, 1.0])
    t3, error = schedule.receive(['a'], [5.0], 0)
    assert t3 is None and 'outside' in error
    np.testing.assert_array_equal(schedule.last_received, [-0.5, 1.0])


def test_schedule_stamps_and_blocking(elbow):
    schedule = TargetSchedule(elbow)
    assert schedule.activate(0) is None
    now, _ = schedule.receive(['elbow_pitch'], [-0.5], 0)
    assert now.apply_ns == APPLY_NOW
    later, _ = schedule.receive(['elbow_pitch'], [-1.0], 3_000_000_000, ready=False)
    assert not schedule.blocks(2_990_000_000)
    assert schedule.blocks(3_000_000_000)          # its answer is not in: the tick must wait
    assert schedule.activate(1_000_000_000) is now
    later.ready = True
    assert not schedule.blocks(3_000_000_000)
    assert schedule.activate(2_990_000_000) is now
    assert schedule.activate(3_000_000_000) is later
    assert schedule.pending == []


def test_zero_stamp_not_ready_does_not_block(elbow):
    schedule = TargetSchedule(elbow)
    pending, _ = schedule.receive(['elbow_pitch'], [-0.5], 0, ready=False)
    assert not schedule.blocks(10**9)
    assert schedule.activate(10**9) is None
    pending.ready = True
    assert schedule.activate(2 * 10**9) is pending


def test_future_target_survives_a_later_immediate_one(elbow):
    schedule = TargetSchedule(elbow)
    future, _ = schedule.receive(['elbow_pitch'], [-1.0], 5 * 10**9)
    now, _ = schedule.receive(['elbow_pitch'], [-0.3], 0)
    assert schedule.activate(10**9) is now
    assert schedule.activate(5 * 10**9) is future


def test_target_stamps_out_of_time_order_are_rejected(elbow):
    """Targets merge in receipt order, so one stamped before an earlier-received one is refused; zero ("now")
    and an equal stamp pass."""
    schedule = TargetSchedule(elbow)
    later, _ = schedule.receive(['elbow_pitch'], [-1.0], 5 * 10**9)
    assert later is not None and schedule.newest_stamp_ns == 5 * 10**9
    earlier, error = schedule.receive(['elbow_pitch'], [-0.3], 3 * 10**9)
    assert earlier is None
    assert error.startswith('target out-of-order stamp 3000000000 ns: 2 s older than the newest accepted')
    np.testing.assert_array_equal(schedule.last_received, [-1.0])     # nothing merged
    now, error = schedule.receive(['elbow_pitch'], [-0.3], 0)
    assert error is None and now.apply_ns == APPLY_NOW
    same, error = schedule.receive(['elbow_pitch'], [-0.4], 5 * 10**9)
    assert error is None
    _, error = schedule.receive(['elbow_pitch'], [-0.4], -1)
    assert error == 'negative stamp -1 ns'
    assert [t.posture[0] for t in schedule.pending] == [-1.0, -0.3, -0.4]
    assert schedule.activate(5 * 10**9) is same
