"""The pull-up's feasibility bound against a hand calculation: the elbow torque as the lever of the bar's
force and the forearm's weight about the elbow axis, and the flexors' moment arms by finite differences of
the geometric model's lengths."""

import numpy as np
import pytest

from aic_analysis.pullup_bound import (
    HangingBody,
    elbow_flexor_torque,
    flexion_bound,
    pullup_postures,
    stiffness_law_torque,
)
from kengoro_description import GeometricModel, load_description


@pytest.fixture(scope='module')
def body():
    # No model error: the body is symmetric, so each hand carries half the weight straight up.
    return HangingBody(load_description('body'), model_error_scale=0.0)


def test_needed_elbow_torque_is_the_lever_of_the_bar_and_the_forearm(body):
    description, m, d = body.description, body.model, body.data
    index = description.joint_index()
    for q in pullup_postures(description, [0.3, 0.7]):
        tau, residual = body.joint_torques(q)
        assert residual < 1e-6
        for side in ('right', 'left'):
            joint = m.joint(f'{side}_elbow_pitch')
            anchor, axis = d.xanchor[joint.id], d.xaxis[joint.id]
            forearm = m.body(f'{side}_forearm').id
            hand = d.site_xpos[m.site(f'grasp_{side}_hand').id]
            bar_force = np.array([0.0, 0.0, body.weight / 2.0])
            weight = np.array([0.0, 0.0, -9.81 * m.body_mass[forearm]])
            moment = np.cross(hand - anchor, bar_force) + np.cross(d.xipos[forearm] - anchor, weight)
            assert tau[index[f'{side}_elbow_pitch']] == pytest.approx(-axis @ moment, rel=1e-6, abs=1e-6)


def test_available_torque_is_the_flexors_at_the_limit():
    description = load_description('body')
    geometric_model = GeometricModel(description)
    q = pullup_postures(description, [0.5])[0]
    e = description.joint_index()['right_elbow_pitch']
    step = np.zeros(len(q))
    step[e] = 1e-6
    arm = (geometric_model.muscle_lengths(q + step) - geometric_model.muscle_lengths(q - step)) / 2e-6
    names = description.muscle_names
    flexors = [names.index('right_biceps_brachii'), names.index('right_brachialis')]
    available, net = elbow_flexor_torque(description, geometric_model, q, 'right_elbow_pitch')
    assert available == pytest.approx(description.module.tension_limit * arm[flexors].sum(), rel=1e-5)
    triceps = names.index('right_triceps_brachii')
    assert net == pytest.approx(available + description.module.bias_tension * arm[triceps], rel=1e-5)


def test_bound_interpolates_where_the_need_first_exceeds_what_is_available():
    rows = [{'flexion_deg': a, 'right': {'needed': n, 'net_available': 10.0}} for a, n in
            ((0.0, 2.0), (10.0, 8.0), (20.0, 14.0), (30.0, 5.0))]
    assert flexion_bound(rows, 'right') == pytest.approx(10.0 + 10.0 * 2.0 / 6.0)


def test_stiffness_law_torque_is_the_slope_of_the_springs_energy():
    """A second formulation: the flexors as springs k max(0, l - l_target) on top of T_bias and the triceps at
    T_bias store E(q) = sum 1/2 k max(0, l_i(q) - l_i(q_t))^2 + T_bias l_i(q); the flexion torque they give is
    dE/d(elbow_pitch) (a wire pulls towards shorter), here by central differences of the lengths, along the
    pull-up; at the target itself no length error is left and the law gives only T_bias' torque."""
    description = load_description('body')
    geometric_model = GeometricModel(description)
    names = description.muscle_names
    muscles = [names.index(f'right_{m}') for m in ('biceps_brachii', 'brachialis', 'triceps_brachii')]
    flexor = np.array([True, True, False])
    k, bias = 9806.65, description.module.bias_tension          # 10 kgf/cm, the paper's k
    target = pullup_postures(description, [1.0])[0]
    l_target = geometric_model.muscle_lengths(target)[muscles]
    e = description.joint_index()['right_elbow_pitch']

    def energy(q):
        stretch = geometric_model.muscle_lengths(q)[muscles] - l_target
        return float(np.sum(np.where(flexor, 0.5 * k * np.clip(stretch, 0.0, None) ** 2, 0.0))
                     + bias * np.sum(geometric_model.muscle_lengths(q)[muscles]))
    for q in pullup_postures(description, [0.2, 0.5, 0.8, 1.0]):
        step = np.zeros(len(q))
        step[e] = 1e-6
        expected = (energy(q + step) - energy(q - step)) / 2e-6
        torque = stiffness_law_torque(description, geometric_model, q, target, 'right_elbow_pitch', k)
        assert torque == pytest.approx(expected, rel=1e-4)
    arm = (geometric_model.muscle_lengths(q + step) - geometric_model.muscle_lengths(q - step))[muscles] / 2e-6
    assert torque == pytest.approx(bias * arm.sum(), rel=1e-5)
