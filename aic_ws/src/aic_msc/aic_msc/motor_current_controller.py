"""Node motor_current_controller: /muscle_tension_targets (+ /muscle_states of the same stamp) ->
/muscle_commands, by the current law (current_law.py). The command's stamp is the stamp of the
/muscle_states tick it answers: in lockstep the sim waits for exactly that stamp.

Bad input (docs/architecture.md, "Bad input"): target tensions must name the description's muscles in order,
be finite and in [0, load-cell limit] N; /muscle_states must pass ``check_muscle_states`` with the module's
limits; on either topic a stamp older than the newest accepted is refused (the same stamp again is a lockstep
re-send). A refused message is dropped before the pairing (never stored or used), logged (throttled) and
counted in ``rejects``.

Staleness (real time only): no target tensions yet, or a newest target older than ``target_timeout`` (s of
sim time) relative to the /muscle_states tick, means the tension source (MSC or JSC) has stopped answering.
The node then keeps the tension loop closed on T_bias (the description's ``module.bias_tension``) for every
muscle, so the wires stay taut and the arm goes limp, and warns (throttled). The fallback runs without the
proportional term (current_law.FALLBACK_KP: stable however slowly and late the ticks come); fresh targets
resume normal control. Before the first target nothing is commanded at all, so the driver's firmware keeps its
safe hold. If this node itself dies, the driver's command watchdog puts every module in safe hold
(docs/architecture.md)."""

import numpy as np

from aic_common.checks.validation import check_muscle_states, check_muscle_tensions
from aic_common.node.declaration import declare_parameters
from aic_common.node.parameters import FromDescription, ParameterSpec
from aic_common.node.robot_node import TickNode, tick_node_parameters
from aic_common.node.spin import spin_node
from aic_common.stamps import stamp_to_ns
from aic_common.wire.sync import StampPairing
from aic_interfaces.msg import MuscleCommand, MuscleState, MuscleTension

from .current_law import (
    DEFAULT_KI,
    DEFAULT_KP,
    DEFAULT_KV,
    DEFAULT_KW,
    DEFAULT_MAX_WINDING_SPEED,
    DEFAULT_TARGET_TIME_CONSTANT,
    FALLBACK_KP,
    CurrentController,
    CurrentGains,
)


def validate_targets(msg, muscle_names, load_cell_limit) -> str:
    """Target tensions (N) must be finite and in [0, load_cell_limit]: a wire can only pull, and the load
    cell cannot report more."""
    return check_muscle_tensions(msg, muscle_names, load_cell_limit)


LOCKSTEP_EFFECT = ('pair /muscle_tension_targets with /muscle_states of the same stamp; real time also holds '
                   'T_bias on stale targets')
"""What ``lockstep`` changes in this node (its description)."""
PARAMETERS = (
    ParameterSpec('kp', DEFAULT_KP, 'Proportional gain on the tension error (A/N).', unit='A/N',
                  lower=0.0, upper=1.0, read_only=True),
    ParameterSpec('ki', DEFAULT_KI, 'Integral gain on the tension error (A/(N s)).', unit='A/(N s)',
                  lower=0.0, upper=10.0, read_only=True),
    ParameterSpec('kv', DEFAULT_KV,
                  'Damping gain on the muscle velocity (A/(m/s)); positive velocity = wire paid out.',
                  unit='A/(m/s)', lower=0.0, upper=100.0, read_only=True),
    ParameterSpec('kw', DEFAULT_KW, 'Braking gain (A/(m/s)) on winding in faster than '
                  'max_winding_speed.', unit='A/(m/s)', lower=0.0, upper=100.0, read_only=True),
    ParameterSpec('max_winding_speed', DEFAULT_MAX_WINDING_SPEED,
                  'Winding-in speed (m/s) above which kw brakes (slack take-up).', unit='m/s',
                  lower=0.001, upper=10.0, read_only=True),
    ParameterSpec('target_time_constant', DEFAULT_TARGET_TIME_CONSTANT,
                  'Time constant (s) of the low-pass shaping of the target tension; 0 disables it.', unit='s',
                  lower=0.0, upper=1.0, read_only=True),
    ParameterSpec('current_limit', FromDescription('module.max_current'),
                  'Current command limit (A), at most the driver limit.', unit='A',
                  lower=0.0, upper=FromDescription('module.max_current'), read_only=True),
    ParameterSpec('target_timeout', 0.1, 'Age (s, sim time) of the newest /muscle_tension_targets relative to '
                  '/muscle_states beyond which every muscle is regulated to T_bias (real time only).', unit='s',
                  lower=0.0, upper=10.0, read_only=True),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters). T_bias is none of them: the
node reads the description's ``module.bias_tension``."""
SHARED_PARAMETERS = tick_node_parameters(LOCKSTEP_EFFECT)
"""Those its base classes declare for it."""


class MotorCurrentController(TickNode):

    def __init__(self, **node_options):
        super().__init__('motor_current_controller', LOCKSTEP_EFFECT, **node_options)
        spec = self.description.module
        parameters = declare_parameters(self, PARAMETERS)
        kp, ki, kv, kw = parameters.kp, parameters.ki, parameters.kv, parameters.kw
        max_winding_speed = parameters.max_winding_speed
        tau = parameters.target_time_constant
        current_limit = parameters.current_limit
        self.target_timeout = parameters.target_timeout
        self.bias_tension = spec.bias_tension
        """T_bias (N), held by every muscle while the targets are stale: the description's
        ``module.bias_tension``."""
        self.stale_ticks = 0
        self.controller = CurrentController(len(self.muscle_names), CurrentGains(
            tension_per_current=spec.tension_per_current(), current_limit=current_limit,
            load_cell_limit=spec.load_cell_limit, kp=kp, ki=ki, kv=kv, target_time_constant=tau,
            kw=kw, max_winding_speed=max_winding_speed))
        # /muscle_states drives the update: in real time every sensor tick is answered at once with the
        # newest target tensions, one DDS hop from the sim, so the tension loop's delay stays one tick
        # however far behind the stiffness chain runs. In lockstep the pairing is exact either way.
        self.pairing = StampPairing(exact=self.lockstep)
        self.tick_output(MuscleCommand, '/muscle_commands')
        self.tick_input(MuscleTension, '/muscle_tension_targets', self.on_targets)
        self.tick_input(MuscleState, '/muscle_states', self.on_states)
        self.get_logger().info(f'current control of {len(self.muscle_names)} muscles of {self.robot_model!r}: '
                               f'kp {kp} A/N, '
                               f'ki {ki} A/(N s), kv {kv} A/(m/s), winding speed limit {max_winding_speed} m/s, '
                               f'limit {current_limit} A')

    def diagnostic_events(self) -> dict:
        return {'stale_target_ticks': self.stale_ticks}

    def on_targets(self, msg):
        if not self.admit_input('/muscle_tension_targets', msg,
                                validate_targets(msg, self.muscle_names, self.limits.load_cell_limit)):
            return
        for pair in self.pairing.push_secondary(stamp_to_ns(msg.header.stamp), msg):
            self.update(*pair)

    def on_states(self, msg):
        if not self.admit_input('/muscle_states', msg, check_muscle_states(msg, self.muscle_names, self.limits)):
            return
        for pair in self.pairing.push_primary(stamp_to_ns(msg.header.stamp), msg):
            self.update(*pair)

    def is_stale(self, targets_msg, states_msg) -> bool:
        """Real time: the newest target is older than ``target_timeout`` (sim time)."""
        age_ns = stamp_to_ns(states_msg.header.stamp) - stamp_to_ns(targets_msg.header.stamp)
        return not self.lockstep and age_ns * 1e-9 > self.target_timeout

    def update(self, stamp_ns, states_msg, targets_msg):
        if not self.admit_tick(stamp_ns):
            return
        states_ns = stamp_to_ns(states_msg.header.stamp)
        if self.is_stale(targets_msg, states_msg):
            self.stale_ticks += 1
            self.get_logger().warning(
                f'/muscle_tension_targets older than {self.target_timeout} s: holding {self.bias_tension:.4g} N '
                f'on every muscle ({self.stale_ticks} ticks so far)', throttle_duration_sec=2.0)
            targets = np.full(len(self.muscle_names), self.bias_tension)
            kp = FALLBACK_KP
        else:
            targets = targets_msg.tension
            kp = None
        currents = self.controller.update(states_ns * 1e-9, targets, states_msg.tension, states_msg.velocity,
                                          kp=kp)
        self.output.current[:] = currents
        self.publish_tick(stamp_ns)


def main(args=None):
    spin_node(MotorCurrentController, args)


if __name__ == '__main__':
    main()
