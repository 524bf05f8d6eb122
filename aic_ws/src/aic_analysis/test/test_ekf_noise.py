"""ekf_noise on a run whose muscle lengths are the polynomial model's own (no model error), read from a bag
whose topics list their names in another order than the description: the replayed estimate follows the
true elbow, and the innovations are far below the assumed 1 mm noise (NIS per degree of freedom near 0)."""

from pathlib import Path

import numpy as np
import pytest

from aic_analysis.ekf_noise import model_floor, recorded_measurements, replay_run
from aic_bags.reader import Bag, NamedSeries
from kengoro_description import load_description
from kengoro_description.muscle_polynomial import load_or_fit

ROOT = Path(__file__).resolve().parents[4]


def test_the_replay_follows_a_run_without_model_error():
    description = load_description('elbow')
    polynomial = load_or_fit(description, str(ROOT / 'config/muscle_polynomials/elbow.yaml'))
    t = np.arange(0.0, 2.0, 0.002)
    theta = np.radians(-45.0) * (1.0 - np.cos(np.pi * t / 2.0))           # 0 to -90 deg in 2 s
    theta_dot = np.radians(-45.0) * np.pi / 2.0 * np.sin(np.pi * t / 2.0)
    lengths, jacobians = zip(*[polynomial.evaluate_reference(np.array([q]))[:2] for q in theta])
    lengths = np.array(lengths)
    velocities = np.array([j[:, 0] * w for j, w in zip(jacobians, theta_dot)])
    order = list(reversed(range(len(description.muscle_names))))
    states = NamedSeries(t=t, names=[description.muscle_names[i] for i in order],
                         fields={'length': lengths[:, order], 'velocity': velocities[:, order]})
    truth = NamedSeries(t=t, names=['elbow_pitch'], fields={'position': theta[:, None]})
    bag = Bag(path=Path('run.mcap'), series={'/muscle_states': states, '/ground_truth/joint_states': truth},
              clock=t)
    measurements = recorded_measurements(bag, description)
    np.testing.assert_array_equal(measurements[1], lengths)                 # back in the description's order
    result = replay_run(description, polynomial, measurements, {})
    assert result['ticks'] == 1000
    assert result['noise']['acceleration_noise'] == 50.0                    # the node's default
    assert result['rms_error_deg']['elbow_pitch'] < 0.5
    assert result['nis_per_dof'] < 0.1


def test_the_floor_is_the_posture_the_lengths_were_made_at():
    """Lengths the model gives 5 deg further flexed than the truth: the floor reads them back as that
    posture, 5.0 deg off at every fitted tick (every 10th of 500)."""
    description = load_description('elbow')
    polynomial = load_or_fit(description, str(ROOT / 'config/muscle_polynomials/elbow.yaml'))
    theta = np.radians(np.linspace(-20.0, -100.0, 500))
    lengths = np.array([polynomial.lengths(np.array([q - np.radians(5.0)])) for q in theta])
    measurements = (np.arange(500), lengths, np.zeros_like(lengths), theta[:, None])
    floor = model_floor(description, polynomial, measurements, stride=10)
    assert floor['ticks'] == 50
    assert floor['rms_error_deg']['elbow_pitch'] == pytest.approx(5.0, abs=1e-3)
    assert floor['max_error_deg']['elbow_pitch'] == pytest.approx(5.0, abs=1e-3)
