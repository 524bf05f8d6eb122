"""A short learning run (issue 17) in lockstep, twice: the learner's models reach the EKF and the AIC while they
run, and two runs with hot swaps are bit-identical."""

import numpy as np
import pytest
from graph_runs import ROOT, run_experiment

from aic_bags.reader import read_bag, read_messages
from aic_estimator.model_learning import stretch_compliance
from kengoro_description import MusclePolynomialModel, load_description

EXPERIMENT = ROOT / 'tests/experiments/short_learning.yaml'


@pytest.fixture(scope='module')
def learning_runs(tmp_path_factory):
    first, second = tmp_path_factory.mktemp('learning_a'), tmp_path_factory.mktemp('learning_b')
    return [(out, run_experiment(EXPERIMENT, out, timeout=600)) for out in (first, second)]


def decisions(out):
    """The learner's decisions in the bag, in stamp order (the recorder's volatile twin reader can receive the
    first decision after the second: aic_analysis.learning.model_decisions)."""
    made = [m for _, m in read_messages(out / 'jaic.mcap', ['/muscle_model'])['/muscle_model']]
    return sorted(made, key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec))


def test_the_learner_decides_every_slot_and_its_models_are_swapped_in(learning_runs):
    out, summary = learning_runs[0]
    assert summary['controllers']['jaic']['complete']
    made = decisions(out)
    stamps = sorted({m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in made})
    # One decision per 0.1 s slot over the 7 s run (the last ones may still be on their way at the stop).
    assert stamps[:60] == [k * 100_000_000 for k in range(1, 61)]
    versions = sorted({m.version for m in made})
    assert versions[-1] >= 1, [m.report for m in made][-5:]
    # The saved model is a learned one, loadable as any node's polynomial_file.
    model = MusclePolynomialModel.load(out / 'jaic_learned_model.yaml')
    model.check_matches(load_description('arm'))
    # The newest model the learner accepted: at least the last recorded (a decision taken as the graph stops
    # may come after the recorder's end).
    assert model.learned['version'] >= versions[-1]
    assert np.all(stretch_compliance(model) >= 0.0)
    # After the first swap the AIC's target lengths are the learned model's, not the geometric model's.
    first_swap = min(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in made if m.version >= 1)
    stiffness = read_bag(out / 'jaic.mcap', ['/muscle_stiffness'])['/muscle_stiffness']
    before = stiffness.fields['target_length'][stiffness.t < first_swap][-1]
    after = stiffness.fields['target_length'][stiffness.t >= first_swap][0]
    assert np.max(np.abs(after - before)) > 1e-4


def test_two_lockstep_runs_with_hot_swaps_are_identical(learning_runs):
    (first, _), (second, _) = learning_runs
    a_models, b_models = decisions(first), decisions(second)
    n = min(len(a_models), len(b_models))
    assert n >= 60
    for a, b in zip(a_models[:n], b_models[:n]):
        assert (a.header.stamp.sec, a.header.stamp.nanosec, a.version) == \
            (b.header.stamp.sec, b.header.stamp.nanosec, b.version)
        np.testing.assert_array_equal(np.asarray(a.coefficients), np.asarray(b.coefficients))
    a, b = read_bag(first / 'jaic.mcap'), read_bag(second / 'jaic.mcap')
    for topic, field in (('/estimated_joint_states', 'position'), ('/muscle_stiffness', 'target_length'),
                         ('/muscle_states', 'tension'), ('/ground_truth/joint_states', 'position')):
        # Compared tick by tick at the stamps both bags hold (a recorder busy at start-up may miss a tick).
        x, y = a[topic], b[topic]
        common, in_x, in_y = np.intersect1d(x.t, y.t, return_indices=True)
        assert len(common) > 3000, topic
        np.testing.assert_array_equal(x.fields[field][in_x], y.fields[field][in_y])
