"""What a fault scenario measured, from the time series the fault runner received. No rclpy.

Times are wall-clock seconds of the runner (real-time runs: the sim steps on the wall clock, so they are
also sim seconds up to the delivery delay). Tensions in N, angles in rad."""

from dataclasses import dataclass

import numpy as np

from aic_common.constants import KGF


@dataclass
class Series:
    """Samples of one topic as received: ``t`` (n,) wall time (s) and ``values`` (n, m)."""

    t: np.ndarray
    values: np.ndarray

    @classmethod
    def from_samples(cls, samples, width: int) -> 'Series':
        if not samples:
            return cls(np.zeros(0), np.zeros((0, width)))
        t, values = zip(*samples)
        return cls(np.asarray(t, dtype=float), np.asarray(values, dtype=float).reshape(len(t), width))

    def between(self, start: float, end: float) -> 'Series':
        keep = (self.t >= start) & (self.t < end)
        return Series(self.t[keep], self.values[keep])


def first_time(t, condition, after: float):
    """The first time >= ``after`` at which ``condition`` (bool array aligned with ``t``) holds, else None."""
    hits = np.flatnonzero((np.asarray(t) >= after) & np.asarray(condition, dtype=bool))
    return float(t[hits[0]]) if hits.size else None


def outage_metrics(states_tension: Series, states_status: Series, kill_time: float, restart_time: float,
                   safe_tension: float, safe_tolerance: float, safe_hold_flag: int,
                   states_sim_time: Series = None) -> dict:
    """What the modules did between the kill and the restart: the rate at which the states arrived
    (``sim_rate_hz``, what the observer got) and, from ``states_sim_time`` (each state's stamp, s), the sim
    time the sim itself advanced per second of wall time between the first and the last state received in
    the outage (``sim_speed``: 1 in real time; low when the sim stalled, whatever the observer missed);
    when every module first
    read the safe tension (within ``safe_tolerance`` N: the fallback's reaction time); the mean tension per
    module over the last 0.5 s of the outage (where they stayed); the peak tension (a limp joint hitting its
    stop included); whether the driver reported its own safe hold (``safe_hold_flag`` in every module)."""
    during = states_tension.between(kill_time, restart_time)
    status = states_status.between(kill_time, restart_time)
    duration = restart_time - kill_time
    at_safe = np.all(np.abs(during.values - safe_tension) <= safe_tolerance, axis=1) if len(during.t) else []
    reached = first_time(during.t, at_safe, kill_time)
    last = during.between(restart_time - 0.5, restart_time)
    driver_hold = (bool(len(status.t)) and status.values.shape[1] > 0
                   and bool(np.any(np.all(status.values.astype(int) & safe_hold_flag, axis=1))))
    return {
        'sim_rate_hz': len(during.t) / duration if duration > 0 else 0.0,
        'safe_tension_after_s': None if reached is None else reached - kill_time,
        'tension_end_of_outage_kgf': (last.values.mean(axis=0) / KGF).round(2).tolist() if len(last.t) else None,
        'peak_tension_kgf': float(during.values.max() / KGF) if len(during.t) else None,
        'driver_safe_hold': driver_hold,
        'sim_speed': sim_speed(states_sim_time, kill_time, restart_time),
    }


def sim_speed(states_sim_time: Series, start: float, end: float):
    """Sim seconds per wall second between the first and the last sample of (wall time, sim time) in
    [start, end]; None with fewer than two samples or none given."""
    if states_sim_time is None:
        return None
    during = states_sim_time.between(start, end)
    if len(during.t) < 2 or during.t[-1] <= during.t[0]:
        return None
    return float((during.values[-1, 0] - during.values[0, 0]) / (during.t[-1] - during.t[0]))


def recovery_metrics(output_times, joint_angle: Series, restart_time: float, target_angle: float,
                     tolerance: float) -> dict:
    """After the restart: when the restarted node's output came back, when the joint first came within
    ``tolerance`` rad of the target, and the joint's last angle (rad)."""
    output_times = np.asarray(output_times, dtype=float)
    back = output_times[output_times >= restart_time]
    after = joint_angle.between(restart_time, np.inf)
    near = np.abs(after.values[:, 0] - target_angle) <= tolerance if len(after.t) else []
    posture = first_time(after.t, near, restart_time)
    return {
        'output_back_s': float(back[0] - restart_time) if back.size else None,
        'posture_back_s': None if posture is None else posture - restart_time,
        'final_angle': float(after.values[-1, 0]) if len(after.t) else None,
    }
