"""bench.json: its layout (below, read by other tools), the constants its rows are keyed by, the rows that
follow from others (the highest rate held per model and layout, the composed controllers' overhead) and
what a row says (a rate held, its missed ticks in percent, the CPU of every process). The measurement that
fills it is ``bench``'s.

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


HOPS = 5
"""DDS hops of one tick of the graph: sim -> EKF -> AIC -> MSC -> current controller -> sim."""


TIMED_NODES = ('/muscle_driver_sim', '/joint_angle_ekf', '/antagonist_inhibition',
               '/muscle_stiffness_controller', '/motor_current_controller')
"""The nodes on the tick's path, whose update step is timed (compute_ms in their /diagnostics)."""


HELD_MISSED_FRACTION = 0.001
"""A real-time rate holds when fewer than this share (0.1 %) of its due ticks are missed: the issue's target,
about one late command every 2 s at 500 Hz."""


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
