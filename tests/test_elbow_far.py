"""The far ends of each elbow's range through the graph (issue 28): JAIC commands the flexion stop (-145 deg)
and then the extension stop (+5 deg), on the elbow and on the arm.

Before the triceps' relay the model's triceps turned flexor past -111.6 deg and every AIC mode stuck at
-108.6 deg with 15.7 kgf of co-contraction. Now the extension stop is reached, and the flexion stops where
the statics of the actual robot put a stiffness-controlled forearm: the flexors' moment arms shrink towards
the stop (actual brachialis 4 mm/rad at -145 deg) and a 10 kgf/cm stiffness cannot hold the forearm against
gravity there. That point is computed here from MuJoCo (the actual robot's wire paths, moment arms and
gravity at the run's final posture), the paper's k and T_bias, the wire's E*A and the stiffness the bag
shows commanded, not from the controller's code. The flexion stop itself is not reached within 5 deg
(docs/elbow_model.md, "The far ends of the range")."""

import mujoco
import numpy as np
import pytest
from graph_runs import ROOT, run_experiment

from aic_bags.reader import read_bag
from kengoro_description import GeometricModel, build_mjcf, load_description

KGF = 9.80665
AGONIST_STIFFNESS = 10.0 * KGF / 0.01   # N/m: the paper's k = 10 (kgf/cm, docs/elbow_model.md)
BIAS_TENSION = 2.0 * KGF                # N: the paper's T_bias = 2 kgf
WIRE_EA = 2.0e4                         # N: E*A of the Dyneema wire (docs/elbow_model.md)
ELBOW_MUSCLES = ('triceps_brachii', 'brachialis', 'biceps_brachii')


def statics_equilibrium(description, posture, target, stiffness):
    """The elbow angle (deg) at which the actual robot at ``posture`` (rad, its elbow angle replaced) holds
    still under stiffness control towards ``target`` (rad) with ``stiffness`` (N/m, ELBOW_MUSCLES): wire
    tension T = T_bias + k' (calibrated actual length - model target length), k' = k in series with the
    wire (E*A / length), T >= 0, and the wires' elbow torque -sum(T dl/dtheta) equal to gravity's
    (MuJoCo's qfrc_bias at rest). Searched from the flexion stop outwards in 0.25 deg steps."""
    model = mujoco.MjModel.from_xml_string(build_mjcf(description, 'actual', 1.0))
    data = mujoco.MjData(model)
    geometric = GeometricModel(description)
    joint = description.joint_index()['elbow_pitch']
    muscles = [description.muscle_index()[n] for n in ELBOW_MUSCLES]
    address = [model.joint(n).qposadr[0] for n in description.joint_names]
    dof = model.joint('elbow_pitch').dofadr[0]
    dense = np.zeros((model.ntendon, model.nv))

    def paths(q):
        data.qpos[:] = model.qpos0
        data.qpos[address] = q
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        mujoco.mju_sparse2dense(dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
        return data.ten_length[muscles].copy(), dense[muscles, dof].copy(), data.qfrc_bias[dof]

    calibration = description.calibration_vector()
    at_calibration = paths(calibration)[0]
    model_calibration = geometric.muscle_lengths(calibration)[muscles]
    target_lengths = geometric.muscle_lengths(target)[muscles]
    stiffness = np.asarray(stiffness, dtype=float)
    stiffness = stiffness / (1.0 + stiffness * model_calibration / WIRE_EA)
    previous = None
    for degrees in np.arange(np.degrees(description.joint_lower[joint]), 0.0, 0.25):
        q = np.array(posture, dtype=float)
        q[joint] = np.radians(degrees)
        lengths, moment_arms, gravity = paths(q)
        error = model_calibration + (lengths - at_calibration) - target_lengths
        tension = np.maximum(0.0, BIAS_TENSION + stiffness * error)
        residual = -tension @ moment_arms - gravity
        if previous is not None and np.sign(residual) != np.sign(previous):
            return degrees
        previous = residual
    raise AssertionError('no equilibrium between the flexion stop and 0 deg')


@pytest.mark.parametrize('robot, experiment', [('elbow', 'short_elbow_far'), ('arm', 'short_arm_elbow_far')])
def test_jaic_at_the_far_ends_of_the_elbow_range(robot, experiment, tmp_path):
    summary = run_experiment(ROOT / f'tests/experiments/{experiment}.yaml', tmp_path, timeout=600)
    jaic = summary['controllers']['jaic']
    assert jaic['complete']
    description = load_description(robot)
    joint = description.joint_index()['elbow_pitch']
    flexion, extension = (step['error_deg']['elbow_pitch'] for step in jaic['tracking_error'])
    # The extension stop is reached.
    assert abs(extension) < 5.0
    # The flexion ends where the statics put the forearm, at the posture the rest of the arm ended the rest
    # in (the arm's shoulder sags a few degrees, which turns gravity on the forearm) and with the stiffness
    # JAIC commanded over the rest's last second (the paper's rule flips the triceps' s while the estimate
    # sits at the target, so its K hangs part-ramped, measured 1,300-2,400 N/m). Within 3 deg: the arm's
    # forearm swings 3.5 deg peak to peak there as the triceps switches, against 0.5 kgf of route friction
    # per wire that the statics leave out.
    bag = read_bag(tmp_path / 'jaic.mcap')
    truth, stiffness = bag['/ground_truth/joint_states'], bag['/muscle_stiffness']
    end_of_rest = jaic['tracking_error'][0]['time']
    at_end = np.searchsorted(truth.t, end_of_rest)
    posture = np.array([truth.column('position', n)[at_end] for n in description.joint_names])
    last_second = (stiffness.t > end_of_rest - 1.0) & (stiffness.t <= end_of_rest)
    commanded = [stiffness.column('stiffness', n)[last_second].mean() for n in ELBOW_MUSCLES]
    target = description.calibration_vector()
    target[joint] = np.radians(-145.0)
    reached = -145.0 + flexion
    assert reached == pytest.approx(statics_equilibrium(description, posture, target, commanded), abs=3.0)
    # Even the paper's decision held perfectly (flexors at k, the triceps at K = 0) leaves the forearm
    # short of the flexion stop by more than 5 deg (measured -123.7 deg on the elbow, -127.7 on the arm),
    # though past -111.6 deg, where the straight triceps turned flexor.
    ideal = statics_equilibrium(description, posture, target, [0.0, AGONIST_STIFFNESS, AGONIST_STIFFNESS])
    assert -140.0 < ideal < -111.6
    # No pull of the triceps against the flexors: below half the 15.7 kgf the straight triceps built at
    # its -108.6 deg stop (issue 28's bags).
    assert jaic['peak_cocontraction_kgf'] < 0.5 * 15.7


def test_jaic_ff_holds_the_flexion_stop(tmp_path):
    """jaic_ff (the holding torque of the model's statics fed forward to the agonists, issue 28's far end):
    the forearm reaches the flexion stop that the paper's law leaves more than 20 deg short (above) and rests
    there; no module near its limiter; the inhibited triceps at T_bias while the flexors hold the forearm at
    the stop. From the bag's ground truth and load cells."""
    summary = run_experiment(ROOT / 'tests/experiments/short_elbow_flexion_stop.yaml', tmp_path, timeout=600)
    run = summary['controllers']['jaic_ff']
    assert run['complete']
    (flexion,) = run['tracking_error']
    assert abs(flexion['error_deg']['elbow_pitch']) < 5.0
    bag = read_bag(tmp_path / 'jaic_ff.mcap')
    states, truth = bag['/muscle_states'], bag['/ground_truth/joint_states']
    assert states.fields['tension'].max() < 0.8 * load_description('elbow').module.tension_limit
    # The rest's last second: still at the stop, the triceps at T_bias (2 kgf) within the load cell's noise
    # and the route's friction, the flexors carrying the forearm.
    end = flexion['time']
    rest = (states.t > end - 1.0) & (states.t <= end)
    at_rest = (truth.t > end - 1.0) & (truth.t <= end)
    elbow = np.degrees(truth.column('position', 'elbow_pitch')[at_rest])
    assert np.ptp(elbow) < 1.0 and np.all(elbow < -140.0)
    triceps = states.column('tension', 'triceps_brachii')[rest]
    assert np.all(np.abs(triceps - BIAS_TENSION) < 0.1 * BIAS_TENSION)
    flexors = states.column('tension', 'brachialis')[rest] + states.column('tension', 'biceps_brachii')[rest]
    assert np.all(flexors > 2 * BIAS_TENSION + 5.0 * KGF)
