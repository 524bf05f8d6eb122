"""Domain reservations: two reservations never share an id, an id is free again after release, and the
test environment really carries the test's own id."""

import os
import subprocess
import sys

from aic_common.ros_domain import DOMAIN_IDS, graph_domain, isolated_ros_environment, reserved_domain


def test_each_test_runs_on_its_reserved_domain(ros_domain):
    assert os.environ['ROS_DOMAIN_ID'] == str(ros_domain)
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert ros_domain in DOMAIN_IDS and ros_domain != 0


def test_reservations_exclude_each_other_across_processes(ros_domain):
    """Another process (another test run) cannot take the id this test holds, nor one held here."""
    with reserved_domain() as second:
        assert second != ros_domain
        code = 'from aic_common.ros_domain import reserved_domain\nwith reserved_domain() as d: print(d)'
        taken = {ros_domain, second}
        other = int(subprocess.run([sys.executable, '-c', code], check=True,
                                   capture_output=True, text=True).stdout)
        assert other not in taken


def test_a_released_id_is_free_again_and_the_environment_restored():
    environ = {'ROS_DOMAIN_ID': '7'}
    with isolated_ros_environment(environ) as first:
        assert environ['ROS_DOMAIN_ID'] == str(first)
    assert environ == {'ROS_DOMAIN_ID': '7'}
    ids = []
    for _ in range(3):
        with reserved_domain() as domain_id:
            ids.append(domain_id)
    assert len(set(ids)) == 1      # each reservation released the id for the next


def test_a_tool_keeps_the_users_domain_and_reserves_one_otherwise(ros_domain):
    """run_experiment and run_faults: a user's ROS_DOMAIN_ID is kept (to watch the graph from another
    shell); without one the run gets a reserved id of its own, not everyone's default 0."""
    environ = {'ROS_DOMAIN_ID': '42'}
    with graph_domain(environ) as domain_id:
        assert domain_id == 42 and environ == {'ROS_DOMAIN_ID': '42'}
    environ = {}
    with graph_domain(environ) as domain_id:
        assert domain_id in DOMAIN_IDS and domain_id != ros_domain
        assert environ == {'ROS_DOMAIN_ID': str(domain_id), 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    assert environ == {}
