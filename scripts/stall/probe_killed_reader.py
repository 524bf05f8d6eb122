"""Does a writer stall when one of its readers is SIGKILLed? A writer publishes 116-muscle MuscleStates on
three topics at 250 Hz, best effort (the real-time sim's QoS), to two reader processes; 4 s in, one reader is
SIGKILLed; over the next 5 s the writer records its longest gap between two publications and its longest
publish call. One JSON line per run appended to OUT.jsonl (the transport from FASTDDS_BUILTIN_TRANSPORTS).

usage: probe_killed_reader.py writer OUT.jsonl   (after `source scripts/env.sh`; the readers start themselves)"""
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
TOPICS = ('probe_a', 'probe_b', 'probe_c')
PERIOD_S = 0.004
KILL_AT_S, STOP_AT_S = 4.0, 9.0
MUSCLES = 116


def reader() -> None:
    rclpy.init()
    node = rclpy.create_node(f'probe_reader_{os.getpid()}')
    subscriptions = [node.create_subscription(MuscleState, topic, lambda msg: None, QOS) for topic in TOPICS]
    while rclpy.ok() and subscriptions:
        rclpy.spin_once(node, timeout_sec=0.1)


def writer(out_path: str) -> None:
    rclpy.init()
    node = rclpy.create_node('probe_writer')
    publishers = [node.create_publisher(MuscleState, topic, QOS) for topic in TOPICS]
    msg = MuscleState()
    msg.name = [f'muscle_{i}' for i in range(MUSCLES)]
    msg.length = msg.velocity = msg.tension = msg.temperature = msg.current = [0.1] * MUSCLES
    msg.status = [0] * MUSCLES
    readers = [subprocess.Popen([sys.executable, os.path.abspath(__file__), 'reader']) for _ in range(2)]
    start = next_tick = last = time.monotonic()
    killed_at = None
    gaps, publish_times = [], []
    while time.monotonic() - start < STOP_AT_S:
        if killed_at is None and time.monotonic() - start > KILL_AT_S:
            readers[0].send_signal(signal.SIGKILL)
            killed_at = time.monotonic()
        before = time.monotonic()
        for publisher in publishers:
            publisher.publish(msg)
        if killed_at is not None:
            gaps.append(before - last)
            publish_times.append(time.monotonic() - before)
        last = before
        next_tick += PERIOD_S
        time.sleep(max(0.0, next_tick - time.monotonic()))
    for process in readers:
        process.kill()
    result = {'transports': os.environ.get('FASTDDS_BUILTIN_TRANSPORTS', 'DEFAULT'), 'max_gap_s': max(gaps),
              'max_publish_s': max(publish_times), 'ticks_after_kill': len(gaps),
              'due_after_kill': round((STOP_AT_S - KILL_AT_S) / PERIOD_S)}
    with open(out_path, 'a') as out:
        out.write(json.dumps(result) + '\n')
    print(result)


if __name__ == '__main__':
    reader() if sys.argv[1] == 'reader' else writer(sys.argv[2])
