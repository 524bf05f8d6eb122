"""The summary of an experiment's analysis as text: its Markdown tables (per controller, per step, per
joint, temperatures, the recording), the lines on the common range and the paper's peaks, summary.md, and
what the tools print at the end of a run. From the summary ``metrics.analyze_experiment`` returns (or its
summary.json); no bag is read here."""

import math

from .metrics import DEFAULT_HEAT_THRESHOLD_KGF, ROLE_MODES


def lowest_role_share(step: dict):
    """(share, muscle) of the muscle that had the paper's role least often in a step; (None, None)."""
    share = step.get('role_share') or {}
    if not share:
        return None, None
    muscle = min(share, key=share.get)
    return share[muscle], muscle


def step_table(summary: dict) -> str:
    """Per step and controller (Markdown): the paper's role (the lowest share of any muscle), the pair's
    co-contraction, the final error and the oscillation over the rest's last second; '' with no steps."""
    runs = summary['controllers']
    count = max((len(r.get('steps') or []) for r in runs.values()), default=0)
    if not count:
        return ''
    lines = ["| step | controller | paper's role: lowest share (muscle) | co-contraction (kgf) | "
             'final error (deg) | rest oscillation, last 1 s (deg p-p) | peak speed (deg/s) | overshoot (deg) |',
             '|---|---|---|---|---|---|---|---|']
    for k in range(count):
        for controller, r in runs.items():
            steps = r.get('steps') or []
            if k >= len(steps):
                continue
            step = steps[k]
            share, muscle = lowest_role_share(step)
            role = '-' if share is None else f'{100 * share:.0f} % ({muscle})'
            lines.append(f'| {step["label"]} | {controller.upper()} | {role} '
                         f'| {_fmt(step.get("cocontraction_kgf"))} | {_fmt(step.get("final_error_deg"), 2)} '
                         f'| {_fmt(step.get("rest_peak_to_peak_deg"), 2)} '
                         f'| {_fmt(step.get("peak_speed_deg_s"), 0)} | {_fmt(step.get("overshoot_deg"), 1)} |')
    return '\n'.join(lines)


def recording_table(summary: dict) -> str:
    """Per controller, what its bag holds: the recorder's own count of missing ticks and its CPU share."""
    lines = ['| controller | mode | ticks recorded (/muscle_states) | ticks missing (recorder) | '
             'ticks missing (analysis) | recorder CPU share |', '|---|---|---|---|---|---|']
    for controller, r in summary['controllers'].items():
        recorder = r.get('recorder')
        if recorder is None:
            continue
        missing = {t: c['missing'] for t, c in recorder['topics'].items() if c.get('missing')}
        missing_text = ', '.join(f'{t} {n}' for t, n in missing.items()) or 'none'
        analysis_text = ', '.join(f'{t} {n}' for t, n in (r.get('missing_ticks') or {}).items()) or 'none'
        ticks = recorder['topics'].get('/muscle_states', {}).get('ticks')
        lines.append(f'| {controller.upper()} | {"lockstep" if recorder["lockstep"] else "real time"} | '
                     f'{ticks if ticks is not None else "-"} | {missing_text} | {analysis_text} | '
                     f'{recorder["cpu_share"]:.3f} |')
    return '\n'.join(lines) if len(lines) > 2 else ''


def common_range_text(summary: dict) -> str:
    """One Markdown line on the peaks over the common range, '' without one."""
    common = summary.get('common_range')
    if not common:
        return ''
    low, high = common['range_deg']
    peaks = ', '.join(f'{c.upper()} ' + (f'{p["kgf"]:.1f} kgf ({p["muscle"]})' if p else '-')
                      for c, p in common['peaks'].items())
    return (f'Within {common["joint"]} {low:.0f} .. {high:.0f} deg, the range every controller reached: '
            f'peak tension {peaks}.')


def sim_parameters_text(summary: dict) -> str:
    """The sim parameters a run had, 'name value, ...' ('' for none)."""
    return ', '.join(f'{k} {v}' for k, v in (summary.get('sim_parameters') or {}).items())


def paper_text(summary: dict) -> str:
    """One Markdown line setting the peaks against the paper's (``analysis.paper_peak_kgf``), '' without
    them or without a JAIC and an MSC run: whether JAIC (the paper's AIC in its section 5) came out below
    MSC, as on Kengoro."""
    paper, runs = summary.get('paper_peak_kgf'), summary['controllers']
    if not paper or 'msc' not in runs or 'jaic' not in runs:
        return ''
    msc, jaic = runs['msc']['peak_tension_kgf'], runs['jaic']['peak_tension_kgf']
    return (f'Paper (Kengoro): peak tension MSC {paper["msc"]:g} kgf, AIC {paper["aic"]:g} kgf. Here: MSC '
            f'{msc:.1f} kgf, JAIC {jaic:.1f} kgf: ' + ('lower, as in the paper.' if jaic < msc else
                                                     'not lower, unlike the paper.'))


def _fmt(value, digits=1):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return '-'
    return f'{value:.{digits}f}'


MAX_JOINTS_LISTED = 4
"""Above this many joints per step the summary table gives each step's worst |error| only."""


def summary_table(summary: dict) -> str:
    """The per-controller table (Markdown)."""
    thresholds = {r.get('heat_threshold_kgf', DEFAULT_HEAT_THRESHOLD_KGF)
                  for r in summary['controllers'].values()}
    threshold = thresholds.pop() if len(thresholds) == 1 else DEFAULT_HEAT_THRESHOLD_KGF
    lines = ['| controller | peak tension (kgf) | muscle | peak co-contraction (kgf) | time > '
             f'{threshold:g} kgf (s) | time at load-cell limit (s) | final error per step (deg) | '
             "paper's roles: lowest share |",
             '|---|---|---|---|---|---|---|---|']
    for controller, r in summary['controllers'].items():
        steps = r.get('tracking_error', [])
        if any(len(e['error_deg']) > MAX_JOINTS_LISTED for e in steps):
            # Many joints (the body): the worst joint of each step; all of them are in the joint table.
            errors = ' / '.join(_fmt(max((abs(v) for v in e['error_deg'].values() if v is not None), default=None), 1)
                                for e in steps)
        else:
            errors = ' / '.join(_fmt(v, 2) for e in steps for v in e['error_deg'].values())
        lowest = [(share, muscle, step['label']) for step in r.get('steps') or []
                  for share, muscle in [lowest_role_share(step)] if share is not None]
        worst = min(lowest, default=None)
        roles_text = '-' if worst is None else f'{100 * worst[0]:.0f} % ({worst[1]}, {worst[2]})'
        note = '' if r['complete'] else f' (incomplete: ends at {r["end_time"]:.2f} s)'
        if r.get('missing_ticks'):
            note += ' (not recorded: ' + ', '.join(f'{n} ticks of {topic}' for topic, n in
                                                   r['missing_ticks'].items()) + ')'
        lines.append(f'| {controller.upper()}{note} | {_fmt(r.get("peak_tension_kgf"))} | '
                     f'{r.get("peak_tension_muscle", "-")} | {_fmt(r.get("peak_cocontraction_kgf"))} | '
                     f'{_fmt(r.get("time_above_threshold_s"), 2)} | {_fmt(r.get("time_at_limit_s"), 2)} | '
                     f'{errors or "-"} | {roles_text} |')
    return '\n'.join(lines)


def joint_table(summary: dict) -> str:
    """Per controller and joint: the largest final tracking error over the rests, and the EKF error
    (Markdown)."""
    lines = ['| controller | joint | max final tracking error (deg) | EKF RMS error (deg) | EKF max error (deg) |',
             '|---|---|---|---|---|']
    for controller, r in summary['controllers'].items():
        joints = []
        for entry in r.get('tracking_error', []):
            joints += [j for j in entry['error_deg'] if j not in joints]
        estimation = r.get('estimation_error', {})
        for joint in joints:
            finals = [abs(e['error_deg'][joint]) for e in r['tracking_error']
                      if e['error_deg'].get(joint) is not None]
            ekf = estimation.get(joint, {})
            lines.append(f'| {controller.upper()} | {joint} | {_fmt(max(finals) if finals else None, 2)} | '
                         f'{_fmt(ekf.get("rms_deg"), 2)} | {_fmt(ekf.get("max_deg"), 2)} |')
    return '\n'.join(lines)


def temperature_table(summary: dict) -> str:
    """Per controller: peak temperature, heating in and outside the exertion phases, derated and
    tension-limited muscles, poses held (Markdown); '' when no bag had temperatures."""
    rows = [(c, r) for c, r in summary['controllers'].items() if 'peak_temperature_c' in r]
    if not rows:
        return ''
    lines = ['| controller | peak temperature (degC) | muscle | heating in exertion (K) | heating outside (K) | '
             'derated muscles | tension-limited muscles | poses held |',
             '|---|---|---|---|---|---|---|---|']
    for controller, r in rows:
        poses = r.get('poses')
        held = '-' if not poses else f'{sum(p["held"] for p in poses)} of {len(poses)}' + ''.join(
            f'; not {p["label"]} ({p["worst_joint"]} {_fmt(p["worst_error_deg"])} deg)'
            for p in poses if not p['held'])
        where_in = r.get('heating_in_exertion_where')
        where_out = r.get('heating_outside_exertion_where')
        lines.append(
            f'| {controller.upper()} | {_fmt(r["peak_temperature_c"])} | {r["peak_temperature_muscle"]} | '
            f'{_fmt(r.get("heating_in_exertion_k"))}{f" ({where_in})" if where_in else ""} | '
            f'{_fmt(r.get("heating_outside_exertion_k"))}{f" ({where_out})" if where_out else ""} | '
            f'{", ".join(r.get("derated_muscles", [])) or "none"} | '
            f'{", ".join(r.get("tension_limited_muscles", [])) or "none"} | {held} |')
    return '\n'.join(lines)


def printed_summary(summary: dict) -> str:
    """What the tools print at the end of a run: the table, then the common-range peaks and the paper's
    peaks if the experiment has them."""
    return '\n'.join(filter(None, [summary_table(summary), common_range_text(summary), paper_text(summary)]))


DIAGNOSTIC_NOTE = ('**Diagnostic run, not a controller**: the controllers decided on the sim\'s true joint '
                   'angles (/ground_truth/joint_states) in place of the EKF\'s estimate '
                   '(run_experiment --ground-truth-estimate). No robot has them.')


def summary_markdown(summary: dict) -> str:
    pair = summary.get('antagonist_pair') or {}
    definition = (f'min({" + ".join(pair["side_a"])}, {" + ".join(pair["side_b"])})' if pair else 'n/a')
    parameters = sim_parameters_text(summary)
    return '\n'.join([
        f'# {summary["experiment"]} ({summary["robot_model"]}), {summary["duration"]:.1f} s sim time'
        + (f'; sim: {parameters}' if parameters else ''), '',
        *([DIAGNOSTIC_NOTE, ''] if summary.get('ground_truth_estimate') else []),
        summary_table(summary), '', common_range_text(summary), '', paper_text(summary), '',
        step_table(summary), '', joint_table(summary), '', temperature_table(summary), '',
        recording_table(summary), '',
        'Definitions: tensions are the load-cell tensions of /muscle_states (1 kgf = 9.80665 N). '
        f'Co-contraction = {definition}: the tension both sides of the antagonist pair pull against each '
        'other. Time above the threshold counts sim time with at least one muscle above it; time at the '
        'load-cell limit, with at least one muscle reading the saturation. Final error = '
        'ground truth minus target at the end of each rest (with more than '
        f'{MAX_JOINTS_LISTED} joints, the largest |error| of each rest). EKF error: estimate minus ground truth after '
        'the settle time. Paper\'s roles (the modes whose s decides: '
        f'{", ".join(m.upper() for m in ROLE_MODES)}): per move, the '
        'share of its ticks (after role_check_margin s) on which a muscle had the role the paper\'s rule gives '
        'it for the move\'s direction (agonist s < 0 if the geometric model shortens it along goal - start, '
        'antagonist s >= 0 otherwise); the table gives the lowest share of any muscle. Rest oscillation: the '
        'largest peak-to-peak swing of a commanded joint (ground truth) over the last second of the rest. Peak '
        'speed and overshoot (past the goal, in the move\'s direction) over the step, of the joint that moves '
        'most. Heating: the largest rise of a module temperature within one labelled '
        'phase, in the exertion phases and in the others; derated / tension-limited: the driver\'s flags. '
        'Recording: ticks missing as the recorder counted them while recording, and as the analysis counts '
        'them from the bag\'s stamps (the run up to its end, the last tick not counted); the recorder\'s CPU '
        'time over its wall time (1.0 = one core).', ''])
