"""Shared by every test under this directory (aic_ws/src/*/test and tests/): each test runs on a ROS domain
of its own (aic_common/ros_domain.py), with discovery limited to this host. In-process rclpy contexts and the
processes a test starts read it from the environment."""

import pytest

from aic_common.ros_domain import isolated_ros_environment


@pytest.fixture(autouse=True)
def ros_domain():
    """The ROS domain id reserved for this test."""
    with isolated_ros_environment() as domain_id:
        yield domain_id
