"""Does a writer stall when another writer to the same reader is SIGKILLed? (docs/notebook.md, "The stall in
the suite's fault test", 2026-12-22; not run by the suite.) One reader process; a victim process publishing
116-muscle MuscleStates to it as fast as it can; this process publishing them at 250 Hz to the same reader, on
another topic (the sim beside the current controller, both writing to the runner). 2 s in, the victim is
SIGKILLed; over the next 3 s this writer records its longest publish call and its longest gap. One JSON line
per run appended to OUT.jsonl, with whether a shared-memory profile was in effect.

usage: probe_killed_writer.py writer OUT.jsonl   (after `source scripts/env.sh`, with
       ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST; unset FASTRTPS_DEFAULT_PROFILES_FILE for rmw's shared memory)"""
import json
import os
import signal
import subprocess
import sys
import time

import rclpy
from aic_interfaces.msg import MuscleState
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5, reliability=ReliabilityPolicy.BEST_EFFORT,
                 durability=DurabilityPolicy.VOLATILE)
PERIOD_S = 0.004
KILL_AT_S, STOP_AT_S = 2.0, 5.0
MUSCLES = 116


def message() -> MuscleState:
    msg = MuscleState()
    msg.name = [f'muscle_{i}' for i in range(MUSCLES)]
    msg.length = msg.velocity = msg.tension = msg.temperature = msg.current = [0.1] * MUSCLES
    msg.status = [0] * MUSCLES
    return msg


def reader() -> None:
    rclpy.init()
    node = rclpy.create_node(f'probe_reader_{os.getpid()}')
    subscriptions = [node.create_subscription(MuscleState, topic, lambda msg: None, QOS)
                     for topic in ('probe_victim', 'probe_writer')]
    while rclpy.ok() and subscriptions:
        rclpy.spin_once(node, timeout_sec=0.1)


def victim() -> None:
    rclpy.init()
    node = rclpy.create_node(f'probe_victim_{os.getpid()}')
    publisher, msg = node.create_publisher(MuscleState, 'probe_victim', QOS), message()
    while True:
        publisher.publish(msg)


def writer(out_path: str) -> None:
    rclpy.init()
    node = rclpy.create_node('probe_writer')
    publisher, msg = node.create_publisher(MuscleState, 'probe_writer', QOS), message()
    spawn = lambda role: subprocess.Popen([sys.executable, os.path.abspath(__file__), role])     # noqa: E731
    others = [spawn('reader'), spawn('victim')]
    start = next_tick = last = time.monotonic()
    killed = False
    gaps, publish_times = [], []
    while time.monotonic() - start < STOP_AT_S:
        if not killed and time.monotonic() - start > KILL_AT_S:
            others[1].send_signal(signal.SIGKILL)
            killed = True
        before = time.monotonic()
        publisher.publish(msg)
        if killed:
            gaps.append(before - last)
            publish_times.append(time.monotonic() - before)
        last = before
        next_tick += PERIOD_S
        time.sleep(max(0.0, next_tick - time.monotonic()))
    for process in others:
        process.kill()
        process.wait()
    result = {'profile': os.environ.get('FASTRTPS_DEFAULT_PROFILES_FILE'), 'max_gap_s': max(gaps),
              'max_publish_s': max(publish_times), 'loadavg': open('/proc/loadavg').read().split()[0]}
    with open(out_path, 'a') as out:
        out.write(json.dumps(result) + '\n')
    print(result, flush=True)


if __name__ == '__main__':
    {'reader': reader, 'victim': victim}.get(sys.argv[1], lambda: writer(sys.argv[2]))()
