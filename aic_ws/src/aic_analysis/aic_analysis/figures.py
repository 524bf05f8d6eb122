"""The figures of an experiment (matplotlib, Agg): the paper's "Basic experiment of elbow joint" layout
(``plot_experiment``), every muscle's tension per controller (``plot_all_muscles``) and the dangling
experiment's temperatures and pull-up (``plot_dangling``), from the bags (``aic_bags.reader.Bag``)."""

from pathlib import Path

import numpy as np

from aic_common.constants import KGF

from .experiment import CONTROLLERS
from .metrics import DEFAULT_HEAT_THRESHOLD_KGF, _is_exertion, _load_cell_limit_kgf


def plot_experiment(experiment, bags: dict, path) -> None:
    """Upper row: tensions (kgf) of the plotted muscles per controller; lower left: joint angle (deg,
    ground truth) of every controller against the target; lower right: s of JAIC for every muscle."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    settings = experiment.analysis
    pair = settings.get('antagonist_pair') or {}
    joint = pair.get('joint') or experiment.joint_names[0]
    figure = plt.figure(figsize=(16, 8), constrained_layout=True)
    grid = figure.add_gridspec(2, len(CONTROLLERS))
    top = None
    for i, controller in enumerate(CONTROLLERS):
        ax = figure.add_subplot(grid[0, i], sharey=top)
        top = top or ax
        ax.set_title(controller.upper())
        ax.set_xlim(0.0, experiment.duration)
        ax.set_xlabel('time (s)')
        if i == 0:
            ax.set_ylabel('muscle tension (kgf)')
        bag = bags.get(controller)
        if bag is None or not bag.has('/muscle_states'):
            ax.text(0.5, 0.5, 'not run', ha='center', va='center', transform=ax.transAxes)
            continue
        states = bag['/muscle_states']
        for muscle in settings.get('plot_muscles') or states.names:
            ax.plot(states.t, states.column('tension', muscle) / KGF, label=muscle)
        ax.axhline(settings.get('heat_threshold_kgf', DEFAULT_HEAT_THRESHOLD_KGF), color='grey', lw=0.8,
                   ls=':')
        ax.legend(fontsize='small')
        ax.grid(alpha=0.3)

    half = len(CONTROLLERS) // 2
    ax = figure.add_subplot(grid[1, :half])
    t_end = experiment.duration
    times = np.linspace(0.0, t_end, 2000)
    ax.plot(times, np.degrees(experiment.target_at(times)[joint]), 'k--', label='target')
    for controller in CONTROLLERS:
        bag = bags.get(controller)
        if bag is not None and bag.has('/ground_truth/joint_states'):
            truth = bag['/ground_truth/joint_states']
            if joint in truth.names:
                ax.plot(truth.t, np.degrees(truth.column('position', joint)), label=controller.upper())
    ax.set_xlim(0.0, experiment.duration)
    ax.set_xlabel('time (s)')
    ax.set_ylabel(f'{joint} (deg, ground truth)')
    ax.legend(fontsize='small')
    ax.grid(alpha=0.3)

    ax = figure.add_subplot(grid[1, half:])
    bag = bags.get('jaic')
    if bag is not None and bag.has('/muscle_stiffness'):
        stiffness = bag['/muscle_stiffness']
        for muscle in stiffness.names:
            ax.plot(stiffness.t, stiffness.column('s', muscle), label=muscle)
        ax.axhline(0.0, color='grey', lw=0.8)
        ax.legend(fontsize='small')
    else:
        ax.text(0.5, 0.5, 'JAIC not run', ha='center', va='center', transform=ax.transAxes)
    ax.set_xlim(0.0, experiment.duration)
    ax.set_xlabel('time (s)')
    ax.set_ylabel('s of JAIC (m/rad)')
    ax.grid(alpha=0.3)
    figure.suptitle(f'{experiment.name}: basic experiment ({experiment.robot_model})')
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)


PAPER_ROW_ORDER = ('msc', 'jaic', 'jaic_ls', 'maic', 'jsc')


LEGEND_MUSCLES = 20
"""Muscles named in a tension plot's legend at most (the highest peaks)."""
"""Rows of the all-muscle figure: the paper puts MSC above AIC; JAIC with load sharing below JAIC."""


def plot_all_muscles(experiment, bags: dict, path) -> None:
    """The paper's layout for the upper-limb experiments: one row per controller (MSC first, then JAIC,
    MAIC, JSC as run) with the tension (kgf) of every muscle against time, the heat threshold and the
    load-cell limit dotted; a last row with the moved joints (ground truth, deg) against their targets."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    settings = experiment.analysis
    rows = [c for c in PAPER_ROW_ORDER if c in bags and bags[c].has('/muscle_states')]
    times = np.linspace(0.0, experiment.duration, 2000)
    targets = experiment.target_at(times)
    moved = [j for j in experiment.joint_names
             if np.nanmax(targets[j]) - np.nanmin(targets[j]) > 1e-6] or experiment.joint_names[:1]
    figure, axes = plt.subplots(len(rows) + 1, 1, figsize=(14, 3.2 * (len(rows) + 1)), sharex=True,
                                constrained_layout=True, squeeze=False)
    axes = axes[:, 0]
    limit = _load_cell_limit_kgf(experiment.robot_model)
    colours = plt.get_cmap('tab20')
    for ax, controller in zip(axes, rows):
        states = bags[controller]['/muscle_states']
        # With many muscles (the body's 116) only the ones that pull hardest get a legend entry.
        peaks = np.max(states.fields['tension'], axis=0)
        labelled = set(np.argsort(peaks)[-LEGEND_MUSCLES:]) if len(states.names) > LEGEND_MUSCLES else None
        for i, muscle in enumerate(states.names):
            label = muscle if labelled is None or i in labelled else None
            if labelled is not None and label:
                label = f'{muscle} {peaks[i] / KGF:.0f} kgf'
            ax.plot(states.t, states.column('tension', muscle) / KGF, lw=0.9, color=colours(i % 20),
                    label=label)
        ax.axhline(settings.get('heat_threshold_kgf', DEFAULT_HEAT_THRESHOLD_KGF), color='grey', lw=0.8, ls=':')
        if limit is not None:
            ax.axhline(limit, color='red', lw=0.8, ls=':')
        ax.set_ylabel(f'{controller.upper()}\ntension (kgf)')
        ax.grid(alpha=0.3)
    for ax in axes[:len(rows)]:
        ax.legend(fontsize='x-small', ncol=2, loc='upper left', bbox_to_anchor=(1.0, 1.0))
    ax = axes[-1]
    styles = ['-', '--', '-.', ':']
    for j, joint in enumerate(moved):
        ax.plot(times, np.degrees(targets[joint]), color='k', lw=1.2, ls=styles[j % 4], label=f'{joint} target')
        for c, controller in enumerate(rows):
            bag = bags[controller]
            if bag.has('/ground_truth/joint_states') and joint in bag['/ground_truth/joint_states'].names:
                truth = bag['/ground_truth/joint_states']
                ax.plot(truth.t, np.degrees(truth.column('position', joint)), ls=styles[j % 4], lw=0.9,
                        color=f'C{c}', label=f'{joint} {controller.upper()}')
    ax.set_ylabel('joint angle (deg,\nground truth)')
    ax.set_xlabel('time (s)')
    ax.set_xlim(0.0, experiment.duration)
    ax.grid(alpha=0.3)
    ax.legend(fontsize='x-small', ncol=2, loc='upper left', bbox_to_anchor=(1.0, 1.0))
    figure.suptitle(f'{experiment.name} ({experiment.robot_model}): muscle tensions per controller')
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)


def plot_dangling(experiment, bags: dict, path) -> None:
    """The paper's dangling figure, one column per controller (MSC first): above, the temperature (degC) of
    every muscle over the whole run, the exertion phases shaded; below, the tension (kgf) of every muscle
    during the first exertion phase (a pull-up)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    settings = experiment.analysis
    columns = [c for c in PAPER_ROW_ORDER if c in bags and bags[c].has('/muscle_states')]
    exertions = [p for p in experiment.phases()
                 if p.label and _is_exertion(p.label, settings.get('exertion_labels', []))]
    pull = (exertions[0].move_start, exertions[0].rest_end) if exertions else (0.0, experiment.duration)
    figure, axes = plt.subplots(2, max(1, len(columns)), figsize=(8 * max(1, len(columns)), 9),
                                constrained_layout=True, squeeze=False)
    colours = plt.get_cmap('tab20')
    limit = _load_cell_limit_kgf(experiment.robot_model)
    for k, controller in enumerate(columns):
        states = bags[controller]['/muscle_states']
        top, bottom = axes[0, k], axes[1, k]
        window = (states.t >= pull[0] - 1.0) & (states.t <= pull[1] + 1.0)
        for i, muscle in enumerate(states.names):
            top.plot(states.t, states.column('temperature', muscle), lw=0.7, color=colours(i % 20))
            bottom.plot(states.t[window], states.column('tension', muscle)[window] / KGF, lw=0.7,
                        color=colours(i % 20))
        for phase in exertions:
            top.axvspan(phase.move_start, phase.rest_end, color='orange', alpha=0.15, lw=0)
        top.set_title(f'{controller.upper()}: muscle temperature (all {len(states.names)} muscles)')
        top.set_xlabel('time (s)')
        top.set_ylabel('temperature (degC)')
        top.set_xlim(0.0, experiment.duration)
        top.grid(alpha=0.3)
        bottom.axhline(settings.get('heat_threshold_kgf', DEFAULT_HEAT_THRESHOLD_KGF), color='grey', lw=0.8, ls=':')
        if limit is not None:
            bottom.axhline(limit, color='red', lw=0.8, ls=':')
        bottom.set_title(
            f'{controller.upper()}: muscle tension during {exertions[0].label if exertions else "the run"}')
        bottom.set_xlabel('time (s)')
        bottom.set_ylabel('tension (kgf)')
        bottom.grid(alpha=0.3)
        peak = np.max(states.fields['tension'][window], axis=0)
        for i in np.argsort(peak)[-6:]:   # the paper labels the few high muscles, not all of them
            bottom.plot([], [], color=colours(i % 20), label=f'{states.names[i]} {peak[i] / KGF:.0f} kgf')
        bottom.legend(fontsize='x-small', loc='upper right')
    figure.suptitle(f'{experiment.name} ({experiment.robot_model}): temperature over the run, tension in a pull-up')
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)
