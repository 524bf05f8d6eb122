"""The /diagnostics status a node publishes: level, message and values from its counts (no rclpy)."""

from diagnostic_msgs.msg import DiagnosticStatus

from aic_common.node.diagnostics import diagnostic_status


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_a_quiet_node_is_ok_with_its_rate_and_counts():
    status = diagnostic_status('/joint_angle_ekf', 'arm', 487.04, 9741, {}, {}, {}, new_events=0)
    assert status.level == DiagnosticStatus.OK
    assert status.name == '/joint_angle_ekf' and status.hardware_id == 'arm'
    assert values(status) == {'tick_rate_hz': '487.0', 'ticks': '9741', 'rejected_total': '0'}


def test_rejects_and_safety_events_warn_and_are_listed():
    status = diagnostic_status('/muscle_driver_sim', 'elbow', 500.0, 100,
                               {'/muscle_commands': 3}, {'watchdog_trips': 1, 'tension_limited': 2},
                               {'ignored_stamps': 5}, new_events=2)
    assert status.level == DiagnosticStatus.WARN
    assert '2 rejected inputs or safety events' in status.message
    v = values(status)
    assert v['rejected_total'] == '3' and v['rejected /muscle_commands'] == '3'
    assert v['safety watchdog_trips'] == '1' and v['safety tension_limited'] == '2'
    assert v['ignored_stamps'] == '5'


def test_a_standing_fault_is_an_error_whatever_else():
    status = diagnostic_status('/muscle_driver_sim', 'elbow', 500.0, 100, {}, {}, {}, new_events=0,
                               fault='no valid /muscle_commands for 0.7 s: every module in safe hold')
    assert status.level == DiagnosticStatus.ERROR
    assert status.message.startswith('no valid /muscle_commands')


def test_duration_statistics_are_listed_in_ms():
    status = diagnostic_status('/muscle_driver_sim', 'arm', 500.0, 100, {}, {}, {}, new_events=0,
                               durations={'compute': {'p50': 0.21, 'p99': 0.9, 'max': 3.25},
                                          'command_latency': {'p50': 1.5, 'p99': 2.75, 'max': 7.0}})
    v = values(status)
    assert v['compute_ms p50'] == '0.2100' and v['compute_ms max'] == '3.2500'
    assert v['command_latency_ms p99'] == '2.7500'
    assert status.level == DiagnosticStatus.OK
