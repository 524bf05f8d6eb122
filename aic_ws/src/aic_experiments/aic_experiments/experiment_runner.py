"""An experiment run with each controller, recorded and analysed: run_experiment's work (its command line
is ``experiment_cli``).

Per controller: start scripts/launch_graph.sh (lockstep, recording results/<exp>/<controller>.mcap) in its
own process group; publish every stamped target of the experiment up front on /target_posture and its latched
twin (aic_common.node.qos.CommandPublisher: transient local, deep enough for all of them); wait until the
controller and the recorder have subscribed and the recorder has matched every per-tick publisher the runner
sees (its check_matched service); call the sim's start service; show progress while /clock runs; stop the graph
(SIGINT to the launcher, which stops its nodes and lets the recorder finish the file) when the clock reaches the
experiment's duration. Then the analysis writes summary.md, summary.json and the figure, and the summary table
is printed. The experiment as run (the file with any --sim-param applied) is kept as experiment.yaml beside the
bags, for ``analyze_experiment --experiment <results>/experiment.yaml`` and as the record of what was run. Last,
unless --no-video, the video and the stills are rendered from the bags (aic_render's render_experiment, in a
process of its own: after the run, so it never touches the run's timing); where rendering cannot start the
experiment still succeeds, and one line says why no video was written."""

import os
import subprocess
import sys
import time
from pathlib import Path

import rclpy
import yaml
from builtin_interfaces.msg import Time
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from aic_analysis.cli import run_analysis
from aic_analysis.experiment import parse_experiment
from aic_common.node.diagnostics import DIAGNOSTICS_TOPIC
from aic_common.node.qos import RECORDER_PROGRESS_QOS, CommandPublisher, control_subscription_qos
from aic_common.ros_domain import graph_domain
from aic_common.stamps import ns_to_stamp, stamp_to_ns
from aic_interfaces.srv import CheckPublishersMatched
from aic_tools.topics import DEFAULT_RECORDED_TOPICS, LATCHED_TOPICS, RECORDER_PROGRESS_TOPIC

from .graph_tools import POLL_PERIOD, aic_root, launcher_arguments, run_with_node, spin_until
from .processes import stop_launched

TARGET_SUBSCRIBERS = ('antagonist_inhibition', 'joint_space_controller')
"""Nodes that take /target_posture (one of them runs, depending on the controller)."""

RECORDER_NODE = 'mcap_recorder'
START_SERVICE = '/muscle_driver_sim/start'
CHECK_MATCHED_SERVICE = f'/{RECORDER_NODE}/check_matched'


class GraphError(RuntimeError):
    """The graph did not come up, stalled or a node died."""


def target_messages(experiment) -> list:
    messages = []
    for target in experiment.targets():
        message = JointState()
        message.name = list(target.positions)
        message.position = [float(v) for v in target.positions.values()]
        ns_to_stamp(round(target.stamp * 1e9), message.header.stamp)
        messages.append(message)
    return messages


def _tail(path: Path, lines: int = 25) -> str:
    try:
        return '\n'.join(path.read_text(errors='replace').splitlines()[-lines:])
    except OSError:
        return f'(no log at {path})'


class ControllerRun:
    """One controller's run of the experiment."""

    def __init__(self, experiment, controller, output_dir: Path, options):
        self.experiment = experiment
        self.controller = controller
        self.bag_path = output_dir / f'{controller}.mcap'
        self.log_dir = output_dir / 'logs' / controller
        self.launcher_log = self.log_dir / 'launch_graph.log'
        self.options = options
        self.launcher = None
        self.sim_time = None
        self.clock_count = 0
        self.recorded_ns = None
        """Lockstep: the newest tick (ns) the recorder reports holding on every per-tick topic."""

    def _launch(self):
        self.log_dir.mkdir(parents=True, exist_ok=True)
        if self.bag_path.exists():
            self.bag_path.unlink()
        command = [self.options.launcher, '--model', self.experiment.robot_model, '--controller', self.controller,
                   '--mode', self.options.mode, '--record', str(self.bag_path),
                   '--sim-param', 'autostart:=false']
        for name, value in self.experiment.sim_parameters.items():
            command += ['--sim-param', f'{name}:={value}']
        for name, value in self.experiment.controller_parameters.items():
            command += ['--controller-param', f'{name}:={value}']
        learning = self.experiment.learning
        if learning.get('learn'):
            command += ['--learn', str(self.bag_path.with_name(f'{self.controller}_learned_model.yaml'))]
            if 'held_out' in learning:
                command += ['--learner-param', f'held_out_frames:={int(learning["held_out"])}']
        if learning.get('start_model'):
            command += ['--polynomial-file', str(aic_root() / learning['start_model'])]
        for name, value in self.experiment.recorder_parameters.items():
            # A list goes as one word (the launcher passes each parameter as one argument).
            text = '[' + ','.join(str(v) for v in value) + ']' if isinstance(value, (list, tuple)) else value
            command += ['--recorder-param', f'{name}:={text}']
        if self.experiment.ground_truth_estimate:
            command += ['--controller-remap', '/estimated_joint_states:=/ground_truth/joint_states']
        command += launcher_arguments(self.options)
        env = dict(os.environ, AIC_LOG_DIR=str(self.log_dir))
        with open(self.launcher_log, 'w') as log:
            # Its own process group: a Ctrl-C on the terminal reaches only this runner, which stops the
            # launcher once, in order.
            self.launcher = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                             start_new_session=True)

    def _check_launcher(self, what: str):
        if self.launcher.poll() is not None:
            at = '' if self.sim_time is None else f' at sim time {self.sim_time:.3f} s'
            raise GraphError(f'{self.controller}: the graph stopped {what}{at} (launch_graph exit status '
                             f'{self.launcher.returncode}). Launcher output ({self.launcher_log}):\n'
                             f'{_tail(self.launcher_log)}\nNode logs: {self.log_dir}')

    def _wait(self, node, condition, what: str, timeout: float):
        if not spin_until(node, condition, timeout, lambda: self._check_launcher(f'while waiting for {what}')):
            raise GraphError(f'{self.controller}: timed out after {timeout:.0f} s waiting for {what}. '
                             f'Node logs: {self.log_dir}')

    def _on_recorded(self, message):
        self.recorded_ns = max(stamp_to_ns(message), self.recorded_ns or 0)

    def _on_clock(self, message):
        self.sim_time = message.clock.sec + message.clock.nanosec * 1e-9
        self.clock_count += 1

    def run(self, node):
        targets = target_messages(self.experiment)
        publisher = CommandPublisher(node, JointState, '/target_posture', len(targets))
        # The clock's QoS of the mode: reliable in lockstep, as the sim's writer; best effort in real time.
        clock_subscription = node.create_subscription(Clock, '/clock', self._on_clock,
                                                      control_subscription_qos(self.options.mode == 'lockstep'))
        progress_subscription = node.create_subscription(Time, RECORDER_PROGRESS_TOPIC, self._on_recorded,
                                                         RECORDER_PROGRESS_QOS)
        try:
            for message in targets:
                publisher.publish(message)
            self._launch()
            self._run_graph(node, publisher)
        finally:
            self.stop()
            if rclpy.ok():
                node.destroy_subscription(clock_subscription)
                node.destroy_subscription(progress_subscription)
                publisher.destroy()

    def _subscribers(self, node, topic):
        return {info.node_name for info in node.get_subscriptions_info_by_topic(topic)}

    def _run_graph(self, node, publisher):
        timeout = self.options.startup_timeout
        self._wait(node, lambda: bool(self._subscribers(node, '/target_posture') & set(TARGET_SUBSCRIBERS)),
                   'the controller to subscribe to /target_posture', timeout)
        recorded = self.experiment.recorder_parameters.get('topics') or DEFAULT_RECORDED_TOPICS
        self._wait(node, lambda: all(RECORDER_NODE in self._subscribers(node, t) for t in recorded),
                   'the recorder to subscribe to every recorded topic', timeout)
        if not publisher.wait_for_all_acked(Duration(seconds=timeout)):
            raise GraphError(f'{self.controller}: the targets were not acknowledged within {timeout:.0f} s')
        # The sim checks its own writers; the controllers' writers are checked from the recorder's side.
        self._call_until_success(node, CheckPublishersMatched, CHECK_MATCHED_SERVICE,
                                 lambda: self._matched_request(node, recorded), timeout)
        # The sim refuses until it sees the recorder and every known subscription is matched.
        self._call_until_success(node, Trigger, START_SERVICE, Trigger.Request, timeout)
        self._follow_clock(node)
        if self.options.mode == 'lockstep' and '/muscle_states' in recorded:
            # The recorder is in the lockstep handshake, up to RECORDER_WINDOW_TICKS behind the sim: stopped
            # now, the writers would take the ticks it has yet to receive with them. It reports every
            # quarter window while the graph runs on, so this waits for less than a window of ticks.
            end_ns = round(self.experiment.duration * 1e9)
            self._wait(node, lambda: self.recorded_ns is not None and self.recorded_ns >= end_ns,
                       f'the recorder to hold every tick up to {self.experiment.duration:.2f} s',
                       self.options.stall_timeout)

    def _matched_request(self, node, recorded):
        """The per-tick publishers the runner's graph shows on the recorded topics (every node but itself)."""
        request = CheckPublishersMatched.Request()
        for topic in recorded:
            if topic in LATCHED_TOPICS or topic == DIAGNOSTICS_TOPIC:
                continue  # the targets are acknowledged above; diagnostics need no first message
            for info in node.get_publishers_info_by_topic(topic):
                if info.node_name != node.get_name():
                    request.topic.append(topic)
                    request.publisher_node.append(info.node_name)
        return request

    def _call_until_success(self, node, service_type, name: str, make_request, timeout: float):
        """Call ``name`` every POLL_PERIOD until it answers success (GraphError after ``timeout`` s)."""
        client = node.create_client(service_type, name)
        try:
            self._wait(node, lambda: client.service_is_ready(), f'the service {name}', timeout)
            deadline = time.monotonic() + timeout
            while True:
                future = client.call_async(make_request())
                self._wait(node, future.done, f'the answer of {name}', timeout)
                response = future.result()
                if response.success:
                    return
                if time.monotonic() > deadline:
                    raise GraphError(f'{self.controller}: {name} refused: {response.message}')
                time.sleep(POLL_PERIOD)
        finally:
            node.destroy_client(client)

    def _follow_clock(self, node):
        duration = self.experiment.duration
        started = last_report = last_advance = time.monotonic()
        last_time, last_count, reported_time = self.sim_time, self.clock_count, self.sim_time or 0.0
        while self.sim_time is None or self.sim_time < duration:
            self._check_launcher('before the end of the experiment')
            rclpy.spin_once(node, timeout_sec=POLL_PERIOD)
            now = time.monotonic()
            if self.sim_time != last_time:
                last_time, last_advance = self.sim_time, now
            elif now - last_advance > self.options.stall_timeout:
                raise GraphError(f'{self.controller}: the sim clock stalled at '
                                 f'{self.sim_time if self.sim_time is not None else 0.0:.3f} s for '
                                 f'{self.options.stall_timeout:.0f} s (a node not answering in lockstep?). '
                                 f'Node logs: {self.log_dir}')
            if now - last_report >= 1.0:
                sim_now = self.sim_time or 0.0
                ticks = (self.clock_count - last_count) / (now - last_report)
                speed = (sim_now - reported_time) / (now - last_report)
                print(f'[{self.controller}] sim {sim_now:6.2f} / {duration:.2f} s  {ticks:6.0f} ticks/s  '
                      f'{speed:5.2f}x real time', flush=True)
                last_report, last_count, reported_time = now, self.clock_count, sim_now
        elapsed = time.monotonic() - started
        print(f'[{self.controller}] done: {self.sim_time:.2f} s sim time in {elapsed:.1f} s', flush=True)

    def stop(self):
        """SIGINT to the launcher (it stops its nodes, the recorder finishes the bag); after the timeout, or
        if a node outlived the launcher, SIGKILL to everything left in the launcher's session (its nodes
        run in process groups of their own, so killing the launcher's group would orphan them, and an
        orphaned graph would drive the next controller's run)."""
        if self.launcher is None:
            return
        late, leftover = stop_launched([self.launcher], self.options.stop_timeout)
        if late:
            print(f'[{self.controller}] launch_graph did not stop in {self.options.stop_timeout:.0f} s; '
                  'killed it and its nodes', file=sys.stderr)
        if leftover:
            print(f'[{self.controller}] killed {len(leftover)} process(es) left by launch_graph: '
                  f'{", ".join(leftover)}', file=sys.stderr)
        if self.launcher.returncode != 0:
            print(f'[{self.controller}] launch_graph exited with status {self.launcher.returncode}; see '
                  f'{self.launcher_log}', file=sys.stderr)


def experiment_as_run(path, sim_parameters) -> dict:
    """The experiment file's contents with ``sim_parameters`` ((name, value) pairs) set over its own."""
    data = yaml.safe_load(Path(path).read_text())
    data['sim_parameters'] = {**(data.get('sim_parameters') or {}), **dict(sim_parameters)}
    return data


def run_follow_ups(experiment, output_dir: Path, controller: str, options, args) -> None:
    """A learning experiment's follow-ups (issue 17): each experiment of ``learning.then`` with the learned
    model (``<name>_learned``) and with the geometric one (``<name>_geometric``), ``learning.then_controllers``
    each, then the learning summary (aic_analysis.learning) into summary.json and learning.md."""
    from aic_analysis.learning import summarise_learning, summary_table
    learned = output_dir / f'{controller}_learned_model.yaml'
    if not learned.exists():
        sys.exit(f'{experiment.name}: the learner wrote no model ({learned}); no follow-ups')
    runs = {}
    for name in experiment.learning['then']:
        for variant, start_model in (('geometric', ''), ('learned', str(learned))):
            data = experiment_as_run(aic_root() / 'config/experiments' / f'{name}.yaml', options.sim_param)
            data['learning'] = {'start_model': start_model} if start_model else {}
            follow = parse_experiment(data)
            follow_dir = output_dir / f'{name}_{variant}'
            follow_dir.mkdir(parents=True, exist_ok=True)
            (follow_dir / 'experiment.yaml').write_text(f'# {name} with the {variant} model (learning follow-up)\n'
                                                        + yaml.safe_dump(data, sort_keys=False))
            chosen = list(experiment.learning.get('then_controllers') or follow.controllers)
            with graph_domain():
                status = run_with_node(
                    'run_experiment',
                    lambda node, follow=follow, follow_dir=follow_dir, chosen=chosen: [
                        ControllerRun(follow, c, follow_dir, options).run(node) for c in chosen],
                    (GraphError,), args)
            if status:
                sys.exit(status)
            runs[(name, variant)] = (follow, follow_dir, run_analysis(follow, follow_dir, chosen))
    summary = summarise_learning(experiment, output_dir, controller, runs)
    print(summary_table(summary))


def write_video(output_dir: Path, controllers) -> int:
    """Render the run's video and stills (render_experiment, which prints its line: the video and its wall
    time, or why there is none) in a process of its own: a renderer that crashes takes no result with it.
    Returns its exit status; never raises."""
    command = [sys.executable, '-m', 'aic_render.cli', '--results', str(output_dir), '--controllers',
               *controllers]
    try:
        status = subprocess.run(command).returncode
    except OSError as error:
        print(f'no video: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print('no video: interrupted', file=sys.stderr)
        return 130
    if status < 0:
        print(f'no video: the renderer was killed by signal {-status}', file=sys.stderr)
    return status
