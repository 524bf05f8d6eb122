"""Smoke test of the node's lockstep logic, driving its callbacks directly (no DDS delivery involved)."""

import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter

from aic_common.sync import ns_to_stamp
from aic_interfaces.msg import MuscleCommand
from kengoro_sim.muscle_driver_sim_node import MuscleDriverSimNode


@pytest.fixture
def node(request):
    rclpy.init(args=['--ros-args', '-p', 'mode:=lockstep', '-p', 'autostart:=false'])
    n = MuscleDriverSimNode()
    published = []
    n.state_pub.publish = lambda msg: published.append(
        (msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, np.array(msg.tension)))
    n.published = published
    yield n
    n.destroy_node()
    rclpy.try_shutdown()


def command(node, stamp_ns, currents):
    msg = MuscleCommand()
    ns_to_stamp(stamp_ns, msg.header.stamp)
    msg.name = list(node.muscle_names)
    msg.current = [float(c) for c in currents]
    return msg


def test_lockstep_advances_only_on_answers(node):
    assert node.get_parameter('mode').value == 'lockstep'
    assert node.published == []                      # autostart false: nothing before ~/start
    node._on_command(command(node, 0, [0.2, 0.2, 0.2]))
    assert node.sim.substeps_done == 0               # not started: ignored
    node.start()
    assert [s for s, _ in node.published] == [0]     # tick 0
    node._on_command(command(node, 0, [0.2, 0.6, 0.6]))
    node._on_command(command(node, 0, [0.2, 0.6, 0.6]))   # a re-sent answer to tick 0: ignored
    node._on_command(command(node, 7, [0.2, 0.6, 0.6]))   # answers no tick: ignored
    assert [s for s, _ in node.published] == [0, 2_000_000]
    assert node.ignored_stamps == 3
    node._on_command(command(node, 2_000_000, [0.2, float('nan'), 0.6]))
    node._on_command(command(node, 2_000_000, [0.2, 11.0, 0.6]))  # above max_current 10 A
    bad_names = command(node, 2_000_000, [0.2, 0.6, 0.6])
    bad_names.name = list(reversed(bad_names.name))
    node._on_command(bad_names)
    assert node.rejects.counts['/muscle_commands'] == 3
    assert node.sim.substeps_done == 4
    node._on_command(command(node, 2_000_000, [0.2, 0.6, 0.6]))
    assert [s for s, _ in node.published] == [0, 2_000_000, 4_000_000]
    assert node.get_parameter('physics_timestep').type_ == Parameter.Type.DOUBLE
