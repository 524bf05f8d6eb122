"""The top of the arm raise through the graph (issue 32): the arm raised to 180 deg (tests/experiments/
short_arm_raise.yaml) and held there for 3 s, JAIC and jaic_predict, lockstep.

Up there gravity topples the arm in shoulder flexion, and the muscles the paper's rule leaves on cannot hold
it alone (docs/jaic_decision.md, "The raised arm at rest"): the paper's rule swings the arm through the
joints the raise holds at 0, and jaic_predict, which decides on the error t_k / 2 ahead, rests it. The
swing is measured here from the bag's ground truth, not from the analysis' summary."""

import numpy as np
import pytest
from graph_runs import ROOT, run_experiment

from aic_analysis.rest_swing import main
from aic_bags.reader import read_bag

REST_END = 8.0        # s: settle 1 s, the raise 4 s, the rest 3 s (the experiment file)


@pytest.fixture(scope='module')
def raise_run(tmp_path_factory):
    out = tmp_path_factory.mktemp('short_arm_raise')
    return out, run_experiment(ROOT / 'tests/experiments/short_arm_raise.yaml', out, timeout=600)


def last_second_swing(bag_path):
    """Per joint, the ground truth's peak to peak (deg) over the rest's last second."""
    truth = read_bag(bag_path)['/ground_truth/joint_states']
    inside = (truth.t >= REST_END - 1.0) & (truth.t <= REST_END)
    assert np.count_nonzero(inside) >= 499           # every 2 ms tick of the second
    swing = np.degrees(np.ptp(truth.fields['position'][inside], axis=0))
    return dict(zip(truth.names, swing))


def test_jaic_predict_rests_the_raised_arm(raise_run):
    out, summary = raise_run
    swing = last_second_swing(out / 'jaic_predict.mcap')
    assert max(swing.values()) < 2.0, swing                    # the goal: 2 deg peak to peak
    run = summary['controllers']['jaic_predict']
    assert run['time_at_limit_s'] == 0.0
    assert run['peak_tension_kgf'] < 40.0                      # measured 34.7 (MSC's arm_raise peak: 38.5)
    final = run['tracking_error'][-1]['error_deg']
    assert abs(final['shoulder_abduction']) < 5.0 and abs(final['scapula_upward_rotation']) < 8.0


def test_the_paper_rule_swings_there_in_the_joints_held_at_zero(raise_run):
    """The mechanism's signature: a swing of tens of degrees, largest in shoulder flexion (held at 0), while
    the raised shoulder abduction stays within a few degrees."""
    out, _ = raise_run
    swing = last_second_swing(out / 'jaic.mcap')
    assert swing['shoulder_flexion'] > 10.0, swing
    assert max(swing, key=swing.get) == 'shoulder_flexion'
    assert swing['shoulder_abduction'] < 5.0


def test_the_one_joint_loop_predicts_the_swing_and_its_end(raise_run, capsys):
    """rest_swing on the paper's rule's bag: the loop of shoulder flexion alone (the actual robot's
    inertia, gravity and moment arms from MuJoCo; the flips, stretches and estimate offset from the bag)
    swings by tens of degrees with the paper's rule, as the bag does, and rests with the error predicted
    t_k / 2 ahead."""
    out, _ = raise_run
    main([str(out / 'jaic.mcap'), '--experiment', str(ROOT / 'tests/experiments/short_arm_raise.yaml'),
          '--joint', 'shoulder_flexion', '--prediction-time', '0', '0.5'])
    rows = [line.split('|') for line in capsys.readouterr().out.splitlines() if line.startswith('| jaic.mcap')
            or '/jaic.mcap | shoulder_flexion' in line]
    assert len(rows) == 2, rows
    paper, predicted = ([float(x) for x in row[7].split(',')] for row in rows)
    bag_swing = float(rows[0][8].split(',')[0])
    assert paper[0] > 10.0 and bag_swing > 10.0
    assert predicted[0] < 1.0
    assert float(rows[0][4]) < 0.0 < float(rows[0][3]) < -float(rows[0][4])   # gravity outweighs the on-set
