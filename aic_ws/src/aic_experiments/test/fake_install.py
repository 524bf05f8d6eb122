"""A fake install tree (<dir>/<pkg>/lib/<pkg>/<exe>) whose executables run fake_graph.py, plus the real
mcap_recorder from the source tree, for testing launch_graph.sh and run_experiment."""

import stat
import sys
from pathlib import Path

TEST_DIR = Path(__file__).resolve().parent
PACKAGE_DIR = TEST_DIR.parent
TOOLS_DIR = PACKAGE_DIR.parent / 'aic_tools'
BAGS_DIR = PACKAGE_DIR.parent / 'aic_bags'
SOURCE_PATH = f'{PACKAGE_DIR}:{PACKAGE_DIR.parent / "aic_analysis"}:{TOOLS_DIR}:{BAGS_DIR}'
"""The source trees run_experiment imports from (aic_experiments, aic_analysis, aic_tools, aic_bags), for
PYTHONPATH."""

EXECUTABLES = {
    'kengoro_sim': ['muscle_driver_sim'],
    'aic_estimator': ['joint_angle_ekf'],
    'aic_controller': ['geometric_model_server', 'antagonist_inhibition', 'joint_space_controller'],
    'aic_msc': ['muscle_stiffness_controller', 'motor_current_controller'],
}


def _write(path: Path, text: str):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)


def make_fake_install(root) -> Path:
    root = Path(root)
    python = sys.executable
    for pkg, exes in EXECUTABLES.items():
        for exe in exes:
            _write(root / pkg / 'lib' / pkg / exe,
                   f'#!/bin/sh\nexec "{python}" "{TEST_DIR / "fake_graph.py"}" {exe} "$@"\n')
    _write(root / 'aic_tools' / 'lib' / 'aic_tools' / 'mcap_recorder',
           f'#!/bin/sh\nPYTHONPATH="{TOOLS_DIR}:{BAGS_DIR}:$PYTHONPATH" exec "{python}" '
           '-m aic_tools.mcap_recorder_node "$@"\n')
    return root


if __name__ == '__main__':
    print(make_fake_install(sys.argv[1] if len(sys.argv) > 1 else '/tmp/aic_fake_install'))
