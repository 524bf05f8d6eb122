"""launch_graph.sh and run_experiment against fake nodes (fake_graph.py) and the real recorder."""

import json
import os
import subprocess
import sys

import pytest
import yaml
from fake_install import PACKAGE_DIR, SOURCE_PATH, make_fake_install

ROOT = PACKAGE_DIR.parents[2]
LAUNCHER = ROOT / 'scripts' / 'launch_graph.sh'

SHORT_EXPERIMENT = """
name: short
robot_model: elbow
controllers: [jaic, jsc]
settle_time: 0.3
target_period: 0.05
motion:
  start: {elbow_pitch: 0.0}
  move_time: 0.5
  rest_time: 0.3
  waypoints:
    - {elbow_pitch: -30.0}
    - {elbow_pitch: -45.0}
sim_parameters:
  model_error_scale: 1.0
analysis:
  antagonist_pair: {joint: elbow_pitch, side_a: [triceps_brachii], side_b: [brachialis, biceps_brachii]}
  role_check_margin: 0.1
"""


@pytest.fixture()
def fake_env(tmp_path):
    env = dict(os.environ)
    env['AIC_INSTALL_DIR'] = str(make_fake_install(tmp_path / 'install'))
    env['PYTHONPATH'] = f'{SOURCE_PATH}:{env.get("PYTHONPATH", "")}'
    env['AIC_STOP_TIMEOUT'] = '10'
    # The fake nodes are executables, not components a container could load: every one its own process.
    env['AIC_LAYOUT'] = 'separate'
    return env


def _run_experiment(tmp_path, env, *extra):
    experiment = tmp_path / 'short.yaml'
    experiment.write_text(SHORT_EXPERIMENT)
    return subprocess.run([sys.executable, '-m', 'aic_experiments.experiment_cli', '--experiment', str(experiment),
                           '--output', str(tmp_path / 'results'), '--startup-timeout', '30', *extra],
                          env=env, capture_output=True, text=True, timeout=180)


def test_run_experiment_records_and_analyses(tmp_path, fake_env):
    result = _run_experiment(tmp_path, fake_env)
    assert result.returncode == 0, result.stdout + result.stderr
    summary = json.loads((tmp_path / 'results' / 'summary.json').read_text())
    jaic = summary['controllers']['jaic']
    assert jaic['complete'] and jaic['end_time'] >= 1.9 - 1e-9
    # The fake sim's angle is exactly the target that applies: no error at the end of either rest.
    assert [e['error_deg']['elbow_pitch'] for e in jaic['tracking_error']] == pytest.approx([0.0, 0.0], abs=1e-9)
    assert jaic['peak_tension_kgf'] == pytest.approx(10.0)
    assert jaic['peak_tension_muscle'] == 'triceps_brachii'
    # The fake AIC publishes the flexors' s < 0 and the triceps' s > 0: the paper's roles of both flexions.
    assert [step['role_share'] for step in jaic['steps']] == [
        {'triceps_brachii': 1.0, 'brachialis': 1.0, 'biceps_brachii': 1.0}] * 2
    assert summary['controllers']['jsc']['complete']
    assert '| JAIC | 10.0 | triceps_brachii |' in result.stdout
    assert (tmp_path / 'results' / 'short.png').is_file()
    # The recorder caught every latched target before the start.
    from aic_bags.reader import read_bag
    bag = read_bag(tmp_path / 'results' / 'jaic.mcap')
    assert len(bag['/target_posture']) == 2 * 11
    assert 'launch_graph: stopped' in (tmp_path / 'results' / 'logs' / 'jaic' / 'launch_graph.log').read_text()


def test_run_experiment_sets_sim_parameters_over_the_file_and_keeps_what_it_ran(tmp_path, fake_env):
    result = _run_experiment(tmp_path, fake_env, '--controllers', 'jaic', '--sim-param', 'model_error_scale:=0.25',
                             '--sim-param', 'sensor_seed:=3')
    assert result.returncode == 0, result.stdout + result.stderr
    results = tmp_path / 'results'
    command = (results / 'logs' / 'jaic' / 'muscle_driver_sim.log').read_text().splitlines()[0]
    assert 'model_error_scale:=0.25' in command and 'model_error_scale:=1.0' not in command
    assert 'sensor_seed:=3' in command
    from aic_analysis.experiment import load_experiment
    kept = load_experiment(results / 'experiment.yaml')
    assert kept.sim_parameters == {'model_error_scale': 0.25, 'sensor_seed': 3}
    assert kept.waypoints == load_experiment(tmp_path / 'short.yaml').waypoints
    summary = json.loads((results / 'summary.json').read_text())
    assert summary['sim_parameters'] == {'model_error_scale': 0.25, 'sensor_seed': 3}
    assert 'sim: model_error_scale 0.25, sensor_seed 3' in (results / 'summary.md').read_text()


def test_an_experiment_file_sets_parameters_of_the_controller_node(tmp_path, fake_env):
    """``controller_parameters`` of the file reach the controller node (antagonist_inhibition for jaic, the
    joint-space controller for jsc) and no other, and the summary keeps them."""
    experiment = tmp_path / 'short.yaml'
    experiment.write_text(SHORT_EXPERIMENT + 'controller_parameters: {threshold: 0.002}\n')
    result = subprocess.run([sys.executable, '-m', 'aic_experiments.experiment_cli', '--experiment', str(experiment),
                             '--output', str(tmp_path / 'results'), '--startup-timeout', '30', '--controllers',
                             'jaic'], env=fake_env, capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stdout + result.stderr
    logs = tmp_path / 'results' / 'logs' / 'jaic'
    assert '-p threshold:=0.002' in (logs / 'antagonist_inhibition.log').read_text().splitlines()[0]
    for other in ('muscle_driver_sim', 'joint_angle_ekf', 'muscle_stiffness_controller'):
        assert 'threshold' not in (logs / f'{other}.log').read_text().splitlines()[0]
    summary = json.loads((tmp_path / 'results' / 'summary.json').read_text())
    assert summary['controller_parameters'] == {'threshold': 0.002}


def test_run_experiment_refuses_a_malformed_sim_parameter(tmp_path, fake_env):
    result = _run_experiment(tmp_path, fake_env, '--sim-param', 'model_error_scale=0.25')
    assert result.returncode == 2
    assert "expected name:=value, got 'model_error_scale=0.25'" in result.stderr


def test_run_experiment_reports_a_dead_node(tmp_path, fake_env):
    fake_env.update(FAKE_EXIT_NODE='geometric_model_server', FAKE_EXIT_AFTER='0.05')
    result = _run_experiment(tmp_path, fake_env, '--controllers', 'msc')
    assert result.returncode == 1
    assert 'node geometric_model_server exited on its own with status 3' in result.stderr


def test_launch_graph_stops_when_a_node_exits(tmp_path, fake_env):
    fake_env.update(FAKE_EXIT_NODE='joint_angle_ekf', FAKE_EXIT_AFTER='1.0', AIC_LOG_DIR=str(tmp_path / 'logs'))
    result = subprocess.run([str(LAUNCHER), '--controller', 'msc', '--record', str(tmp_path / 'x.mcap')],
                            env=fake_env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 1
    assert 'node joint_angle_ekf exited on its own with status 3' in result.stderr
    logs = sorted(p.name for p in (tmp_path / 'logs').iterdir())
    assert logs == sorted(f'{n}.log' for n in ['mcap_recorder', 'muscle_driver_sim', 'joint_angle_ekf',
                                               'geometric_model_server', 'antagonist_inhibition',
                                               'muscle_stiffness_controller', 'motor_current_controller'])
    # The recorder was stopped cleanly: the file has its summary.
    from mcap.reader import make_reader
    with open(tmp_path / 'x.mcap', 'rb') as f:
        assert make_reader(f).get_summary() is not None


def test_launch_graph_rejects_bad_arguments(fake_env):
    result = subprocess.run([str(LAUNCHER), '--controller', 'pid'], env=fake_env, capture_output=True, text=True)
    assert result.returncode == 2
    assert ('--controller must be jaic, jaic_intent, jaic_load, jaic_ls, jaic_ff, jaic_predict, maic, msc or jsc'
            in result.stderr)


def test_stop_kills_nodes_that_outlive_the_launcher():
    """A launcher that starts its nodes in process groups of their own (as launch_graph.sh does, with job
    control) and dies without stopping them: everything left in its session is killed, nothing else."""
    import signal
    import time

    from aic_experiments.processes import kill_session
    launcher = subprocess.Popen(['bash', '-c', 'set -m; sleep 120 & sleep 120 & echo started; wait'],
                                stdout=subprocess.PIPE, text=True, start_new_session=True)
    bystander = subprocess.Popen(['sleep', '120'])
    try:
        assert launcher.stdout.readline().strip() == 'started'
        children = [p for p in os.listdir('/proc') if p.isdigit() and int(p) != launcher.pid
                    and _session(int(p)) == launcher.pid]
        assert len(children) == 2
        launcher.send_signal(signal.SIGKILL)
        launcher.wait()
        killed = kill_session(launcher.pid)
        assert sorted(k.split()[0] for k in killed) == sorted(children)
        assert all('sleep 120' in k for k in killed)
        deadline = time.monotonic() + 5
        while any(_session(int(p)) == launcher.pid for p in children) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(_alive(int(p)) for p in children)
        assert bystander.poll() is None
    finally:
        bystander.kill()
        bystander.wait()


def _session(pid):
    try:
        return os.getsid(pid)
    except ProcessLookupError:
        return None


def _alive(pid):
    """Running (a killed child reparented to init may linger a moment as a zombie)."""
    try:
        with open(f'/proc/{pid}/stat') as f:
            return f.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def test_the_ground_truth_estimate_diagnostic_reaches_the_controller_node_and_the_record(tmp_path, fake_env):
    """--ground-truth-estimate remaps the controller node's estimate to the sim's true angles (rcl's -r, on
    that node alone) and says so in experiment.yaml and in the summary, so a diagnostic run cannot pass for
    a controller's."""
    result = _run_experiment(tmp_path, fake_env, '--controllers', 'jaic', '--ground-truth-estimate')
    assert result.returncode == 0, result.stdout + result.stderr
    logs = tmp_path / 'results' / 'logs' / 'jaic'
    remap = '-r /estimated_joint_states:=/ground_truth/joint_states'
    assert remap in (logs / 'antagonist_inhibition.log').read_text().splitlines()[0]
    for other in ('muscle_driver_sim', 'joint_angle_ekf', 'muscle_stiffness_controller'):
        assert remap not in (logs / f'{other}.log').read_text().splitlines()[0]
    as_run = yaml.safe_load((tmp_path / 'results' / 'experiment.yaml').read_text())
    assert as_run['diagnostic'] == {'ground_truth_estimate': True}
    assert json.loads((tmp_path / 'results' / 'summary.json').read_text())['ground_truth_estimate'] is True
    assert 'Diagnostic run, not a controller' in (tmp_path / 'results' / 'summary.md').read_text()
