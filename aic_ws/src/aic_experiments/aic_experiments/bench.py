"""``make bench``: the graph's speed measured side by side with what the ROS 2 transport itself allows.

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

The numbers come from the nodes' own /diagnostics (aic_common.diagnostics), read once a second, so the
bench adds no per-tick subscriber to the graph but in the latency-budget window. With --viewer every graph
runs with the sim's live viewer open (launch_graph.sh --viewer; needs a display): the same tables with and
without it show what the viewer costs the control loop; --learn does the same for the muscle-model learner
(launch_graph.sh --learn). Writes ``bench.json`` (layout below, read by other tools), ``bench.png`` and
``bench.md``, and prints the tables. A benchmark, not a test: nothing here asserts a speed.

    {"machine": "...", "viewer": false,
     "lockstep": [{"model", "muscles", "layout", "hops", "ticks_per_s", "baseline_ticks_per_s",
                   "raw_baseline_ticks_per_s", "composed_raw_baseline_ticks_per_s",
                   "composed_raw_baseline_cpu_ms_per_tick"}],
     "realtime": [{"model", "muscles", "layout", "rate_hz", "duration_s", "ticks", "missed_ticks",
                   "latency_ms": {"p50", "p99", "max"}}],
     "node_cost_ms": [{"node", "muscles", "layout", "p50", "p99"}],
     "latency_budget_ms": [{"model", "muscles", "layout", "rate_hz", "topic", "ticks", "p50", "p99"}],
     "rate_search": [{"model", "muscles", "layout", "rate_hz", "duration_s", "ticks", "missed_ticks", "held"}],
     "max_realtime_rate_hz": [{"model", "muscles", "layout", "rate_hz"}],
     "node_cpu_ms_per_tick": [{"model", "muscles", "layout", "mode", "node", "cpu_ms_per_tick"}],
     "node_tick_cpu_ms": [{"model", "muscles", "layout", "mode", "node", "update_cpu_ms_per_tick",
                           "callback_cpu_ms_per_tick", "beyond_update_ms_per_tick"}],
     "overhead_ms_per_tick": [{"model", "muscles", "container_cpu_ms_per_tick", "update_ms_per_tick",
                               "beyond_update_ms_per_tick", "chain_cpu_ms_per_tick", "ratio_to_chain"}],
     "learning": false}

``layout`` is ``composed`` or ``separate``; the rows of one model are in the order of ``--layouts``.
``baseline_ticks_per_s`` is the typed relay chain (message objects), ``raw_baseline_ticks_per_s`` the chain
passing serialized bytes as the graph's nodes do, ``composed_raw_baseline_ticks_per_s`` that chain with its
relays in one process (the baselines are the model's, the same in the rows of both layouts).
``max_realtime_rate_hz`` is per model and layout, null for one that held none of the ladder's rates.
``node_cpu_ms_per_tick`` is each process's whole CPU time (every thread, from /proc) over a window divided
by the ticks run, ``node`` the name launch_graph.sh started it under: a node's (its update step,
``node_cost_ms``, plus what it pays per message: the executor, taking, checking and publishing, the
middleware's threads), or a container's (``controllers``, every node in it); their sum times the ticks per
second is the cores the graph needs at that rate. ``node_tick_cpu_ms``: per timed node in lockstep, from its
/diagnostics over the window, its update step's and its per-tick input callbacks' CPU per tick, and the
difference (what the node itself pays per tick beyond its maths; the executor's and the middleware's share
is its process's, outside both). ``overhead_ms_per_tick`` (``overhead_rows``): per model,
the composed controllers' CPU per lockstep tick beyond their update steps, against the composed raw chain's
(``composed_raw_baseline_cpu_ms_per_tick``: its relays' container, every thread, per tick).
"""

import argparse
import json
import math
import os
import platform
import re
import struct
import subprocess
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState

from aic_common.diagnostics import DIAGNOSTICS_QOS, DIAGNOSTICS_TOPIC
from aic_common.node_utils import process_cpu_seconds
from aic_common.qos import CommandPublisher
from aic_common.ros_domain import graph_domain
from aic_tools.topics import TOPIC_TYPES, import_message_type
from kengoro_description import load_description

from .experiment_runner import (LAYOUTS, add_graph_tool_arguments, launcher_arguments, parse_graph_tool_options,
                                results_dir, run_with_node, spin_for, spin_until, stop_launched)
from .relay_chain import measure_relay_chain

HOPS = 5
"""DDS hops of one tick of the graph: sim -> EKF -> AIC -> MSC -> current controller -> sim."""
SIM = '/muscle_driver_sim'
TIMED_NODES = ('/muscle_driver_sim', '/joint_angle_ekf', '/antagonist_inhibition',
               '/muscle_stiffness_controller', '/motor_current_controller')
"""The nodes on the tick's path, whose update step is timed (compute_ms in their /diagnostics)."""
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

HELD_MISSED_FRACTION = 0.001
"""A real-time rate holds when fewer than this share (0.1 %) of its due ticks are missed: the issue's target,
about one late command every 2 s at 500 Hz."""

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


def machine_description() -> str:
    """CPU model, cores and OS, e.g. 'Intel(R) Xeon(R) ... x 2 cores, Linux 6.1 x86_64, Python 3.11'."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path('/proc/cpuinfo').read_text().splitlines():
            if line.startswith('model name'):
                cpu = line.split(':', 1)[1].strip()
                break
    except OSError:
        pass
    return (f'{cpu} x {os.cpu_count()} cores, {platform.system()} {platform.release()} {platform.machine()}, '
            f'Python {platform.python_version()}')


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


STARTED = re.compile(r'^launch_graph: started (\S+) \(pid (\d+)\)', re.MULTILINE)
"""launch_graph.sh's line for each process it starts: a node's name, or a container's (``controllers``)."""


def launched_processes(log_text: str) -> dict:
    """pid -> name of every process launch_graph.sh reports started in its output ``log_text``."""
    return {int(pid): name for name, pid in STARTED.findall(log_text)}


def node_cpu_seconds(processes: dict) -> dict:
    """CPU time (s, user + system, every thread) of each process of ``processes`` (pid -> name) still
    running, by name, from /proc."""
    seconds = {name: process_cpu_seconds(pid) for pid, name in processes.items()}
    return {name: value for name, value in seconds.items() if value is not None}


def cpu_per_tick_ms(before: dict, after: dict, ticks: float) -> dict:
    """ms of CPU per tick of each node between two ``node_cpu_seconds`` readings."""
    return {name: (after[name] - before[name]) * 1e3 / ticks for name in after if name in before and ticks > 0}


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
            # After the window: its subscriptions take CPU from the graph (measured on the elbow at 500 Hz,
            # 2026-12-17: 55 % of the ticks missed without them, 85 % with them).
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


BASELINES = (('baseline_ticks_per_s', False, False), ('raw_baseline_ticks_per_s', True, False),
             ('composed_raw_baseline_ticks_per_s', True, True))
"""The relay chains a lockstep row is compared with: its key, raw, composed (measure_relay_chain)."""
COMPOSED_CHAIN_CPU = 'composed_raw_baseline_cpu_ms_per_tick'
"""The lockstep row's key of the composed raw chain's CPU per tick (ms, its container's every thread): what
the controllers' container costs per tick beyond their update steps is held against it."""
CONTAINER = 'controllers'
"""The composed layout's container of the controllers, as launch_graph.sh names it."""
CONTROLLER_NODES = TIMED_NODES[1:]
"""The timed nodes in that container (every one but the sim)."""


def overhead_rows(bench: dict) -> list:
    """Per model in the composed layout, in lockstep: the controllers' container's CPU per tick (ms), the sum
    of their update steps' mean CPU per tick (ms, ``node_tick_cpu_ms``), what is left (the nodes' cost per
    tick beyond their maths: decoding, checks, pairing, diagnostics, publishing, the executor and the
    middleware) and that against the composed raw relay chain's CPU per tick of the same size."""
    rows = []
    for lockstep in bench['lockstep']:
        model, layout = lockstep['model'], lockstep['layout']
        cpu = [row['cpu_ms_per_tick'] for row in bench.get('node_cpu_ms_per_tick', ())
               if (row['model'], row['layout'], row['mode'], row['node']) == (model, layout, 'lockstep', CONTAINER)]
        updates = [row['update_cpu_ms_per_tick'] for row in bench.get('node_tick_cpu_ms', ())
                   if (row['model'], row['layout'], row['mode']) == (model, layout, 'lockstep')
                   and '/' + row['node'] in CONTROLLER_NODES]
        chain = lockstep.get(COMPOSED_CHAIN_CPU)
        if layout != 'composed' or not cpu or len(updates) != len(CONTROLLER_NODES) or not chain:
            continue
        beyond = cpu[0] - sum(updates)
        rows.append({'model': model, 'muscles': lockstep['muscles'], 'container_cpu_ms_per_tick': cpu[0],
                     'update_ms_per_tick': sum(updates), 'beyond_update_ms_per_tick': beyond,
                     'chain_cpu_ms_per_tick': chain, 'ratio_to_chain': beyond / chain})
    return rows


def bench_json(machine: str, lockstep: list, realtime: list, node_cost: list, latency_budget: list = (),
               rate_search: list = (), node_cpu: list = (), viewer: bool = False, learning: bool = False,
               node_tick_cpu: list = ()) -> dict:
    """The bench.json layout (see the module docstring); ``max_realtime_rate_hz`` from ``rate_search``."""
    bench = {'machine': machine, 'viewer': viewer, 'lockstep': lockstep, 'realtime': realtime,
             'node_cost_ms': node_cost, 'latency_budget_ms': list(latency_budget), 'rate_search': list(rate_search),
             'max_realtime_rate_hz': max_realtime_rates(rate_search), 'node_cpu_ms_per_tick': list(node_cpu),
             'learning': learning, 'node_tick_cpu_ms': list(node_tick_cpu)}
    bench['overhead_ms_per_tick'] = overhead_rows(bench)
    return bench


def max_realtime_rates(trials) -> list:
    """Per model and layout (in the order of ``trials``), the highest rate of its trials that held; None if
    none held."""
    best = {}
    for trial in trials:
        entry = best.setdefault((trial['model'], trial['layout']), {
            'model': trial['model'], 'muscles': trial['muscles'], 'layout': trial['layout'], 'rate_hz': None})
        if trial['held'] and (entry['rate_hz'] is None or trial['rate_hz'] > entry['rate_hz']):
            entry['rate_hz'] = trial['rate_hz']
    return list(best.values())


def rates_to_try(ladder, start: float, held: bool) -> list:
    """The ladder's rates (Hz) the search tries after ``start``: above it, lowest first, when ``start``
    held (it goes up until one fails); below it, highest first, when it did not (down until one holds)."""
    if held:
        return sorted(rate for rate in ladder if rate > start)
    return sorted((rate for rate in ladder if rate < start), reverse=True)


def held(window: dict, rate: float) -> bool:
    due = rate * window['elapsed_s']
    return not window['gave_up'] and window['missed_ticks'] < HELD_MISSED_FRACTION * due


def missed_percent(row: dict) -> float:
    """A real-time row's missed ticks in percent of its due ticks."""
    return 100.0 * row['missed_ticks'] / max(row['rate_hz'] * row['duration_s'], 1.0)


def cpu_totals(bench: dict) -> dict:
    """(model, layout, mode) -> ms of CPU per tick of all the graph's processes, in the rows' order."""
    totals = {}
    for row in bench.get('node_cpu_ms_per_tick', ()):
        key = (row['model'], row['layout'], row['mode'])
        totals[key] = totals.get(key, 0.0) + row['cpu_ms_per_tick']
    return totals


def _ratio(value: float, baseline) -> str:
    return f'{value / baseline:.2f}' if baseline else '-'


def layouts_table(bench: dict) -> list:
    """The layouts side by side: per model and layout, the lockstep rate against the composed raw chain, the
    CPU per lockstep tick, the real-time window's missed ticks and latency, the highest rate held."""
    realtime = {(row['model'], row['layout']): row for row in bench['realtime']}
    best = {(row['model'], row['layout']): row['rate_hz'] for row in bench['max_realtime_rate_hz']}
    totals = cpu_totals(bench)
    lines = ['| model | muscles | layout | lockstep ticks/s | graph / composed raw chain | CPU per lockstep tick (ms) '
             '| real-time missed (%) | latency p50 (ms) | highest rate held (Hz) |',
             '|---|---|---|---|---|---|---|---|---|']
    for row in bench['lockstep']:
        key = (row['model'], row['layout'])
        cpu = totals.get((*key, 'lockstep'))
        window = realtime.get(key)
        missed = f'{missed_percent(window):.2f} at {window["rate_hz"]:g} Hz' if window else '-'
        latency = f'{window["latency_ms"]["p50"]:.2f}' if window else '-'
        rate = '-' if key not in best else 'none' if best[key] is None else f'{best[key]:g}'
        lines.append(f'| {row["model"]} | {row["muscles"]} | {row["layout"]} | {row["ticks_per_s"]:.0f} | '
                     f'{_ratio(row["ticks_per_s"], row.get("composed_raw_baseline_ticks_per_s"))} | '
                     f'{"-" if cpu is None else f"{cpu:.3f}"} | {missed} | {latency} | '
                     f'{rate} |')
    return lines


def summary_table(bench: dict) -> str:
    lines = layouts_table(bench)
    lines += ['', '| model | muscles | layout | hops | lockstep ticks/s | typed chain ticks/s | raw chain ticks/s | '
              'composed raw chain ticks/s | graph / typed chain | graph / raw chain | graph / composed raw chain |',
              '|---|---|---|---|---|---|---|---|---|---|---|']
    for row in bench['lockstep']:
        chains = [row.get(key) for key, _, _ in BASELINES]
        lines.append(f'| {row["model"]} | {row["muscles"]} | {row["layout"]} | {row["hops"]} | '
                     f'{row["ticks_per_s"]:.0f} | '
                     + ' | '.join('-' if chain is None else f'{chain:.0f}' for chain in chains) + ' | '
                     + ' | '.join(_ratio(row['ticks_per_s'], chain) for chain in chains) + ' |')
    lines += ['', '| model | muscles | layout | rate (Hz) | duration (s) | ticks | missed | missed (%) | '
              'latency p50 / p99 / max (ms) |', '|---|---|---|---|---|---|---|---|---|']
    for row in bench['realtime']:
        latency = row['latency_ms']
        lines.append(f'| {row["model"]} | {row["muscles"]} | {row["layout"]} | {row["rate_hz"]:g} | '
                     f'{row["duration_s"]:.0f} | {row["ticks"]} | {row["missed_ticks"]} | {missed_percent(row):.2f} | '
                     f'{latency["p50"]:.2f} / {latency["p99"]:.2f} / {latency["max"]:.1f} |')
    lines += ['', '| node | muscles | layout | compute p50 (ms) | compute p99 (ms) |', '|---|---|---|---|---|']
    for row in bench['node_cost_ms']:
        lines.append(f'| {row["node"]} | {row["muscles"]} | {row["layout"]} | {row["p50"]:.3f} | {row["p99"]:.3f} |')
    if bench.get('node_cpu_ms_per_tick'):
        lines += ['', '| model | layout | mode | process | CPU per tick (ms) |', '|---|---|---|---|---|']
        for row in bench['node_cpu_ms_per_tick']:
            lines.append(f'| {row["model"]} | {row["layout"]} | {row["mode"]} | {row["node"]} | '
                         f'{row["cpu_ms_per_tick"]:.3f} |')
        lines += [f'| {model} | {layout} | {mode} | all processes | {total:.3f} |'
                  for (model, layout, mode), total in cpu_totals(bench).items()]
    if bench.get('node_tick_cpu_ms'):
        lines += ['', '| model | layout | node | update step CPU per tick (ms) | input callbacks CPU per tick (ms) | '
                  'beyond the update (ms) |', '|---|---|---|---|---|---|']
        lines += [f'| {row["model"]} | {row["layout"]} | {row["node"]} | {row["update_cpu_ms_per_tick"]:.3f} | '
                  f'{row["callback_cpu_ms_per_tick"]:.3f} | {row["beyond_update_ms_per_tick"]:.3f} |'
                  for row in bench['node_tick_cpu_ms']]
    overheads = bench.get('overhead_ms_per_tick', ())
    if overheads:
        lines += ['', '| model | muscles | controllers CPU per lockstep tick (ms) | their update steps (ms) | '
                  'beyond the update steps (ms) | composed raw chain CPU per tick (ms) | beyond / chain |',
                  '|---|---|---|---|---|---|---|']
        lines += [f'| {row["model"]} | {row["muscles"]} | {row["container_cpu_ms_per_tick"]:.3f} | '
                  f'{row["update_ms_per_tick"]:.3f} | {row["beyond_update_ms_per_tick"]:.3f} | '
                  f'{row["chain_cpu_ms_per_tick"]:.3f} | {row["ratio_to_chain"]:.2f} |' for row in overheads]
    if bench.get('rate_search'):
        lines += ['', '| model | muscles | layout | rate (Hz) | seconds | ticks | missed | held |',
                  '|---|---|---|---|---|---|---|---|']
        for row in bench['rate_search']:
            lines.append(f'| {row["model"]} | {row["muscles"]} | {row["layout"]} | {row["rate_hz"]:g} | '
                         f'{row["duration_s"]:.0f} | {row["ticks"]} | {row["missed_ticks"]} | '
                         f'{"yes" if row["held"] else "no"} |')
        best = ', '.join(f'{row["model"]} {row["layout"]} ' + (f'{row["rate_hz"]:g} Hz' if row['rate_hz'] else 'none')
                         for row in bench['max_realtime_rate_hz'])
        lines += ['', f'Highest rate held (under {100 * HELD_MISSED_FRACTION:g} % missed): {best}']
    if bench.get('latency_budget_ms'):
        lines += ['', '| model | layout | rate (Hz) | after /muscle_states: topic | ticks | p50 (ms) | p99 (ms) |',
                  '|---|---|---|---|---|---|---|']
        for row in bench['latency_budget_ms']:
            lines.append(f'| {row["model"]} | {row["layout"]} | {row["rate_hz"]:g} | {row["topic"]} | {row["ticks"]} | '
                         f'{row["p50"]:.2f} | {row["p99"]:.2f} |')
    return '\n'.join(lines)


LAYOUT_STYLES = {'composed': ('-', 'o'), 'separate': ('--', 'x')}
"""The plot's line style and marker of each layout."""


def plot(bench: dict, path: Path) -> None:
    """Three panels, the layouts side by side: lockstep ticks/s of the relay chains and of the graph in each
    layout; each process's CPU per lockstep tick, stacked, per model and layout; each node's update step."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (rate_ax, cpu_ax, cost_ax) = plt.subplots(1, 3, figsize=(17, 5))
    rows = bench['lockstep']
    models = list(dict.fromkeys(row['model'] for row in rows))
    first = {row['model']: row for row in reversed(rows)}
    graph = {(row['model'], row['layout']): row['ticks_per_s'] for row in rows}
    series = [(label, [first[model].get(key) or 0.0 for model in models])
              for (key, _, _), label in zip(BASELINES, ('typed relay chain', 'raw relay chain',
                                                        'composed raw relay chain'))]
    series += [(f'AIC graph (JAIC), {layout}', [graph.get((model, layout), 0.0) for model in models])
               for layout in dict.fromkeys(row['layout'] for row in rows)]
    width = 0.8 / len(series)
    for k, (label, values) in enumerate(series):
        rate_ax.bar([i + (k - (len(series) - 1) / 2) * width for i in range(len(models))], values, width,
                    label=label)
    rate_ax.set_xticks(range(len(models)), [f'{model}\n{first[model]["muscles"]} muscles' for model in models])
    rate_ax.set_ylabel('lockstep ticks/s')
    rate_ax.set_title(f'lockstep, {HOPS} hops')
    rate_ax.legend(fontsize=7)
    cpu = [row for row in bench.get('node_cpu_ms_per_tick', ()) if row['mode'] == 'lockstep']
    bars = list(dict.fromkeys((row['model'], row['layout']) for row in cpu))
    bottom = [0.0] * len(bars)
    for name in dict.fromkeys(row['node'] for row in cpu):
        heights = [sum(row['cpu_ms_per_tick'] for row in cpu if (row['model'], row['layout']) == bar
                       and row['node'] == name) for bar in bars]
        cpu_ax.bar(range(len(bars)), heights, 0.6, bottom=bottom, label=name)
        bottom = [b + h for b, h in zip(bottom, heights)]
    cpu_ax.set_xticks(range(len(bars)), [f'{model}\n{layout}' for model, layout in bars])
    cpu_ax.set_ylabel('CPU per lockstep tick (ms, every thread)')
    cpu_ax.set_title('CPU per tick by process')
    if bars:
        cpu_ax.legend(fontsize=7)
    costs = bench['node_cost_ms']
    for name in sorted({row['node'] for row in costs}):
        color = None
        for layout in dict.fromkeys(row['layout'] for row in costs):
            points = sorted((row['muscles'], row['p50']) for row in costs
                            if row['node'] == name and row['layout'] == layout)
            if points:
                style, marker = LAYOUT_STYLES.get(layout, (':', '.'))
                line, = cost_ax.plot([p[0] for p in points], [p[1] for p in points], style, marker=marker,
                                     color=color, label=f'{name}, {layout}')
                color = line.get_color()
    cost_ax.set_xlabel('muscles')
    cost_ax.set_ylabel('update step per tick, p50 (ms)')
    cost_ax.set_yscale('log')
    cost_ax.set_title('update step per tick (o composed, x separate)')
    cost_ax.legend(fontsize=6)
    fig.suptitle(bench['machine'], fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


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


def build_parser():
    parser = argparse.ArgumentParser(prog='run_bench', description=__doc__.split('\n\n')[0])
    parser.add_argument('--models', nargs='+', default=['elbow', 'arm', 'body'])
    add_graph_tool_arguments(parser, 'bench')
    parser.add_argument('--layouts', nargs='+', choices=LAYOUTS,
                        help='the layouts every graph measurement runs in, in this order (default: '
                             f'{" ".join(LAYOUTS)}; --layout L is --layouts L)')
    parser.add_argument('--lockstep-seconds', type=float, default=20.0,
                        help='wall seconds measured in lockstep')
    parser.add_argument('--realtime-seconds', type=float, default=60.0,
                        help='wall seconds measured in real time (the issue\'s target is stated for 600)')
    parser.add_argument('--rate', type=float, default=500.0, help='real-time control rate (Hz)')
    parser.add_argument('--warmup', type=float, default=3.0,
                        help='wall seconds after the target before measuring')
    parser.add_argument('--baseline-ticks', type=int, default=3000, help='relay-chain ticks timed per model')
    parser.add_argument('--search-seconds', type=float, default=60.0,
                        help='wall seconds a rate must hold in the rate search (0: no search)')
    parser.add_argument('--search-rates', type=float, nargs='+', default=list(SEARCH_RATES),
                        help='the rates (Hz) the search may try')
    parser.add_argument('--viewer', action='store_true',
                        help='run every graph with the sim\'s live viewer open (needs a display)')
    parser.add_argument('--learn', action='store_true',
                        help='run every graph with the muscle-model learner on (launch_graph.sh --learn): what '
                             'online learning costs the control loop')
    return parser


def parse_options(args=None):
    """run_bench's options, ``layouts`` resolved: --layouts, else --layout alone, else every layout."""
    parser = build_parser()
    options = parse_graph_tool_options(parser, args)
    if options.layouts and options.layout:
        parser.error('give --layouts or --layout, not both')
    options.layouts = list(dict.fromkeys(options.layouts or ([options.layout] if options.layout else LAYOUTS)))
    return options


def main(args=None):
    options = parse_options(args)
    output_dir = results_dir(options, 'bench')
    result = {}
    with graph_domain() as domain_id:
        print(f'[bench] ROS_DOMAIN_ID={domain_id}, results in {output_dir}', flush=True)
        status = run_with_node('run_bench', lambda node: result.update(run(node, options, output_dir)),
                               (RuntimeError,), args)
    if status:
        sys.exit(status)
    (output_dir / 'bench.json').write_text(json.dumps(result, indent=2))
    plot(result, output_dir / 'bench.png')
    table = summary_table(result)
    extras = ''.join(text for key, text in (('viewer', ', the live viewer open'), ('learning', ', the learner on'))
                     if result[key])
    (output_dir / 'bench.md').write_text(f'# Bench ({result["machine"]}{extras})\n\n{table}\n')
    print(table)
    print(f'\n{output_dir / "bench.json"}, {output_dir / "bench.png"}, {output_dir / "bench.md"}')


if __name__ == '__main__':
    main()
