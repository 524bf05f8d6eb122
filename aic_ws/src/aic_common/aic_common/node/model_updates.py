"""The hot swap of the muscle-length model (issue 17). Pure Python, no rclpy.

The nodes that use the muscle polynomials (the EKF: lengths, Jacobian and Hessians at the estimate; the
antagonist inhibition: the Jacobian at the estimate and, with a learned model, the target lengths it sends the
MSC) start from ``polynomial_file`` (``RobotNode.muscle_polynomial``). With the learner running, its decisions
arrive on ``/muscle_model`` (aic_interfaces/MuscleModel, one per decision slot, every
``model_update_period`` s of sim time), each stamped with the tick from which it applies; the
``ModelSchedule`` here says which model is in force at a tick:

- the newest decision whose stamp is at or before the tick; the swap happens between two ticks, never inside
  one;
- in lockstep a tick at or after a slot's stamp waits until that slot's decision is in (``blocks``), so every
  node swaps at the same tick in every run: bit-identical. The learner is then part of the loop like every
  other node;
- in real time nothing waits: a decision applies from the first tick processed after it arrived (and not
  before its stamp); a learner that dies leaves the model in force, its last good one.

A decision is refused (counted and logged by the node, the model in force kept) unless it names the
description's muscles with the start polynomial's number of coefficients each, every number is finite, the
compliances are >= 0, and the model's lengths are in (0, ``max_length``] at ``CHECK_POSTURES`` seeded postures
of the joint ranges: a model that gives non-finite or out-of-range lengths never reaches a controller.
"""

import numpy as np

MODEL_TOPIC = '/muscle_model'
VISION_TOPIC = '/vision/joint_states'
"""The camera's joint angles the learner learns from (the sim's stand-in, or a real tracker)."""
CHECK_POSTURES = 64
"""Seeded postures of the joint ranges at which a received model's lengths are checked."""


def fill_model_message(msg, model, version: int, stamp_ns: int, report: str = '') -> None:
    """Write ``model`` (a MusclePolynomialModel) into an aic_interfaces/MuscleModel message."""
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp_ns), 1_000_000_000)
    msg.version = int(version)
    msg.muscle_name = list(model.muscle_names)
    coefficients = [m.coefficients for m in model._muscles]
    msg.term_count = [len(c) for c in coefficients]
    msg.coefficients = np.concatenate(coefficients).tolist()
    msg.stretch_compliance = model.stretch_compliance().tolist()
    msg.report = report


def model_from_message(start, msg, version: int):
    """(the model of ``msg`` built on ``start``'s muscles and monomials, None) or (None, the reason)."""
    if list(msg.muscle_name) != list(start.muscle_names):
        return None, f'muscle_name {list(msg.muscle_name)[:3]}... is not the description\'s muscles in order'
    expected = [len(m.coefficients) for m in start._muscles]
    if list(msg.term_count) != expected:
        return None, 'term_count differs from the start polynomial\'s monomials (another polynomial_file?)'
    coefficients = np.asarray(msg.coefficients, dtype=float)
    compliance = np.asarray(msg.stretch_compliance, dtype=float)
    if len(coefficients) != sum(expected) or len(compliance) != len(expected):
        return None, f'{len(coefficients)} coefficients and {len(compliance)} compliances do not fit the muscles'
    if not (np.all(np.isfinite(coefficients)) and np.all(np.isfinite(compliance))):
        return None, 'non-finite coefficient or compliance'
    if np.any(compliance < 0.0):
        return None, 'negative stretch compliance'
    split = np.split(coefficients, np.cumsum(expected)[:-1])
    learned = {'version': int(version), 'stretch_compliance': compliance.tolist()}
    return start.with_coefficients(split, learned), None


class ModelSchedule:
    """Which muscle model is in force at a tick. ``start``: the node's MusclePolynomialModel;
    ``update_period`` (s): the learner's decision period, 0 = no learner; ``lower``/``upper``: the joint
    range (rad) of the range check; ``max_length`` (m)."""

    def __init__(self, start, update_period: float, lockstep: bool, lower, upper, max_length: float):
        self.current = start
        self.version = 0
        self.period_ns = int(round(update_period * 1e9))
        self.lockstep = bool(lockstep)
        self.max_length = float(max_length)
        # Every received model shares the start's monomials: their values at the check postures are computed
        # once (20 ms per received arm model before, most of what a swap cost the EKF and the AIC).
        self._check_basis = start.batch_basis(
            np.random.default_rng(0).uniform(lower, upper, size=(CHECK_POSTURES, len(lower))))
        self._decisions = []            # (stamp_ns, version, model), stamp order, not yet in force
        self.newest_stamp_ns = 0        # stamp of the newest decision received (0: none)
        self.swaps = 0
        """Models put in force so far."""

    def receive(self, msg, stamp_ns: int):
        """Take a decision; returns the reason it was refused, or None."""
        if stamp_ns <= self.newest_stamp_ns:
            return None if stamp_ns == self.newest_stamp_ns else \
                f'decision stamp {stamp_ns} ns before the newest received ({self.newest_stamp_ns} ns)'
        known = self._decisions[-1][1] if self._decisions else self.version
        model = None
        if msg.version != known:
            model, error = model_from_message(self.current, msg, msg.version)
            if error is None:
                lengths = model.lengths_from_basis(self._check_basis)
                if not np.all(np.isfinite(lengths)) or lengths.min() <= 0.0 or lengths.max() > self.max_length:
                    error = (f'lengths {np.nanmin(lengths):.3f}..{np.nanmax(lengths):.3f} m outside '
                             f'(0, {self.max_length}] m or non-finite')
            if error:
                # The slot is decided all the same (lockstep must not wait for it): the model in force stays.
                self._decisions.append((stamp_ns, known, None))
                self.newest_stamp_ns = stamp_ns
                return f'version {msg.version} refused: {error}'
        self._decisions.append((stamp_ns, msg.version, model))
        self.newest_stamp_ns = stamp_ns
        return None

    def blocks(self, stamp_ns: int) -> bool:
        """Lockstep with a learner: whether the decision of the newest slot at or before ``stamp_ns`` is still
        missing (the tick must wait for it)."""
        if not self.lockstep or self.period_ns <= 0:
            return False
        slot_stamp = (stamp_ns // self.period_ns) * self.period_ns
        return slot_stamp > 0 and self.newest_stamp_ns < slot_stamp

    def model_at(self, stamp_ns: int):
        """The model in force at the tick of ``stamp_ns`` (call in tick order): every decision at or before it
        is applied first."""
        while self._decisions and self._decisions[0][0] <= stamp_ns:
            _, version, model = self._decisions.pop(0)
            if model is not None and version != self.version:
                self.current, self.version = model, version
                self.swaps += 1
        return self.current
