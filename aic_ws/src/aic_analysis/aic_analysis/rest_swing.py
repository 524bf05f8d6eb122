"""Why a rest swings: a recorded rest taken apart, and the loop of one joint, the decision and the ramp that
predicts the swing. No rclpy.

From a bag, over the last ``window`` s of a rest (``rest_swing BAG --experiment F --step N``):

- per joint: the true angle's swing (peak to peak) and centre, the estimate's error against the truth (mean
  and RMS), and the swing's phase against the joint that swings most (a positive lag: it follows);
- per muscle: how often its K target flips (s crosses C = 0), its K and tension ranges.

The loop (``identify_loop``, ``simulate_loop``): the joint that swings most, alone, the others held at their
centres. Its quantities come from the actual robot's MJCF at the rest's centre (kengoro_description's
build_mjcf, the sim's robot; an analysis, never a controller): the inertia (mj_fullM), gravity's torque as
the angle moves, the bearing's damping and each muscle's moment arm (the path length's derivative). From
the bag: which muscles stay agonists all along (K = k), which flip, each muscle's stretch l - l_target at the
centre, and the estimate's mean offset. The loop then runs the stiffness law with its damping term
(aic_msc.stiffness_law), the ramp of K at k / t_k, and the decision on the sign of the joint's error (the
paper's rule for one joint: a muscle is an agonist when it shortens towards the target), optionally on the
error predicted ``prediction_time`` ahead (jaic_predict). It leaves out the other joints, the current loop's
lag and the EKF's dynamics.
"""

import argparse
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from scipy.signal import find_peaks

from aic_bags.reader import columns, common_ticks, read_bag
from aic_common.constants import KGF, PAPER_STIFFNESS
from aic_msc.stiffness_law import DEFAULT_DAMPING_TIME
from kengoro_description import build_mjcf, load_description

from .experiment import load_experiment

SETTLED = np.radians(0.1)
"""rad: a swing below this has no period (the graph's rest oscillations at rest measure 0.02-0.4 deg)."""


@dataclass
class RestWindow:
    """A rest's last seconds from a bag, in the description's joint and muscle order (rad, m, N)."""
    t: np.ndarray
    truth: np.ndarray
    estimate: np.ndarray
    s: np.ndarray
    stiffness: np.ndarray
    target_length: np.ndarray
    length: np.ndarray
    tension: np.ndarray
    target: np.ndarray


def rest_window(bag, experiment, description, step: int, window: float) -> RestWindow:
    """The last ``window`` s of rest ``step`` (1-based) at the ticks every topic holds."""
    phase = experiment.phases()[step - 1]
    start, end = max(phase.move_end, phase.rest_end - window), phase.rest_end
    truth, estimate = bag['/ground_truth/joint_states'], bag['/estimated_joint_states']
    decision, states = bag['/muscle_stiffness'], bag['/muscle_states']
    stamps, (ti, ei, di, si) = common_ticks([truth, estimate, decision, states], start, end)
    joints, muscles = description.joint_names, description.muscle_names
    target = experiment.target_at(end)
    return RestWindow(t=stamps * 1e-9, truth=columns(truth, 'position', joints)[ti],
                      estimate=columns(estimate, 'position', joints)[ei],
                      s=columns(decision, 's', muscles)[di], stiffness=columns(decision, 'stiffness', muscles)[di],
                      target_length=columns(decision, 'target_length', muscles)[di],
                      length=columns(states, 'length', muscles)[si], tension=columns(states, 'tension', muscles)[si],
                      target=np.array([float(target[j]) for j in joints]))


def peak_to_peak_and_period(t, x):
    """(peak to peak, mean period s) of ``x`` (rad); the period from the peaks that rise a third of the swing
    above their surroundings, nan with fewer than two or a swing below ``SETTLED`` (at rest)."""
    swing = float(np.ptp(x))
    if swing < SETTLED:
        return swing, float('nan')
    peaks, _ = find_peaks(x - np.mean(x), prominence=swing / 3.0)
    return swing, float(np.mean(np.diff(t[peaks]))) if len(peaks) > 1 else float('nan')


def lag_behind(t, leader, follower) -> float:
    """s by which ``follower`` lags ``leader``: the cross-correlation's largest magnitude within a quarter of
    the leader's period, so a joint that swings the opposite way counts by its own lag too."""
    a, b = leader - leader.mean(), follower - follower.mean()
    if not np.any(a) or not np.any(b):
        return float('nan')
    dt = float(np.median(np.diff(t)))
    shifts = np.arange(-len(a) + 1, len(a))
    # Per overlapping sample: the raw sum of a finite window favours small lags.
    correlation = np.correlate(b, a, mode='full') / (len(a) - np.abs(shifts))
    lags = shifts * dt
    _, period = peak_to_peak_and_period(t, leader)
    inside = np.abs(lags) <= (period / 4.0 if np.isfinite(period) else lags.max())
    return float(lags[inside][np.argmax(np.abs(correlation[inside]))])


@dataclass
class JointLoop:
    """One joint's loop at a rest (SI units: kg m^2, N m/rad, N m s/rad, m/rad, m, N/m, s, N). ``stiffness``
    and ``ramp_time`` are the paper's k and t_k, which the runs analysed here use (the antagonist
    inhibition's defaults); a run with others needs them set here too."""
    joint: str
    centre: float
    target: float
    estimate_offset: float
    inertia: float
    gravity_torque: object
    bearing_damping: float
    moment_arm: np.ndarray
    stretch: np.ndarray
    always_on: np.ndarray
    flipping: np.ndarray
    stiffness: float = PAPER_STIFFNESS
    bias_tension: float = 0.0
    ramp_time: float = 1.0
    damping_time: float = DEFAULT_DAMPING_TIME

    @property
    def on_stiffness(self) -> float:
        """N m/rad: the joint stiffness k sum G^2 of the muscles that stay agonists."""
        return float(self.stiffness * np.sum(self.moment_arm[self.always_on] ** 2))

    def gravity_stiffness(self, step: float = 1e-4) -> float:
        """N m/rad: -d(gravity's torque)/d(angle) at the centre; negative where gravity topples the joint."""
        return -(self.gravity_torque(self.centre + step) - self.gravity_torque(self.centre - step)) / (2 * step)


def identify_loop(window: RestWindow, description, joint: str, model_error_scale: float) -> JointLoop:
    """The loop of ``joint`` at the rest of ``window`` (module docstring)."""
    model = mujoco.MjModel.from_xml_string(build_mjcf(description, 'actual', model_error_scale, 0.0005))
    data = mujoco.MjData(model)
    qpos = np.array([model.joint(n).qposadr[0] for n in description.joint_names])
    dof = np.array([model.joint(n).dofadr[0] for n in description.joint_names])
    tendons = np.array([model.tendon(n).id for n in description.muscle_names])
    j = description.joint_names.index(joint)
    centre = window.truth.mean(axis=0)

    def forward(angle):
        data.qpos[:] = 0.0
        data.qpos[qpos] = centre
        data.qpos[qpos[j]] = angle
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)

    def lengths(angle):
        forward(angle)
        return data.ten_length[tendons].copy()

    def gravity_torque(angle):
        forward(angle)
        return -float(data.qfrc_bias[dof[j]])        # at rest the bias force is gravity's, with its sign flipped

    step = 1e-6
    moment_arm = (lengths(centre[j] + step) - lengths(centre[j] - step)) / (2 * step)
    forward(centre[j])
    inertia_matrix = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, inertia_matrix)
    agonist = window.s < 0.0
    stretch = (window.length - window.target_length).mean(axis=0)
    return JointLoop(joint=joint, centre=float(centre[j]), target=float(window.target[j]),
                     estimate_offset=float(np.mean(window.estimate[:, j] - window.truth[:, j])),
                     inertia=float(inertia_matrix[dof[j], dof[j]]), gravity_torque=gravity_torque,
                     bearing_damping=float(model.dof_damping[dof[j]]), moment_arm=moment_arm, stretch=stretch,
                     always_on=agonist.all(axis=0), flipping=agonist.any(axis=0) & ~agonist.all(axis=0),
                     bias_tension=float(description.module.bias_tension))


def simulate_loop(loop: JointLoop, prediction_time: float = 0.0, duration: float = 20.0, dt: float = 5e-4,
                  start_offset: float = 0.01):
    """(t s, angle rad) of the loop from ``start_offset`` rad off its centre, at rest, with the flipping
    muscles' K half way: semi-implicit Euler at ``dt``. The estimate is the angle plus the recorded offset;
    the decision is the paper's on the error, or on the error ``prediction_time`` s ahead."""
    steps = int(round(duration / dt))
    angle, velocity = loop.centre + start_offset, 0.0
    fraction = np.where(loop.always_on, 1.0, np.where(loop.flipping, 0.5, 0.0))   # K / k
    ramp = dt / loop.ramp_time if loop.ramp_time > 0 else 1.0
    angles = np.empty(steps)
    for i in range(steps):
        error = loop.target - (angle + loop.estimate_offset) - prediction_time * velocity
        agonist = loop.always_on | (loop.flipping & (loop.moment_arm * np.sign(error) < 0.0))
        fraction += np.clip(agonist.astype(float) - fraction, -ramp, ramp)
        stretch = loop.stretch + loop.moment_arm * (angle - loop.centre + loop.damping_time * velocity)
        tension = loop.bias_tension + loop.stiffness * fraction * np.maximum(0.0, stretch)
        torque = loop.gravity_torque(angle) - float(np.sum(loop.moment_arm * tension)) - loop.bearing_damping * velocity
        velocity += dt * torque / loop.inertia
        angle += dt * velocity
        angles[i] = angle
    return np.arange(1, steps + 1) * dt, angles


def joint_table(window: RestWindow, description) -> str:
    joints = description.joint_names
    swings = np.ptp(window.truth, axis=0)
    leader = int(np.argmax(swings))
    lines = ['| joint | swing (deg p-p) | centre (deg) | target (deg) | estimate error: mean, RMS (deg) | '
             f'lag (s) behind {joints[leader]} |', '|---|---|---|---|---|---|']
    for j, name in enumerate(joints):
        error = np.degrees(window.estimate[:, j] - window.truth[:, j])
        lag = lag_behind(window.t, window.truth[:, leader], window.truth[:, j])
        lines.append(f'| {name} | {np.degrees(swings[j]):.2f} | {np.degrees(window.truth[:, j].mean()):.1f} | '
                     f'{np.degrees(window.target[j]):.1f} | {error.mean():+.1f}, {np.sqrt(np.mean(error ** 2)):.1f} '
                     f'| {lag:+.2f} |')
    return '\n'.join(lines)


def muscle_table(window: RestWindow, description) -> str:
    agonist = window.s < 0.0
    flips = np.sum(agonist[1:] != agonist[:-1], axis=0)
    lines = ['| muscle | K target flips | K (N/m) | tension (kgf) | s (mm/rad) |', '|---|---|---|---|---|']
    for i, name in enumerate(description.muscle_names):
        tension = window.tension[:, i] / KGF
        lines.append(f'| {name} | {flips[i]} | {window.stiffness[:, i].min():.0f}-{window.stiffness[:, i].max():.0f} | '
                     f'{tension.min():.1f}-{tension.max():.1f} | {1e3 * window.s[:, i].min():+.0f} to '
                     f'{1e3 * window.s[:, i].max():+.0f} |')
    return '\n'.join(lines)


def loop_table(rows) -> str:
    lines = ['| bag | joint | on stiffness (N m/rad) | gravity stiffness (N m/rad) | inertia (kg m^2) | '
             'prediction time (s) | loop: swing (deg p-p), period (s) | bag: swing, period |',
             '|---|---|---|---|---|---|---|---|']
    lines += rows
    return '\n'.join(lines)


def main(args=None):
    parser = argparse.ArgumentParser(prog='rest_swing', description=__doc__.split('\n\n')[0])
    parser.add_argument('bags', nargs='+', type=Path)
    parser.add_argument('--experiment', required=True, type=Path, help='the experiment YAML of the runs')
    parser.add_argument('--step', type=int, default=1, help='which rest (1 = after the first move)')
    parser.add_argument('--window', type=float, default=3.0,
                        help='s at the rest\'s end (at most the rest; 3 s: two periods of arm_raise\'s swing)')
    parser.add_argument('--joint', help='the loop\'s joint (default: the one that swings most)')
    parser.add_argument('--prediction-time', type=float, nargs='*', default=[0.0],
                        help='s: the loop\'s decision on the error this far ahead (0: the paper\'s rule)')
    parser.add_argument('--model-error-scale', type=float,
                        help="the sim's model_error_scale of the runs (default: the experiment's)")
    options = parser.parse_args(args)
    experiment = load_experiment(options.experiment)
    description = load_description(experiment.robot_model)
    scale = (options.model_error_scale if options.model_error_scale is not None
             else float(experiment.sim_parameters.get('model_error_scale', 1.0)))
    rows = []
    for path in options.bags:
        window = rest_window(read_bag(path), experiment, description, options.step, options.window)
        print(f'\n{path}: rest {options.step}, {window.t[0]:.2f}-{window.t[-1]:.2f} s\n')
        print(joint_table(window, description) + '\n\n' + muscle_table(window, description))
        joint = options.joint or description.joint_names[int(np.argmax(np.ptp(window.truth, axis=0)))]
        loop = identify_loop(window, description, joint, scale)
        bag_swing, bag_period = peak_to_peak_and_period(window.t, window.truth[:, description.joint_names.index(joint)])
        for prediction_time in options.prediction_time:
            t, angle = simulate_loop(loop, prediction_time)
            tail = t >= t[-1] - 4.0
            swing, period = peak_to_peak_and_period(t[tail], angle[tail])
            rows.append(f'| {path.parent.name}/{path.name} | {joint} | {loop.on_stiffness:.1f} | '
                        f'{loop.gravity_stiffness():.1f} | {loop.inertia:.3f} | {prediction_time:g} | '
                        f'{np.degrees(swing):.1f}, {period:.2f} | {np.degrees(bag_swing):.1f}, {bag_period:.2f} |')
    print('\n' + loop_table(rows))


if __name__ == '__main__':
    main()
