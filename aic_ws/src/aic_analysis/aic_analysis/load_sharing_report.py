"""The tables of docs/load_sharing.md from the bags of arm_raise, elbow and the dangling pull-ups. No rclpy.

    python -m aic_analysis.load_sharing_report --arm-raise results/arm_raise --elbow results/elbow \
        --dangling results/dangling_ls results/dangling_pullups

- Spread (arm_raise): over the raise (its move and rest), at each recorded tick, the tension of the most
  loaded agonist over the mean tension of the agonists, the agonists being the muscles the paper's rule
  makes agonists of the raise (``metrics.paper_roles``: the geometric model along the move's direction,
  the same muscles for every controller). Reported at the tick where the most loaded agonist peaks, and
  averaged over the ticks on which it is above the heating threshold (30 kgf).
- Pull-ups (dangling): per pull-up step (its move and rest), the largest elbow flexion of each arm (ground
  truth), the peak tension of each elbow flexor and the flexors' temperature rise over the step.
"""

import argparse
import json
from pathlib import Path

import numpy as np

from aic_bags.reader import read_bag
from aic_common.constants import KGF

from .experiment import load_experiment
from .metrics import _role_model, paper_roles

ELBOW_FLEXORS = ('biceps_brachii', 'brachialis')


def agonist_spread(bag, experiment, step=0, threshold_kgf=30.0):
    """(ratio at the most loaded agonist's peak, mean ratio while it is above ``threshold_kgf``, that
    agonist, its peak kgf) over the move and rest of ``step``."""
    phase = experiment.phases()[step]
    states = bag['/muscle_states']
    model, groups = _role_model(experiment.robot_model)
    description = model.description
    posture = description.calibration_vector()
    index = description.joint_index()
    for joint, value in phase.goal.items():
        posture[index[joint]] = value
    roles = paper_roles(model, groups, phase, posture[None, :])[0]
    agonists = [m for m, r in zip(description.muscle_names, roles) if r < 0]
    window = (states.t >= phase.move_start) & (states.t <= phase.rest_end)
    tension = np.column_stack([states.column('tension', m)[window] for m in agonists]) / KGF
    most = tension.max(axis=1)
    ratio = most / tension.mean(axis=1)
    peak = int(np.argmax(most))
    loaded = most > threshold_kgf
    muscle = agonists[int(np.argmax(tension[peak]))]
    return (float(ratio[peak]), float(ratio[loaded].mean()) if np.any(loaded) else float('nan'), muscle,
            float(most[peak]))


def pullups(bag, experiment, label='pull-up'):
    """Per step whose label starts with ``label`` and is not a way down: elbow flexion reached (deg, per
    side), each elbow flexor's peak tension (kgf) and temperature rise (K) over the step."""
    truth, states = bag['/ground_truth/joint_states'], bag['/muscle_states']
    rows = []
    for phase in experiment.phases():
        if not (phase.label or '').startswith(label) or 'down' in phase.label:
            continue
        end = phase.rest_end
        in_truth = (truth.t >= phase.move_start) & (truth.t <= end)
        in_states = (states.t >= phase.move_start) & (states.t <= end)
        row = {'label': phase.label}
        for side in ('right', 'left'):
            row[f'{side}_flexion_deg'] = float(-np.degrees(np.min(
                truth.column('position', f'{side}_elbow_pitch')[in_truth])))
            for muscle in ELBOW_FLEXORS:
                name = f'{side}_{muscle}'
                row[f'{name}_kgf'] = float(np.max(states.column('tension', name)[in_states]) / KGF)
                temperature = states.column('temperature', name)[in_states]
                row[f'{name}_heating_k'] = float(temperature[-1] - temperature[0])
        rows.append(row)
    return rows


def _summary(results: Path):
    return json.loads((results / 'summary.json').read_text())['controllers']


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--arm-raise', type=Path)
    parser.add_argument('--elbow', type=Path)
    parser.add_argument('--dangling', type=Path, nargs='*', default=[])
    args = parser.parse_args(argv)
    if args.arm_raise:
        experiment = load_experiment(args.arm_raise / 'experiment.yaml')
        summary = _summary(args.arm_raise)
        print('| controller | peak tension (kgf) | muscle | time > 30 kgf (s) | spread at the peak | mean spread above '
              '30 kgf |\n|---|---|---|---|---|---|')
        for controller, run in summary.items():
            at_peak, loaded, _, _ = agonist_spread(read_bag(args.arm_raise / f'{controller}.mcap'), experiment)
            print(f"| {controller} | {run['peak_tension_kgf']:.1f} | {run['peak_tension_muscle']} | "
                  f"{run['time_above_threshold_s']:.2f} | {at_peak:.2f} | {loaded:.2f} |")
        print()
    if args.elbow:
        summary = _summary(args.elbow)
        print('| controller | peak co-contraction (kgf) | peak tension (kgf) | final error per step (deg) |\n'
              '|---|---|---|---|')
        for controller, run in summary.items():
            errors = ' / '.join(f"{abs(s['final_error_deg']):.2f}" for s in run['steps'])
            print(f"| {controller} | {run['peak_cocontraction_kgf']:.1f} | {run['peak_tension_kgf']:.1f} | "
                  f'{errors} |')
        print()
    rows = []
    for results in args.dangling:
        experiment = load_experiment(results / 'experiment.yaml')
        for controller in _summary(results):
            for row in pullups(read_bag(results / f'{controller}.mcap'), experiment):
                rows.append((controller, row))
    if rows:
        print('| controller | pull-up | elbow flexion R / L (deg) | biceps R / L (kgf) | brachialis R / L (kgf) '
              '| heating of the flexors, max (K) |\n|---|---|---|---|---|---|')
        for controller, r in rows:
            heating = max(r[f'{s}_{m}_heating_k'] for s in ('right', 'left') for m in ELBOW_FLEXORS)
            print(f"| {controller} | {r['label']} | {r['right_flexion_deg']:.1f} / {r['left_flexion_deg']:.1f} | "
                  f"{r['right_biceps_brachii_kgf']:.1f} / {r['left_biceps_brachii_kgf']:.1f} | "
                  f"{r['right_brachialis_kgf']:.1f} / {r['left_brachialis_kgf']:.1f} | {heating:.2f} |")


if __name__ == '__main__':
    main()
