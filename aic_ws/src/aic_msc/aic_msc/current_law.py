"""Motor current controller: target wire tension -> motor current, per muscle module. No rclpy.

    i = i_ff + kp e + I + kv v + kw min(0, v + v_wind),
    i_ff = T_ref / tension_per_current,   e = T_ref - T_measured,
    I(k) = I(k-1) + ki e dt                                              (anti-windup rules below),
    i clamped to [-current_limit, current_limit].

- Feed-forward: the current that holds T_ref statically through gear and pulley
  (``ModuleSpec.tension_per_current()``, N/A = torque constant * gear ratio * gear efficiency / pulley
  radius). Alone it already gives the right tension if the model of the module is right.
- PI on the load cell tension (kp in A/N, ki in A/(N s)) corrects what the feed-forward gets wrong (gear
  efficiency, friction) and stiffens the tension loop against motion of the joint side.
- Velocity damping (kv in A/(m/s), v = muscle velocity, m/s, positive when the wire is paid out): the
  reflected module inertia (rotor_inertia (gear/pulley_radius)^2, ~28 kg in wire coordinates) on the wire
  spring (~8e4 N/m) is an 8.5 Hz mode with only the wire's own damping; kv adds damping to it. It opposes
  the motor's motion: winding in (v < 0) lowers the current, being pulled out raises it. It acts on the
  joint as a small extra viscosity (kv * tension_per_current, N s/m, per muscle).
- Winding speed limit (kw in A/(m/s), v_wind in m/s): a slack wire reads 0 N, so the PI winds it in ever
  faster until it goes taut, and the reflected inertia then hits the wire spring: the peak tension of that
  snap is about v sqrt(k M) (0.27 m/s on the elbow's 1.2e5 N/m wire gives ~50 kgf, the load cell's limit).
  Winding in faster than v_wind is braked with kw, so taking up slack ends in a snap of about
  v_wind sqrt(k M) (0.1 m/s: ~18 kgf). Paying out is not limited: a muscle stretched by the joint must
  follow. Real-time control makes slack likely: a tension spike answered one or two ticks late pays out
  wire that the next ticks must take up.
- Reference shaping: T_ref is the target tension through a first-order low-pass of time constant
  ``target_time_constant`` (s). A step of the feed-forward would kick the underdamped mode and overshoot by
  ~40 %; the shaped reference (15 ms) keeps the overshoot of a 20 N -> 200 N step near 1 % and still settles
  within ~30 ms (see test_current_law.py's closed-loop simulation). 0 disables it.

Anti-windup: (1) while the output is clamped at the current limit, the integral does not grow in the
direction that pushes further into the limit; (2) while the load cell reads at (or above) its saturation
limit, the integral does not grow upwards: a saturated reading says only "at least this much", so a
positive error may be false.

Time: dt is the difference of the stamps (sim time, s) of consecutive ticks. The first tick (and any tick
with dt <= 0) has no integration; the reference filter starts at the measured tension (bumpless: a
controller started, or restarted, while the wires carry load ramps to its first target like to any other).
"""

from dataclasses import dataclass

import numpy as np

DEFAULT_KP = 0.03
"""A/N: the tension loop gain kp * tension_per_current is ~3 (dimensionless)."""
DEFAULT_KI = 0.1
"""A/(N s): integral time kp/ki = 0.3 s, slow next to the 30 ms tension response; it only removes the
feed-forward's model error."""
DEFAULT_KV = 3.0
"""A/(m/s): ~300 N s/m of damping in wire coordinates (~0.1 N m s/rad at a 2 cm moment arm)."""
DEFAULT_TARGET_TIME_CONSTANT = 0.015
"""s: time constant of the reference shaping."""
DEFAULT_MAX_WINDING_SPEED = 0.1
"""m/s: winding-in speed above which the speed limit brakes (~3 rad/s of elbow at a 3 cm moment arm)."""
FALLBACK_KP = 0.0
"""A/N: the proportional gain while the node holds T_bias on its own (stale targets). The delayed
proportional term is what makes the tension loop unstable when it is sampled slowly: against a locked
joint (a limp forearm on its stop) the default kp limit-cycles between slack and 16-27 kgf at 250 Hz with
2 ticks of delay and at 150 Hz with 1 (test_current_law's closed-loop model; seen in the fault runs, where
the sim fell to 146 ticks/s). Feed-forward, integral and damping alone are stable in that model from 500 Hz
down to 50 Hz with up to 4 ticks of delay. A fallback must be: the tension source may have stopped because
the computer is overloaded."""
DEFAULT_KW = 10.0
"""A/(m/s): braking gain of the speed limit, ~1000 N s/m in wire coordinates: a 28 ms time constant on the
28 kg reflected inertia, slow enough next to one or two ticks of delay."""


@dataclass
class CurrentGains:
    """Gains of the current law. Units: kp A/N, ki A/(N s), kv and kw A/(m/s), max_winding_speed m/s,
    target_time_constant s, current_limit A, tension_per_current N/A, load_cell_limit N."""

    tension_per_current: float
    current_limit: float
    load_cell_limit: float
    kp: float = DEFAULT_KP
    ki: float = DEFAULT_KI
    kv: float = DEFAULT_KV
    target_time_constant: float = DEFAULT_TARGET_TIME_CONSTANT
    kw: float = DEFAULT_KW
    max_winding_speed: float = DEFAULT_MAX_WINDING_SPEED


def feedforward_current(target_tension, tension_per_current: float) -> np.ndarray:
    """Static current (A) that holds the target tension (N) through gear and pulley."""
    return np.asarray(target_tension, dtype=float) / tension_per_current


class CurrentController:
    """PI + feed-forward tension controller of ``n`` muscle modules (vectorised over muscles)."""

    def __init__(self, n: int, gains: CurrentGains):
        self.n = n
        self.gains = gains
        self.integral = np.zeros(n)
        """Integral term (A) per muscle."""
        self.reference = None
        """Shaped target tension (N) per muscle; None before the first tick, which sets it to the measured one."""
        self.last_time = None
        """Time (s) of the last tick."""

    def reset(self) -> None:
        self.integral = np.zeros(self.n)
        self.reference = None
        self.last_time = None

    def update(self, time: float, target_tension, measured_tension, velocity=None, kp=None) -> np.ndarray:
        """One tick at ``time`` (s, sim time). target_tension, measured_tension in N, velocity (m/s, muscle
        length rate) or None for no damping; ``kp`` (A/N) replaces the gains' proportional gain for this
        tick (the integral carries over: switching is bumpless). Returns the current command (A) per
        muscle."""
        g = self.gains
        kp = g.kp if kp is None else kp
        target = np.asarray(target_tension, dtype=float)
        measured = np.asarray(measured_tension, dtype=float)
        dt = None if self.last_time is None else time - self.last_time
        if dt is not None and dt <= 0.0:
            dt = None
        if g.target_time_constant <= 0.0:
            self.reference = target.copy()
        elif self.reference is None:
            # Bumpless start: shape the first target from the tension the wires hold now. A controller
            # restarted under load that stepped straight to its target snapped the biceps to the limiter.
            self.reference = np.clip(measured, 0.0, g.load_cell_limit)
        elif dt is not None:
            # Exact discretisation of the first-order low-pass for this dt.
            alpha = 1.0 - np.exp(-dt / g.target_time_constant)
            self.reference = self.reference + alpha * (target - self.reference)
        error = self.reference - measured
        proportional = feedforward_current(self.reference, g.tension_per_current) + kp * error
        if velocity is not None:
            velocity = np.asarray(velocity, dtype=float)
            proportional = (proportional + g.kv * velocity
                            + g.kw * np.minimum(0.0, velocity + g.max_winding_speed))
        if dt is not None and g.ki > 0.0:
            step = g.ki * error * dt
            unclamped = proportional + self.integral + step
            into_upper = (unclamped >= g.current_limit) & (step > 0.0)
            into_lower = (unclamped <= -g.current_limit) & (step < 0.0)
            saturated_cell = (measured >= g.load_cell_limit) & (step > 0.0)
            hold = into_upper | into_lower | saturated_cell
            self.integral = np.where(hold, self.integral, self.integral + step)
        self.last_time = time
        return np.clip(proportional + self.integral, -g.current_limit, g.current_limit)
