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

The parameters the base classes and their helpers declare are tables (``ROBOT_NODE_PARAMETERS``,
``POLYNOMIAL_FILE``, ``MODEL_UPDATE_PERIOD``, ``COMMON_PARAMETERS``; aic_common.node.parameters), as a subclass's
own are (its module's ``PARAMETERS``); docs/parameters.md is written from them.

Per-tick messages travel as serialized bytes (rclpy's ``raw=True`` subscriptions, ``publish(bytes)``): the
wire format is the same CDR, so every other ROS 2 node, the recorder and Foxglove see the same typed
messages, but the node never converts 116-long arrays into Python objects and back. An input is decoded by
an ``aic_common.wire.cdr_codec.CdrDecoder`` built once for the description's names, into a message with the typed
message's attributes (numpy views), which the checks of ``aic_common.checks.validation`` take as they take a typed
one. The output is written into the views of one ``CdrEncoder`` (``self.output``) and published as bytes.
The callbacks also take typed messages (tests drive them directly).
"""

import dataclasses

from rclpy.node import Node

from aic_common.checks.rejects import RejectCounter
from aic_common.checks.validation import MuscleLimits, StampOrder
from aic_common.node.declaration import LOCKSTEP, declare_lockstep, declare_parameters, lockstep_parameter
from aic_common.node.diagnostics import NodeDiagnostics
from aic_common.node.parameters import ParameterSpec
from aic_common.node.qos import control_publisher_qos, control_subscription_qos
from aic_common.timing.scheduling import apply_node_scheduling
from aic_common.wire.cdr_codec import MESSAGE_TYPES, CdrDecoder, CdrEncoder, CdrError
from aic_common.wire.sync import TickGate
from kengoro_description import load_description
from kengoro_description.muscle_polynomial import load_or_fit

ROBOT_MODEL_DEFAULT = 'elbow'
"""The description a node loads when ``robot_model`` is not set: the paper's first experiment, the
smallest model (3 muscles)."""

ROBOT_MODEL = ParameterSpec('robot_model', ROBOT_MODEL_DEFAULT, 'Robot description name (kengoro_description).',
                            read_only=True)
"""Every node's ``robot_model`` (a RobotNode declares it, ``declare_robot_model`` the other nodes)."""
SCHEDULING_PARAMETERS = (
    ParameterSpec('sched_priority', 0, "SCHED_FIFO priority (1-99) of every thread of the node's process (the "
                  "executor, the sim's tick loop, the middleware's threads); 0 = the default scheduler. Where the "
                  'process may not set it, a warning says so and the node runs on. Every node of a component '
                  'container must have the same (it is the process\'s).', lower=0, upper=99, read_only=True),
    ParameterSpec('cpu_affinity', '', "CPUs every thread of the node's process runs on, e.g. '1' or "
                  "'0-1'; '' = any. Every node of a component container must have the same.", read_only=True),
)
"""A RobotNode's real-time scheduling (``apply_node_scheduling``), declared after ``robot_model``."""
ROBOT_NODE_PARAMETERS = (ROBOT_MODEL,) + SCHEDULING_PARAMETERS
"""What every RobotNode declares, in this order."""
POLYNOMIAL_FILE = ParameterSpec('polynomial_file', '', "muscle polynomial YAML; '' = fit from the geometric model "
                                'at start-up', read_only=True)
"""Declared by ``RobotNode.muscle_polynomial``."""
MODEL_UPDATE_PERIOD = ParameterSpec(
    'model_update_period', 0.0, "s of sim time between the muscle-model learner's decisions on /muscle_model; "
    '0 = no learner. In lockstep a tick at or after a decision slot waits for the slot\'s decision (every node '
    'swaps at the same tick).', unit='s', lower=0.0, upper=60.0, read_only=True)
"""Declared by ``RobotNode.model_updates``."""
COMMON_PARAMETERS = ROBOT_NODE_PARAMETERS + (LOCKSTEP, POLYNOMIAL_FILE, MODEL_UPDATE_PERIOD)
"""The parameters the base classes and their helpers declare for a node; a node module's
``SHARED_PARAMETERS`` are those of them its node has (``LOCKSTEP`` with the node's effect in its
description, ``aic_common.node.declaration.lockstep_parameter``)."""


def tick_node_parameters(lockstep_effect: str) -> tuple:
    """What a TickNode's base classes declare, in this order, for a node in which lockstep does
    ``lockstep_effect``."""
    return ROBOT_NODE_PARAMETERS + (lockstep_parameter(lockstep_effect),)


def ros_type_name(msg_class) -> str:
    """``pkg/msg/Name`` of a generated message class."""
    return f'{msg_class.__module__.split(".")[0]}/msg/{msg_class.__name__}'


def declare_robot_model(node, description: str = ROBOT_MODEL.description) -> str:
    """Declare the read-only ``robot_model`` parameter (``ROBOT_MODEL``, its description ``description``)
    and return its value."""
    return declare_parameters(node, (dataclasses.replace(ROBOT_MODEL, description=description),)).robot_model


class RobotNode(Node):
    """A node of one robot: ``description``, ``muscle_names``, ``joint_names``, ``limits`` (the module's
    ranges for input checks), ``rejects`` and ``diagnostics``."""

    def __init__(self, node_name: str, **node_options):
        """``node_options``: rclpy.node.Node's keyword arguments (``cli_args``: the node's own
        ``--ros-args``, as a component container gives each of its nodes)."""
        super().__init__(node_name, **node_options)
        self.robot_model = declare_robot_model(self)
        self.description = load_description(self.robot_model)
        self.muscle_names = self.description.muscle_names
        self.joint_names = self.description.joint_names
        self.limits = MuscleLimits.from_module(self.description.module)
        self.rejects = RejectCounter(self)
        scheduling = declare_parameters(self, SCHEDULING_PARAMETERS)
        apply_node_scheduling(node_name, self.get_logger(), scheduling.sched_priority, scheduling.cpu_affinity)
        self.diagnostics = NodeDiagnostics(self, self.rejects, hardware_id=self.robot_model,
                                           events=self.diagnostic_events, counters=self.diagnostic_counters,
                                           fault=self.standing_fault)

    def raw_subscription(self, msg_type, topic: str, callback, names, qos, filled_fields=None):
        """Subscribe to the serialized bytes of ``topic`` and pass ``callback`` each message decoded for
        ``names`` (``filled_fields``: the arrays with one entry per name, the others empty; default all).
        Bytes that are no message of the type are refused like any bad input (counted, logged). The
        callback's CPU time counts in /diagnostics (``callback_cpu_s``)."""
        decoder = CdrDecoder(MESSAGE_TYPES[ros_type_name(msg_type)], names, filled_fields)

        def receive(data: bytes) -> None:
            try:
                msg = decoder.decode(data)
            except CdrError as error:
                self.rejects.reject(topic, str(error))
                return
            callback(msg)
        return self.create_subscription(msg_type, topic, self.diagnostics.timed_callback(receive), qos, raw=True)

    def muscle_polynomial(self):
        """Declare ``polynomial_file`` and return the muscle polynomials (lengths and Jacobian as functions
        of the joint angles) it names, or, with '', those fitted to the geometric model at start-up."""
        self.polynomial_file = declare_parameters(self, (POLYNOMIAL_FILE,)).polynomial_file
        return load_or_fit(self.description, self.polynomial_file)

    def model_updates(self, polynomial, on_decision=None):
        """Declare ``model_update_period`` and follow the learner's decisions on ``/muscle_model``
        (aic_common.node.model_updates): returns the ModelSchedule that says which model is in force at a tick,
        starting with ``polynomial``. ``on_decision()`` is called after each decision taken (a node in
        lockstep resumes the ticks it held back)."""
        from aic_common.checks.validation import MAX_MUSCLE_LENGTH, check_stamp
        from aic_common.node.model_updates import MODEL_TOPIC, ModelSchedule
        from aic_common.node.qos import COMMAND_QOS
        from aic_common.stamps import stamp_to_ns
        from aic_interfaces.msg import MuscleModel
        period = declare_parameters(self, (MODEL_UPDATE_PERIOD,)).model_update_period
        schedule = ModelSchedule(polynomial, period, getattr(self, 'lockstep', False), self.description.joint_lower,
                                 self.description.joint_upper, MAX_MUSCLE_LENGTH)

        def receive(msg) -> None:
            error = check_stamp(msg.header.stamp) or schedule.receive(msg, stamp_to_ns(msg.header.stamp))
            if error:
                self.rejects.reject(MODEL_TOPIC, error)
            if on_decision is not None:
                on_decision()
        # Latched and reliable, as the learner publishes it: a node started late gets the newest decisions.
        self.create_subscription(MuscleModel, MODEL_TOPIC, receive, COMMAND_QOS)
        return schedule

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
    """A RobotNode answering the sim's ticks with one output message per tick, computed by the subclass's
    ``update`` method (which the base times: every subclass defines one)."""

    def __init__(self, node_name: str, lockstep_effect: str, **node_options):
        """``lockstep_effect``: what the ``lockstep`` parameter changes in this node (its description);
        ``node_options`` as RobotNode's."""
        super().__init__(node_name, **node_options)
        self.lockstep = declare_lockstep(self, lockstep_effect)
        self.input_order = {}
        """Topic -> StampOrder of the accepted inputs: an older stamp than the newest is refused."""
        self.gate = TickGate()
        self.publisher = None
        self.output = None
        """The CdrEncoder of the per-tick output: fill its arrays, then ``publish_tick``."""
        self.update = self.diagnostics.timed(self.update)   # ticks and compute time per update

    def names_of(self, msg_type) -> list:
        """The names a per-tick message of ``msg_type`` carries: the joints for a JointState, else the
        muscles."""
        return self.joint_names if msg_type.__name__ == 'JointState' else self.muscle_names

    def tick_input(self, msg_type, topic: str, callback, filled_fields=None):
        """Subscribe ``callback`` to a per-tick input, with the QoS of the mode (queued and reliable in
        lockstep, newest-only in real time; aic_common.node.qos). The bytes are decoded for the description's
        names (``filled_fields``: the arrays that have one entry per name, the others empty; default all);
        bytes that are no message of the type are refused like any bad input. The callback passes the
        decoded message to ``admit_input`` before it uses it."""
        self.input_order[topic] = StampOrder()
        return self.raw_subscription(msg_type, topic, callback, self.names_of(msg_type),
                                     control_subscription_qos(self.lockstep), filled_fields)

    def admit_input(self, topic: str, msg, error) -> bool:
        """Whether ``msg`` of ``topic`` may be used: ``error`` (its content check) is None and its stamp is
        not older than the newest accepted (the same stamp again is a lockstep re-send). Otherwise it is
        refused: counted, logged (throttled), and False returned."""
        return self.rejects.admit(topic, error, self.input_order[topic], msg.header.stamp)

    def tick_output(self, msg_type, topic: str, filled_fields=None):
        """Create the node's per-tick output: its publisher (the QoS of the mode) and ``self.output``, the
        encoder whose arrays
        (one entry per name for ``filled_fields``, default all; the others empty) the update fills."""
        self.publisher = self.create_publisher(msg_type, topic, control_publisher_qos(self.lockstep))
        self.output = CdrEncoder(MESSAGE_TYPES[ros_type_name(msg_type)], self.names_of(msg_type),
                                 filled_fields=filled_fields)
        return self.publisher

    def admit_tick(self, stamp_ns: int) -> bool:
        """Whether the tick of ``stamp_ns`` is new and must be computed. The tick answered last is answered
        again from the cache (the sim re-sends a tick while it waits; computing it twice would change the
        result); an older one is dropped."""
        return self.gate.admit(stamp_ns, self.publisher.publish)

    def publish_tick(self, stamp_ns: int) -> None:
        """Publish ``self.output``, stamped ``stamp_ns``, as the answer to that tick, and keep it for a
        re-send."""
        self.output.set_stamp_ns(stamp_ns)
        data = self.output.to_bytes()
        self.gate.done(stamp_ns, data)
        self.publisher.publish(data)
