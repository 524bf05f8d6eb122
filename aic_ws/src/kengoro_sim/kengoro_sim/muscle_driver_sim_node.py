"""Node ``muscle_driver_sim``: the simulated robot standing in for the muscle-module drivers.

Publishes every tick ``/muscle_states`` (aic_interfaces/MuscleState, header.stamp = sim time),
``/ground_truth/joint_states`` (sensor_msgs/JointState, position and velocity; for evaluation only, no
controller may use it) and ``/clock``; and ``/vision/joint_states`` (sensor_msgs/JointState, position of the
observed joints, header.stamp = the frame's capture time) as a camera tracking markers reports them
(``kengoro_sim.vision``: ``vision_rate``, ``vision_latency``, ``vision_noise``, ``vision_dropout``,
``vision_seed``, ``vision_joints``; a frame without markers has no names). Subscribes ``/muscle_commands``
(aic_interfaces/MuscleCommand): a command must name the description's muscles in order with one finite current
within +-max_current (A) each and a well-formed stamp, and in real time a stamp not older than the newest
applied; any other is dropped, logged (throttled) and counted in ``rejects``, and never applied.

- ``lockstep: true``: publish tick 0, then advance one control period with the command's currents only
  when a valid command whose stamp equals the current tick's arrives, and publish the next tick. While it
  waits, the current tick is re-published every ``lockstep_resend_period`` s of wall time (DDS discovery at
  start-up; the other nodes answer a repeated stamp from their cache). A command with any other stamp is
  ignored.
- ``recorder_progress_topic`` (lockstep): the recorder's progress (builtin_interfaces/Time, the newest tick
  it holds on every per-tick topic; aic_tools mcap_recorder's ``~/recorded``). The sim holds its next tick,
  stepped but not published, while that tick is more than ``RECORDER_WINDOW_TICKS`` ahead of the progress,
  and publishes it when the recorder reports: so the recorder loses no tick however far behind it falls.
  The re-send timer is off while a tick is held (``recorder_holds``, ``recorder_wait_s`` in /diagnostics).
- ``lockstep: false`` (real time): a loop of its own (a thread beside the executor) steps with the newest
  valid command at absolute deadlines, ``1/control_rate`` apart on the monotonic clock (``DeadlineClock``:
  the wake-up's lateness and the step's time never add up into a drift). A deadline passed by a whole
  period is skipped, not run late, and counted (``skipped_ticks``). Until the first command arrives the
  modules' firmware holds T_bias (safe hold; the description's ``module.bias_tension``).
- Command watchdog (real time): when no valid command has arrived for ``command_timeout`` s of wall time
  (a crashed or stalled current controller), every module falls back to safe hold at T_bias and the node
  says so (warning); it resumes current control with the next valid command (info). The last
  command is never replayed past the timeout: a stale current is a tension nobody asked for any more.
- Driver protection (tension limiting, over-temperature derating; see ``muscle_module``) is the modules'
  own: ``status`` of /muscle_states carries its flags every tick, and the node warns (throttled) when a
  module starts limiting or derating.
- Timing, in /diagnostics: ``compute_ms`` (CPU time of one control period stepped, every substep and the
  modules, and the tick published), ``command_latency_ms`` (a state published to the valid command answering it
  received) and, in real time, ``missed_ticks`` (ticks at which that command had not arrived yet).
- ``viewer: true``: MuJoCo's passive viewer on the sim, every wire coloured by its load-cell tension
  (aic_render.viewer; needs a display). It runs in a process of its own, fed a copy of the sim's state
  taken under the tick's lock by a thread of its own (``aic_render.viewer.VIEWER_RATE_HZ`` times a second):
  a tick never waits for a frame.
- ``autostart: false``: nothing is published or stepped until ``~/start`` (std_srvs/Trigger) is called.
  It refuses (success false, retry) while a subscriber named in ``start_wait_for`` is not yet seen (a
  recorder on every per-tick topic, the learner on /vision/joint_states and /muscle_states), or a
  subscription this node's graph shows is not yet matched to its publisher: a recorder not yet discovered
  or matched would miss the first ticks, and a learner that misses a vision frame in lockstep would never
  decide its first slot (the graph once waited for it forever in CI).
"""

import threading
import time

import numpy as np
from builtin_interfaces.msg import Time
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from aic_common.checks.validation import StampOrder, check_muscle_command, check_stamp
from aic_common.node.declaration import declare_parameters, lockstep_parameter
from aic_common.node.matching import parse_start_wait_for, unmatched_subscriptions
from aic_common.node.model_updates import VISION_TOPIC
from aic_common.node.parameters import ParameterSpec
from aic_common.node.qos import (
    RECORDER_PROGRESS_QOS,
    RECORDER_WINDOW_TICKS,
    control_publisher_qos,
    control_subscription_qos,
)
from aic_common.node.robot_node import ROBOT_NODE_PARAMETERS, RobotNode
from aic_common.node.spin import spin_node
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_common.timing.durations import DeadlineClock
from aic_common.wire.cdr_codec import JOINT_STATE, MUSCLE_STATE, CdrEncoder
from aic_interfaces.msg import MuscleCommand, MuscleState

from . import vision
from .simulation import MuscleRobotSim

COMMAND_TOPIC = '/muscle_commands'
_PUBLISH_TIMES_KEPT = 64
"""Ticks whose publication time is kept for the command latency (128 ms at 500 Hz)."""
PARAMETERS = (
    lockstep_parameter('advance one tick per answered command; real time steps on the '
                       'wall clock with the newest command'),
    ParameterSpec('control_rate', 500.0, 'Control tick rate (Hz).', unit='Hz', lower=1.0, upper=10000.0,
                  read_only=True),
    ParameterSpec('physics_timestep', 0.0005, 'Physics substep (s).', unit='s', lower=1e-5, upper=0.01,
                  read_only=True),
    ParameterSpec('model_error_scale', 1.0, 'Scale of the actual robot\'s deviation '
                  'from the geometric model (0 = identical).', lower=0.0, upper=10.0, read_only=True),
    ParameterSpec('sensor_seed', 0, 'Seed of the load-cell noise.', lower=0, upper=2**31 - 1, read_only=True),
    ParameterSpec('lockstep_resend_period', 0.5, 'Wall time (s) after which '
                  'lockstep re-publishes the tick it waits on.', unit='s', lower=0.01, upper=60.0, read_only=True),
    ParameterSpec('autostart', True, 'Start at once (once every start_wait_for subscriber is '
                  'seen and matched); otherwise wait for ~/start.', read_only=True),
    ParameterSpec('command_timeout', 0.5, 'Real time: wall time (s) without a '
                  'valid command after which every module falls back to safe hold.', unit='s',
                  lower=0.01, upper=10.0, read_only=True),
    ParameterSpec('viewer', False, 'Open MuJoCo\'s passive viewer on the sim, the wires coloured '
                  'by tension (needs a display); drawn off the tick path.', read_only=True),
    ParameterSpec('vision_rate', vision.RATE, 'Frames per second of the vision stand-in '
                  '(/vision/joint_states); 0 = no camera.', unit='Hz', lower=0.0, upper=1000.0, read_only=True),
    ParameterSpec('vision_latency', vision.LATENCY, 'Vision: capture to release (s of sim '
                  'time).', unit='s', lower=0.0, upper=10.0, read_only=True),
    ParameterSpec('vision_noise', vision.NOISE_STD, 'Vision: angle noise std (rad) per joint '
                  'and frame.', unit='rad', lower=0.0, upper=1.0, read_only=True),
    ParameterSpec('vision_dropout', vision.DROPOUT, 'Vision: probability that a frame sees '
                  'no marker.', lower=0.0, upper=1.0, read_only=True),
    ParameterSpec('vision_seed', 0, 'Seed of the vision noise and drop-outs.', lower=0, upper=2**31 - 1,
                  read_only=True),
    ParameterSpec('vision_joints', '', "Comma-separated joints the camera's marker chain observes; '' = every "
                  'joint of the description (the arm: plates on the scapula, humerus and forearm).',
                  read_only=True),
    ParameterSpec('start_wait_for', '', "Comma-separated subscribers that must be seen before ~/start is "
                  "accepted: 'node' (a recorder) on every per-tick topic (/muscle_states, /ground_truth/joint_states, "
                  "/clock), 'node@/topic' (the learner on /vision/joint_states) on that topic.", read_only=True),
    ParameterSpec('recorder_progress_topic', '', 'Lockstep: the recorder\'s progress topic '
                  '(builtin_interfaces/Time); the next tick is held while it is more than RECORDER_WINDOW_TICKS ahead '
                  "of it. '' = no recorder in the handshake (real time ignores it).", read_only=True),
)
"""The parameters this node declares itself, in order (aic_common.node.parameters)."""
SHARED_PARAMETERS = ROBOT_NODE_PARAMETERS
"""Those its base class declares for it."""


class MuscleDriverSimNode(RobotNode):

    @property
    def mode_name(self) -> str:
        """'lockstep' or 'realtime', for the logs."""
        return 'lockstep' if self.lockstep else 'realtime'

    def __init__(self, **node_options):
        super().__init__('muscle_driver_sim', **node_options)
        parameters = declare_parameters(self, PARAMETERS)
        self.lockstep = parameters.lockstep
        self.control_rate = parameters.control_rate
        physics_timestep = parameters.physics_timestep
        model_error_scale = parameters.model_error_scale
        sensor_seed = parameters.sensor_seed
        self.resend_period = parameters.lockstep_resend_period
        autostart = parameters.autostart
        self.command_timeout = parameters.command_timeout
        viewer = parameters.viewer
        vision_rate, vision_latency = parameters.vision_rate, parameters.vision_latency
        vision_noise, vision_dropout = parameters.vision_noise, parameters.vision_dropout
        vision_seed = parameters.vision_seed
        vision_joints = [name for name in parameters.vision_joints.split(',') if name]
        self.start_wait_for = parameters.start_wait_for
        recorder_progress_topic = parameters.recorder_progress_topic

        self.control_period = 1.0 / self.control_rate
        substeps = self.control_period / physics_timestep
        if abs(substeps - round(substeps)) > 1e-6 or round(substeps) < 1:
            raise ValueError(f'1/control_rate = {self.control_period} s is not a whole number of '
                             f'physics_timestep = {physics_timestep} s')
        self.max_current = self.description.module.max_current
        n = len(self.muscle_names)
        self.sim = MuscleRobotSim(self.description, model_error_scale=model_error_scale,
                                  timestep=physics_timestep,
                                  sensor_seed=sensor_seed)

        # The per-tick messages are serialized in place (aic_common.wire.cdr_codec): each tick only writes the
        # stamp and the numbers into their buffers, and the bytes are published as they are.
        self._state_out = CdrEncoder(MUSCLE_STATE, self.muscle_names)
        self._joint_out = CdrEncoder(JOINT_STATE, self.joint_names, filled_fields=('position', 'velocity'))
        self._clock_msg = Clock()
        self.vision = None
        if vision_rate > 0.0:
            unknown = sorted(set(vision_joints) - set(self.joint_names))
            if unknown:
                raise ValueError(f'vision_joints names joints the description lacks: {unknown}')
            self.vision_joint_names = vision_joints or list(self.joint_names)
            self.vision = vision.VisionStandIn([self.joint_names.index(n) for n in self.vision_joint_names],
                                               vision_rate, vision_latency, vision_noise, vision_dropout,
                                               vision_seed)

        output_qos = control_publisher_qos(self.lockstep)
        self.state_pub = self.create_publisher(MuscleState, '/muscle_states', output_qos)
        self.joint_pub = self.create_publisher(JointState, '/ground_truth/joint_states', output_qos)
        self.clock_pub = self.create_publisher(Clock, '/clock', output_qos)
        self.vision_pub = self.create_publisher(JointState, VISION_TOPIC, output_qos)
        self.raw_subscription(MuscleCommand, COMMAND_TOPIC, self._on_command, self.muscle_names,
                              control_subscription_qos(self.lockstep))
        self.start_required = parse_start_wait_for(
            self.start_wait_for, (self.state_pub.topic_name, self.joint_pub.topic_name, self.clock_pub.topic_name))
        self.create_service(Trigger, '~/start', self._on_start)
        self._recorder_window_ns = None
        """Lockstep with a recorder: how far (ns of sim time) a published tick may be ahead of its progress."""
        self._recorded_ns = None
        """The recorder's newest reported progress (ns), None before its first report."""
        self._first_tick_ns = None
        self._held = False
        """A tick stepped and not yet published: the recorder is too far behind."""
        self.recorder_holds = 0
        self.recorder_wait = 0.0
        """Wall time (s) ticks were held for the recorder."""
        self._held_since = None
        if self.lockstep and recorder_progress_topic:
            self._recorder_window_ns = RECORDER_WINDOW_TICKS * round(self.control_period * 1e9)
            self.create_subscription(Time, recorder_progress_topic, self._on_recorder_progress,
                                     RECORDER_PROGRESS_QOS)
        self.command_order = StampOrder()
        """Real time: the newest stamp of an applied command; an older one is out of order."""
        self.ignored_stamps = 0
        """Valid commands whose stamp answered no pending tick (lockstep)."""
        self.ticks_published = 0
        self.started = False
        self._newest_currents = None
        self._last_command_wall = None
        self.watchdog_trips = 0
        """Times the command watchdog put the modules in safe hold (real time)."""
        self.safety_events = {'tension_limited': 0, 'derated': 0}
        """Per protection, the times a module entered it."""
        self.missed_ticks = 0
        """Real time: control ticks at which no command answering the previous tick's state had arrived
        (the loop through the controllers missed its deadline; the modules kept the newest command)."""
        self._newest_command_stamp_ns = None
        self._publish_wall = {}
        """Stamp (ns) -> wall time (s, monotonic) the state was published, for the last few ticks."""
        self._previous_status = np.zeros(n, dtype=np.uint8)
        # A child logger per protection, made once: rclpy throttles per logger (and call site).
        self._protection_loggers = {key: self.get_logger().get_child(key) for key in self.safety_events}
        self.command_latency = self.diagnostics.durations('command_latency')
        """Wall time (s) from publishing a state to receiving the valid command answering it."""
        # A tick is a control period stepped (re-sends of an unanswered state are not); its compute time is
        # the physics with every substep and the muscle modules, and publishing the tick.
        self._advance = self.diagnostics.timed(self._advance)
        self._last_publish_wall = 0.0
        self._timer = None
        self._deadlines = None
        """Real time: the deadlines of the tick loop."""
        self._tick_thread = None
        self._stop = threading.Event()
        self._lock = threading.Lock()
        """Held by a tick and by a command (in real time they run in different threads) and by the
        viewer's snapshot."""
        self._viewer = None
        if viewer:
            from aic_render.viewer import LiveViewer
            self._viewer = LiveViewer(self.robot_model, model_error_scale, self.sim.model.nq, n,
                                      self._viewer_snapshot, self.get_logger().info, self.get_logger().warning)
            self._viewer.start()
        self._autostart_timer = None
        if autostart and self.start_required:
            self.get_logger().info(f'starting once subscribed: {self.start_wait_for}')
            self._autostart_timer = self.create_timer(0.1, self._on_autostart_timer)
        elif autostart:
            self.start()
        else:
            self.get_logger().info('waiting for ~/start')

    # --- start ----------------------------------------------------------------------------------------------
    def _unmatched(self) -> str:
        return unmatched_subscriptions(self, (self.state_pub, self.joint_pub, self.clock_pub, self.vision_pub),
                                       self.start_required)

    def _on_autostart_timer(self) -> None:
        unmatched = self._unmatched()
        if unmatched:
            self.get_logger().info(f'not started: {unmatched}', throttle_duration_sec=5.0)
            return
        self.destroy_timer(self._autostart_timer)
        self.start()

    def _on_start(self, request, response):
        if self.started:
            response.success, response.message = False, 'already started'
        elif self._autostart_timer is not None:
            response.success, response.message = False, 'autostart: starts by itself once subscribed'
        elif unmatched := self._unmatched():
            response.success, response.message = False, f'subscriptions not yet matched: {unmatched}'
        else:
            self.start()
            response.success, response.message = True, f'started in {self.mode_name} mode'
        return response

    def start(self) -> None:
        self.started = True
        if self.lockstep:
            self._first_tick_ns = self.sim.time_ns
            self._publish_tick()
            self._timer = self.create_timer(min(self.resend_period, 0.1), self._on_resend_timer)
        else:
            self._deadlines = DeadlineClock(round(self.control_period * 1e9), time.monotonic_ns())
            self._tick_thread = threading.Thread(target=self._run_ticks, name='sim_ticks', daemon=True)
            self._tick_thread.start()
        self.get_logger().info(f'started: {self.mode_name}, {self.control_rate:g} Hz, '
                               f'{self.sim.substeps_for(self.control_period)} substeps per tick')

    # --- inputs ---------------------------------------------------------------------------------------------
    def _validate(self, msg) -> str:
        return check_muscle_command(msg, self.muscle_names, self.max_current) or check_stamp(msg.header.stamp)

    def _on_command(self, msg) -> None:
        """A MuscleCommand, typed or decoded from its bytes."""
        with self._lock:
            self._apply_command(msg)

    def _apply_command(self, msg: MuscleCommand) -> None:
        # Real time applies the newest command every tick, so an older one arriving late must not replace
        # it: out-of-order stamps are refused. Lockstep applies only the stamp of the tick it waits on and
        # ignores any other (below), a late re-send included.
        order = None if self.lockstep else self.command_order
        if not self.rejects.admit(COMMAND_TOPIC, self._validate(msg), order, msg.header.stamp):
            return
        stamp_ns = stamp_to_ns(msg.header.stamp)
        sent = self._publish_wall.pop(stamp_ns, None)
        if sent is not None:
            self.command_latency.add(time.monotonic() - sent)
        if not self.lockstep:
            self._newest_command_stamp_ns = stamp_ns
            now = time.monotonic()
            if self._newest_currents is None and self._last_command_wall is not None:
                self.get_logger().info(f'valid commands again after {now - self._last_command_wall:.2f} s: '
                                       'current control resumed')
            self._newest_currents = np.asarray(msg.current, dtype=float)
            self._last_command_wall = now
            return
        if not self.started or stamp_ns != self.sim.time_ns:
            # A re-sent answer to a tick already advanced past, or one from another run: not ours to answer.
            self.ignored_stamps += 1
            self.get_logger().debug(f'ignored a command with stamp {stamp_ns} ns '
                                    f'(waiting on {self.sim.time_ns} ns)', throttle_duration_sec=2.0)
            return
        self._advance(np.asarray(msg.current, dtype=float))

    # --- update ---------------------------------------------------------------------------------------------
    def _run_ticks(self) -> None:
        """Real time: sleep until each deadline, then tick, until the node is destroyed."""
        while not self._stop.is_set():
            deadline = self._deadlines.next(time.monotonic_ns())
            if self._stop.wait(max(0.0, (deadline - time.monotonic_ns()) * 1e-9)):
                return
            with self._lock:
                self._on_control_timer()

    def destroy_node(self):
        self._stop.set()
        if self._tick_thread is not None:
            self._tick_thread.join(timeout=5.0)
        if self._viewer is not None:
            self._viewer.stop()
        return super().destroy_node()

    def _viewer_snapshot(self) -> tuple:
        """(qpos, load-cell tensions N, sim time s), copied between two ticks."""
        with self._lock:
            return self.sim.data.qpos.copy(), self.sim.muscle_tension.copy(), self.sim.time

    def _on_control_timer(self) -> None:
        if self._newest_currents is not None and \
                time.monotonic() - self._last_command_wall > self.command_timeout:
            self._newest_currents = None
            self.watchdog_trips += 1
            self.get_logger().warning(
                f'no valid {COMMAND_TOPIC} for {self.command_timeout:g} s: every module in safe hold at '
                f'{self.sim.bias_tension:.1f} N')
        if self._newest_command_stamp_ns != self.sim.time_ns:
            self.missed_ticks += 1
        self._advance(self._newest_currents)

    def _on_resend_timer(self) -> None:
        if not self._held and time.monotonic() - self._last_publish_wall >= self.resend_period:
            self._publish_tick()

    def _advance(self, currents) -> None:
        """Step one control period (``currents`` in A, or None for safe hold) and publish the new tick (or
        hold it for the recorder)."""
        self.sim.step(currents, self.control_period)
        self._report_protection()
        if self._recorder_behind():
            self._held, self._held_since = True, time.monotonic()
            self.recorder_holds += 1
            return
        self._publish_tick()

    def _recorder_behind(self) -> bool:
        if self._recorder_window_ns is None:
            return False
        recorded = self._recorded_ns if self._recorded_ns is not None else self._first_tick_ns
        return self.sim.time_ns - recorded > self._recorder_window_ns

    def _on_recorder_progress(self, msg: Time) -> None:
        with self._lock:
            progress = stamp_to_ns(msg)
            if self._recorded_ns is None or progress > self._recorded_ns:
                self._recorded_ns = progress
            if self._held and not self._recorder_behind():
                self._held = False
                self.recorder_wait += time.monotonic() - self._held_since
                self._publish_tick()

    def diagnostic_events(self) -> dict:
        return {'watchdog_trips': self.watchdog_trips, **self.safety_events}

    def diagnostic_counters(self) -> dict:
        return {'ignored_stamps': self.ignored_stamps, 'missed_ticks': self.missed_ticks,
                'vision_frames': self.vision.frames_captured if self.vision is not None else 0,
                'skipped_ticks': self._deadlines.skipped if self._deadlines is not None else 0,
                'recorder_holds': self.recorder_holds, 'recorder_wait_s': f'{self.recorder_wait:.3f}',
                'sim_time_s': f'{self.sim.time:.3f}'}

    def standing_fault(self) -> str:
        if not self.lockstep and self._newest_currents is None and self._last_command_wall is not None:
            return (f'no valid {COMMAND_TOPIC} for {time.monotonic() - self._last_command_wall:.1f} s: every '
                    'module in safe hold')
        return ''

    def _report_protection(self) -> None:
        status = self.sim.muscle_status
        entered = status & ~self._previous_status
        self._previous_status[:] = status
        if not entered.any():
            return
        for key, flag in (('tension_limited', MuscleState.STATUS_TENSION_LIMITED),
                          ('derated', MuscleState.STATUS_DERATED)):
            muscles = [name for name, bits in zip(self.muscle_names, entered) if bits & flag]
            if muscles:
                self.safety_events[key] += len(muscles)
                self._protection_loggers[key].warning(f'{key.replace("_", " ")}: {", ".join(muscles)}',
                                                      throttle_duration_sec=1.0)

    def _publish_tick(self) -> None:
        sim = self.sim
        stamp_ns = sim.time_ns
        state = self._state_out
        state.set_stamp_ns(stamp_ns)
        state.length[:] = sim.muscle_length
        state.velocity[:] = sim.muscle_velocity
        state.tension[:] = sim.muscle_tension
        state.temperature[:] = sim.muscle_temperature
        state.current[:] = sim.muscle_current
        state.status[:] = sim.muscle_status
        joints = self._joint_out
        joints.set_stamp_ns(stamp_ns)
        joints.position[:] = sim.joint_positions
        joints.velocity[:] = sim.joint_velocities
        # The tick path's input first: the controllers start on it while the rest is published.
        self.state_pub.publish(state.to_bytes())
        ns_to_stamp(stamp_ns, self._clock_msg.clock)
        self.clock_pub.publish(self._clock_msg)
        self.joint_pub.publish(joints.to_bytes())
        if self.vision is not None:
            for capture_ns, angles in self.vision.tick(stamp_ns, sim.joint_positions):
                frame = JointState()
                ns_to_stamp(capture_ns, frame.header.stamp)
                if angles is not None:
                    frame.name = self.vision_joint_names
                    frame.position = angles.tolist()
                self.vision_pub.publish(frame)
        self.ticks_published += 1
        self._last_publish_wall = time.monotonic()
        self._publish_wall.setdefault(stamp_ns, self._last_publish_wall)   # a re-send keeps the first time
        if len(self._publish_wall) > _PUBLISH_TIMES_KEPT:
            del self._publish_wall[next(iter(self._publish_wall))]   # the oldest: dicts keep insertion order


def main(args=None):
    spin_node(MuscleDriverSimNode, args)


if __name__ == '__main__':
    main()
