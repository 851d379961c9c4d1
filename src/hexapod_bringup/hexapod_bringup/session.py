"""A ROS session of a tool or a test: its own ROS_DOMAIN_ID (the caller's, or a free one
locked against other runs on this machine), a private rclpy context, one node and one
executor. Used by the orchestrator, the re-drive and the integration tests."""
from __future__ import annotations

import fcntl
import os
import random
import time
from typing import Callable, Dict, Optional


class DomainLock:
    """ROS_DOMAIN_ID from the environment if set (and use_env), else a free one in 1..100,
    held with an flock on /tmp/hexapod-ros-domain-<id>.lock until release()."""

    def __init__(self, use_env: bool = True) -> None:
        self._file = None
        if use_env and os.environ.get('ROS_DOMAIN_ID'):
            self.domain = int(os.environ['ROS_DOMAIN_ID'])
            return
        ids = list(range(1, 101))
        random.shuffle(ids)
        for d in ids:
            f = open(f'/tmp/hexapod-ros-domain-{d}.lock', 'w')
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                f.close()
                continue
            self._file, self.domain = f, d
            return
        raise RuntimeError('no free ROS_DOMAIN_ID')

    def env(self, base: Optional[Dict[str, str]] = None) -> Dict[str, str]:
        """Environment for child processes: this domain, localhost discovery by default."""
        env = dict(os.environ if base is None else base)
        env['ROS_DOMAIN_ID'] = str(self.domain)
        env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
        return env

    def release(self) -> None:
        if self._file is not None:
            fcntl.flock(self._file, fcntl.LOCK_UN)
            self._file.close()
            self._file = None


class RosSession:
    """rclpy context + node + executor (ros_interface.make_executor) on one domain; close()
    ends them."""

    def __init__(self, node_name: str, domain: int) -> None:
        import rclpy
        from hexapod_description.ros_interface import make_executor
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node(node_name, context=self.context)
        self.executor = make_executor(self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate: Callable[[], object], timeout: float) -> bool:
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
