"""Target postures: validation, merging and the stamp schedule. No rclpy.

A target posture is a sensor_msgs/JointState-like pair of lists (name, position in rad). A target is
*rejected* as a whole, with a reason, when a name is unknown or repeated, the lists differ in length, a
value is NaN/inf or an angle lies outside the joint range. Rejected, not clamped: a clamped target would be
a posture nobody asked for, and the operator should learn that the request was wrong. Joints a target
does not name keep their previous target (initially the description's calibration posture).

Stamp rule (docs/architecture.md): a target with header.stamp zero applies as soon as it is usable (at the
next tick); a non-zero stamp is the sim time from which it applies. Partial targets merge onto the
previously *received* target, in receipt order, so a target's full posture is known when it arrives (the
antagonist inhibition node asks the geometric model for its lengths right away); experiment files therefore
send their targets in time order, and a non-zero stamp before the newest non-zero stamp received is rejected
(out of order). A stamp equal to it passes (the newer target replaces the older at that time).
"""

import numpy as np

from aic_common.checks.validation import check_posture, check_stamp_order

APPLY_NOW = -1
"""``apply_ns`` of a zero-stamped target: applies at the first tick after it became usable."""


def validate_posture(description, names, positions) -> str:
    """Return why the posture is refused, or None when it is acceptable (``check_posture``: known, unique
    names, one finite angle per name inside the joint range)."""
    return check_posture(names, positions, description.joint_names, description.joint_lower,
                         description.joint_upper)


def merge_posture(description, previous, names, positions):
    """(full posture vector in joint order, error). On error the previous vector is returned unchanged."""
    previous = np.asarray(previous, dtype=float)
    error = validate_posture(description, names, positions)
    if error:
        return previous.copy(), error
    merged = previous.copy()
    index = description.joint_index()
    for name, value in zip(names, positions):
        merged[index[name]] = float(value)
    return merged, None


class PendingTarget:
    """A received, valid target: its full posture (rad, joint order), when it applies, and the data it needs
    before it can be used (``ready``; the AIC node waits for the geometric model's target lengths)."""

    def __init__(self, seq, apply_ns, posture, ready=True, data=None):
        self.seq = seq
        self.apply_ns = apply_ns
        self.posture = posture
        self.ready = ready
        self.data = data


class TargetSchedule:
    """Received targets in receipt order and the active one.

    ``receive(names, positions, stamp_ns)`` validates and merges (onto the last received target) and
    returns (PendingTarget or None, error). ``blocks(tick_ns)`` tells whether a tick must wait: a target
    with a non-zero stamp <= tick_ns is not ready yet (determinism rule). ``activate(tick_ns)`` makes the
    newest-received ready target whose time has come active (older received due ones are dropped) and
    returns the active target (None before the first).
    """

    def __init__(self, description):
        self.description = description
        self.last_received = description.calibration_vector()
        self.pending = []
        self.active = None
        self.newest_stamp_ns = None
        """The newest non-zero target stamp (ns) received, None before the first."""
        self._seq = 0

    def receive(self, names, positions, stamp_ns: int, ready=True, data=None):
        error = self.check_stamp(stamp_ns)
        if error:
            return None, error
        posture, error = merge_posture(self.description, self.last_received, names, positions)
        if error:
            return None, error
        self.last_received = posture
        apply_ns = APPLY_NOW if stamp_ns == 0 else int(stamp_ns)
        if apply_ns != APPLY_NOW:
            self.newest_stamp_ns = max(self.newest_stamp_ns or 0, apply_ns)
        target = PendingTarget(self._seq, apply_ns, posture, ready, data)
        self._seq += 1
        self.pending.append(target)
        return target, None

    def check_stamp(self, stamp_ns: int) -> str:
        """Why a target stamp (ns) is refused, or None. Zero ("now") always passes; a non-zero stamp must
        not be before the newest non-zero stamp received: partial targets merge in receipt order, so a
        target sent out of time order would apply a posture merged from a future target."""
        if stamp_ns < 0:
            return f'negative stamp {stamp_ns} ns'
        if stamp_ns == 0:
            return None
        error = check_stamp_order(stamp_ns, self.newest_stamp_ns, stale_after=None)
        return f'target {error}: targets must be sent in time order' if error else None

    def drop(self, target) -> None:
        """Forget a pending target (its data could not be obtained)."""
        if target in self.pending:
            self.pending.remove(target)

    def blocks(self, tick_ns: int) -> bool:
        return any(not t.ready and t.apply_ns != APPLY_NOW and t.apply_ns <= tick_ns for t in self.pending)

    def activate(self, tick_ns: int):
        due = [i for i, t in enumerate(self.pending) if t.ready and t.apply_ns <= tick_ns]
        if due:
            newest = due[-1]
            self.active = self.pending[newest]
            # due targets received before the one now active are superseded by it; future ones stay
            self.pending = [t for i, t in enumerate(self.pending)
                            if i > newest or (i < newest and t.apply_ns > tick_ns)]
        return self.active
