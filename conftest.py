"""Shared pytest fixtures: an isolated ROS 2 domain per test and a process group that is
always cleaned up."""
import fcntl
import os
from pathlib import Path
import random
import time

from hexapod_bringup.process_group import ProcessGroup
import pytest

ROOT = Path(__file__).resolve().parent


@pytest.fixture
def ros_env(tmp_path):
    """Environment for ROS processes: own ROS_DOMAIN_ID (locked against concurrent runs on this
    machine), localhost-only discovery. Also applied to os.environ for in-process rclpy."""
    ids = list(range(1, 101))
    random.shuffle(ids)
    lock = None
    for domain in ids:
        f = open(f'/tmp/hexapod-ros-domain-{domain}.lock', 'w')
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            continue
        lock = f
        break
    assert lock is not None, 'no free ROS_DOMAIN_ID'
    saved = {k: os.environ.get(k) for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')}
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ['ROS_LOG_DIR'] = str(tmp_path / 'ros_log')
    env = dict(os.environ)
    yield env
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v
    fcntl.flock(lock, fcntl.LOCK_UN)
    lock.close()


@pytest.fixture
def procs(tmp_path, ros_env):
    """A ProcessGroup on the test's domain; every process is stopped at teardown."""
    group = ProcessGroup(tmp_path / 'proc_logs', env=ros_env)
    yield group
    group.stop()


class RosProbe:
    """A node in the test process, on the test's domain, in its own context."""

    def __init__(self, domain_id: int) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('pytest_probe', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout: float) -> bool:
        """Spin until predicate() is true or timeout (s) passed; returns predicate()."""
        deadline = time.monotonic() + timeout
        while not predicate() and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.05)
        return bool(predicate())

    def close(self) -> None:
        import rclpy
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


@pytest.fixture
def ros_probe(ros_env):
    probe = RosProbe(int(ros_env['ROS_DOMAIN_ID']))
    yield probe
    probe.close()
