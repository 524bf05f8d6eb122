"""The fault scenarios (run_faults; its command line is ``fault_cli``): crash each controller process in the
middle of a real-time run, restart it, and measure what the muscle modules did and how long the graph took to
recover.

Scenarios (SCENARIOS), one per process that can crash:

- a controller node alone: joint_angle_ekf, antagonist_inhibition, muscle_stiffness_controller,
  joint_space_controller, motor_current_controller, each in the graph of launch_graph.sh ``--layout
  separate`` (every node its own process: the scenario is about one node dying while the rest run on);
- ``controllers``: the container of ``--layout composed`` (aic_common's component_container), which runs
  every controller of the tick path (joint_angle_ekf, antagonist_inhibition, muscle_stiffness_controller,
  motor_current_controller) and the geometric model server in one process: killing it kills them all at
  once, and only the sim runs on.

Each scenario chooses its layout and passes it to the launcher, whatever ``$AIC_LAYOUT`` says: the
runner has no ``--layout`` of its own, as the other graph tools have (the process killed decides it).

Each scenario is a fresh real-time elbow graph (scripts/launch_graph.sh --keep-going, so the others run on
when one process dies):

1. settle: the elbow is commanded to ``--target`` deg; once within ``--tolerance`` of it, held for
   ``--settle`` s;
2. kill: SIGKILL to the process's group (a crash: no clean-up, no last message);
3. outage: ``--outage`` s without it;
4. restart: the process again, with its own command line (the first line of its log, ``<killed>.log``, as
   launch_graph wrote it: the container's is the whole container's), and again if it has no output after
   ``--restart-retry`` s (``restart_attempts`` in the report);
5. recover: from the first output after the restart (at most ``--startup-timeout`` s), ``--recover`` s more.

Measured from what this runner receives (/muscle_states, the killed process's output topic: for the
container, /muscle_commands of its last node on the tick path; the ground-truth elbow angle): whether every
other process still runs (for the container: the sim), the sim's tick rate during the outage, when every
module settled at T_bias (and whether the driver reported its own safe hold), the peak tension during the
outage, and after the restart when the process's output came back and when the elbow was back within
``--tolerance`` deg of the target: the result of each scenario, a row of faults.json and of the table of
``fault_tables``.

Expected behaviour (docs/architecture.md): a dead EKF or AIC leaves the MSC without fresh stiffness, so after
its ``stiffness_timeout`` it commands T_bias to every muscle; a dead MSC or JSC leaves the current controller
without fresh target tensions, so after its ``target_timeout`` it regulates every muscle to T_bias; a dead
current controller leaves the driver without commands, so after ``command_timeout`` the modules' firmware
holds T_bias (safe hold). A dead container is every controller dead at once: none is left to fall back,
and nobody commands the driver, so, as after a dead current controller, the driver's command watchdog puts
every module in safe hold at T_bias after ``command_timeout``. In every case the elbow goes limp with taut
wires, and control resumes when the process is back.

``--sched-priority N`` runs this runner and every node of the graph (the restarted one too) at SCHED_FIFO
priority N, as a robot's controllers would run: on a machine busy with other work, processes of the default
scheduler go without CPU for up to a second at a time, and the sim and this runner with them (measured,
docs/notebook.md "The stall after a SIGKILL").
"""

import math
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
from sensor_msgs.msg import JointState

from aic_analysis.fault_metrics import Series, outage_metrics, recovery_metrics
from aic_common.node.qos import REALTIME_CONTROL_QOS, CommandPublisher
from aic_common.timing.scheduling import alive, apply_scheduling
from aic_interfaces.msg import MuscleState
from aic_tools.topics import TOPIC_TYPES, import_message_type
from kengoro_description import load_description

from .graph_tools import launcher_arguments, spin_for
from .processes import stop_launched

SCENARIOS = {
    # killed process (launch_graph's name for it): (controller of the graph, its output topic, the layout)
    'joint_angle_ekf': ('jaic', '/estimated_joint_states', 'separate'),
    'antagonist_inhibition': ('jaic', '/muscle_stiffness', 'separate'),
    'muscle_stiffness_controller': ('jaic', '/muscle_tension_targets', 'separate'),
    'joint_space_controller': ('jsc', '/muscle_tension_targets', 'separate'),
    'motor_current_controller': ('jaic', '/muscle_commands', 'separate'),
    # The composed layout's container of every controller: its last node on the tick path is the current
    # controller, so its output is /muscle_commands (and the driver's watchdog must trip without it).
    'controllers': ('jaic', '/muscle_commands', 'composed'),
}
"""Every controller process that can be killed: the graph it is killed in, the topic it publishes and the
layout of launch_graph.sh that makes it a process of its own (a node alone, or the container)."""
MODEL = 'elbow'
JOINT = 'elbow_pitch'
SAFE_TENSION = load_description(MODEL).module.bias_tension
"""T_bias and the modules' safe-hold tension (N): the description's."""
SAFE_TOLERANCE = 4.0
"""N: a module counts as at T_bias within this band (load-cell noise 0.5 N, the hold loop's ripple)."""
POLL = 0.02
"""s: spin period of the runner."""


class ScenarioError(RuntimeError):
    """A scenario could not be run (the graph did not come up)."""


class Observer:
    """What the runner receives during one scenario, stamped with its own wall clock on arrival.

    Newest-only subscriptions (as a real-time controller's): the receive time is then the time the message
    was sent, give or take the delivery. With the graph's deep reliable queues the runner, sharing two cores
    with six nodes at 500 Hz, fell behind by up to 2.4 s and timed the outage by when it read the backlog."""

    def __init__(self, node, output_topic):
        self.tension, self.status, self.angle, self.output_times = [], [], [], []
        self.sim_time = []
        """(arrival, [the state's stamp (s, sim time)]): how far the sim itself got, whatever the runner
        missed."""
        self.muscle_names = None
        self._node = node
        self._subscriptions = [
            node.create_subscription(MuscleState, '/muscle_states', self._on_states, REALTIME_CONTROL_QOS),
            node.create_subscription(JointState, '/ground_truth/joint_states', self._on_joints,
                                     REALTIME_CONTROL_QOS),
            node.create_subscription(import_message_type(TOPIC_TYPES[output_topic]), output_topic,
                                     lambda _: self.output_times.append(time.monotonic()), REALTIME_CONTROL_QOS),
        ]

    def _on_states(self, msg):
        now = time.monotonic()
        self.muscle_names = list(msg.name)
        self.tension.append((now, list(msg.tension)))
        self.status.append((now, list(msg.status)))
        self.sim_time.append((now, [msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9]))

    def _on_joints(self, msg):
        if JOINT in msg.name:
            self.angle.append((time.monotonic(), [msg.position[list(msg.name).index(JOINT)]]))

    def close(self):
        for subscription in self._subscriptions:
            self._node.destroy_subscription(subscription)


def node_pids(launcher_log: Path) -> dict:
    """process name -> pid, from launch_graph's 'started NAME (pid N)' lines: a node alone, or a container
    ('started controllers (pid N), log PATH: container of ...')."""
    pids = {}
    for line in launcher_log.read_text(errors='replace').splitlines():
        if line.startswith('launch_graph: started '):
            name, rest = line[len('launch_graph: started '):].split(' (pid ', 1)
            pids[name] = int(rest.split(')', 1)[0])
    return pids


def run_scenario(node, killed: str, options, output_dir: Path) -> dict:
    controller, output_topic, layout = SCENARIOS[killed]
    log_dir = output_dir / 'logs' / killed
    log_dir.mkdir(parents=True, exist_ok=True)
    launcher_log = log_dir / 'launch_graph.log'
    command = [options.launcher, '--model', MODEL, '--controller', controller, '--mode', 'realtime',
               '--keep-going', '--layout', layout, '--sim-param', f'control_rate:={options.control_rate}']
    if options.sched_priority:
        command += ['--param', f'sched_priority:={options.sched_priority}']
    command += launcher_arguments(options)
    env = dict(os.environ, AIC_LOG_DIR=str(log_dir))
    target = math.radians(options.target)
    publisher = CommandPublisher(node, JointState, '/target_posture')
    observer = Observer(node, output_topic)
    restarted = None
    with open(launcher_log, 'w') as log:
        launcher = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                    start_new_session=True)
    try:
        def check_launcher():
            if launcher.poll() is not None:
                raise ScenarioError(f'{killed}: the graph stopped (status {launcher.returncode}); see '
                                    f'{launcher_log}')

        deadline = time.monotonic() + options.startup_timeout
        while len(observer.output_times) < 10:
            if time.monotonic() > deadline:
                raise ScenarioError(f'{killed}: no {output_topic} within {options.startup_timeout:.0f} s; '
                                    f'logs in {log_dir}')
            spin_for(node, 0.1, check_launcher, POLL)
        message = JointState()
        message.name = [JOINT]
        message.position = [target]
        publisher.publish(message)          # zero stamp: apply now
        # The controller needs the target's muscle lengths and ramps K up over t_k: wait until the elbow
        # is there, then hold it for --settle s.
        deadline = time.monotonic() + options.startup_timeout
        tolerance = math.radians(options.tolerance)
        while not (observer.angle and abs(observer.angle[-1][1][0] - target) <= tolerance):
            if time.monotonic() > deadline:
                raise ScenarioError(f'{killed}: the elbow did not reach {options.target:g} deg within '
                                    f'{options.startup_timeout:.0f} s; logs in {log_dir}')
            spin_for(node, 0.1, check_launcher, POLL)
        spin_for(node, options.settle, check_launcher, POLL)

        pids = node_pids(launcher_log)
        if killed not in pids:
            raise ScenarioError(f'{killed}: no such process in {launcher_log} (started: {", ".join(pids)})')
        kill_time = time.monotonic()
        os.killpg(pids[killed], signal.SIGKILL)
        spin_for(node, options.outage, check_launcher, POLL)
        others = {name: alive(pid) for name, pid in pids.items() if name != killed}

        node_log = log_dir / f'{killed}.log'
        restart_command = node_log.read_text(errors='replace').splitlines()[0].split()
        restart_time = time.monotonic()

        def restart(attempt):
            with open(log_dir / f'{killed}.restarted.log', 'w' if attempt == 1 else 'a') as log:
                log.write(f'--- restart attempt {attempt}\n')
                log.flush()
                return subprocess.Popen(restart_command, stdout=log, stderr=subprocess.STDOUT,
                                        start_new_session=True)

        restarted, attempts = restart(1), 1
        # A restart takes as long as the process's start-up (imports, description, DDS discovery; for the
        # container, every node's): several seconds on a busy machine. Wait for its first output, then watch
        # the recovery for --recover s.
        # A restarted node that is up but has no output after --restart-retry s is restarted again, as a
        # supervisor would: now and then (1 run in about 10) a node restarted after a SIGKILL exchanged no
        # data with the graph for a minute (Fast DDS over UDPv4; not understood, docs/notebook.md "Reliability").
        deadline = restart_time + options.startup_timeout
        retry_at = restart_time + options.restart_retry
        while not any(t >= restart_time for t in observer.output_times[-50:]):
            if time.monotonic() > deadline:
                break
            if restarted.poll() is not None or time.monotonic() > retry_at:
                stop_launched((restarted,), timeout=5.0)
                restarted, attempts = restart(attempts + 1), attempts + 1
                retry_at = time.monotonic() + options.restart_retry
            spin_for(node, 0.1, check_launcher, POLL)
        spin_for(node, options.recover, check_launcher, POLL)
        end_time = time.monotonic()
        restarted_alive = restarted.poll() is None
    finally:
        observer.close()
        publisher.destroy()
        stop_launched((restarted, launcher), timeout=15.0)

    width = len(observer.muscle_names or [])
    tension = Series.from_samples(observer.tension, width)
    status = Series.from_samples([(t, s) for t, s in observer.status if len(s) == width], width)
    angle = Series.from_samples(observer.angle, 1)
    sim_time = Series.from_samples(observer.sim_time, 1)
    np.savez_compressed(log_dir / 'series.npz', kill_time=kill_time, restart_time=restart_time,
                        tension_t=tension.t, tension=tension.values, status_t=status.t, status=status.values,
                        sim_time_t=sim_time.t, sim_time=sim_time.values,
                        angle_t=angle.t, angle=angle.values, output_times=np.asarray(observer.output_times))
    result = {'killed': killed, 'controller': controller, 'layout': layout,
              'others_alive': all(others.values()),
              'dead_others': sorted(name for name, ok in others.items() if not ok),
              'restarted_alive': restarted_alive, 'restart_attempts': attempts,
              'outage_s': restart_time - kill_time,
              'recover_window_s': end_time - restart_time}
    result.update(outage_metrics(tension, status, kill_time, restart_time, SAFE_TENSION, SAFE_TOLERANCE,
                                 MuscleState.STATUS_SAFE_HOLD, sim_time))
    result.update(recovery_metrics(observer.output_times, angle, restart_time, target,
                                   math.radians(options.tolerance)))
    before = angle.between(kill_time - 1.0, kill_time)
    result['angle_before_kill_deg'] = float(math.degrees(before.values[-1, 0])) if len(before.t) else None
    lowest = angle.between(kill_time, restart_time)
    result['angle_end_of_outage_deg'] = float(math.degrees(lowest.values[-1, 0])) if len(lowest.t) else None
    return result


def run_scenarios(node, options, output_dir, results: list) -> None:
    """Run the scenarios in turn, appending each result to ``results``."""
    apply_scheduling(node.get_logger(), options.sched_priority, '')
    for killed in options.scenarios:
        print(f'[faults] {killed}: settle {options.settle:g} s, kill, {options.outage:g} s outage, restart, '
              f'{options.recover:g} s', flush=True)
        results.append(run_scenario(node, killed, options, output_dir))
