"""The full body's 116 muscle modules through the whole graph: the dangling experiment shortened to a minute
of sim time (tests/experiments/short_dangling.yaml: hang, one pull-up, legs raised, knees bent), JAIC."""

import numpy as np
import pytest
from graph_runs import ROOT, assert_every_tick_recorded, run_experiment

from aic_bags.reader import read_bag
from aic_common.constants import KGF
from kengoro_description import load_description


@pytest.fixture(scope='module')
def dangling(tmp_path_factory):
    out = tmp_path_factory.mktemp('short_dangling')
    summary = run_experiment(ROOT / 'tests/experiments/short_dangling.yaml', out, timeout=900)
    return summary['controllers']['jaic'], read_bag(out / 'jaic.mcap')


def test_the_recorder_keeps_its_share_of_every_tick_of_every_topic(dangling):
    """Lockstep: of the sim's 250 Hz ticks the recorder keeps every 10th on each topic it records, none
    lost, and its own count of what it received agrees (the bag's metadata)."""
    summary, bag = dangling
    recorded = ['/muscle_states', '/ground_truth/joint_states', '/clock', '/estimated_joint_states',
                '/muscle_stiffness']   # tests/experiments/short_dangling.yaml's per-tick topics
    ticks = assert_every_tick_recorded(bag.path, summary['duration'], recorded, keep_every=10)
    assert ticks > 55.0 * 25                    # 55 s of sim time at 25 kept ticks a second
    assert summary['recorder']['lockstep'] and summary['missing_ticks'] == {}


def test_muscle_states_carry_the_116_modules_of_the_description(dangling):
    _, bag = dangling
    body = load_description('body')
    states = bag['/muscle_states']
    assert states.names == body.muscle_names and len(states.names) == 116
    for field in ('length', 'velocity', 'tension', 'temperature', 'current', 'status'):
        assert states.fields[field].shape == (len(states.t), 116), field
    # The recorder kept every 10th of the 250 Hz ticks over the 55 s: one state per 40 ms.
    assert np.median(np.diff(states.t)) == pytest.approx(0.04, abs=1e-6)
    assert states.t[-1] > 54.9


def test_the_body_hangs_and_holds_its_poses(dangling):
    summary, bag = dangling
    assert summary['complete']
    poses = {p['label']: p for p in summary['poses']}
    # Legs and trunk hold their posture by the same controllers: legs raised to 70 deg and knees bent to
    # 90 deg are held within 15 deg (ground truth at the end of each rest).
    for label in ('hang', 'legs raised', 'knees bent', 'straight'):
        assert poses[label]['held'], poses[label]
    truth = bag['/ground_truth/joint_states']
    hip = np.degrees(truth.column('position', 'right_hip_flexion'))
    knee = np.degrees(truth.column('position', 'left_knee_flexion'))
    assert hip.max() > 55.0 and knee.max() > 80.0
    # No wire near the limiter or the load cell's saturation; nothing derated in a minute.
    assert summary['peak_tension_kgf'] < 45.0 and summary['time_at_limit_s'] == 0.0
    assert summary['derated_muscles'] == []


def test_pull_up_is_limited_by_the_elbow_flexors(dangling):
    """As on Kengoro (the paper): in the pull-up the elbow does not bend fully, its flexors pulling hard; the
    body's weight, not internal tension, is what they hold."""
    summary, bag = dangling
    truth = bag['/ground_truth/joint_states']
    states = bag['/muscle_states']
    elbow = np.degrees(truth.column('position', 'right_elbow_pitch'))
    assert -80.0 < elbow.min() < -20.0           # commanded -90 deg
    in_pull = (states.t > 6.0) & (states.t < 12.0)
    brachialis = states.column('tension', 'right_brachialis')[in_pull] / KGF
    assert brachialis.max() > 25.0
    assert not poses_held(summary, 'pull-up')
    # The pull-up heats its muscles more than hanging with the legs raised heats any.
    assert summary['heating_in_exertion_k'] > summary['heating_outside_exertion_k']


def poses_held(summary, label):
    return next(p['held'] for p in summary['poses'] if p['label'] == label)


def test_ekf_estimates_the_legs_and_trunk_from_their_muscles(dangling):
    """Estimate minus ground truth over the run: under a degree on the trunk and neck, whose wires follow
    the model closely; a few degrees on the legs (measured: hip flexion 3.8 deg RMS, 8.4 max; knee 6.6 and
    15.3 while it bends to 100 deg), where the quadriceps wrap the knee 5-6 cm away from the model's lengths:
    the model error reaches the estimate, as the paper says of the shoulder."""
    summary, _ = dangling
    errors = summary['estimation_error']
    for joint in ('lumbar_flexion', 'neck_rotation'):
        assert errors[joint]['rms_deg'] < 1.0, (joint, errors[joint])
    for joint in ('right_hip_flexion', 'left_knee_flexion'):
        assert errors[joint]['rms_deg'] < 8.0 and errors[joint]['max_deg'] < 20.0, (joint, errors[joint])
