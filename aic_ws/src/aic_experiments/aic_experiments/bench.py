"""The bench's measurement (run_bench; its command line is ``bench_cli``): the graph's speed measured side
by side with what the ROS 2 transport itself allows.

Every graph measurement runs in each layout of ``--layouts`` (launch_graph.sh's --layout; default both):
``composed`` (the controllers in one process, ``controllers``), ``separate`` (every node its own), so that
the two show side by side, every row with its ``layout``.

1. Baseline: a bare lockstep relay chain of rclpy processes with the graph's number of hops, passing
   MuscleState messages of each model's size (``relay_chain``): typed, raw (serialized bytes) and composed
   raw (its relays the nodes of one component_container, as the composed layout's controllers; the
   transport's baseline for the composed graph).
2. The graph in lockstep (sim, EKF, AIC in JAIC mode, MSC, current controller; no recorder), holding a
   target posture: ticks per second, and the ratio graph / baseline.
3. The graph in real time at ``--rate`` Hz for ``--realtime-seconds``: missed ticks (ticks at which the
   command answering the previous state had not arrived, and ticks the sim's timer did not run at all
   because it fell behind its rate) and the latency from a state's publication to
   the arrival at the sim of the command answering it (p50, p99, max; the sim's own histogram since its
   start, so the first answers after start-up are in it).
4. Per node, the wall time of its update step per tick (p50, p99), from the nodes' /diagnostics, and per
   process its whole CPU time per tick (from /proc) in lockstep and in real time; in the composed layout
   the controllers are one process, ``controllers``.
5. The highest rate each model holds in each layout: from ``--rate`` up the ladder ``--search-rates`` while
   the rate held, or down it until one holds; a rate holds when under ``HELD_MISSED_FRACTION`` of its due
   ticks are missed over ``--search-seconds``. A trial gives up as soon as its missed ticks exceed that
   share of the whole window (it cannot hold any more), so the rates that fail cost little.
6. In real time, after that window, the latency budget of a tick over ``BUDGET_SECONDS``: for each topic on
   the tick's path, the time from the sim's publication of a /muscle_states tick to the publication of
   that topic's message of the same stamp (the writers' source timestamps; raw, best-effort subscriptions
   that read only the stamp: they add no acknowledgements to the writers, but CPU, so they are not there
   while the missed ticks are counted).

The numbers come from the nodes' own /diagnostics (aic_common.node.diagnostics), read once a second, so the
bench adds no per-tick subscriber to the graph but in the latency-budget window. With --viewer every graph
runs with the sim's live viewer open (launch_graph.sh --viewer; needs a display): the same tables with and
without it show what the viewer costs the control loop; --learn does the same for the muscle-model learner
(launch_graph.sh --learn). The rows it measures are bench.json's (``bench_results``)."""

import argparse
import math
import os
import struct
import subprocess
import time
from functools import partial
from pathlib import Path

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from aic_common.node.diagnostics import DIAGNOSTICS_QOS, DIAGNOSTICS_TOPIC
from aic_common.node.qos import CommandPublisher
from aic_tools.topics import TOPIC_TYPES, import_message_type
from kengoro_description import load_description

from .bench_results import BASELINES, COMPOSED_CHAIN_CPU, HELD_MISSED_FRACTION, HOPS, TIMED_NODES, bench_json, held
from .graph_tools import launcher_arguments, spin_for, spin_until
from .processes import cpu_per_tick_ms, launched_processes, machine_description, node_cpu_seconds, stop_launched
from .relay_chain import measure_relay_chain

SIM = '/muscle_driver_sim'

HOLD_POSTURES = {'elbow': {'elbow_pitch': -45.0},
                 'arm': {'shoulder_abduction': 30.0, 'elbow_pitch': -30.0},
                 'body': {'right_elbow_pitch': -20.0, 'left_elbow_pitch': -20.0, 'right_hip_flexion': 30.0,
                          'left_hip_flexion': 30.0}}
"""deg: the posture each model holds while it is measured (the controllers do their whole update)."""


TICK_PATH = ('/muscle_states', '/estimated_joint_states', '/muscle_stiffness', '/muscle_tension_targets',
             '/muscle_commands')
"""The topics of one tick, in the order they are published (JAIC graph)."""


BUDGET_SECONDS = 10.0
"""Wall seconds of the latency-budget window, after the real-time window."""

SEARCH_RATES = (1000.0, 500.0, 400.0, 250.0, 200.0, 125.0, 100.0, 50.0)
"""Hz: the rates the search tries, the ones a user picks for a muscle-module bus (Kengoro's runs at 1 kHz
internally and 500 Hz / 250 Hz / 100 Hz at the PC, depending on the controller's cost), each a period of a
whole number of the sim's 0.5 ms physics steps (the sim refuses any other: 800 and 300 Hz are not)."""


class GaveUp(Exception):
    """A search trial that missed too many ticks to hold its rate any more."""


class ArrivalWatch:
    """When each stamp of every topic of TICK_PATH was published: the writer's source timestamp (ns, the
    machine's system clock, which every process shares) that the middleware hands the bench with the
    sample. The budget is thus the time between the sim's publication and each node's, whenever the bench
    itself gets to read them."""

    QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.BEST_EFFORT)

    def __init__(self, node):
        self._node = node
        self.published = {topic: {} for topic in TICK_PATH}
        self._subscriptions = [
            node.create_subscription(import_message_type(TOPIC_TYPES[topic]), topic, partial(self._on, topic),
                                     self.QOS, raw=True) for topic in TICK_PATH]

    def _on(self, topic: str, data: bytes, info: dict) -> None:
        sec, nanosec = struct.unpack_from('<iI', data, 4)     # header.stamp, after the CDR encapsulation
        self.published[topic].setdefault(sec * 1_000_000_000 + nanosec, info['source_timestamp'])

    def budget(self) -> dict:
        """topic -> {'ticks', 'p50', 'p99'} (ms) of its publication after the /muscle_states of the same
        stamp."""
        states = self.published[TICK_PATH[0]]
        result = {}
        for topic in TICK_PATH[1:]:
            delays = [(published - states[stamp]) * 1e-6 for stamp, published in self.published[topic].items()
                      if stamp in states]
            if delays:
                result[topic] = {'ticks': len(delays), 'p50': float(np.percentile(delays, 50)),
                                 'p99': float(np.percentile(delays, 99))}
        return result

    def close(self) -> None:
        for subscription in self._subscriptions:
            self._node.destroy_subscription(subscription)


class BenchError(RuntimeError):
    """The graph did not come up or stopped during a measurement."""


class DiagnosticsWatch:
    """The newest /diagnostics status of every node, with the bench's wall time (s) of its arrival."""

    def __init__(self, node):
        self.latest = {}
        """node name -> (arrival wall time s, {key: value})."""
        self._subscription = node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_array,
                                                      DIAGNOSTICS_QOS)
        self._node = node

    def _on_array(self, msg) -> None:
        now = time.monotonic()
        for status in msg.status:
            self.latest[status.name] = (now, {kv.key: kv.value for kv in status.values})

    def value(self, name: str, key: str) -> float:
        return float(self.latest[name][1][key])

    def close(self) -> None:
        self._node.destroy_subscription(self._subscription)


def graph_running(launcher):
    """A check for ``spin_until``: raise BenchError once the launcher has exited."""
    def check():
        if launcher.poll() is not None:
            raise BenchError(f'the graph stopped (status {launcher.returncode})')
    return check


def wait_for(node, condition, timeout: float, what: str, launcher) -> None:
    if not spin_until(node, condition, timeout, graph_running(launcher)):
        raise BenchError(f'no {what} within {timeout:.0f} s')


def missed_between(first: dict, last: dict, rate: float, elapsed: float) -> float:
    """Ticks missed between two sim statuses ``elapsed`` s apart at ``rate`` Hz: those the sim counted, and
    those its loop did not run at all (the sim behind its rate), which missed their deadline too."""
    ticks = float(last['ticks']) - float(first['ticks'])
    return float(last['missed_ticks']) - float(first['missed_ticks']) + max(0.0, rate * elapsed - ticks)


def with_layout(options, layout: str):
    """``options`` with launch_graph's ``--layout`` set to ``layout``."""
    return argparse.Namespace(**{**vars(options), 'layout': layout})


def graph_window(node, model: str, mode: str, seconds: float, options, log_dir: Path, layout: str,
                 rate: float = None, give_up: bool = False, budget: bool = True) -> dict:
    """Run the JAIC graph of ``model`` in ``mode`` and ``layout``, hold HOLD_POSTURES[model], and measure
    ``seconds`` of wall time after a warm-up: the sim's ticks and missed ticks over the window (from two of its
    diagnostics statuses), its command latency and every timed node's compute time (latest statuses).
    In real time at ``rate`` Hz (default ``options.rate``); with ``give_up`` the window ends as soon as more
    than HELD_MISSED_FRACTION of its due ticks are missed (``gave_up`` in the result); with ``budget`` the
    latency budget is measured after it."""
    log_dir.mkdir(parents=True, exist_ok=True)
    rate = options.rate if rate is None else rate
    command = [options.launcher, '--model', model, '--controller', 'jaic', '--mode', mode]
    if options.viewer:
        command.append('--viewer')
    if options.learn:
        command += ['--learn', str(log_dir / 'learned_model.yaml')]
    if mode == 'realtime':
        command += ['--sim-param', f'control_rate:={float(rate)}']
    command += launcher_arguments(with_layout(options, layout))
    watch = DiagnosticsWatch(node)
    arrivals = None
    publisher = CommandPublisher(node, JointState, '/target_posture')
    with open(log_dir / 'launch_graph.log', 'w') as log:
        launcher = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                    env=dict(os.environ, AIC_LOG_DIR=str(log_dir)))
    try:
        # Up: every timed node has reported at least one update.
        def all_timed():
            return all('compute_ms p50' in watch.latest.get(name, (0, {}))[1] for name in TIMED_NODES)
        wait_for(node, all_timed, options.startup_timeout, 'diagnostics from every node on the tick path',
                 launcher)
        target = JointState()
        target.name = list(HOLD_POSTURES[model])
        target.position = [math.radians(v) for v in HOLD_POSTURES[model].values()]
        publisher.publish(target)      # zero stamp: from now on
        spin_for(node, options.warmup, graph_running(launcher))
        first = watch.latest[SIM]
        wait_for(node, lambda: watch.latest[SIM][0] > first[0], 5.0, 'a new sim status', launcher)
        first = watch.latest[SIM]
        first_statuses = dict(watch.latest)
        # Every process is started before the nodes report: the launcher's output names them all by now.
        processes = launched_processes((log_dir / 'launch_graph.log').read_text())
        cpu_before = node_cpu_seconds(processes)
        running = graph_running(launcher)
        allowed = HELD_MISSED_FRACTION * rate * seconds

        def check():
            running()
            latest = watch.latest[SIM]
            if give_up and missed_between(first[1], latest[1], rate, latest[0] - first[0]) > allowed:
                raise GaveUp()
        gave_up = False
        try:
            spin_for(node, seconds, check)
            wait_for(node, lambda: watch.latest[SIM][0] > first[0] + seconds * 0.99, 5.0,
                     'the last sim status', launcher)
        except GaveUp:
            gave_up = True
        last = watch.latest[SIM]
        last_statuses = dict(watch.latest)
        cpu_after = node_cpu_seconds(processes)
        if mode == 'realtime' and budget and not gave_up:
            # After the window: its subscriptions take CPU from the graph (measured on the elbow at 500 Hz:
            # 55 % of the ticks missed without them, 85 % with them).
            arrivals = ArrivalWatch(node)
            spin_for(node, min(seconds, BUDGET_SECONDS), graph_running(launcher))
    finally:
        watch.close()
        latency_budget = {}
        if arrivals is not None:
            latency_budget = arrivals.budget()
            arrivals.close()
        publisher.destroy()
        stop_launched([launcher], timeout=20.0)
    elapsed = last[0] - first[0]
    ticks = float(last[1]['ticks']) - float(first[1]['ticks'])
    if mode == 'realtime':
        missed = missed_between(first[1], last[1], rate, elapsed)
    else:
        missed = float(last[1]['missed_ticks']) - float(first[1]['missed_ticks'])
    latency = {q: float(last[1][f'command_latency_ms {q}']) for q in ('p50', 'p99', 'max')}
    costs = {name: {q: float(watch.latest[name][1][f'compute_ms {q}']) for q in ('p50', 'p99')}
             for name in TIMED_NODES}
    return {'elapsed_s': elapsed, 'ticks': int(ticks), 'missed_ticks': int(missed),
            'cpu_per_tick_ms': cpu_per_tick_ms(cpu_before, cpu_after, ticks),
            'ticks_per_s': ticks / elapsed, 'latency_ms': latency, 'node_cost_ms': costs,
            'node_tick_cpu_ms': node_tick_cpu_ms(first_statuses, last_statuses),
            'latency_budget_ms': latency_budget, 'gave_up': gave_up}


def node_tick_cpu_ms(first: dict, last: dict) -> dict:
    """Per timed node, between two of its statuses (node name -> (arrival, values)): its update step's and
    its per-tick input callbacks' CPU time per tick (ms; ``update_cpu_s``, ``callback_cpu_s`` and ``ticks``
    of its /diagnostics), and what the callbacks cost beyond the update (decoding, checks, pairing,
    publishing)."""
    result = {}
    for name in TIMED_NODES:
        if name not in first or name not in last or 'callback_cpu_s' not in last[name][1]:
            continue
        (_, before), (_, after) = first[name], last[name]
        ticks = float(after['ticks']) - float(before['ticks'])
        if ticks <= 0:
            continue
        update, callbacks = ((float(after[key]) - float(before[key])) * 1e3 / ticks
                             for key in ('update_cpu_s', 'callback_cpu_s'))
        result[name] = {'update': update, 'callbacks': callbacks, 'beyond_update': callbacks - update}
    return result


def rates_to_try(ladder, start: float, held: bool) -> list:
    """The ladder's rates (Hz) the search tries after ``start``: above it, lowest first, when ``start``
    held (it goes up until one fails); below it, highest first, when it did not (down until one holds)."""
    if held:
        return sorted(rate for rate in ladder if rate > start)
    return sorted((rate for rate in ladder if rate < start), reverse=True)


def search_rates(node, model: str, muscles: int, layout: str, start: dict, options, log_dir: Path) -> list:
    """The search's trials of ``model`` in ``layout`` after the window at ``options.rate`` (``start``, one of
    them)."""
    trials = [start]
    for rate in rates_to_try(options.search_rates, options.rate, start['held']):
        print(f'[bench] {model}, {layout}: rate search, {rate:g} Hz for up to {options.search_seconds:g} s',
              flush=True)
        window = graph_window(node, model, 'realtime', options.search_seconds, options,
                              log_dir / f'{model}_{layout}_search_{rate:g}', layout, rate=rate, give_up=True,
                              budget=False)
        trials.append(trial_row(model, muscles, layout, rate, window))
        if trials[-1]['held'] != start['held']:
            break
    return trials


def tick_cpu_rows(model: str, muscles: int, layout: str, mode: str, window: dict) -> list:
    """The bench.json rows of ``node_tick_cpu_ms``: one per timed node of a window."""
    return [{'model': model, 'muscles': muscles, 'layout': layout, 'mode': mode, 'node': name.lstrip('/'),
             'update_cpu_ms_per_tick': cost['update'], 'callback_cpu_ms_per_tick': cost['callbacks'],
             'beyond_update_ms_per_tick': cost['beyond_update']}
            for name, cost in window['node_tick_cpu_ms'].items()]


def cpu_rows(model: str, muscles: int, layout: str, mode: str, window: dict) -> list:
    return [{'model': model, 'muscles': muscles, 'layout': layout, 'mode': mode, 'node': name,
             'cpu_ms_per_tick': cpu} for name, cpu in sorted(window['cpu_per_tick_ms'].items())]


def trial_row(model: str, muscles: int, layout: str, rate: float, window: dict) -> dict:
    return {'model': model, 'muscles': muscles, 'layout': layout, 'rate_hz': rate,
            'duration_s': window['elapsed_s'], 'ticks': window['ticks'], 'missed_ticks': window['missed_ticks'],
            'held': held(window, rate)}


def run(node, options, output_dir: Path) -> dict:
    lockstep, realtime, node_cost, budget, trials, node_cpu, tick_cpu = [], [], [], [], [], [], []
    logs = output_dir / 'logs'
    for model in options.models:
        muscles = len(load_description(model).muscle_names)
        print(f'[bench] {model}: relay chains (typed, raw, composed raw), {HOPS} hops, {muscles} muscles',
              flush=True)
        chains = {key: measure_relay_chain(HOPS, muscles, ticks=options.baseline_ticks, node=node, raw=raw,
                                           composed=composed) for key, raw, composed in BASELINES}
        baselines = {key: chain['ticks_per_s'] for key, chain in chains.items()}
        baselines[COMPOSED_CHAIN_CPU] = chains['composed_raw_baseline_ticks_per_s']['relay_cpu_ms_per_tick']
        for layout in options.layouts:
            print(f'[bench] {model}, {layout}: graph in lockstep, {options.lockstep_seconds:g} s', flush=True)
            window = graph_window(node, model, 'lockstep', options.lockstep_seconds, options,
                                  logs / f'{model}_{layout}_lockstep', layout)
            lockstep.append({'model': model, 'muscles': muscles, 'layout': layout, 'hops': HOPS,
                             'ticks_per_s': window['ticks_per_s'], **baselines})
            node_cost += [{'node': name.lstrip('/'), 'muscles': muscles, 'layout': layout, **cost}
                          for name, cost in window['node_cost_ms'].items()]
            node_cpu += cpu_rows(model, muscles, layout, 'lockstep', window)
            tick_cpu += tick_cpu_rows(model, muscles, layout, 'lockstep', window)
            print(f'[bench] {model}, {layout}: graph in real time at {options.rate:g} Hz, '
                  f'{options.realtime_seconds:g} s', flush=True)
            window = graph_window(node, model, 'realtime', options.realtime_seconds, options,
                                  logs / f'{model}_{layout}_realtime', layout)
            realtime.append({'model': model, 'muscles': muscles, 'layout': layout, 'rate_hz': options.rate,
                             'duration_s': window['elapsed_s'], 'ticks': window['ticks'],
                             'missed_ticks': window['missed_ticks'], 'latency_ms': window['latency_ms']})
            budget += [{'model': model, 'muscles': muscles, 'layout': layout, 'rate_hz': options.rate,
                        'topic': topic, **stage} for topic, stage in window['latency_budget_ms'].items()]
            node_cpu += cpu_rows(model, muscles, layout, f'realtime {options.rate:g} Hz', window)
            if options.search_seconds > 0:
                start = trial_row(model, muscles, layout, options.rate, window)
                if start['held'] and window['elapsed_s'] < 0.98 * options.search_seconds:
                    # The window was shorter than the search's: that the rate holds needs the search's length.
                    window = graph_window(node, model, 'realtime', options.search_seconds, options,
                                          logs / f'{model}_{layout}_search_{options.rate:g}', layout,
                                          give_up=True, budget=False)
                    start = trial_row(model, muscles, layout, options.rate, window)
                trials += search_rates(node, model, muscles, layout, start, options, logs)
    return bench_json(machine_description(), lockstep, realtime, node_cost, budget, trials, node_cpu,
                      options.viewer, options.learn, tick_cpu)
