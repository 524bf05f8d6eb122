"""The bench's Markdown tables (bench.md and what run_bench prints), from bench.json (``bench_results``)."""

from .bench_results import BASELINES, HELD_MISSED_FRACTION, cpu_totals, missed_percent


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
