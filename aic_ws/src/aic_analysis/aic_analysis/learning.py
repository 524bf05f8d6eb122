"""What the muscle-model learner learned (issue 17, docs/learning.md), measured from the learning run's bag and
the follow-up runs' summaries. No rclpy.

The truth is the actual robot itself: MuJoCo's tendon lengths of the sim's MJCF at the postures
(kengoro_description.model_error, calibrated to the geometric model at the calibration posture as the
encoders are), and its wires' compliance, rest length / (E A), as kengoro_sim's muscle modules compute it. The
learned models are rebuilt from the /muscle_model decisions recorded in the bag, so the error is known
against learning time, version by version.
"""

import numpy as np

from aic_bags.reader import read_messages
from aic_common.node.model_updates import model_from_message
from kengoro_description import GeometricModel
from kengoro_description.model_error import actual_lengths

HELD_OUT_RANDOM = 500
"""Seeded random postures inside the learning motion's box (the box of its waypoints)."""
FOLLOW_UP_STEP = 0.05
"""s: the follow-up runs' ground-truth postures are taken every this much sim time."""


def model_decisions(bag_path, start) -> list:
    """(effective sim time s, version, model) of every version the learner put out, in order, from the bag's
    /muscle_model; version 0 is ``start``. In stamp order: the recorder takes the latched topic with two
    readers (aic_common.node.qos.create_command_subscription), and one matched after the learner's first decision
    receives it from the history after the live second (seen in a test run)."""
    out = [(0.0, 0, start)]
    messages = [msg for _, msg in read_messages(bag_path, ['/muscle_model']).get('/muscle_model', [])]
    for msg in sorted(messages, key=lambda m: (m.header.stamp.sec, m.header.stamp.nanosec)):
        if msg.version == out[-1][1]:
            continue
        model, error = model_from_message(start, msg, msg.version)
        if error is None:
            out.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, int(msg.version), model))
    return out


def true_lengths(description, postures, model_error_scale: float = 1.0) -> np.ndarray:
    """The actual robot's unstretched wire lengths (m) at ``postures`` (rad), calibrated as the encoders are."""
    calibration = description.calibration_vector()
    lengths = actual_lengths(description, np.vstack([calibration, postures]), model_error_scale)
    return lengths[1:] - lengths[0] + GeometricModel(description).muscle_lengths(calibration)


def true_compliance(description, model_error_scale: float = 1.0) -> np.ndarray:
    """m/N per muscle: rest length (the actual path at calibration) / wire_axial_stiffness."""
    rest = actual_lengths(description, description.calibration_vector()[None, :], model_error_scale)[0]
    return rest / description.module.wire_axial_stiffness


def box_postures(description, waypoints, count: int = HELD_OUT_RANDOM, seed: int = 1) -> np.ndarray:
    """Seeded uniform postures (rad) in the box of ``waypoints`` (dicts joint -> rad); other joints at the
    calibration posture."""
    names = description.joint_names
    low, high = description.calibration_vector().copy(), description.calibration_vector().copy()
    for j, name in enumerate(names):
        values = [w[name] for w in waypoints if name in w]
        if values:
            low[j], high[j] = min(values + [low[j]]), max(values + [high[j]])
    return np.random.default_rng(seed).uniform(low, high, size=(count, len(names)))


def length_errors(model, postures, truth) -> dict:
    """RMS and max |model - truth| (m) per muscle, and the RMS over every muscle and posture."""
    error = model.lengths_batch(postures) - truth
    return {'rms_m': float(np.sqrt(np.mean(error ** 2))),
            'per_muscle': {name: {'rms_m': float(np.sqrt(np.mean(error[:, i] ** 2))),
                                  'max_m': float(np.max(np.abs(error[:, i])))}
                           for i, name in enumerate(model.muscle_names)}}


def learning_curve(decisions, postures, truth, every: float = 30.0, end: float = None) -> list:
    """The model in force every ``every`` s of learning time: (time s, version, RMS error m, ratio to the
    start model's)."""
    start_rms = length_errors(decisions[0][2], postures, truth)['rms_m']
    end = decisions[-1][0] if end is None else end
    rows = []
    for t in list(np.arange(0.0, end, every)) + [end]:
        _, version, model = [d for d in decisions if d[0] <= t + 1e-9][-1]
        rms = length_errors(model, postures, truth)['rms_m']
        rows.append({'time_s': float(t), 'version': version, 'rms_m': rms, 'ratio': rms / start_rms})
    return rows


REACHED_DEG = 5.0
"""A step reached its target when every commanded joint ends its rest within this many degrees."""


def top_swing_deg(bag_path, experiment, joint: str = 'shoulder_flexion', window: float = 1.0) -> float:
    """Peak-to-peak (deg) of ``joint``'s ground truth over the last ``window`` s of the first rest (the top
    of arm_raise, the end of the shoulder's abduction)."""
    from aic_bags.reader import read_bag
    truth = read_bag(bag_path, ['/ground_truth/joint_states'])['/ground_truth/joint_states']
    phase = experiment.phases()[0]
    inside = (truth.t >= max(phase.move_end, phase.rest_end - window)) & (truth.t <= phase.rest_end)
    return float(np.degrees(np.ptp(truth.column('position', joint)[inside])))


def follow_up_rows(runs) -> list:
    """Per follow-up run and controller: the numbers the issue asks for."""
    rows = []
    for (name, variant), (experiment, directory, summary) in runs.items():
        for controller, result in summary['controllers'].items():
            first = result['steps'][0]
            rows.append({
                'experiment': name, 'model': variant, 'controller': controller,
                'peak_tension_kgf': result.get('peak_tension_kgf'),
                'peak_tension_muscle': result.get('peak_tension_muscle'),
                'time_above_30kgf_s': result.get('time_above_threshold_s'),
                'top_flexion_swing_deg': top_swing_deg(directory / f'{controller}.mcap', experiment),
                'top_final_error_deg': first.get('final_error_deg'),
                'reached_top': first.get('final_error_deg') is not None
                and first['final_error_deg'] <= REACHED_DEG,
                'ekf_error_deg': result.get('estimation_error', {}),
            })
    return rows


def summarise_learning(experiment, output_dir, controller: str, runs: dict) -> dict:
    """The learning summary: written into ``output_dir``/summary.json (key ``learning``, and
    ``length_error_ratio`` at the top) and learning.md; returned."""
    import json
    from pathlib import Path

    from kengoro_description import MusclePolynomialModel, load_description
    output_dir = Path(output_dir)
    description = load_description(experiment.robot_model)
    scale = float(experiment.sim_parameters.get('model_error_scale', 1.0))
    learned_file = output_dir / f'{controller}_learned_model.yaml'
    learned = MusclePolynomialModel.load(learned_file)
    start = _start_model(experiment, description)
    decisions = model_decisions(output_dir / f'{controller}.mcap', start)
    # Held out: random postures of the learning motion's box, and what the robot did in the follow-ups (the
    # geometric runs: the learned runs' postures depend on the model under test).
    random_postures = box_postures(description, experiment.waypoints)
    visited = []
    from aic_bags.reader import read_bag
    for (_name, variant), (_follow, directory, summary) in runs.items():
        if variant != 'geometric':
            continue
        for c in summary['controllers']:
            truth = read_bag(directory / f'{c}.mcap', ['/ground_truth/joint_states'])['/ground_truth/joint_states']
            keep = np.unique(np.round(truth.t / FOLLOW_UP_STEP).astype(int), return_index=True)[1]
            visited.append(truth.fields['position'][keep][:, [truth.names.index(j) for j in description.joint_names]])
    held_out = {'random_box': random_postures}
    if visited:
        held_out['follow_up_paths'] = np.vstack(visited)
    held_out['all'] = np.vstack(list(held_out.values()))
    result = {'learned_model': str(learned_file), 'versions': decisions[-1][1],
              'learning_time_s': float(experiment.duration), 'held_out_postures': {}}
    for key, postures in held_out.items():
        truth = true_lengths(description, postures, scale)
        before, after = length_errors(start, postures, truth), length_errors(learned, postures, truth)
        result['held_out_postures'][key] = {
            'count': int(len(postures)), 'geometric': before, 'learned': after,
            'length_error_ratio': after['rms_m'] / before['rms_m']}
        if key == 'all':
            result['learning_curve'] = learning_curve(decisions, postures, truth)
    result['length_error_ratio'] = result['held_out_postures']['all']['length_error_ratio']
    compliance = true_compliance(description, scale)
    result['stretch_compliance'] = {name: {'learned_m_per_n': float(k), 'true_m_per_n': float(t)}
                                    for name, k, t in zip(description.muscle_names, learned.stretch_compliance(),
                                                          compliance)}
    costs = np.asarray(learned.learned.get('update_ms', []), dtype=float)
    if len(costs):
        result['update_ms'] = {'count': int(len(costs)), 'mean': float(costs.mean()),
                               'p99': float(np.percentile(costs, 99)), 'max': float(costs.max())}
    result['follow_ups'] = follow_up_rows(runs)
    summary_path = output_dir / 'summary.json'
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    summary['learning'] = result
    summary['length_error_ratio'] = result['length_error_ratio']
    summary_path.write_text(json.dumps(summary, indent=2) + '\n')
    (output_dir / 'learning.md').write_text(summary_table(summary) + '\n')
    return summary


def _start_model(experiment, description):
    """The model the learning run started from: ``learning.start_model``, else the robot's polynomial file
    (config/muscle_polynomials/<robot>.yaml of $AIC_ROOT, as launch_graph.sh gives it)."""
    import os
    from pathlib import Path

    from kengoro_description.muscle_polynomial import load_or_fit
    root = Path(os.environ.get('AIC_ROOT', '.'))
    path = root / (experiment.learning.get('start_model')
                   or f'config/muscle_polynomials/{description.name}.yaml')
    return load_or_fit(description, str(path) if path.exists() else '')


def summary_table(summary: dict) -> str:
    """Markdown tables of the learning summary."""
    learning = summary['learning']
    lines = [f'Learned model: {learning["learned_model"]} ({learning["versions"]} versions in '
             f'{learning["learning_time_s"]:.0f} s of sim time); length_error_ratio '
             f'{learning["length_error_ratio"]:.3f}.', '',
             '| held-out postures | count | geometric RMS (mm) | learned RMS (mm) | ratio |', '|---|---|---|---|---|']
    for key, entry in learning['held_out_postures'].items():
        lines.append(f'| {key} | {entry["count"]} | {entry["geometric"]["rms_m"] * 1e3:.2f} | '
                     f'{entry["learned"]["rms_m"] * 1e3:.2f} | {entry["length_error_ratio"]:.3f} |')
    every = learning['held_out_postures']['all']
    lines += ['', '| muscle | geometric RMS / max (mm) | learned RMS / max (mm) | compliance learned / true (um/N) |',
              '|---|---|---|---|']
    for name, before in every['geometric']['per_muscle'].items():
        after, k = every['learned']['per_muscle'][name], learning['stretch_compliance'][name]
        lines.append(f'| {name} | {before["rms_m"] * 1e3:.1f} / {before["max_m"] * 1e3:.1f} | '
                     f'{after["rms_m"] * 1e3:.1f} / {after["max_m"] * 1e3:.1f} | '
                     f'{k["learned_m_per_n"] * 1e6:.1f} / {k["true_m_per_n"] * 1e6:.1f} |')
    lines += ['', '| learning time (s) | version | RMS (mm) | ratio |', '|---|---|---|---|']
    for row in learning['learning_curve']:
        lines.append(f'| {row["time_s"]:.0f} | {row["version"]} | {row["rms_m"] * 1e3:.2f} | {row["ratio"]:.3f} |')
    lines += ['', '| experiment | model | controller | peak (kgf) | above 30 kgf (s) | top flexion p-p (deg) | '
              'top error (deg) | reached |', '|---|---|---|---|---|---|---|---|']
    for r in learning['follow_ups']:
        lines.append(f'| {r["experiment"]} | {r["model"]} | {r["controller"]} | {r["peak_tension_kgf"]:.1f} '
                     f'({r["peak_tension_muscle"]}) | {r["time_above_30kgf_s"]:.2f} | '
                     f'{r["top_flexion_swing_deg"]:.1f} | {_num(r["top_final_error_deg"])} | '
                     f'{"yes" if r["reached_top"] else "no"} |')
    joints = sorted({j for r in learning['follow_ups'] for j in r['ekf_error_deg']})
    if joints:
        lines += ['', '| experiment | model | controller | ' + ' | '.join(f'{j} RMS / max' for j in joints) + ' |',
                  '|---|---|---|' + '---|' * len(joints)]
        for r in learning['follow_ups']:
            cells = [f'{r["ekf_error_deg"][j]["rms_deg"]:.1f} / {r["ekf_error_deg"][j]["max_deg"]:.1f}'
                     if j in r['ekf_error_deg'] else '-' for j in joints]
            lines.append(f'| {r["experiment"]} | {r["model"]} | {r["controller"]} | ' + ' | '.join(cells) + ' |')
    if 'update_ms' in learning:
        u = learning['update_ms']
        lines += ['',
                  f'Learner cost per decision (CPU time of its thread, last {u["count"]}): mean {u["mean"]:.1f} ms, '
                  f'p99 {u["p99"]:.1f} ms, max {u["max"]:.1f} ms.']
    return '\n'.join(lines)


def _num(value) -> str:
    return '-' if value is None else f'{value:.1f}'
