"""The README's commands: every one is run by a test, and this file is the index. It also checks what no
other test covers: that each `make` target the README names expands to an installed executable that
starts, with the files it names (the other tests call the executables directly, with shorter settings)."""

import os
import re
import shlex
import subprocess

import pytest
from graph_runs import ROOT

README = (ROOT / 'README.md').read_text()

MAKE_TARGETS = {
    'demo': 'tests/test_experiments.py',           # = make experiment EXP=elbow (7.5 min: not in the suite)
    'test': '.ci/run',
    'experiment': 'tests/test_experiments.py',
    'faults': 'tests/test_faults.py',
    'bench': 'tests/test_bench_run.py',
    'results-doc': 'aic_ws/src/aic_analysis/test/test_results_doc.py',
    'parameters-doc': 'tests/test_parameter_reference.py',
    'video': 'aic_ws/src/aic_render/test/test_render_video.py',
}
"""Each `make` target of the README, and the test that runs its executable in full."""

SCRIPTS = {
    'scripts/launch_graph.sh': 'tests/test_launch_graph.py',
    'scripts/send_posture.sh': 'tests/test_launch_graph.py',
    'scripts/two_hosts.sh': 'tests/test_two_hosts.py',
    'scripts/netns_probe.sh': 'tests/test_netns_probe.py',
    'scripts/setup_env.sh': '.ci/run',             # every make target runs it first
    'scripts/env.sh': '.ci/run',
    'scripts/run_tests.sh': '.ci/run',
}
"""Each script the README names, and the test that runs it."""


def test_every_readme_command_has_its_test():
    assert set(re.findall(r'\bmake ([a-z][a-z-]*)', README)) == set(MAKE_TARGETS)
    assert set(re.findall(r'scripts/[a-z_]+\.sh', README)) <= set(SCRIPTS)
    for test in {*MAKE_TARGETS.values(), *SCRIPTS.values()}:
        assert (ROOT / test).exists(), test


def expanded_command(target: str) -> list:
    """The command `make <target>` runs after its set-up, as words."""
    lines = subprocess.run(['make', '-n', '--no-print-directory', target], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.replace('\\\n', ' ').splitlines()
    (command,) = [line for line in lines if 'aic_ws/install/' in line]
    return shlex.split(command.split('&&', 1)[1])


@pytest.mark.parametrize('target', ['demo', 'experiment', 'faults', 'bench', 'results-doc', 'video'])
def test_each_make_target_runs_an_installed_executable(target):
    command = expanded_command(target)
    executable = ROOT / command[0]
    assert executable.is_file() and os.access(executable, os.X_OK), command[0]
    if '--experiment' in command:
        assert (ROOT / command[command.index('--experiment') + 1]).is_file()
    started = subprocess.run(['bash', '-c', f'source scripts/env.sh && {shlex.quote(str(executable))} --help'],
                             cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert started.returncode == 0, started.stdout[-2000:] + started.stderr[-2000:]
    assert 'usage' in started.stdout.lower()
