"""A synthetic bag of the elbow experiment written without rclpy (CDR encoded from the stored schema),
with known tensions, angles and s, so the analysis can be checked with numbers."""

import math

from cdr_encoders import Encoders

from aic_bags.writer import McapBagWriter
from aic_common.constants import KGF
from aic_tools.topics import TOPIC_TYPES

MUSCLES = ['triceps_brachii', 'brachialis', 'biceps_brachii']
TICK = 0.02
REST_OFFSET_DEG = [0.5, -1.0, 1.5]
"""Ground truth minus target during the rest of each step (deg)."""


def _stamp(t):
    ns = round(t * 1e9)
    return {'sec': ns // 1_000_000_000, 'nanosec': ns % 1_000_000_000}


def truth_angle(experiment, t):
    """The synthetic ground truth (rad): the target, plus a known offset while resting."""
    angle = experiment.target_at([t])['elbow_pitch'][0]
    if math.isnan(angle):
        angle = 0.0
    for k, phase in enumerate(experiment.phases()):
        if phase.move_end <= t < phase.rest_end + 1e-9:
            angle += math.radians(REST_OFFSET_DEG[k])
    return angle


def tensions_kgf(t):
    """triceps 10 kgf with a 35 kgf spike in [5.0, 5.5) s; brachialis 5; biceps 8."""
    return [35.0 if 5.0 <= t < 5.5 - 1e-9 else 10.0, 5.0, 8.0]


def write_synthetic_bag(path, experiment, wrong_triceps_sign_ticks=0, metadata=None):
    """Write the bag; with ``wrong_triceps_sign_ticks`` > 0, that many moving ticks of the first move give
    triceps s < 0 (a role violation); ``metadata``: name -> record, written as the recorder writes its own."""
    enc = Encoders()
    bag = McapBagWriter(path)
    for topic in ['/muscle_states', '/ground_truth/joint_states', '/muscle_stiffness', '/target_posture',
                  '/clock']:
        bag.add_topic(topic, TOPIC_TYPES[topic])
    log_ns = 1_000_000_000
    for target in experiment.targets():
        msg = {'header': {'stamp': _stamp(target.stamp), 'frame_id': ''}, 'name': list(target.positions),
               'position': list(target.positions.values()), 'velocity': [], 'effort': []}
        bag.write('/target_posture', enc.encode(TOPIC_TYPES['/target_posture'], msg), log_ns)
    first = experiment.phases()[0]
    wrong = 0
    n = int(round(experiment.duration / TICK))
    for k in range(n + 1):
        t = k * TICK
        log_ns += 1000
        stamp = _stamp(t)
        for _repeat in range(2 if k == 0 else 1):  # the sim re-sends tick 0 at start-up
            bag.write('/muscle_states', enc.encode(TOPIC_TYPES['/muscle_states'], {
                'header': {'stamp': stamp, 'frame_id': ''}, 'name': MUSCLES,
                'length': [0.1, 0.1, 0.1], 'velocity': [0.0] * 3,
                'tension': [v * KGF for v in tensions_kgf(t)], 'temperature': [25.0] * 3,
                'current': [0.0] * 3}), log_ns)
        bag.write('/ground_truth/joint_states', enc.encode(TOPIC_TYPES['/ground_truth/joint_states'], {
            'header': {'stamp': stamp, 'frame_id': ''}, 'name': ['elbow_pitch'],
            'position': [truth_angle(experiment, t)], 'velocity': [0.0], 'effort': []}), log_ns)
        s = [0.015, -0.01, -0.02]
        if wrong < wrong_triceps_sign_ticks and first.move_start + 0.5 <= t < first.move_end:
            s[0] = -0.001
            wrong += 1
        bag.write('/muscle_stiffness', enc.encode(TOPIC_TYPES['/muscle_stiffness'], {
            'header': {'stamp': stamp, 'frame_id': ''}, 'name': MUSCLES, 'stiffness': [1000.0] * 3,
            'target_length': [0.1] * 3, 's': s}), log_ns)
        bag.write('/clock', enc.encode(TOPIC_TYPES['/clock'], {'clock': stamp}), log_ns)
    for name, record in (metadata or {}).items():
        bag.add_metadata(name, record)
    bag.close()
    return wrong
