"""Helpers of the cross-package tests: they run the built graph (scripts/, aic_ws/install)."""

import json
import subprocess
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
RUN_EXPERIMENT = ROOT / 'aic_ws/install/aic_tools/lib/aic_tools/run_experiment'


def run_experiment(experiment: Path, output: Path, controllers=None, timeout=300):
    """Run an experiment file through the real graph (lockstep) and return its summary.json."""
    command = [str(RUN_EXPERIMENT), '--experiment', str(experiment), '--output', str(output)]
    if controllers:
        command += ['--controllers', *controllers]
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    assert result.returncode == 0, f'run_experiment failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}'
    return json.loads((output / 'summary.json').read_text())


def write_experiment(tmp_path: Path, base: str, name: str, **overrides) -> Path:
    """A copy of tests/experiments/<base>.yaml with top-level or sim_parameters overrides."""
    data = yaml.safe_load((ROOT / 'tests/experiments' / f'{base}.yaml').read_text())
    data['name'] = name
    for key, value in overrides.items():
        if key in ('model_error_scale',):
            data['sim_parameters'][key] = value
        else:
            data[key] = value
    path = tmp_path / f'{name}.yaml'
    path.write_text(yaml.safe_dump(data))
    return path
