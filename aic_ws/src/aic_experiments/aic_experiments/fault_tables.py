"""run_faults' Markdown table (faults.md and what run_faults prints), from the scenarios' results
(``fault_runner.run_scenario``, faults.json's ``scenarios``)."""

import math


def _fmt(value, digits=2, unit=''):
    if value is None:
        return 'never'
    if isinstance(value, bool):
        return 'yes' if value else 'NO'
    return f'{value:.{digits}f}{unit}'


def fault_table(results) -> str:
    lines = ['| killed process | graph | others alive | sim during outage (ticks/s) '
             '| every module at T_bias after (s) | driver safe hold | tensions at end of outage (kgf) '
             '| peak tension in outage (kgf) | elbow at end of outage (deg) | output back after restart (s) '
             '| elbow near target after restart (s) | elbow at the end (deg) |',
             '|---|---|---|---|---|---|---|---|---|---|---|---|']
    for r in results:
        others = 'yes' if r['others_alive'] else 'NO: ' + ', '.join(r['dead_others'])
        lines.append(f"| {r['killed']} | {r['controller']} | {others} | {r['sim_rate_hz']:.0f} "
                     f"| {_fmt(r['safe_tension_after_s'])} | {_fmt(r['driver_safe_hold'])} "
                     f"| {' / '.join(f'{v:.1f}' for v in r['tension_end_of_outage_kgf'] or [])} "
                     f"| {_fmt(r['peak_tension_kgf'], 1)} | {_fmt(r['angle_end_of_outage_deg'], 1)} "
                     f"| {_fmt(r['output_back_s'])} | {_fmt(r['posture_back_s'])} "
                     f"| {_fmt(None if r['final_angle'] is None else math.degrees(r['final_angle']), 1)} |")
    return '\n'.join(lines)
