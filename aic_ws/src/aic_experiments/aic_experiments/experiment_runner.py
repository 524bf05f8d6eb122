"""run_experiment: run an experiment with each controller, record it, analyse it.

    run_experiment --experiment config/experiments/elbow.yaml [--controllers jaic msc] [--output results/elbow]
                   [--sim-param model_error_scale:=0.5 ...]

Per controller: start scripts/launch_graph.sh (lockstep, recording results/<exp>/<controller>.mcap) in its
own process group; publish every stamped target of the experiment up front on /target_posture and its latched
twin (aic_common.qos.CommandPublisher: transient local, deep enough for all of them); wait until the
controller and the recorder have subscribed and the recorder has matched every per-tick publisher the runner sees (its check_matched service); call the sim's
start service; show progress while /clock runs; stop the graph (SIGINT to the launcher, which stops
its nodes and lets the recorder finish the file) when the clock reaches the experiment's duration. Then the
analysis writes summary.md, summary.json and the figure, and the summary table is printed. The experiment as
run (the file with any --sim-param applied) is kept as experiment.yaml beside the bags, for
``analyze_experiment --experiment <results>/experiment.yaml`` and as the record of what was run. Last, unless
--no-video, the video and the stills are rendered from the bags (aic_render's render_experiment, in a process
of its own: after the run, so it never touches the run's timing); where rendering cannot start the
experiment still succeeds, and one line says why no video was written."""

import argparse
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import rclpy
import yaml
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from builtin_interfaces.msg import Time
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from aic_analysis.analysis import printed_summary, run_analysis
from aic_analysis.experiment import CONTROLLERS, parse_experiment
from aic_common.diagnostics import DIAGNOSTICS_TOPIC
from aic_common.qos import RECORDER_PROGRESS_QOS, CommandPublisher, control_subscription_qos
from aic_common.ros_domain import graph_domain
from aic_common.sync import ns_to_stamp, stamp_to_ns
from aic_interfaces.srv import CheckPublishersMatched
from aic_tools.topics import DEFAULT_RECORDED_TOPICS, LATCHED_TOPICS, RECORDER_PROGRESS_TOPIC

TARGET_SUBSCRIBERS = ('antagonist_inhibition', 'joint_space_controller')
"""Nodes that take /target_posture (one of them runs, depending on the controller)."""
RECORDER_NODE = 'mcap_recorder'
START_SERVICE = '/muscle_driver_sim/start'
CHECK_MATCHED_SERVICE = f'/{RECORDER_NODE}/check_matched'
POLL_PERIOD = 0.05
"""Wall time (s) between checks while waiting."""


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


def kill_session(session_id: int) -> list:
    """SIGKILL every process of the session ``session_id`` (Linux /proc); returns their command lines."""
    killed = []
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        pid = int(entry.name)
        try:
            if os.getsid(pid) != session_id:
                continue
            if (entry / 'stat').read_text().rsplit(')', 1)[1].split()[0] == 'Z':
                continue  # exited, waiting to be reaped
            command = (entry / 'cmdline').read_bytes().replace(b'\0', b' ').decode(errors='replace').strip()
            os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError, FileNotFoundError):
            continue
        killed.append(f'{pid} {command[:80]}')
    return killed


def stop_launched(processes, timeout: float) -> tuple:
    """Stop processes started in sessions of their own (a launcher and its nodes, a restarted node): SIGINT to
    each still running (a launcher stops its nodes, the recorder finishes its bag), then, once it has exited
    or after ``timeout`` s, SIGKILL to everything left in its session (the nodes run in process groups of
    their own, so killing a group would orphan them), and reap it. Returns (the processes that did not stop
    within the timeout, the command lines of the processes killed)."""
    processes = [process for process in processes if process is not None]
    for process in processes:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
    late, killed = [], []
    for process in processes:
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            late.append(process)
        killed += kill_session(process.pid)
        process.wait()
    return late, killed


def spin_until(node, condition, timeout: float, check=None, period: float = POLL_PERIOD) -> bool:
    """Spin ``node`` until ``condition()`` holds (True) or ``timeout`` s of wall time pass (False); ``check()``
    runs before every turn and raises to abort (the graph stopped)."""
    deadline = time.monotonic() + timeout
    while not condition():
        if check is not None:
            check()
        if time.monotonic() > deadline:
            return False
        rclpy.spin_once(node, timeout_sec=period)
    return True


def spin_for(node, seconds: float, check=None, period: float = POLL_PERIOD) -> None:
    """Spin ``node`` for ``seconds`` of wall time, ``check()`` before every turn (see ``spin_until``)."""
    spin_until(node, lambda: False, seconds, check, period)


def build_parser():
    parser = argparse.ArgumentParser(prog='run_experiment', description=__doc__.split('\n\n')[0])
    parser.add_argument('--experiment', required=True, help='experiment YAML (config/experiments/...)')
    parser.add_argument('--controllers', nargs='+', choices=CONTROLLERS,
                        help='subset of the experiment\'s controllers (default: all of them)')
    parser.add_argument('--sim-param', action='append', default=[], type=sim_parameter, metavar='NAME:=VALUE',
                        help='set a sim parameter over the experiment\'s sim_parameters (repeatable), e.g. '
                             'model_error_scale:=0.5 to run the same experiment on a robot nearer its model')
    add_graph_tool_arguments(parser, '<experiment name>')
    parser.add_argument('--mode', default='lockstep', choices=['lockstep', 'realtime'])
    parser.add_argument('--stall-timeout', type=float, default=30.0,
                        help='wall seconds without sim-clock progress before giving up')
    parser.add_argument('--stop-timeout', type=float, default=30.0,
                        help='wall seconds to wait for the launcher to stop the graph')
    parser.add_argument('--ground-truth-estimate', action='store_true',
                        help='a diagnostic, never a controller (no robot has its true joint angles): the '
                             'controller node reads /ground_truth/joint_states in place of '
                             '/estimated_joint_states, which separates what the estimate does from what the '
                             'decision does; the EKF runs and is recorded as ever (the file\'s '
                             '"diagnostic: {ground_truth_estimate: true}", kept in experiment.yaml and the summary)')
    parser.add_argument('--no-video', action='store_true',
                        help='no video and stills of the run (they are rendered from the bags after the analysis)')
    return parser


def sim_parameter(text: str) -> tuple:
    """'name:=value' -> (name, value), the value read as YAML (0.5 -> float, true -> bool)."""
    name, separator, value = text.partition(':=')
    if not separator or not name:
        raise argparse.ArgumentTypeError(f'expected name:=value, got {text!r}')
    return name, yaml.safe_load(value)


def experiment_as_run(path, sim_parameters) -> dict:
    """The experiment file's contents with ``sim_parameters`` ((name, value) pairs) set over its own."""
    data = yaml.safe_load(Path(path).read_text())
    data['sim_parameters'] = {**(data.get('sim_parameters') or {}), **dict(sim_parameters)}
    return data


LAYOUTS = ('composed', 'separate')
"""launch_graph.sh's --layout: which nodes share a process."""


def add_graph_tool_arguments(parser, results: str, layout: bool = True) -> None:
    """The options every tool that starts its own graph has: --output (default results/``results``),
    --launcher, --startup-timeout, --param and, with ``layout``, --layout (``launcher_arguments`` passes
    them on; a tool whose graphs each choose their layout has none)."""
    parser.add_argument('--output', help=f'results directory (default results/{results})')
    parser.add_argument('--launcher', help='graph launcher (default $AIC_ROOT/scripts/launch_graph.sh)')
    parser.add_argument('--startup-timeout', type=float, default=60.0,
                        help='wall seconds to wait for the graph to come up')
    parser.add_argument('--param', dest='node_param', action='append', default=[], metavar='NAME:=VALUE',
                        help='a parameter for every node of the graph (repeatable), e.g. sched_priority:=50')
    if layout:
        parser.add_argument('--layout', choices=LAYOUTS,
                            help="composed: the controllers in one process; separate: every node its own; "
                                 "default: the launcher's (composed, or $AIC_LAYOUT)")


def launcher_arguments(options) -> list:
    """The launcher's arguments for ``--param`` (each one to every node) and ``--layout``."""
    words = [word for parameter in options.node_param for word in ('--param', parameter)]
    return words + (['--layout', options.layout] if getattr(options, 'layout', None) else [])


def parse_graph_tool_options(parser, args):
    """A graph tool's options (ROS arguments removed) with ``launcher`` resolved."""
    options = parser.parse_args(rclpy.utilities.remove_ros_args(sys.argv if args is None else args)[1:])
    options.launcher = options.launcher or str(aic_root() / 'scripts' / 'launch_graph.sh')
    return options


def results_dir(options, name: str) -> Path:
    """``--output``, else $AIC_ROOT/results/``name``; made if missing."""
    path = Path(options.output or aic_root() / 'results' / name).resolve()
    path.mkdir(parents=True, exist_ok=True)
    return path


def aic_root() -> Path:
    return Path(os.environ.get('AIC_ROOT', '.'))


def run_with_node(node_name: str, work, errors: tuple, args=None) -> int:
    """Run ``work(node)`` with an rclpy node of its own; the exit status: 0, 1 when it raised one of
    ``errors`` (printed), 130 when interrupted."""
    rclpy.init(args=args)
    node = rclpy.create_node(node_name)
    try:
        work(node)
    except errors as error:
        print(f'{node_name}: {error}', file=sys.stderr)
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        print(f'{node_name}: interrupted', file=sys.stderr)
        return 130
    finally:
        if rclpy.ok():
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(args=None):
    options = parse_graph_tool_options(build_parser(), args)
    data = experiment_as_run(options.experiment, options.sim_param)
    if options.ground_truth_estimate:
        data['diagnostic'] = {'ground_truth_estimate': True}
    experiment = parse_experiment(data)
    controllers = options.controllers or list(experiment.controllers)
    output_dir = results_dir(options, experiment.name)
    (output_dir / 'experiment.yaml').write_text(
        f'# {experiment.name} as run_experiment ran it (from {options.experiment})\n'
        + yaml.safe_dump(data, sort_keys=False))
    with graph_domain() as domain_id:
        print(f'{experiment.name}: {len(experiment.targets())} targets, {experiment.duration:.2f} s sim time, '
              f'controllers {", ".join(controllers)}, ROS_DOMAIN_ID={domain_id}, results in {output_dir}',
              flush=True)
        status = run_with_node('run_experiment', lambda node: [
            ControllerRun(experiment, controller, output_dir, options).run(node) for controller in controllers],
            (GraphError,), args)
    if status:
        sys.exit(status)
    summary = run_analysis(experiment, output_dir, controllers)
    print()
    print(printed_summary(summary))
    print(f'\nsummary: {output_dir / "summary.md"}, {output_dir / "summary.json"}; '
          f'figure: {output_dir / (experiment.name + ".png")}')
    if experiment.learning.get('then'):
        run_follow_ups(experiment, output_dir, controllers[0], options, args)
    if not options.no_video:
        write_video(output_dir, controllers)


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
                status = run_with_node('run_experiment', lambda node: [
                    ControllerRun(follow, c, follow_dir, options).run(node) for c in chosen], (GraphError,), args)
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


if __name__ == '__main__':
    main()
