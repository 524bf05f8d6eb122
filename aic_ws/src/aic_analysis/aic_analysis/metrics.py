"""Metrics of an experiment's recordings, per controller, from its bags: plain numpy on the series of
``aic_bags.reader``. No rclpy. The summary's tables are ``reports``', the figures ``figures``', the command
(analyze_experiment) ``cli``'s.

Metrics (muscle tension is the load-cell tension of /muscle_states, in kgf; 1 kgf = 9.80665 N):
- peak tension: the largest tension of any muscle over the run, and which muscle;
- co-contraction of the antagonist pair: min(sum of side_a tensions, sum of side_b tensions) at each
  tick, i.e. the part of the tension both sides pull against each other (for the elbow,
  min(triceps, brachialis + biceps)); its peak is reported;
- time above the heat threshold (30 kgf, where Kengoro's modules start to heat): sim time during which
  at least one muscle is above it, and per muscle;
- time at the load-cell limit: sim time during which at least one muscle reads the load cell's
  saturation (the module's rated load, from the robot description), and per muscle;
- tracking error at the end of each rest: ground-truth angle minus the target held, per joint (deg);
- EKF error: /estimated_joint_states minus ground truth per joint after the settle time, RMS and max
  (deg), ground truth taken at the estimate's stamp;
- per step (a move and its rest): the final error, the peak-to-peak oscillation of the ground truth over
  the rest's last second, the pair's co-contraction, and for the modes whose s decides (``ROLE_MODES``) the
  share of the move's ticks (after role_check_margin s) on which each muscle had the role the
  paper's rule gives it for that move's direction (from the geometric model's Jacobian along goal - start,
  per muscle group): agonists of a flexion are antagonists of the extension;
- temperature: the peak module temperature and which muscle; the heating within the exertion phases
  (waypoints whose label starts with one of ``exertion_labels``, the dangling experiment's pull-ups) and
  within the other labelled phases: the largest rise of any muscle's temperature from the start of such a
  phase to any time in it (K); the muscles whose driver derated (MuscleState.STATUS_DERATED) or limited
  the tension (MuscleState.STATUS_TENSION_LIMITED) on a recorded tick (a recorder keeping every N-th tick
  sees those ticks only);
- poses: per labelled waypoint, whether it was held: every commanded joint within ``pose_tolerance_deg`` of
  its target at the end of the rest;
- common range (``common_range_joint``, two or more controllers): the peak tension of each controller while
  that joint is within the range every controller reached (a controller that stalls half-way is compared
  over the half it did).
Muscle and joint names come from the bag; only the antagonist pair comes from the experiment file.
"""

import functools
import math

import numpy as np

from aic_common.constants import KGF, MUSCLE_LENGTH_UNCERTAINTY, PER_TICK_TOPICS
from aic_interfaces.msg import MuscleState
from kengoro_description import GeometricModel, load_description

DEFAULT_HEAT_THRESHOLD_KGF = 30.0


def _durations(t: np.ndarray) -> np.ndarray:
    """Sim time (s) each sample stands for: the interval to the next sample (the last one repeats the
    median interval)."""
    if len(t) < 2:
        return np.zeros(len(t))
    dt = np.diff(t)
    return np.append(dt, np.median(dt))


def _value_at(t: np.ndarray, values: np.ndarray, time: float, not_before: float = -math.inf):
    """The last sample at or before ``time`` (and not before ``not_before``); NaN if none."""
    k = np.searchsorted(t, time + 1e-9, side='right') - 1
    if k < 0 or t[k] < not_before:
        return float('nan')
    return float(values[k])


LIMIT_MARGIN_KGF = 0.05
"""A reading within this of the load cell's limit counts as saturated (the reading is clipped there)."""


def cocontraction_kgf(kgf, names, pair) -> np.ndarray:
    """min(sum of side_a tensions, sum of side_b tensions) per tick, from tensions in kgf (n, muscles)."""
    side_a = kgf[:, [names.index(n) for n in pair['side_a']]].sum(axis=1)
    side_b = kgf[:, [names.index(n) for n in pair['side_b']]].sum(axis=1)
    return np.minimum(side_a, side_b)


def tension_metrics(t, names, tension_n, pair=None, heat_threshold_kgf=DEFAULT_HEAT_THRESHOLD_KGF,
                    load_cell_limit_kgf=None) -> dict:
    """Peak tension, co-contraction, time above the threshold and at the load-cell limit from tensions
    (N), shape (n, muscles)."""
    kgf = np.asarray(tension_n, dtype=float) / KGF
    result = {}
    if kgf.size == 0:
        return result
    flat = int(np.nanargmax(kgf))
    row, col = divmod(flat, kgf.shape[1])
    result['peak_tension_kgf'] = float(kgf[row, col])
    result['peak_tension_muscle'] = names[col]
    result['peak_tension_time'] = float(t[row])
    result['peak_tension_per_muscle_kgf'] = {n: float(np.nanmax(kgf[:, i])) for i, n in enumerate(names)}
    durations = _durations(t)
    above = kgf > heat_threshold_kgf
    result['heat_threshold_kgf'] = float(heat_threshold_kgf)
    result['time_above_threshold_s'] = float(np.sum(durations[np.any(above, axis=1)]))
    result['time_above_threshold_per_muscle_s'] = {n: float(np.sum(durations[above[:, i]]))
                                                   for i, n in enumerate(names)}
    if load_cell_limit_kgf is not None:
        saturated = kgf >= load_cell_limit_kgf - LIMIT_MARGIN_KGF
        result['load_cell_limit_kgf'] = float(load_cell_limit_kgf)
        result['time_at_limit_s'] = float(np.sum(durations[np.any(saturated, axis=1)]))
        result['time_at_limit_per_muscle_s'] = {n: float(np.sum(durations[saturated[:, i]]))
                                                for i, n in enumerate(names) if np.any(saturated[:, i])}
    if pair:
        co = cocontraction_kgf(kgf, names, pair)
        k = int(np.nanargmax(co))
        result['peak_cocontraction_kgf'] = float(co[k])
        result['peak_cocontraction_time'] = float(t[k])
    return result


def tracking_errors(t, names, position, experiment) -> list:
    """Per rest period: ground truth minus target (deg) per joint at the end of the rest."""
    errors = []
    for i, phase in enumerate(experiment.phases()):
        entry = {'step': i + 1, 'time': phase.rest_end, 'error_deg': {}}
        for joint, goal in phase.goal.items():
            if joint not in names:
                continue
            actual = _value_at(t, position[:, names.index(joint)], phase.rest_end, not_before=phase.move_end)
            entry['error_deg'][joint] = math.degrees(actual - goal) if math.isfinite(actual) else None
        errors.append(entry)
    return errors


def estimation_errors(estimate_t, estimate_names, estimate, truth_t, truth_names, truth, after: float) -> dict:
    """Per joint: RMS and max of |estimate - ground truth| (deg) over estimates stamped after ``after``
    (s), the ground truth taken at the estimate's stamp (the last sample at or before it)."""
    keep = estimate_t > after
    result = {}
    if not np.any(keep):
        return result
    k = np.clip(np.searchsorted(truth_t, estimate_t[keep] + 1e-9, side='right') - 1, 0, len(truth_t) - 1)
    for j, joint in enumerate(estimate_names):
        if joint not in truth_names:
            continue
        error = np.degrees(estimate[keep, j] - truth[k, truth_names.index(joint)])
        result[joint] = {'rms_deg': float(np.sqrt(np.mean(error ** 2))), 'max_deg': float(np.max(np.abs(error)))}
    return result


ROLE_MODES = ('jaic', 'jaic_intent', 'jaic_load', 'jaic_ls', 'jaic_ff', 'jaic_predict', 'maic')
"""Controllers whose published s decides the roles (msc reports the jaic formula's s but decides nothing)."""


def paper_roles(model, groups, phase, postures) -> np.ndarray:
    """The role the paper's rule gives each muscle on a move, at each of ``postures`` (target postures,
    rad, (n, joints) in the description's order): -1 agonist (shortens along the move's direction
    goal - start, s < 0), +1 antagonist, 0 no role (its group's joints do not move, or the whole move
    changes its length by less than MUSCLE_LENGTH_UNCERTAINTY). The direction is taken per muscle group
    (``groups``: joint indices, muscle indices, their ``np.ix_``), as the controllers do; G from the
    geometric ``model``, not from the controllers' polynomials."""
    index = model.description.joint_index()
    direction = np.zeros(len(model.joint_names))
    for joint, goal in phase.goal.items():
        if joint in index:
            direction[index[joint]] = goal - phase.start.get(joint, goal)
    # Per group that moves: the unit direction and the move's size (rad).
    moved_groups = [(muscles, block, direction[joints] / np.linalg.norm(direction[joints]),
                     np.linalg.norm(direction[joints]))
                    for joints, muscles, block in groups if np.any(direction[joints])]
    roles = np.zeros((len(postures), len(model.muscle_names)))
    for row, posture in enumerate(postures):
        jacobian = model.muscle_jacobian(posture)
        for muscles, block, unit, size in moved_groups:
            value = jacobian[block] @ unit
            # A muscle the whole move would lengthen or shorten by less than a length reading's uncertainty
            # has no role the rule could tell.
            value[np.abs(value) * size < MUSCLE_LENGTH_UNCERTAINTY] = 0.0
            roles[row, muscles] = np.sign(value)
    return roles


@functools.lru_cache(maxsize=None)
def _role_model(robot_model: str):
    """The geometric model of a robot and its muscle groups (joint indices, muscle indices, their
    ``np.ix_``), built once per model, not per controller's bag."""
    description = load_description(robot_model)
    groups = [(np.asarray(j), np.asarray(m), np.ix_(np.asarray(m), np.asarray(j)))
              for j, m in description.muscle_groups()]
    return GeometricModel(description), groups


def move_roles(t, names, s, experiment, margin) -> list:
    """Per move: the share of its ticks (after ``margin`` s into the move, to its end) on which each muscle
    had the role the paper's rule gives it for that move's direction (agonist s < 0, antagonist s >= 0:
    the decision with C = 0). Muscles with no role in a move are left out."""
    model, groups = _role_model(experiment.robot_model)
    description = model.description
    column = [names.index(m) for m in description.muscle_names]
    joint_index = description.joint_index()
    result = []
    for number, phase in enumerate(experiment.phases(), start=1):
        moving = (t >= phase.move_start + margin) & (t < phase.move_end)
        entry = {'move': number, 'label': phase.label or f'move {number}', 'ticks': int(np.sum(moving)),
                 'share': {}}
        if np.any(moving):
            targets = experiment.target_at(t[moving])
            postures = np.tile(description.calibration_vector(), (int(np.sum(moving)), 1))
            for joint, values in targets.items():
                if joint in joint_index:
                    postures[:, joint_index[joint]] = values
            # The geometric model is evaluated once per distinct target posture, not per tick.
            unique, inverse = np.unique(postures, axis=0, return_inverse=True)
            roles = paper_roles(model, groups, phase, unique)[inverse.reshape(-1)]
            had = np.where(s[moving][:, column] < 0.0, -1.0, 1.0)
            for i, muscle in enumerate(description.muscle_names):
                judged = roles[:, i] != 0
                if np.any(judged):
                    entry['share'][muscle] = float(np.mean(had[judged, i] == roles[judged, i]))
        result.append(entry)
    return result


def rest_oscillation(t, names, position, experiment, window=1.0) -> list:
    """Per rest: the largest peak-to-peak swing (deg) of any commanded joint's ground truth over the last
    ``window`` s of the rest, and which joint."""
    result = []
    for phase in experiment.phases():
        inside = (t >= max(phase.move_end, phase.rest_end - window)) & (t <= phase.rest_end)
        worst = (0.0, None)
        for joint in phase.goal:
            if joint in names and np.any(inside):
                swing = float(np.degrees(np.ptp(position[inside, names.index(joint)])))
                if swing > worst[0] or worst[1] is None:
                    worst = (swing, joint)
        result.append({'peak_to_peak_deg': worst[0] if worst[1] else None, 'joint': worst[1]})
    return result


def step_motion(t, names, position, experiment) -> list:
    """Per step, for the joint that moves the most (ground truth): its peak speed (deg/s) over the step
    (move and rest) and its overshoot (deg): how far it went past the goal in the move's direction (0 if
    never)."""
    result = []
    for phase in experiment.phases():
        moves = {j: phase.goal[j] - phase.start.get(j, phase.goal[j]) for j in phase.goal if j in names}
        joint = max(moves, key=lambda j: abs(moves[j]), default=None)
        inside = (t >= phase.move_start) & (t <= phase.rest_end)
        if joint is None or not moves[joint] or np.sum(inside) < 2:
            result.append({'joint': joint, 'peak_speed_deg_s': None, 'overshoot_deg': None})
            continue
        angle = position[inside, names.index(joint)]
        speed = np.abs(np.diff(angle) / np.diff(t[inside]))
        past = (angle - phase.goal[joint]) * np.sign(moves[joint])
        result.append({'joint': joint, 'peak_speed_deg_s': float(np.degrees(np.max(speed))),
                       'overshoot_deg': float(np.degrees(max(0.0, np.max(past))))})
    return result


def move_cocontraction(t, tension_n, names, pair, experiment) -> list:
    """Per step (move and its rest): the peak co-contraction (kgf) of the antagonist pair."""
    co = cocontraction_kgf(np.asarray(tension_n, dtype=float) / KGF, names, pair)
    result = []
    for phase in experiment.phases():
        inside = (t >= phase.move_start) & (t < phase.rest_end)
        result.append(float(np.max(co[inside])) if np.any(inside) else None)
    return result


def _is_exertion(label: str, exertion_labels) -> bool:
    return any(label.startswith(prefix) for prefix in exertion_labels)


def temperature_metrics(t, names, temperature, status, experiment, exertion_labels) -> dict:
    """Peak temperature (degC), heating in and outside the exertion phases (K), derated and tension-limited
    muscles, from /muscle_states temperatures (n, muscles) and status flags."""
    temperature = np.asarray(temperature, dtype=float)
    if temperature.size == 0:
        return {}
    flat = int(np.nanargmax(temperature))
    row, col = divmod(flat, temperature.shape[1])
    result = {'peak_temperature_c': float(temperature[row, col]), 'peak_temperature_muscle': names[col],
              'peak_temperature_per_muscle_c': {n: float(np.max(temperature[:, i])) for i, n in enumerate(names)}}
    heating = {'exertion': (0.0, None), 'other': (0.0, None)}
    for phase in experiment.phases():
        if not phase.label:
            continue
        inside = (t >= phase.move_start) & (t <= phase.rest_end)
        if not np.any(inside):
            continue
        window = temperature[inside]
        rise = window.max(axis=0) - window[0]
        kind = 'exertion' if _is_exertion(phase.label, exertion_labels) else 'other'
        i = int(np.argmax(rise))
        if heating[kind][1] is None or rise[i] > heating[kind][0]:
            heating[kind] = (float(rise[i]), f'{names[i]} in {phase.label}')
    result['heating_in_exertion_k'], result['heating_in_exertion_where'] = heating['exertion']
    result['heating_outside_exertion_k'], result['heating_outside_exertion_where'] = heating['other']
    if status is not None and np.asarray(status).size:
        # A muscle a message did not carry reads NaN (reader.named_series fills with it): no flag reported there.
        status = np.nan_to_num(np.asarray(status, dtype=float), nan=0.0).astype(np.int64)
        result['derated_muscles'] = [n for i, n in enumerate(names)
                                     if np.any(status[:, i] & MuscleState.STATUS_DERATED)]
        result['tension_limited_muscles'] = [n for i, n in enumerate(names)
                                             if np.any(status[:, i] & MuscleState.STATUS_TENSION_LIMITED)]
    return result


def pose_holding(tracking_error, experiment, tolerance_deg: float) -> list:
    """Per labelled waypoint: held when every joint the waypoint itself commands is within ``tolerance_deg``
    of its target at the end of the rest; the worst of them and its error (deg). (The joints it leaves as
    they were are judged by the waypoints that set them.)"""
    poses = []
    for phase, waypoint, entry in zip(experiment.phases(), experiment.waypoints, tracking_error):
        if not phase.label:
            continue
        errors = {j: e for j, e in entry['error_deg'].items() if e is not None and j in waypoint}
        worst = max(errors, key=lambda j: abs(errors[j])) if errors else None
        poses.append({'label': phase.label, 'held': bool(errors) and abs(errors[worst]) <= tolerance_deg,
                      'worst_joint': worst, 'worst_error_deg': errors.get(worst)})
    return poses


def analyze_bag(bag, experiment, controller: str) -> dict:
    settings = experiment.analysis
    bag = bag.until(experiment.duration)
    result = {'controller': controller, 'bag': str(bag.path), 'end_time': float(bag.end_time),
              'duration': experiment.duration,
              'complete': bool(bag.end_time >= experiment.duration - 2 * experiment.target_period),
              'missing_ticks': missing_ticks(bag), 'recorder': recorder_accounting(bag)}
    if bag.has('/muscle_states'):
        states = bag['/muscle_states']
        result.update(tension_metrics(states.t, states.names, states.fields['tension'],
                                      settings.get('antagonist_pair'),
                                      settings.get('heat_threshold_kgf', DEFAULT_HEAT_THRESHOLD_KGF),
                                      _load_cell_limit_kgf(experiment.robot_model)))
        if 'temperature' in states.fields:
            result.update(temperature_metrics(states.t, states.names, states.fields['temperature'],
                                              states.fields.get('status'), experiment,
                                              settings.get('exertion_labels', [])))
    if bag.has('/ground_truth/joint_states'):
        truth = bag['/ground_truth/joint_states']
        result['tracking_error'] = tracking_errors(truth.t, truth.names, truth.fields['position'], experiment)
        finals = [abs(v) for e in result['tracking_error'] for v in e['error_deg'].values() if v is not None]
        result['max_final_tracking_error_deg'] = max(finals) if finals else None
        if 'pose_tolerance_deg' in settings:
            result['poses'] = pose_holding(result['tracking_error'], experiment,
                                           float(settings['pose_tolerance_deg']))
        if bag.has('/estimated_joint_states'):
            estimate = bag['/estimated_joint_states']
            result['estimation_error'] = estimation_errors(
                estimate.t, estimate.names, estimate.fields['position'], truth.t, truth.names,
                truth.fields['position'], experiment.settle_time)
    result['steps'] = step_metrics(bag, experiment, controller, result.get('tracking_error'))
    return result


def missing_ticks(bag) -> dict:
    """Per per-tick topic the recording has at all, the sim's ticks it has no message of: a recorder that
    fell behind by more than its writers' history loses messages, and every metric of that topic is then
    computed on fewer ticks. The ticks are one period apart (the smallest step between two states) from the
    first state to the last, the sim's own lost states included; the last tick is not counted: its answers
    may still have been on their way when the recording stopped."""
    if not bag.has('/muscle_states') or len(bag['/muscle_states']) < 2:
        return {}
    states = bag['/muscle_states'].t
    period = float(np.min(np.diff(states)))
    expected = np.arange(round((states[-1] - states[0]) / period))

    def ticks(times):
        return np.round((np.asarray(times) - states[0]) / period).astype(int)

    recorded = {topic: bag[topic].t for topic in PER_TICK_TOPICS if bag.has(topic)}
    if len(bag.clock):
        recorded['/clock'] = bag.clock
    lost = {topic: int(np.count_nonzero(~np.isin(expected, ticks(times)))) for topic, times in recorded.items()}
    return {topic: n for topic, n in lost.items() if n}


RECORDER_METADATA = 'aic_recorder'
"""The metadata record of aic_tools' mcap_recorder (its name there: METADATA_NAME)."""


def recorder_accounting(bag):
    """What the recorder says of its own recording (None for a bag without its record): lockstep or real
    time, its CPU share (1.0 = one core), and per per-tick topic the ticks it recorded and those it counted
    missing. ``missing_ticks`` counts the same from the messages, independently."""
    record = bag.metadata.get(RECORDER_METADATA)
    if record is None:
        return None
    per_topic = {}
    for key, value in record.items():
        kind, _, topic = key.partition(' ')
        if kind in ('ticks', 'missing') and topic:
            per_topic.setdefault(topic, {})[kind] = int(value)
    return {'lockstep': record.get('lockstep') == 'true', 'cpu_share': float(record.get('cpu_share', 'nan')),
            'topics': per_topic}


def step_metrics(bag, experiment, controller, tracking_error) -> list:
    """Per step (a move and its rest): label, final error (the largest |error| of its joints in
    ``tracking_error``, deg), the rest's oscillation, peak speed and overshoot, the pair's co-contraction
    and, for the deciding modes, the share of the paper's role per muscle."""
    settings = experiment.analysis
    steps = [{'label': label} for label in experiment.step_labels()]
    if bag.has('/ground_truth/joint_states'):
        truth = bag['/ground_truth/joint_states']
        swings = rest_oscillation(truth.t, truth.names, truth.fields['position'], experiment)
        motion = step_motion(truth.t, truth.names, truth.fields['position'], experiment)
        for step, error, swing, moved in zip(steps, tracking_error, swings, motion):
            step['peak_speed_deg_s'] = moved['peak_speed_deg_s']
            step['overshoot_deg'] = moved['overshoot_deg']
            step['moving_joint'] = moved['joint']
            finals = [abs(v) for v in error['error_deg'].values() if v is not None]
            step['final_error_deg'] = max(finals) if finals else None
            step['rest_peak_to_peak_deg'] = swing['peak_to_peak_deg']
    if bag.has('/muscle_states') and settings.get('antagonist_pair'):
        states = bag['/muscle_states']
        for step, co in zip(steps, move_cocontraction(states.t, states.fields['tension'], states.names,
                                                      settings['antagonist_pair'], experiment)):
            step['cocontraction_kgf'] = co
    if controller in ROLE_MODES and bag.has('/muscle_stiffness'):
        stiffness = bag['/muscle_stiffness']
        roles = move_roles(stiffness.t, stiffness.names, stiffness.fields['s'], experiment,
                           float(settings.get('role_check_margin', 0.1)))
        for step, entry in zip(steps, roles):
            step['role_share'] = entry['share']
    return steps


@functools.lru_cache(maxsize=None)
def _load_cell_limit_kgf(robot_model: str):
    """The load cell's saturation (kgf) of a robot model, or None if the model is unknown. Read once per
    model, not per bag and figure."""
    try:
        return load_description(robot_model).module.load_cell_limit / KGF
    except (ValueError, OSError):
        return None


def common_range_peaks(runs: dict, joint: str) -> dict:
    """Peak tension per controller over the range of ``joint`` that every controller reached.

    A controller that stalls half-way never meets the tensions of the rest of the motion, so its whole-run
    peak is not comparable with that of one that goes all the way; within the common range it is.
    ``runs``: controller -> (truth_t (s), joint angle (rad) at truth_t, states_t (s), muscle names, tension
    (N), an (n, muscles) array). The range is [largest minimum, smallest maximum] of the ground-truth angle;
    a muscle-state sample counts while the angle (interpolated to its time) is inside it."""
    angles = [run[1] for run in runs.values()]
    low, high = max(float(np.min(a)) for a in angles), min(float(np.max(a)) for a in angles)
    peaks = {}
    for controller, (truth_t, angle, states_t, names, tension) in runs.items():
        at_states = np.interp(states_t, truth_t, angle)
        inside = np.flatnonzero((at_states >= low) & (at_states <= high))
        if low > high or len(inside) == 0:
            peaks[controller] = None
            continue
        row, column = np.unravel_index(np.argmax(tension[inside]), (len(inside), tension.shape[1]))
        peaks[controller] = {'kgf': float(tension[inside[row], column] / KGF), 'muscle': names[column],
                             'time': float(states_t[inside[row]])}
    return {'joint': joint, 'range_deg': [math.degrees(low), math.degrees(high)], 'peaks': peaks}


def analyze_experiment(experiment, bags: dict) -> dict:
    """``bags``: controller -> Bag. Returns the summary (JSON-ready); with ``analysis.common_range_joint``
    and two or more bags, also the peaks over that joint's common range (``common_range_peaks``)."""
    summary = {'experiment': experiment.name, 'robot_model': experiment.robot_model,
               'duration': experiment.duration, 'sim_parameters': dict(experiment.sim_parameters),
               'controller_parameters': dict(experiment.controller_parameters),
               'ground_truth_estimate': experiment.ground_truth_estimate,
               'antagonist_pair': experiment.analysis.get('antagonist_pair'),
               'controllers': {c: analyze_bag(b, experiment, c) for c, b in bags.items()}}
    if experiment.analysis.get('paper_peak_kgf'):
        summary['paper_peak_kgf'] = dict(experiment.analysis['paper_peak_kgf'])
    joint = experiment.analysis.get('common_range_joint')
    if not joint:
        return summary
    runs = {c: (b['/ground_truth/joint_states'].t, b['/ground_truth/joint_states'].column('position', joint),
                b['/muscle_states'].t, b['/muscle_states'].names, b['/muscle_states'].fields['tension'])
            for c, b in bags.items() if b.has('/ground_truth/joint_states') and b.has('/muscle_states')}
    if len(runs) >= 2:
        summary['common_range'] = common_range_peaks(runs, joint)
    return summary
