"""Cost of the five update steps of a tick, and a record of their outputs to compare two versions of the code.

The maths of the graph's tick path in one process, without ROS, built as the nodes build it (read the *_node.py
files): the sim (MuscleRobotSim.step, 4 physics substeps of a 2 ms control period), the EKF
(GroupedJointAngleEKF.step), the AIC (polynomial.jacobian at the estimate, then AntagonistInhibition.update in
JAIC mode), the MSC (stiffness_law.target_tensions) and the current controller (CurrentController.update). The
loop is closed as in the graph (sim -> EKF -> AIC -> MSC -> current -> sim); the inputs the nodes take from
messages (float64[] fields, array.array) are given as array.array.

    profile_steps --models elbow body --ticks 3000            # p50 thread time per step (ms)
    profile_steps --models elbow --ticks 3000 --record a.npz  # every step's outputs, every tick
    profile_steps --compare a.npz b.npz                       # max abs / rel difference per output

Run it with the workspace's environment (scripts/env.sh). Thread CPU time (time.thread_time) per call; the first
``--warmup`` ticks are left out of the statistics.
"""

import argparse
import array
import time

import numpy as np

from aic_common.constants import MUSCLE_LENGTH_UNCERTAINTY, PAPER_STIFFNESS
from aic_controller.inhibition import AntagonistInhibition
from aic_estimator.ekf import GroupedJointAngleEKF
from aic_msc.current_law import CurrentController, CurrentGains
from aic_msc.stiffness_law import DEFAULT_DAMPING_TIME, target_tensions
from kengoro_description import GeometricModel, load_description
from kengoro_description.muscle_polynomial import load_or_fit
from kengoro_sim.simulation import MuscleRobotSim

STEPS = ('ekf', 'sim', 'aic', 'current', 'msc')
TARGETS = {'elbow': [{'elbow_pitch': -45.0}, {'elbow_pitch': -90.0}],
           'arm': [{'shoulder_abduction': 30.0, 'elbow_pitch': -30.0}, {'shoulder_abduction': 10.0}],
           'body': [{'right_elbow_pitch': -20.0, 'left_elbow_pitch': -20.0, 'right_hip_flexion': 30.0,
                     'left_hip_flexion': 30.0}, {'right_elbow_pitch': -60.0, 'left_hip_flexion': 10.0}]}
"""deg: the target posture of the first and of the second half of the run (bench's hold postures first)."""
CONTROL_PERIOD = 0.002


def build(model: str):
    d = load_description(model)
    poly = load_or_fit(d, '')
    geometric = GeometricModel(d)
    spec = d.module
    ekf = GroupedJointAngleEKF(poly, d.joint_lower, d.joint_upper, d.calibration_vector(), d.muscle_groups(),
                               length_noise=MUSCLE_LENGTH_UNCERTAINTY, velocity_noise=1e-2,
                               acceleration_noise=50.0, initial_angle_std=0.05, initial_velocity_std=0.1)
    aic = AntagonistInhibition(len(d.muscle_names), 'jaic', PAPER_STIFFNESS, 0.0, 1.0, MUSCLE_LENGTH_UNCERTAINTY,
                               d.muscle_groups())
    current = CurrentController(len(d.muscle_names), CurrentGains(
        tension_per_current=spec.tension_per_current(), current_limit=spec.max_current,
        load_cell_limit=spec.load_cell_limit))
    sim = MuscleRobotSim(d, model_error_scale=1.0, timestep=0.0005)
    targets = []
    for posture in TARGETS[model]:
        q = (targets[-1][0] if targets else d.calibration_vector()).copy()
        for name, deg in posture.items():
            q[d.joint_index()[name]] = np.radians(deg)
        targets.append((q, geometric.muscle_lengths(q)))
    return d, poly, ekf, aic, current, sim, targets, spec


def run(model: str, ticks: int, warmup: int, record: bool):
    d, poly, ekf, aic, current, sim, targets, spec = build(model)
    clock = time.thread_time
    cost = {s: np.empty(ticks) for s in STEPS}
    out = {k: [] for k in ('angles', 'velocities', 'jacobian', 'stiffness', 's', 'tensions', 'currents',
                           'length', 'velocity', 'tension', 'temperature', 'current', 'status', 'qpos')}
    currents = None
    last_ns = None
    for tick in range(ticks):
        t0 = clock()
        sim.step(currents, CONTROL_PERIOD)
        t1 = clock()
        stamp_ns = sim.time_ns
        # What the sim publishes and the other nodes read (float64[] message fields).
        length = array.array('d', sim.muscle_length)
        velocity = array.array('d', sim.muscle_velocity)
        tension = array.array('d', sim.muscle_tension)
        t2 = clock()
        angles, velocities = ekf.step(stamp_ns, np.asarray(length), np.asarray(velocity))
        t3 = clock()
        q_target, l_target = targets[0] if tick < ticks // 2 else targets[1]
        theta = np.asarray(array.array('d', angles), dtype=float)
        dt = 0.0 if last_ns is None else (stamp_ns - last_ns) * 1e-9
        t4 = clock()
        jacobian = poly.jacobian(theta)
        stiffness, s = aic.update(dt, jacobian, theta, q_target, None, l_target, None)
        t5 = clock()
        stiffness_msg, target_msg = array.array('d', stiffness), array.array('d', l_target)
        t6 = clock()
        tensions = target_tensions(length, target_msg, stiffness_msg, spec.bias_tension, spec.tension_limit,
                                   velocity, DEFAULT_DAMPING_TIME)
        t7 = clock()
        tension_msg = array.array('d', tensions)
        t8 = clock()
        command = current.update(stamp_ns * 1e-9, tension_msg, tension, velocity)
        t9 = clock()
        currents = np.asarray(array.array('d', command), dtype=float)
        last_ns = stamp_ns
        for step, c in zip(STEPS, (t3 - t2, t1 - t0, t5 - t4, t9 - t8, t7 - t6)):
            cost[step][tick] = c
        if record:
            for key, value in (('angles', angles), ('velocities', velocities), ('jacobian', jacobian),
                               ('stiffness', stiffness), ('s', s), ('tensions', tensions), ('currents', command),
                               ('length', length), ('velocity', velocity), ('tension', tension),
                               ('temperature', sim.muscle_temperature), ('current', sim.muscle_current),
                               ('status', sim.muscle_status), ('qpos', sim.joint_positions)):
                out[key].append(np.array(value, dtype=float))
    p50 = {s: float(np.median(cost[s][warmup:])) * 1e3 for s in STEPS}
    return len(d.muscle_names), p50, ({k: np.array(v) for k, v in out.items()} if record else None)


def compare(a_path, b_path):
    a, b = np.load(a_path), np.load(b_path)
    print(f'{"output":12s} {"max |a-b|":>12s} {"max rel":>12s} {"first tick differing":>22s}')
    for key in a.files:
        x, y = a[key], b[key]
        diff = np.abs(x - y)
        rel = diff / np.maximum(np.abs(x), 1e-300)
        rows = np.nonzero(diff.reshape(len(diff), -1).max(axis=1) > 0)[0]
        first = str(rows[0]) if len(rows) else '-'
        print(f'{key:12s} {diff.max():12.3e} {rel.max():12.3e} {first:>22s}')


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--models', nargs='+', default=['elbow', 'body'])
    parser.add_argument('--ticks', type=int, default=3000)
    parser.add_argument('--warmup', type=int, default=200)
    parser.add_argument('--record', help='write every output of every tick to this .npz (one model)')
    parser.add_argument('--compare', nargs=2, metavar=('A', 'B'), help='compare two records')
    args = parser.parse_args()
    if args.compare:
        compare(*args.compare)
        return
    rows = []
    for model in args.models:
        muscles, p50, outputs = run(model, args.ticks, args.warmup, bool(args.record))
        if args.record:
            np.savez(args.record, **outputs)
        rows.append((model, muscles, p50))
    print(f'p50 thread time per call (ms), {args.ticks - args.warmup} calls after {args.warmup} warm-up ticks')
    print('| model | muscles | ' + ' | '.join(STEPS) + ' | total |')
    print('|---|---|' + '---|' * (len(STEPS) + 1))
    for model, muscles, p50 in rows:
        print(f'| {model} | {muscles} | ' + ' | '.join(f'{p50[s]:.3f}' for s in STEPS)
              + f' | {sum(p50.values()):.3f} |')


if __name__ == '__main__':
    main()
