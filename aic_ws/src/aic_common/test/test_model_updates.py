"""ModelSchedule: a decision applies from its tick on, lockstep waits for a slot's decision, and a model with
non-finite or out-of-range lengths never comes into force."""

from types import SimpleNamespace

import numpy as np
import pytest

from aic_common.node.model_updates import ModelSchedule, fill_model_message
from kengoro_description import MusclePolynomialModel, load_description

PERIOD = 0.1
SLOT_NS = 100_000_000


@pytest.fixture(scope='module')
def elbow():
    description = load_description('elbow')
    return description, MusclePolynomialModel.fit(description, degree=4, samples=200, held_out=20)


def message(model, version, stamp_ns, offset=0.0, compliance=1e-5):
    """A decision whose model is ``model`` with every length ``offset`` m longer."""
    shifted = model.with_coefficients([np.concatenate([[m.coefficients[0] + offset], m.coefficients[1:]])
                                       for m in model._muscles],
                                      {'stretch_compliance': [compliance] * len(model.muscle_names)})
    msg = SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=0, nanosec=0)))
    fill_model_message(msg, shifted, version, stamp_ns)
    return msg


def schedule(description, model, lockstep=True):
    return ModelSchedule(model, PERIOD, lockstep, description.joint_lower, description.joint_upper, 2.0)


def test_a_decision_applies_from_its_tick_on(elbow):
    description, model = elbow
    plan = schedule(description, model)
    q = description.calibration_vector()
    assert plan.receive(message(model, 1, SLOT_NS, offset=0.01), SLOT_NS) is None
    assert plan.model_at(SLOT_NS - 2_000_000) is model
    swapped = plan.model_at(SLOT_NS)
    np.testing.assert_allclose(swapped.lengths(q), model.lengths(q) + 0.01, atol=1e-12)
    np.testing.assert_array_equal(swapped.stretch_compliance(), [1e-5] * 3)
    assert plan.version == 1 and plan.swaps == 1
    # The same version again (the learner keeps its model) changes nothing.
    assert plan.receive(message(model, 1, 2 * SLOT_NS, offset=0.01), 2 * SLOT_NS) is None
    assert plan.model_at(2 * SLOT_NS) is swapped and plan.swaps == 1


def test_lockstep_waits_for_each_slot_and_real_time_does_not(elbow):
    description, model = elbow
    plan = schedule(description, model)
    assert not plan.blocks(SLOT_NS - 2_000_000)        # before the first slot
    assert plan.blocks(SLOT_NS) and plan.blocks(SLOT_NS + 50_000_000)
    plan.receive(message(model, 0, SLOT_NS), SLOT_NS)
    assert not plan.blocks(SLOT_NS + 98_000_000) and plan.blocks(2 * SLOT_NS)
    assert not schedule(description, model, lockstep=False).blocks(5 * SLOT_NS)
    assert not ModelSchedule(model, 0.0, True, description.joint_lower, description.joint_upper, 2.0).blocks(
        5 * SLOT_NS)


@pytest.mark.parametrize('offset, compliance, reason', [(np.nan, 1e-5, 'non-finite'), (5.0, 1e-5, 'outside'),
                                                        (0.0, -1e-5, 'negative')])
def test_a_bad_model_never_comes_into_force_and_its_slot_is_decided(elbow, offset, compliance, reason):
    description, model = elbow
    plan = schedule(description, model)
    error = plan.receive(message(model, 1, SLOT_NS, offset=offset, compliance=compliance), SLOT_NS)
    assert error is not None and reason in error
    assert plan.model_at(SLOT_NS) is model and plan.version == 0
    assert not plan.blocks(SLOT_NS)                      # lockstep goes on with the model in force


def test_a_decision_for_another_polynomial_is_refused(elbow):
    description, model = elbow
    other = MusclePolynomialModel.fit(description, degree=3, samples=200, held_out=20)
    error = schedule(description, model).receive(message(other, 1, SLOT_NS), SLOT_NS)
    assert error is not None and 'term_count' in error


def test_lengths_from_a_shared_basis_are_each_models_own():
    """The range check evaluates every received model on the start model's monomials (computed once): for a
    model of the same basis with other coefficients they are that model's lengths, bit for bit."""
    description = load_description('arm')
    start = MusclePolynomialModel.fit(description, degree=3, samples=300, held_out=20)
    rng = np.random.default_rng(5)
    other = start.with_coefficients([m.coefficients + 1e-3 * rng.standard_normal(m.coefficients.shape)
                                     for m in start._muscles], {'stretch_compliance': [0.0] * 18})
    q = rng.uniform(description.joint_lower, description.joint_upper, size=(16, len(description.joint_names)))
    basis = start.batch_basis(q)
    np.testing.assert_array_equal(other.lengths_from_basis(basis), other.lengths_batch(q))
    assert np.max(np.abs(other.lengths_from_basis(basis) - start.lengths_batch(q))) > 1e-4
    for k in range(4):   # and lengths_batch is each posture's lengths
        np.testing.assert_allclose(other.lengths_batch(q)[k], other.lengths(q[k]), rtol=0, atol=1e-12)
