"""Shared pytest fixtures: an isolated ROS 2 domain per test, a process group that is always
cleaned up, and a probe node in the test process."""
import os

from hexapod_bringup.process_group import ProcessGroup
from hexapod_bringup.session import DomainLock, RosSession
import pytest


@pytest.fixture
def ros_env(tmp_path):
    """Environment for ROS processes: own ROS_DOMAIN_ID (locked against concurrent runs on this
    machine), localhost-only discovery. Also applied to os.environ for in-process rclpy."""
    lock = DomainLock(use_env=False)
    saved = {k: os.environ.get(k) for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
                                            'ROS_LOG_DIR')}
    os.environ.update(ROS_DOMAIN_ID=str(lock.domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                      ROS_LOG_DIR=str(tmp_path / 'ros_log'))
    yield dict(os.environ)
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v
    lock.release()


@pytest.fixture
def procs(tmp_path, ros_env):
    """A ProcessGroup on the test's domain; every process is stopped at teardown."""
    group = ProcessGroup(tmp_path / 'proc_logs', env=ros_env)
    yield group
    group.stop()


@pytest.fixture
def ros_probe(ros_env):
    """A node in the test process on the test's domain (RosSession: node, executor,
    spin_until)."""
    probe = RosSession('pytest_probe', int(ros_env['ROS_DOMAIN_ID']))
    yield probe
    probe.close()
