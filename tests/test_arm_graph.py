"""The upper-limb graph in lockstep: the same nodes as the elbow's, on the arm's 18 muscles and 7 joints."""

import numpy as np
import pytest
from graph_runs import ROOT, assert_bags_equal_tick_by_tick, other_layout, run_experiment

from aic_bags.reader import read_bag
from kengoro_description import load_description


@pytest.fixture(scope='module')
def arm_run(tmp_path_factory):
    out = tmp_path_factory.mktemp('short_arm')
    return out, run_experiment(ROOT / 'tests/experiments/short_arm.yaml', out, timeout=600)


def test_the_arm_graph_carries_every_muscle_and_joint(arm_run):
    out, summary = arm_run
    description = load_description('arm')
    bag = read_bag(out / 'jaic.mcap')
    assert summary['controllers']['jaic']['complete']
    for topic in ('/muscle_states', '/muscle_stiffness', '/muscle_tension_targets', '/muscle_commands'):
        assert bag[topic].names == description.muscle_names, topic
    for topic in ('/ground_truth/joint_states', '/estimated_joint_states'):
        assert bag[topic].names == description.joint_names, topic
    # Lockstep: one state per 2 ms tick from 0 to the end of the experiment (5 s). The runner stops the graph
    # once the clock has passed the end, so a slow stop records a few ticks more (32 on a loaded machine).
    stamps = bag['/muscle_states'].t
    assert np.count_nonzero(stamps <= 5.0 + 1e-9) == pytest.approx(5.0 / 0.002 + 1, abs=2)


def test_jaic_raises_the_arm_without_saturating_a_wire(arm_run):
    _, summary = arm_run
    jaic = summary['controllers']['jaic']
    # Stiffness control is a spring: about 15 N m/rad from the abductors at k = 10 kgf/cm against ~4 N m
    # of gravity, so the 3.2 kg arm held at 45 deg sags below the target (measured 14.8 deg; the shoulder
    # experiment's 90 deg hold sags by 20 deg). It must get well over half way and hold the girdle.
    final = jaic['tracking_error'][-1]['error_deg']
    assert -20.0 < final['shoulder_abduction'] < 2.0
    for joint in ('scapula_elevation', 'scapula_abduction', 'scapula_upward_rotation'):
        assert abs(final[joint]) < 8.0, joint
    assert jaic['time_at_limit_s'] == 0.0
    assert jaic['peak_tension_kgf'] < 30.0


def test_the_ekf_follows_the_arm(arm_run):
    _, summary = arm_run
    # The estimate only decides agonist against antagonist, but on this model it is good to a few degrees
    # on every joint (measured 0.2-1 deg RMS on the shoulder experiment).
    for joint, error in summary['controllers']['jaic']['estimation_error'].items():
        assert error['rms_deg'] < 3.0, joint
        assert error['max_deg'] < 10.0, joint


def test_a_lockstep_run_in_the_other_layout_is_identical_tick_by_tick(arm_run, tmp_path):
    """As the elbow's (tests/test_experiments.py): the controllers composed or each in its own process, the
    same bag."""
    out, _ = arm_run
    run_experiment(ROOT / 'tests/experiments/short_arm.yaml', tmp_path, timeout=600, layout=other_layout())
    assert_bags_equal_tick_by_tick(out / 'jaic.mcap', tmp_path / 'jaic.mcap', min_ticks=2500)
