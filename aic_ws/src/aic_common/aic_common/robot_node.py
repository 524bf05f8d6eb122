"""The skeleton every node of the graph shares, as ros2_controllers' controller_interface is for its
controllers: a subclass is its own parameters, maths and I/O, and nothing else.

- ``RobotNode``: the ``robot_model`` parameter (one default, ``ROBOT_MODEL_DEFAULT``), the description it
  names, the module's limits the input checks use, the reject counter, /diagnostics, and the real-time
  scheduling parameters ``sched_priority`` and ``cpu_affinity``. A subclass reports
  through ``diagnostic_events`` (safety events), ``diagnostic_counters`` (informational) and
  ``standing_fault``, read at each status.
- ``TickNode``: a RobotNode that answers the sim's ticks. It adds the ``lockstep`` parameter, per-tick
  inputs (``tick_input``: the QoS of the mode, a stamp order per topic, ``admit_input`` to check, count and
  log), one per-tick output behind the once-per-tick gate (``tick_output``, ``admit_tick``, ``publish_tick``)
  and the subclass's ``update`` step timed in /diagnostics (compute_ms).
"""

from kengoro_description import load_description
from kengoro_description.muscle_polynomial import load_or_fit
from rclpy.node import Node

from .diagnostics import NodeDiagnostics
from .node_utils import RejectCounter, apply_scheduling, declare, declare_lockstep
from .qos import CONTROL_QOS, control_subscription_qos
from .sync import TickGate
from .validation import MuscleLimits, StampOrder

ROBOT_MODEL_DEFAULT = 'elbow'
"""The description a node loads when ``robot_model`` is not set: the paper's first experiment, the
smallest model (3 muscles)."""


def declare_robot_model(node, description: str = 'Robot description name (kengoro_description).') -> str:
    """Declare the read-only ``robot_model`` parameter with its one default and return its value."""
    return declare(node, 'robot_model', ROBOT_MODEL_DEFAULT, description, read_only=True)


class RobotNode(Node):
    """A node of one robot: ``description``, ``muscle_names``, ``joint_names``, ``limits`` (the module's
    ranges for input checks), ``rejects`` and ``diagnostics``."""

    def __init__(self, node_name: str):
        super().__init__(node_name)
        self.robot_model = declare_robot_model(self)
        self.description = load_description(self.robot_model)
        self.muscle_names = self.description.muscle_names
        self.joint_names = self.description.joint_names
        self.limits = MuscleLimits.from_module(self.description.module)
        self.rejects = RejectCounter(self)
        apply_scheduling(self.get_logger(), declare(
            self, 'sched_priority', 0, "SCHED_FIFO priority (1-99) of the node's threads (its executor; the "
            "sim's tick loop); 0 = the default scheduler. Where the process may not set it, a warning says so "
            'and the node runs on. The middleware\'s own threads keep their scheduling.', 0, 99, read_only=True),
            declare(self, 'cpu_affinity', '', "CPUs the node's threads run on, e.g. '1' or '0-1'; '' = any.",
                    read_only=True))
        self.diagnostics = NodeDiagnostics(self, self.rejects, hardware_id=self.robot_model,
                                           events=self.diagnostic_events, counters=self.diagnostic_counters,
                                           fault=self.standing_fault)

    def muscle_polynomial(self):
        """Declare ``polynomial_file`` and return the muscle polynomials (lengths and Jacobian as functions
        of the joint angles) it names, or, with '', those fitted to the geometric model at start-up."""
        self.polynomial_file = declare(self, 'polynomial_file', '', "muscle polynomial YAML; '' = fit from the "
                                       'geometric model at start-up', read_only=True)
        return load_or_fit(self.description, self.polynomial_file)

    def diagnostic_events(self) -> dict:
        """Safety events so far (name -> count): a new one makes the status WARN."""
        return {}

    def diagnostic_counters(self) -> dict:
        """Informational values for the status (name -> value)."""
        return {}

    def standing_fault(self) -> str:
        """'' or what is wrong right now (the status is ERROR while it is)."""
        return ''


class TickNode(RobotNode):
    """A RobotNode answering the sim's ticks with one output message per tick, computed by ``update``."""

    def __init__(self, node_name: str, lockstep_effect: str):
        """``lockstep_effect``: what the ``lockstep`` parameter changes in this node (its description)."""
        super().__init__(node_name)
        self.lockstep = declare_lockstep(self, lockstep_effect)
        self.input_order = {}
        """Topic -> StampOrder of the accepted inputs: an older stamp than the newest is refused."""
        self.gate = TickGate()
        self.publisher = None
        self.update = self.diagnostics.timed(self.update)   # ticks and compute time per update

    def update(self, *inputs) -> None:
        raise NotImplementedError

    def tick_input(self, msg_type, topic: str, callback):
        """Subscribe ``callback`` to a per-tick input, with the QoS of the mode (queued and reliable in
        lockstep, newest-only in real time; aic_common.qos). The callback passes the message to
        ``admit_input`` before it uses it."""
        self.input_order[topic] = StampOrder()
        return self.create_subscription(msg_type, topic, callback, control_subscription_qos(self.lockstep))

    def admit_input(self, topic: str, msg, error) -> bool:
        """Whether ``msg`` of ``topic`` may be used: ``error`` (its content check) is None and its stamp is
        not older than the newest accepted (the same stamp again is a lockstep re-send). Otherwise it is
        refused: counted, logged (throttled), and False returned."""
        return self.rejects.admit(topic, error, self.input_order[topic], msg.header.stamp)

    def tick_output(self, msg_type, topic: str):
        """Create the node's per-tick output publisher."""
        self.publisher = self.create_publisher(msg_type, topic, CONTROL_QOS)
        return self.publisher

    def admit_tick(self, stamp_ns: int) -> bool:
        """Whether the tick of ``stamp_ns`` is new and must be computed. The tick answered last is answered
        again from the cache (the sim re-sends a tick while it waits; computing it twice would change the
        result); an older one is dropped."""
        return self.gate.admit(stamp_ns, self.publisher.publish)

    def publish_tick(self, stamp_ns: int, msg) -> None:
        """Publish the answer to the tick of ``stamp_ns`` and keep it for a re-send."""
        self.gate.done(stamp_ns, msg)
        self.publisher.publish(msg)
