"""The bench's figure (bench.png, matplotlib Agg), from bench.json (``bench_results``)."""

from pathlib import Path

from .bench_results import BASELINES, HOPS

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
