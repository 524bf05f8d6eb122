"""The live viewer (launch_graph.sh --viewer) under Xvfb: MuJoCo's window opens on the running graph, the
sim keeps ticking with it, and Ctrl-C / SIGTERM closes it with the graph, cleanly."""

import os
import re
import signal
import subprocess
import time
from pathlib import Path

import rclpy
from graph_runs import ROOT, wait_for
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from aic_common.node.qos import OBSERVER_QOS


def free_display() -> int:
    """A display number no X server of this machine has taken."""
    for number in range(90, 200):
        if not Path(f'/tmp/.X11-unix/X{number}').exists() and not Path(f'/tmp/.X{number}-lock').exists():
            return number
    raise AssertionError('no free X display number')


def wait_until(predicate, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.1)
    return False


def test_the_viewer_opens_on_the_running_graph_and_closes_with_it(tmp_path):
    number = free_display()
    xvfb = subprocess.Popen(['Xvfb', f':{number}', '-screen', '0', '800x600x24', '-nolisten', 'tcp'],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    launcher = None
    sim_log = tmp_path / 'logs' / 'muscle_driver_sim.log'
    try:
        assert wait_until(lambda: Path(f'/tmp/.X11-unix/X{number}').exists(), 30.0), 'Xvfb did not start'
        env = dict(os.environ, DISPLAY=f':{number}', AIC_LOG_DIR=str(tmp_path / 'logs'))
        # 125 Hz, not the default 500: at 500 Hz the graph takes both cores of a 2-core machine (it misses a
        # third of its ticks), the niced viewer drew 2 frames per run, and once in three fresh-clone suites
        # it did not close within the 5 s the sim gives it. What the viewer costs the loop at
        # 500 Hz is the bench's to measure (run_bench --viewer, docs/notebook.md).
        launcher = subprocess.Popen([str(ROOT / 'scripts/launch_graph.sh'), '--model', 'elbow', '--controller',
                                     'jaic', '--viewer', '--sim-param', 'control_rate:=125'], cwd=ROOT, env=env,
                                    stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, start_new_session=True)
        assert wait_until(lambda: sim_log.exists() and 'viewer open' in sim_log.read_text(), 120.0), \
            sim_log.read_text() if sim_log.exists() else 'no sim log'
        windows = subprocess.run(['xwininfo', '-root', '-tree', '-display', f':{number}'], capture_output=True,
                                 text=True, timeout=30).stdout
        assert 'MuJoCo' in windows, windows

        rclpy.init()
        node = Node('viewer_test')
        times = []
        node.create_subscription(Clock, '/clock', lambda m: times.append(m.clock.sec + m.clock.nanosec * 1e-9),
                                 OBSERVER_QOS)
        try:
            # The graph runs on with the window open: its sim time advances.
            assert wait_for(node, lambda: len(times) > 1 and times[-1] - times[0] > 1.0, 60.0), times[-3:]
        finally:
            node.destroy_node()
            rclpy.try_shutdown()
        launcher.send_signal(signal.SIGTERM)
        output = launcher.communicate(timeout=60)[0].decode(errors='replace')
        assert launcher.returncode == 0, output
        log = sim_log.read_text()
        # It drew the running robot (how often depends on the CPU the graph leaves it) and closed itself.
        closed = re.search(r'viewer closed after (\d+) frames', log)
        assert closed and int(closed.group(1)) >= 1, log[-3000:]
        assert 'killed' not in log, log[-3000:]
        assert 'Traceback' not in log and 'Segmentation' not in log, log[-3000:]
        windows = subprocess.run(['xwininfo', '-root', '-tree', '-display', f':{number}'], capture_output=True,
                                 text=True, timeout=30).stdout
        assert 'MuJoCo' not in windows, windows
    finally:
        if launcher is not None and launcher.poll() is None:
            launcher.send_signal(signal.SIGTERM)
            launcher.communicate(timeout=60)
        xvfb.terminate()
        xvfb.wait(timeout=30)
