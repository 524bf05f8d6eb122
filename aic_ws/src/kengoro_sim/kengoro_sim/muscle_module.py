"""Kengoro's sensor-driver integrated muscle module, vectorised over N muscles. Plain numpy: no rclpy, no
MuJoCo; the caller supplies the wire path length and its rate each physics substep and applies the returned
tension to the skeleton.

One module: a brushless DC motor under current control (command clamped to +-max_current), a 29:1 gear
head with forward efficiency, and a pulley that winds a Dyneema wire. Everything is written in wire
coordinates (m of wire, N of wire force):

- ``x``: wire paid out by the pulley (m, motor side); ``v = dx/dt``.
- Wire: pull-only and elastic. Stiffness ``k = wire_axial_stiffness / rest_length`` (N/m), with the rest
  length the path length at calibration. Tension
  ``T = max(0, k (L - x) + c (dL/dt - v))`` while the wire is stretched (``L > x``), 0 when it is slack.
  ``L`` is the path length (the actual robot's wire route, MuJoCo's tendon length).
- Module inertia reflected to the wire: ``M = rotor_inertia (gear_ratio / pulley_radius)^2`` (kg), likewise
  the motor's viscous friction ``b = motor_viscous_friction (gear_ratio / pulley_radius)^2`` (N s/m). The
  wire damping is ``c = 2 wire_damping_ratio sqrt(k M)`` (N s/m), the damping ratio of the
  wire-spring / module-inertia mode.
- Module dynamics: ``M dv/dt = T - F_motor - b v`` with ``F_motor = current * tension_per_current`` (the
  static tension one ampere holds, gear efficiency included; back-driving uses the same factor, a
  simplification). Positive current winds the wire in.
- Integration per substep (semi-implicit Euler): the tension of the substep start (the one applied to the
  skeleton over the substep, so action equals reaction), ``v`` updated with the motor friction implicit,
  then ``x += dt v_new``. With the elbow numbers (M = 28 kg, k = 1.2e5 N/m, c = 1.1e3 N s/m) the wire mode
  is 66 rad/s, so ``omega dt = 0.033`` and ``c dt / M = 0.02`` at dt = 0.5 ms: far inside the stability
  limit (omega dt < 2); test_muscle_module checks that a disturbed module settles.

Sensors (``sample_sensors``):

- Encoder length: ``x`` quantised to ``encoder_resolution``, calibrated so that at calibration it equals the
  geometric model's muscle length: ``l_geo_cal + round((x - x_cal) / resolution) * resolution``. It does not
  see the wire's stretch (it reads the pulley, not the wire).
- Velocity: ``v`` (m/s).
- Load cell: ``clip(T + N(0, load_cell_noise), 0, load_cell_limit)``: the tension measurement unit saturates
  at its rated load (55 kgf = 539.3 N on Kengoro). The noise is drawn from a seeded generator.
- Temperature: first-order thermal model ``tau dTheta/dt = P R_th - (Theta - Theta_ambient)`` with Joule
  heating ``P = current^2 winding_resistance`` (W), ``R_th = thermal_resistance`` (K/W) and
  ``tau = thermal_time_constant`` (s); integrated exactly per substep. The steady rise is
  ``(T / tension_per_current)^2 winding_resistance thermal_resistance``, quadratic in the held tension: with
  the elbow module (98.6 N/A, 1 ohm, 2 K/W, 300 s) it is 2.0 K at 10 kgf, 7.9 K at 20 kgf (only after many
  minutes: 2.6 K after 120 s), 17.8 K at 30 kgf, 31.7 K at 40 kgf and 60 K at 55 kgf. So there is no
  meaningful rise below about 30 kgf sustained and a clear rise above it, as the paper observes
  ("the temperature starts to rise when the muscle tension is more than about 30 kgf").
- Current: the current applied to the motor (A), after clamping.

Driver protection (firmware, every physics substep, on the module's own noisy load-cell reading and
temperature; it acts on every current, commanded or the firmware's own):

- Tension limiting: the current is cut to
  ``(tension_limit - limiter_gain (T_measured - tension_limit)) / tension_per_current``, which only bites
  near ``tension_limit`` (N, 50 kgf by default, under the load cell's 55 kgf saturation so that the limiter
  reads the true tension; far below it the cut is above any current a command asks for there). Statically
  the wire then holds ``tension_limit``; when the joint side stretches the wire further, the motor yields
  and pays out wire instead of the wire tearing.
- Over-temperature derating: the current limit falls linearly from ``max_current`` at
  ``derating_start_temperature`` to the safe-hold current (``hold_tension / tension_per_current``) at
  ``derating_end_temperature`` and stays there: a hot module keeps its wire taut at the bias tension but
  can no longer heat itself further.
- ``status`` (per muscle, a bitmask of ``STATUS_SAFE_HOLD``, ``STATUS_TENSION_LIMITED``,
  ``STATUS_DERATED``, the values of aic_interfaces/MuscleState): what the module did during the substeps
  since the previous ``sample_sensors``.

Safe hold: before the first command arrives, a module's own firmware holds a given tension with a PI loop
on its own load-cell reading (feed-forward ``T_hold / tension_per_current`` plus proportional and integral
terms on the tension error), run every physics substep. The loop's gains are dimensionless loop gain and
1/s. Against a fixed path, proportional gain g scales the wire mode's stiffness and damping by (1 + g), so
its damping ratio grows by sqrt(1 + g) (the default g = 1: 0.3 -> 0.42): the loop is as stable as the open
module. The elbow's wire mode coupled to the forearm is faster than the module's alone (reduced mass) but
still far below 1/dt. Like the motor current controller (aic_msc current_law, same default gains), the
loop damps the wire speed (``hold_damping``, 3 A/(m/s)) and brakes winding in faster than 0.1 m/s
(``hold_winding_brake``, 10 A/(m/s)): without them a limp elbow dragging the modules' 28 kg of reflected
inertia swung between its stops with 0-55 kgf snaps. A module entering safe hold under load does not drop to
``T_hold`` at once: its reference starts at the tension the wire has and moves to ``T_hold`` at
``hold_ramp_rate`` (N/s). A step from 300 N to 20 N let the motor pay out so fast that the wires went slack
and then snapped taut again at ~20 kgf; ramped at 1000 N/s they stay taut.
"""

import math

import numpy as np

from . import muscle_kernel
from .muscle_kernel import STATUS_DERATED, STATUS_SAFE_HOLD, STATUS_TENSION_LIMITED

_NO_CTRL = np.zeros(0)


class MuscleModules:
    """N muscle modules of the same ``spec`` (kengoro_description ModuleSpec). Arrays are in muscle order.

    ``rest_lengths``: wire path length (m) at calibration, which sets the wire stiffness.
    ``calibration_lengths``: the geometric model's muscle lengths (m) at the calibration posture, which the
    encoders read at calibration. ``seed``: seed of the load-cell noise.
    Call ``calibrate`` before the first ``substep``.
    """

    def __init__(self, spec, rest_lengths, calibration_lengths, seed: int = 0, hold_gain: float = 1.0,
                 hold_integral_gain: float = 20.0, limiter_gain: float = 1.0, hold_ramp_rate: float = 1000.0,
                 hold_damping: float = 3.0, hold_winding_brake: float = 10.0, hold_winding_speed: float = 0.1,
                 hold_integral_limit: float = 50.0):
        self.spec = spec
        self.rest_lengths = np.array(rest_lengths, dtype=float)
        self.calibration_lengths = np.array(calibration_lengths, dtype=float)
        n = self.rest_lengths.size
        if self.calibration_lengths.size != n:
            raise ValueError('rest_lengths and calibration_lengths differ in size')
        if np.any(self.rest_lengths <= 0.0):
            raise ValueError('rest lengths must be positive')
        self.n = n
        self.tension_per_current = spec.tension_per_current()
        """Static wire tension per ampere (N/A)."""
        transmission = spec.gear_ratio / spec.pulley_radius  # motor rad per m of wire
        self.reflected_mass = spec.rotor_inertia * transmission ** 2
        """Module inertia reflected to the wire (kg)."""
        self.reflected_friction = spec.motor_viscous_friction * transmission ** 2
        """Motor viscous friction reflected to the wire (N s/m)."""
        # The per-muscle state and constants are rows of one array, the compiled substep's argument
        # (muscle_kernel); the attributes below are views of its rows.
        self._state = np.zeros((muscle_kernel.ROWS, n))
        self.wire_stiffness = self._row(muscle_kernel.WIRE_STIFFNESS, spec.wire_axial_stiffness / self.rest_lengths)
        """Wire stiffness k (N/m) per muscle."""
        self.wire_damping = self._row(muscle_kernel.WIRE_DAMPING, 2.0 * spec.wire_damping_ratio
                                      * np.sqrt(self.wire_stiffness * self.reflected_mass))
        """Wire damping c (N s/m) per muscle."""
        self.max_tension = spec.max_current * self.tension_per_current
        self.hold_gain = float(hold_gain)
        self.hold_integral_gain = float(hold_integral_gain)
        self.limiter_gain = float(limiter_gain)
        self.hold_ramp_rate = float(hold_ramp_rate)
        self.hold_damping = float(hold_damping)
        """A/(m/s): current per wire speed (positive paying out) in safe hold: damps the module inertia."""
        self.hold_winding_brake = float(hold_winding_brake)
        """A/(m/s): braking of winding in faster than ``hold_winding_speed`` (m/s) in safe hold."""
        self.hold_winding_speed = float(hold_winding_speed)
        self.hold_integral_limit = float(hold_integral_limit)
        """N: bound of the safe-hold integral (it only corrects the feed-forward's few percent)."""
        """N/s: rate at which the safe-hold reference moves from the tension at entry to ``hold_tension``."""
        """Dimensionless: the tension limiter's current cut per N over the limit, in units of 1/tension_per_current."""
        seeds = np.random.SeedSequence(int(seed)).spawn(2)
        # Two streams: the published load-cell noise does not depend on whether the firmware loop runs.
        self._sensor_rng = np.random.default_rng(seeds[0])
        self._firmware_rng = np.random.default_rng(seeds[1])

        self.paid_out = self._row(muscle_kernel.PAID_OUT)
        """Wire paid out by the pulley x (m)."""
        self.paid_out_rate = self._row(muscle_kernel.PAID_OUT_RATE)
        """dx/dt (m/s)."""
        self.temperature = self._row(muscle_kernel.TEMPERATURE, spec.ambient_temperature)
        """Module temperature (degC)."""
        self.applied_current = self._row(muscle_kernel.APPLIED_CURRENT)
        """Motor current (A) applied in the last substep (after clamping)."""
        self.commanded_current = self._row(muscle_kernel.COMMANDED_CURRENT)
        self.holding = np.ones(n, dtype=bool)
        """Per module: True while its firmware holds ``hold_tension`` (safe hold), False under current
        commands."""
        self.hold_tension = self._row(muscle_kernel.HOLD_TENSION)
        self.hold_reference = self._row(muscle_kernel.HOLD_REFERENCE)
        """Reference (N) of the safe-hold loop, ramping towards ``hold_tension``."""
        self.hold_integral = self._row(muscle_kernel.HOLD_INTEGRAL)
        self.tension = self._row(muscle_kernel.TENSION)
        """True wire tension (N) of the last substep."""
        self.safe_current = self._row(muscle_kernel.SAFE_CURRENT)
        """Current (A) of the safe-hold tension set at calibration: the floor of derating."""
        self._status = np.zeros(n, dtype=np.uint8)
        self._paid_out_calibration = np.zeros(n)
        self._exp_dt = None
        self._exp_factor = 1.0
        # Sensor readings of the last sample_sensors().
        self.encoder_length = self.calibration_lengths.copy()
        self.velocity_reading = np.zeros(n)
        self.load_cell = np.zeros(n)
        self.temperature_reading = self.temperature.copy()
        self.current_reading = np.zeros(n)
        self.status = np.zeros(n, dtype=np.uint8)
        """Per module, the STATUS_* flags of the substeps since the previous reading."""
        # Scratch buffers: the substep runs thousands of times a second.
        self._stretch = np.zeros(n)
        self._force = np.zeros(n)
        self._taut = np.zeros(n, dtype=bool)

    def _row(self, row: int, value=0.0) -> np.ndarray:
        self._state[row] = value
        return self._state[row]

    def _kernel_parameters(self, dt: float) -> np.ndarray:
        """The constants of the compiled substep (muscle_kernel.substep's ``params``), from the attributes of the
        moment (built at every substep: a caller may change a gain between substeps)."""
        spec = self.spec
        self._update_exp_factor(dt)
        return np.array([spec.load_cell_limit, spec.max_current, self.tension_per_current, self.reflected_mass,
                         self.reflected_friction, self.hold_ramp_rate, self.hold_integral_gain,
                         self.hold_integral_limit, self.hold_gain, self.hold_damping, self.hold_winding_brake,
                         self.hold_winding_speed, spec.derating_start_temperature, spec.derating_end_temperature,
                         spec.tension_limit, self.limiter_gain, spec.ambient_temperature,
                         spec.winding_resistance * spec.thermal_resistance, self._exp_factor])

    # --- set-up and commands ---------------------------------------------------------------------------
    def calibrate(self, path_lengths, path_rates, tension) -> None:
        """Pre-tension every wire to ``tension`` (N, scalar or per muscle) at the current path (the
        calibration posture), zero the encoders there, and hold that tension (safe hold). Temperature is
        reset to ambient."""
        path_lengths = np.asarray(path_lengths, dtype=float)
        tension = np.broadcast_to(np.asarray(tension, dtype=float), (self.n,)).copy()
        if np.any(tension < 0.0):
            raise ValueError('pre-tension must be >= 0')
        self.paid_out[:] = path_lengths - tension / self.wire_stiffness
        self.paid_out_rate[:] = np.asarray(path_rates, dtype=float)
        self._paid_out_calibration[:] = self.paid_out
        self.tension[:] = tension
        self.temperature[:] = self.spec.ambient_temperature
        self.hold(tension)
        self.hold_reference[:] = tension
        self.hold_integral[:] = 0.0
        self.applied_current[:] = tension / self.tension_per_current
        self.safe_current[:] = tension / self.tension_per_current
        self._status[:] = 0
        self.sample_sensors()

    def hold(self, tension, mask=None) -> None:
        """Safe hold: the firmware of the modules in ``mask`` (all if None) holds ``tension`` (N)."""
        mask = np.ones(self.n, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        tension = np.broadcast_to(np.asarray(tension, dtype=float), (self.n,))
        entering = mask & ~self.holding
        self.hold_integral[entering] = 0.0
        self.hold_reference[entering] = self.tension[entering]
        self.hold_tension[mask] = tension[mask]
        self.holding[mask] = True

    def command_currents(self, currents) -> None:
        """Current control of every module: ``currents`` (A, positive winds in), clamped to +-max_current."""
        currents = np.asarray(currents, dtype=float)
        if currents.shape != (self.n,):
            raise ValueError(f'expected {self.n} currents, got shape {currents.shape}')
        np.clip(currents, -self.spec.max_current, self.spec.max_current, out=self.commanded_current)
        self.holding[:] = False

    # --- physics ------------------------------------------------------------------------------------------
    def wire_tension(self, path_lengths, path_rates, out=None) -> np.ndarray:
        """Tension (N) of the wires at path length ``L`` (m) and rate ``dL/dt`` (m/s) in the current state:
        ``max(0, k (L - x) + c (dL/dt - v))`` when stretched, 0 when slack."""
        out = np.empty(self.n) if out is None else out
        np.subtract(path_lengths, self.paid_out, out=self._stretch)
        np.greater(self._stretch, 0.0, out=self._taut)
        np.multiply(self.wire_stiffness, self._stretch, out=out)
        out += self.wire_damping * (np.asarray(path_rates) - self.paid_out_rate)
        np.maximum(out, 0.0, out=out)
        out *= self._taut
        return out

    def substep(self, path_lengths, path_rates, dt: float, noise=None, ctrl=None) -> np.ndarray:
        """Advance the modules by ``dt`` (s) with the wire path at ``L``, ``dL/dt`` (start of the substep)
        and return the tension (N) of the substep, to apply to the skeleton. The returned array is the
        module's own buffer ``self.tension``. Compiled (muscle_kernel.substep); ``substep_reference`` is the
        numpy version it is tested against, with the same numbers bit for bit. ``noise``: the firmware's
        load-cell noise (N) of this substep, drawn here when None (MuscleRobotSim draws a tick's at once: the
        same numbers); ``ctrl``: an array of the muscles' length that receives -tension (MuJoCo's controls)."""
        if noise is None:
            noise = self._firmware_rng.normal(0.0, self.spec.load_cell_noise, self.n)
        muscle_kernel.substep(self._state, self.holding, self._status, np.asarray(path_lengths, dtype=float),
                              np.asarray(path_rates, dtype=float), noise, float(dt), self._kernel_parameters(dt),
                              _NO_CTRL if ctrl is None else ctrl)
        return self.tension

    def draw_firmware_noise(self, substeps: int) -> np.ndarray:
        """The firmware's load-cell noise (N) of the next ``substeps`` substeps, (substeps, n): the numbers
        ``substeps`` calls of ``substep`` without ``noise`` would draw."""
        return self._firmware_rng.normal(0.0, self.spec.load_cell_noise, (substeps, self.n))

    def substep_reference(self, path_lengths, path_rates, dt: float) -> np.ndarray:
        """``substep`` in numpy (the reference of the compiled kernel)."""
        tension = self.wire_tension(path_lengths, path_rates, out=self.tension)
        current = self.applied_current
        measured = tension + self._firmware_rng.normal(0.0, self.spec.load_cell_noise, self.n)
        np.clip(measured, 0.0, self.spec.load_cell_limit, out=measured)
        if self.holding.any():
            self._firmware_current(measured, dt)
            np.copyto(current, self.commanded_current, where=~self.holding)
            self._status |= self.holding.astype(np.uint8) * STATUS_SAFE_HOLD
        else:
            np.copyto(current, self.commanded_current)
        self._protect(current, measured)
        force = np.multiply(current, self.tension_per_current, out=self._force)
        # M (v' - v) / dt = T - F - b v'  (motor friction implicit)
        mass = self.reflected_mass
        v = self.paid_out_rate
        v *= mass
        v += dt * (tension - force)
        v /= mass + dt * self.reflected_friction
        self.paid_out += dt * v
        self._heat(current, dt)
        return tension

    def _protect(self, current, measured) -> None:
        """Derating and tension limiting of ``current`` (A, in place) from the module's own readings."""
        spec = self.spec
        # Derating: the fraction of the headroom above the safe current left at this temperature.
        fraction = (spec.derating_end_temperature - self.temperature) / (
            spec.derating_end_temperature - spec.derating_start_temperature)
        derated = fraction < 1.0
        if derated.any():
            limit = self.safe_current + np.clip(fraction, 0.0, 1.0) * (spec.max_current - self.safe_current)
            np.clip(current, -limit, limit, out=current)
            self._status |= derated.astype(np.uint8) * STATUS_DERATED
        # The cut applies at every reading, not only above the limit: switching it off whenever noise dips
        # the reading under the limit would let the full command through for that substep (chatter).
        cut = (spec.tension_limit - self.limiter_gain * (measured - spec.tension_limit)) / self.tension_per_current
        limited = current > cut
        if limited.any():
            np.copyto(current, cut, where=limited)
            self._status |= limited.astype(np.uint8) * STATUS_TENSION_LIMITED

    def _firmware_current(self, measured, dt: float) -> None:
        """PI tension loop of the modules in safe hold, on their own (noisy, saturated) load-cell reading
        ``measured`` (N)."""
        spec = self.spec
        hold = self.holding
        step = self.hold_ramp_rate * dt
        reference = self.hold_reference
        reference += np.clip(self.hold_tension - reference, -step, step)
        error = reference - measured
        # Anti-windup: a tension spike (a limp joint hitting its stop) must not wind the integral so far
        # that the loop pays the wire out slack for seconds afterwards.
        integral = np.clip(self.hold_integral + dt * self.hold_integral_gain * error,
                           -self.hold_integral_limit, self.hold_integral_limit)
        self.hold_integral[hold] = integral[hold]
        wanted = (reference + self.hold_gain * error + self.hold_integral) / self.tension_per_current
        velocity = self.paid_out_rate
        wanted += self.hold_damping * velocity
        wanted += self.hold_winding_brake * np.minimum(0.0, velocity + self.hold_winding_speed)
        np.clip(wanted, -spec.max_current, spec.max_current, out=wanted)
        np.copyto(self.applied_current, wanted, where=hold)

    def _update_exp_factor(self, dt: float) -> None:
        if dt != self._exp_dt:
            self._exp_dt = dt
            self._exp_factor = math.exp(-dt / self.spec.thermal_time_constant)

    def _heat(self, current, dt: float) -> None:
        spec = self.spec
        self._update_exp_factor(dt)
        # Exact solution of the first-order model over dt with the heating held constant.
        steady = spec.ambient_temperature + current * current * (spec.winding_resistance * spec.thermal_resistance)
        t = self.temperature
        t -= steady
        t *= self._exp_factor
        t += steady

    # --- sensors ------------------------------------------------------------------------------------------
    def sample_sensors(self) -> None:
        """Read every sensor once (draws the load-cell noise) into ``encoder_length`` (m),
        ``velocity_reading`` (m/s), ``load_cell`` (N), ``temperature_reading`` (degC),
        ``current_reading`` (A) and ``status`` (STATUS_* flags since the previous reading)."""
        spec = self.spec
        res = spec.encoder_resolution
        counts = np.rint((self.paid_out - self._paid_out_calibration) / res)
        np.add(self.calibration_lengths, counts * res, out=self.encoder_length)
        np.copyto(self.velocity_reading, self.paid_out_rate)
        noisy = self.tension + self._sensor_rng.normal(0.0, spec.load_cell_noise, self.n)
        np.clip(noisy, 0.0, spec.load_cell_limit, out=self.load_cell)
        np.copyto(self.temperature_reading, self.temperature)
        np.copyto(self.current_reading, self.applied_current)
        np.copyto(self.status, self._status)
        self._status[:] = 0

    def steady_temperature_rise(self, tension) -> np.ndarray:
        """Steady temperature rise (K) of a module holding ``tension`` (N) statically."""
        current = np.asarray(tension, dtype=float) / self.tension_per_current
        return current ** 2 * self.spec.winding_resistance * self.spec.thermal_resistance
