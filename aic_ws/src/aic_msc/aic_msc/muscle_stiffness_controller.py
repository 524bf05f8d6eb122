"""Node muscle_stiffness_controller: /muscle_states + /muscle_stiffness -> /muscle_tension_targets, by the
MSC law (stiffness_law.py). Each /muscle_states tick is answered once, with its stamp: in lockstep with the
stiffness of the previous tick (``pipelined``, the default) or of the same tick, in real time with the
newest stiffness.

Pipelined lockstep: the EKF and the antagonist inhibition need the state of tick k before they can publish
the stiffness of tick k, and the sim cannot step before the command of tick k; waiting for that stiffness
puts all five nodes in series. Answering state k with the stiffness of tick k-1 (tick 0 with its own;
``StampPairing(previous_tick=True)``, still deterministic: the pairing never depends on delivery order) lets the EKF and
AIC of tick k run on the second core while the sim, the MSC and the current controller close the loop of
tick k. The stiffness is then one tick old, as it always is in real time (K ramps over t_k = 1 s; the target
lengths change with the 50 ms target period).

Staleness (real time only, lockstep false): no stiffness yet, or a newest stiffness older than
``stiffness_timeout`` (s of sim time) relative to the /muscle_states tick, means the antagonist inhibition
controller has stopped answering: every muscle is then commanded T_bias (all inhibited, the wire stays taut,
the arm goes limp) and a throttled warning is logged. In lockstep this cannot happen (the sim waits for every
tick), and the node never answers a tick without its stiffness, or the sim would advance without the
controller.

Bad input (docs/architecture.md, "Bad input"): /muscle_stiffness must pass ``validate_stiffness``,
/muscle_states ``check_muscle_states`` with the module's limits; on either topic a stamp older than the newest
accepted is refused (the same stamp again is a lockstep re-send). A refused message is dropped before the
pairing (never stored or used), logged (throttled) and counted in ``rejects``.
"""

from aic_common.checks.validation import check_muscle_states, check_muscle_stiffness
from aic_common.node.declaration import declare_parameters
from aic_common.node.parameters import FromDescription, ParameterSpec
from aic_common.node.robot_node import TickNode, tick_node_parameters
from aic_common.node.spin import spin_node
from aic_common.stamps import stamp_to_ns
from aic_common.wire.sync import StampPairing
from aic_interfaces.msg import MuscleState, MuscleStiffness, MuscleTension

from .stiffness_law import DEFAULT_DAMPING_TIME, bias_tensions, target_tensions

LOCKSTEP_EFFECT = 'pair /muscle_stiffness with /muscle_states by stamp, see pipelined'
"""What ``lockstep`` changes in this node (its description)."""
PARAMETERS = (
    ParameterSpec('max_target_tension', FromDescription('module.tension_limit'),
                  'Upper limit of the target tension (N); the '
                  "description's module.tension_limit (the driver's limiter) by default.", unit='N',
                  lower=0.0, upper=FromDescription('module.load_cell_limit'), read_only=True),
    ParameterSpec('stiffness_timeout', 0.1,
                  'Age (s, sim time) of the newest /muscle_stiffness relative to /muscle_states beyond which every '
                  'muscle gets T_bias (real time only).', unit='s', lower=0.0, upper=10.0, read_only=True),
    ParameterSpec('damping_time', DEFAULT_DAMPING_TIME,
                  'Time constant (s) of the velocity term K damping_time dl/dt of the stiffness law; 0 = the '
                  "paper's law without it (stiffness_law docstring).", unit='s', lower=0.0, upper=1.0,
                  read_only=True),
    ParameterSpec('pipelined', True,
                  'Lockstep: answer the state of tick k with the stiffness of tick k-1, so the EKF and the '
                  'antagonist inhibition of a tick run while the rest of the loop does (false: of tick k).',
                  read_only=True),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters). T_bias is none of them: the
node reads the description's ``module.bias_tension``."""
SHARED_PARAMETERS = tick_node_parameters(LOCKSTEP_EFFECT)
"""Those its base classes declare for it."""


def validate_stiffness(msg, muscle_names) -> str:
    """Stiffness (N/m) finite and >= 0, target length (m) in (0, MAX_MUSCLE_LENGTH], s finite."""
    return check_muscle_stiffness(msg, muscle_names)


class MuscleStiffnessController(TickNode):

    def __init__(self, **node_options):
        super().__init__('muscle_stiffness_controller', LOCKSTEP_EFFECT, **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        self.max_target_tension = parameters.max_target_tension
        self.bias_tension = self.description.module.bias_tension
        """T_bias (N): tension every muscle keeps so its wire never goes slack; the description's
        ``module.bias_tension``."""
        if self.bias_tension > self.max_target_tension:
            raise ValueError(f'max_target_tension {self.max_target_tension} N is below T_bias {self.bias_tension} N '
                             "(the description's module.bias_tension): every muscle must be able to keep T_bias")
        self.stiffness_timeout = parameters.stiffness_timeout
        self.damping_time = parameters.damping_time
        self.pipelined = parameters.pipelined
        self.pairing = StampPairing(exact=self.lockstep, previous_tick=self.lockstep and self.pipelined)
        self.stale_ticks = 0
        self.tick_output(MuscleTension, '/muscle_tension_targets')
        self.tick_input(MuscleStiffness, '/muscle_stiffness', self.on_stiffness)
        self.tick_input(MuscleState, '/muscle_states', self.on_states)
        self.get_logger().info(f'MSC for {len(self.muscle_names)} muscles of {self.robot_model!r}, '
                               f'T_bias {self.bias_tension:.4g} N, limit {self.max_target_tension:.4g} N')

    def diagnostic_events(self) -> dict:
        return {'stale_stiffness_ticks': self.stale_ticks}

    def on_stiffness(self, msg):
        if not self.admit_input('/muscle_stiffness', msg, validate_stiffness(msg, self.muscle_names)):
            return
        for pair in self.pairing.push_secondary(stamp_to_ns(msg.header.stamp), msg):
            self.update(*pair)

    def on_states(self, msg):
        """/muscle_states drives the update: in real time each sensor tick is answered at once with the
        newest stiffness (the law needs the fresh length; the stiffness changes slowly). In lockstep the
        pairing is exact either way."""
        if not self.admit_input('/muscle_states', msg, check_muscle_states(msg, self.muscle_names, self.limits)):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        pairs = self.pairing.push_primary(stamp_ns, msg)
        if not pairs and not self.lockstep:
            pairs = [(stamp_ns, msg, None)]  # no stiffness yet: T_bias
        for pair in pairs:
            self.update(*pair)

    def is_stale(self, stiffness_msg, states_msg) -> bool:
        """Real time: no stiffness yet, or the newest is older than ``stiffness_timeout`` (sim time)."""
        if stiffness_msg is None:
            return True
        age_ns = stamp_to_ns(states_msg.header.stamp) - stamp_to_ns(stiffness_msg.header.stamp)
        return not self.lockstep and age_ns * 1e-9 > self.stiffness_timeout

    def update(self, stamp_ns, states_msg, stiffness_msg):
        """One tick, answering the /muscle_states of ``stamp_ns``; ``stiffness_msg`` is the stiffness of
        the previous tick (pipelined lockstep; the first tick's own), of the same tick (lockstep, not
        pipelined) or the newest one (real time, None before the first)."""
        if not self.admit_tick(stamp_ns):
            return
        if self.is_stale(stiffness_msg, states_msg):
            # Watchdog: the stiffness source has gone quiet; every muscle holds T_bias.
            self.stale_ticks += 1
            self.get_logger().warn(
                f'/muscle_stiffness missing or older than {self.stiffness_timeout} s: commanding T_bias '
                f'to every muscle ({self.stale_ticks} ticks so far)', throttle_duration_sec=2.0)
            tensions = bias_tensions(len(self.muscle_names), self.bias_tension, self.max_target_tension)
        else:
            tensions = target_tensions(states_msg.length, stiffness_msg.target_length, stiffness_msg.stiffness,
                                       self.bias_tension, self.max_target_tension, states_msg.velocity,
                                       self.damping_time)
        self.output.tension[:] = tensions
        self.publish_tick(stamp_ns)


def main(args=None):
    spin_node(MuscleStiffnessController, args)


if __name__ == '__main__':
    main()
