"""Experiment-file parsing and target interpolation (no rclpy)."""

import math
from pathlib import Path

import numpy as np
import pytest

from aic_analysis.experiment import load_experiment, parse_experiment

ELBOW = Path(__file__).resolve().parents[4] / 'config' / 'experiments' / 'elbow.yaml'


def test_elbow_file():
    e = load_experiment(ELBOW)
    assert e.name == 'elbow' and e.robot_model == 'elbow'
    assert e.controllers == ('jaic', 'jaic_intent', 'jaic_load', 'jaic_ls', 'jaic_ff', 'jaic_predict', 'maic', 'msc',
                             'jsc')
    assert e.sim_parameters == {'model_error_scale': 1.0}
    assert e.duration == pytest.approx(1.0 + 3 * 6.0)
    assert [p.move_start for p in e.phases()] == pytest.approx([1.0, 7.0, 13.0])
    assert [math.degrees(p.goal['elbow_pitch']) for p in e.phases()] == pytest.approx([-30.0, -60.0, -90.0])


def test_targets_interpolate_linearly():
    e = load_experiment(ELBOW)
    targets = e.targets()
    assert len(targets) == 3 * 61
    stamps = np.array([t.stamp for t in targets])
    assert np.all(np.diff(stamps) > 0)
    assert stamps[0] == pytest.approx(1.0)  # nothing during the settle time
    angles = np.degrees([t.positions['elbow_pitch'] for t in targets])
    assert angles[0] == pytest.approx(0.0)
    assert angles[30] == pytest.approx(-15.0)   # half-way through the first move (t = 2.5 s)
    assert stamps[30] == pytest.approx(2.5)
    assert angles[60] == pytest.approx(-30.0) and stamps[60] == pytest.approx(4.0)
    assert angles[61] == pytest.approx(-30.0) and stamps[61] == pytest.approx(7.0)  # the second move starts
    assert angles[-1] == pytest.approx(-90.0) and stamps[-1] == pytest.approx(16.0)


def test_target_at_holds_during_rest():
    e = load_experiment(ELBOW)
    values = np.degrees(e.target_at([0.5, 2.5, 5.0, 17.9])['elbow_pitch'])
    assert math.isnan(values[0])
    assert values[1:] == pytest.approx([-15.0, -30.0, -90.0])


def test_period_not_dividing_move_time_ends_on_goal():
    e = parse_experiment({'name': 'x', 'robot_model': 'elbow', 'controllers': ['jaic'], 'settle_time': 0.5,
                          'target_period': 0.4, 'motion': {'start': {'j': 0.0}, 'move_time': 1.0,
                                                           'rest_time': 0.0, 'waypoints': [{'j': 10.0}]}})
    assert [t.stamp for t in e.targets()] == pytest.approx([0.5, 0.9, 1.3, 1.5])
    assert [math.degrees(t.positions['j']) for t in e.targets()] == pytest.approx([0.0, 4.0, 8.0, 10.0])


@pytest.mark.parametrize('change, message', [
    ({'controllers': ['pid']}, 'controllers'),
    ({'settle_time': 0.0}, 'settle_time'),
    ({'target_period': -1.0}, 'target_period'),
    ({'analysis': {'paper_peak_kgf': {'msc': 55}}}, 'paper_peak_kgf'),
    ({'analysis': {'paper_peak_kgf': {'msc': 55, 'aic': -1}}}, 'paper_peak_kgf'),
    ({'diagnostic': {'ground_truth_estimate': 'yes'}}, 'diagnostic'),
    ({'diagnostic': {'true_lengths': True}}, 'diagnostic'),
])
def test_invalid_files_are_refused(change, message):
    data = {'name': 'x', 'robot_model': 'elbow', 'controllers': ['jaic'], 'settle_time': 1.0,
            'target_period': 0.05, 'motion': {'start': {'j': 0.0}, 'move_time': 1.0, 'rest_time': 1.0,
                                              'waypoints': [{'j': 10.0}]}}
    data.update(change)
    with pytest.raises(ValueError, match=message):
        parse_experiment(data)


def test_waypoints_with_their_own_timing_and_labels():
    e = parse_experiment({
        'name': 'x', 'robot_model': 'elbow', 'controllers': ['jaic'], 'settle_time': 0.5, 'target_period': 0.25,
        'motion': {'start': {'j': 0.0}, 'move_time': 1.0, 'rest_time': 2.0, 'waypoints': [
            {'j': 10.0},
            {'label': 'pull', 'move_time': 0.5, 'rest_time': 0.0, 'posture': {'j': -20.0}},
            {'label': 'hold', 'posture': {'j': 5.0}}]}})
    phases = e.phases()
    assert [p.label for p in phases] == ['', 'pull', 'hold']
    assert [t for p in phases for t in (p.move_start, p.move_end, p.rest_end)] == pytest.approx(
        [0.5, 1.5, 3.5, 3.5, 4.0, 4.0, 4.0, 5.0, 7.0])
    assert e.duration == pytest.approx(7.0)
    # The short move reaches its goal at its own end, in two target periods.
    pull = [t for t in e.targets() if 3.5 < t.stamp <= 4.0]
    assert [t.stamp for t in pull] == pytest.approx([3.75, 4.0])
    assert math.degrees(pull[-1].positions['j']) == pytest.approx(-20.0)
    with pytest.raises(ValueError, match='waypoint 0: move_time'):
        parse_experiment({'name': 'x', 'robot_model': 'elbow', 'controllers': ['jaic'], 'settle_time': 0.5,
                          'target_period': 0.25, 'motion': {'start': {'j': 0.0}, 'move_time': 1.0, 'rest_time': 1.0,
                                                            'waypoints': [{'posture': {'j': 1.0}, 'move_time': 0}]}})


def test_a_waypoint_may_only_move_joints_the_start_names():
    with pytest.raises(ValueError, match='waypoint 1 moves k, which motion.start does not name'):
        parse_experiment({'name': 'x', 'robot_model': 'elbow', 'controllers': ['jaic'], 'settle_time': 0.5,
                          'target_period': 0.25, 'motion': {'start': {'j': 0.0}, 'move_time': 1.0, 'rest_time': 1.0,
                                                            'waypoints': [{'j': 1.0}, {'k': 2.0}]}})
