"""config/experiments/learning.yaml's waypoints are the seeded draw its header describes, not chosen by hand:
the file is the experiment, and this test is what says it was drawn (docs/learning.md)."""

import numpy as np
import yaml
from graph_runs import ROOT

JOINTS = ['scapula_elevation', 'scapula_abduction', 'scapula_upward_rotation', 'shoulder_abduction',
          'shoulder_flexion', 'shoulder_rotation', 'elbow_pitch']
LOW = np.array([0.0, -15.0, 0.0, 0.0, -30.0, -40.0, -100.0])       # deg, the header's ranges, joint order
HIGH = np.array([25.0, 15.0, 60.0, 120.0, 60.0, 40.0, 0.0])


def test_the_learning_waypoints_are_the_seeded_draw_of_the_header():
    waypoints = yaml.safe_load((ROOT / 'config/experiments/learning.yaml').read_text())['motion']['waypoints']
    rng = np.random.default_rng(17)
    assert len(waypoints) == 120
    for waypoint in waypoints:
        drawn = np.round(rng.uniform(LOW, HIGH), 1)
        drawn[2] = np.round(np.clip(drawn[3] / 2 + rng.uniform(-20.0, 20.0), 0.0, 60.0), 1)
        np.testing.assert_allclose([waypoint[j] for j in JOINTS], drawn, rtol=0, atol=1e-9)
