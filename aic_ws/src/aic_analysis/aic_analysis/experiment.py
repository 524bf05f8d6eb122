"""Experiment files (config/experiments/*.yaml) and the stamped target postures they define. No rclpy.

Timeline: [0, settle_time) no target; then per waypoint a move of ``move_time`` (target interpolated
linearly from the previous posture, one stamped target every ``target_period``) and a rest of
``rest_time`` (target held). Angles in the file are degrees; everything returned here is SI (s, rad).

A waypoint is a mapping joint: degrees, or ``{posture: {joint: degrees}, move_time: s, rest_time: s,
label: text}`` for a step with its own timing (defaults: the motion's) and a name the analysis reports it by
(the dangling experiment's "pull-up 1", "pose: legs raised", ...)."""

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

CONTROLLERS = ('jaic', 'jaic_intent', 'jaic_load', 'jaic_ls', 'jaic_ff', 'jaic_predict', 'maic', 'msc', 'jsc')


@dataclass(frozen=True)
class Phase:
    """One step: moving in [move_start, move_end), resting in [move_end, rest_end) (sim time, s)."""

    move_start: float
    move_end: float
    rest_end: float
    start: dict
    """Joint angles (rad) at the start of the move."""
    goal: dict
    """Joint angles (rad) held during the rest."""
    label: str = ''
    """The waypoint's name in the experiment file ('' when it has none)."""


@dataclass(frozen=True)
class TargetPosture:
    stamp: float
    """Sim time (s) from which the target applies; > 0."""
    positions: dict
    """Joint name -> angle (rad)."""


@dataclass(frozen=True)
class Experiment:
    name: str
    robot_model: str
    controllers: tuple
    settle_time: float
    target_period: float
    move_time: float
    rest_time: float
    start: dict
    """Joint angles (rad)."""
    waypoints: tuple
    """Joint angles (rad) per step."""
    sim_parameters: dict = field(default_factory=dict)
    analysis: dict = field(default_factory=dict)
    recorder_parameters: dict = field(default_factory=dict)
    """Parameters of the mcap_recorder for this experiment (``keep_every`` for long runs)."""
    controller_parameters: dict = field(default_factory=dict)
    """Parameters of the controller node (antagonist_inhibition, or joint_space_controller for jsc) for this
    experiment, e.g. ``{threshold: 0.002}``; empty: the nodes' defaults."""
    step_times: tuple = ()
    """(move_time s, rest_time s, label) per waypoint; empty: the motion's move and rest times, no labels."""
    ground_truth_estimate: bool = False
    """A diagnostic, never a controller (``diagnostic: {ground_truth_estimate: true}`` in the file,
    run_experiment --ground-truth-estimate): the controller node decides on the sim's true joint angles
    (/ground_truth/joint_states) instead of the EKF's estimate."""
    learning: dict = field(default_factory=dict)
    """The muscle-model learner (issue 17; docs/learning.md): ``learn`` (bool: run the learner, which writes
    <controller>_learned_model.yaml beside the bags), ``start_model`` (a polynomial file every model user starts
    from, e.g. a learned one; '' = config/muscle_polynomials/<robot>.yaml), ``then`` (experiment names run
    after it with the learned model and with the geometric one) and ``then_controllers``."""

    def _step_times(self) -> list:
        return list(self.step_times) or [(self.move_time, self.rest_time, '')] * len(self.waypoints)

    @property
    def joint_names(self) -> list:
        names = list(self.start)
        for w in self.waypoints:
            names += [n for n in w if n not in names]
        return names

    @property
    def duration(self) -> float:
        """Sim time (s) at which the experiment ends (the end of the last rest)."""
        return self.settle_time + sum(move + rest for move, rest, _ in self._step_times())

    def phases(self) -> list:
        phases, posture, t = [], dict(self.start), self.settle_time
        for waypoint, (move, rest, label) in zip(self.waypoints, self._step_times()):
            goal = {**posture, **waypoint}
            phases.append(Phase(move_start=t, move_end=t + move, rest_end=t + move + rest, start=dict(posture),
                                goal=goal, label=label))
            posture, t = goal, t + move + rest
        return phases

    def step_labels(self) -> list:
        """The name each step goes by in the summary: its waypoint's label, else 'step k' (from 1)."""
        return [phase.label or f'step {k}' for k, phase in enumerate(self.phases(), start=1)]

    def targets(self) -> list:
        """Every stamped target of the experiment, in stamp order."""
        result = []
        for phase in self.phases():
            move_time = phase.move_end - phase.move_start
            steps = max(1, int(math.ceil(move_time / self.target_period - 1e-9)))
            for k in range(steps + 1):
                # The last step lands exactly on the goal at move_end.
                t = min(phase.move_start + k * self.target_period, phase.move_end)
                fraction = (t - phase.move_start) / move_time
                positions = {j: phase.start[j] + fraction * (phase.goal[j] - phase.start[j])
                             for j in phase.goal}
                if result and abs(result[-1].stamp - t) < 1e-12:
                    result[-1] = TargetPosture(t, positions)
                else:
                    result.append(TargetPosture(t, positions))
        return result

    def target_at(self, times) -> dict:
        """Target angle (rad) per joint at sim times ``times`` (s): NaN before the first target, then the
        last target whose stamp is <= t (as the controllers apply stamped targets)."""
        times = np.asarray(times, dtype=float)
        targets = self.targets()
        stamps = np.array([p.stamp for p in targets])
        index = np.searchsorted(stamps, times + 1e-12, side='right') - 1
        result = {}
        for joint in self.joint_names:
            values = np.array([p.positions.get(joint, np.nan) for p in targets])
            result[joint] = np.where(index >= 0, values[np.clip(index, 0, None)], np.nan)
        return result


def _degrees_to_rad(mapping, what) -> dict:
    if not isinstance(mapping, dict) or not mapping:
        raise ValueError(f'{what} must be a non-empty mapping joint: degrees')
    result = {}
    for joint, value in mapping.items():
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f'{what}: {joint} is not finite')
        result[str(joint)] = math.radians(value)
    return result


def parse_experiment(data: dict) -> Experiment:
    for key in ('name', 'robot_model', 'controllers', 'settle_time', 'target_period', 'motion'):
        if key not in data:
            raise ValueError(f'experiment file misses {key!r}')
    controllers = tuple(data['controllers'])
    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown or not controllers:
        raise ValueError(f'controllers must be a non-empty subset of {CONTROLLERS}; got {list(controllers)}')
    motion = data['motion']
    settle, period = float(data['settle_time']), float(data['target_period'])
    move, rest = float(motion['move_time']), float(motion['rest_time'])
    # A stamp of zero would mean "apply now"; every stamped target must be after the start.
    if not settle > 0.0:
        raise ValueError('settle_time must be > 0 s')
    if not (period > 0.0 and move > 0.0 and rest >= 0.0):
        raise ValueError('target_period and move_time must be > 0 s, rest_time >= 0 s')
    waypoints, step_times = [], []
    for i, w in enumerate(motion['waypoints']):
        timed = isinstance(w, dict) and 'posture' in w
        waypoints.append(_degrees_to_rad(w['posture'] if timed else w, f'waypoint {i}'))
        step_move = float(w.get('move_time', move)) if timed else move
        step_rest = float(w.get('rest_time', rest)) if timed else rest
        if not (step_move > 0.0 and step_rest >= 0.0):
            raise ValueError(f'waypoint {i}: move_time must be > 0 s, rest_time >= 0 s')
        step_times.append((step_move, step_rest, str(w.get('label', '')) if timed else ''))
    if not waypoints:
        raise ValueError('motion.waypoints is empty')
    start = _degrees_to_rad(motion['start'], 'motion.start')
    for i, w in enumerate(waypoints):
        unnamed = sorted(set(w) - set(start))
        if unnamed:
            # A move interpolates from the joint's previous target: the start must give it one.
            raise ValueError(f'waypoint {i} moves {", ".join(unnamed)}, which motion.start does not name')
    waypoints = tuple(waypoints)
    analysis = dict(data.get('analysis') or {})
    paper = analysis.get('paper_peak_kgf')
    if paper is not None and not (isinstance(paper, dict) and set(paper) == {'msc', 'aic'}
                                  and all(isinstance(v, (int, float)) and v > 0 for v in paper.values())):
        raise ValueError(f'analysis.paper_peak_kgf must give msc and aic, kgf > 0; got {paper!r}')
    if 'common_range_joint' in analysis and analysis['common_range_joint'] not in start:
        raise ValueError(f'analysis.common_range_joint {analysis["common_range_joint"]!r} is not a joint of '
                         'motion.start')
    return Experiment(name=str(data['name']), robot_model=str(data['robot_model']), controllers=controllers,
                      settle_time=settle, target_period=period, move_time=move, rest_time=rest,
                      start=start, waypoints=waypoints,
                      sim_parameters=dict(data.get('sim_parameters') or {}),
                      analysis=analysis,
                      recorder_parameters=dict(data.get('recorder_parameters') or {}),
                      controller_parameters=dict(data.get('controller_parameters') or {}), step_times=tuple(step_times),
                      ground_truth_estimate=_diagnostic(data.get('diagnostic')),
                      learning=_learning(data.get('learning')))


def _diagnostic(section) -> bool:
    """``diagnostic: {ground_truth_estimate: bool}`` (or nothing) -> that bool."""
    section = section or {}
    if not isinstance(section, dict) or set(section) - {'ground_truth_estimate'} \
            or not isinstance(section.get('ground_truth_estimate', False), bool):
        raise ValueError(f'diagnostic must be {{ground_truth_estimate: true|false}}; got {section!r}')
    return section.get('ground_truth_estimate', False)


def _learning(section) -> dict:
    learning = dict(section or {})
    unknown = sorted(set(learning) - {'learn', 'start_model', 'then', 'then_controllers', 'held_out'})
    if unknown:
        raise ValueError(f'learning: unknown keys {unknown}')
    bad = [c for c in learning.get('then_controllers', []) if c not in CONTROLLERS]
    if bad:
        raise ValueError(f'learning.then_controllers: unknown controllers {bad}')
    return learning


def load_experiment(path) -> Experiment:
    return parse_experiment(yaml.safe_load(Path(path).read_text()))
