"""A ROS session of a tool or a test: its own ROS_DOMAIN_ID (the caller's, or a free one
locked against other runs on this machine), a private rclpy context, one node and one
executor. Used by the orchestrator, the re-drive and the integration tests."""
from __future__ import annotations

import fcntl
import os
from pathlib import Path
import random
import time
from typing import Callable, Dict, List, Optional, TextIO


def _ancestors(pid: int) -> List[int]:
    """pid's parent, grandparent, ... (from /proc)."""
    out = []
    while pid > 1:
        try:
            status = Path(f'/proc/{pid}/status').read_text()
        except OSError:
            break
        pid = next((int(line.split()[1]) for line in status.splitlines()
                    if line.startswith('PPid:')), 0)
        out.append(pid)
    return out


class LockFile:
    """A file held with an flock by one process at a time, from acquire() to release(); it
    holds '<pid> <note>' of its holder. The kernel drops the flock of a process that dies
    however (SIGKILL): the next acquire() takes the file over, keeping what it held in
    `previous`. release() removes the file while still holding it (a process that opened it
    meanwhile sees it removed and opens a fresh one), so none is left behind. One mechanism
    for a ROS domain (DomainLock) and a study's directory (hexapod_studies.lock)."""

    def __init__(self, path: Path, note: str = '') -> None:
        self.path, self.note = Path(path), note
        self.holder = ''        # who held it when acquire() failed ('' : unknown)
        self.previous = ''      # what a dead holder left in it, when acquire() took it over
        self._file: Optional[TextIO] = None

    @staticmethod
    def read(path: Path) -> str:
        """What the file at `path` holds ('' : nothing, or no file)."""
        try:
            return Path(path).read_text(errors='replace').strip()
        except OSError:
            return ''

    def acquire(self) -> bool:
        """True when this process holds the file (now or already), False when another does
        (`holder` says who)."""
        while self._file is None:
            f = open(self.path, 'a+', errors='replace')    # garbage in it: read as such
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                f.seek(0)
                self.holder = f.read().strip()
                f.close()
                return False
            try:                # the holder before us may have removed it meanwhile
                same = os.stat(self.path).st_ino == os.fstat(f.fileno()).st_ino
            except FileNotFoundError:
                same = False
            if not same:
                f.close()
                continue
            f.seek(0)
            self.previous = f.read().strip()
            f.seek(0)
            f.truncate()
            f.write(f'{os.getpid()} {self.note}'.strip() + '\n')
            f.flush()
            self._file = f
        return True

    def release(self) -> None:
        if self._file is None:
            return
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass
        fcntl.flock(self._file, fcntl.LOCK_UN)
        self._file.close()
        self._file = None


class DomainInUse(RuntimeError):
    """The ROS_DOMAIN_ID asked for is held by another run on this machine."""


class DomainLock:
    """A ROS_DOMAIN_ID held with a LockFile /tmp/hexapod-ros-domain-<id>.lock (naming the
    holder's pid) until release(): the one in the environment if set (and use_env), else a
    free one in 1..100. A graph in a namespace holds the domain's lock of that namespace
    (hexapod-ros-domain-<id>-<ns>.lock): graphs in distinct namespaces share a domain, their
    names never meet.

    A domain set in the environment is locked too: if another run holds it, DomainInUse names
    that run's pid, unless the holder is one of this process's ancestors (e.g. a test that
    locked the domain and runs the orchestrator on it)."""

    def __init__(self, use_env: bool = True, namespace: str = '') -> None:
        self.file: Optional[LockFile] = None
        self.namespace = namespace
        if use_env and os.environ.get('ROS_DOMAIN_ID'):
            self.domain = int(os.environ['ROS_DOMAIN_ID'])
            if not self._try(self.domain):
                holder = self.holder(self.domain, namespace)
                if holder not in _ancestors(os.getpid()):
                    raise DomainInUse(
                        f'ROS_DOMAIN_ID={self.domain} is in use by another hexapod run on this '
                        f'machine (pid {holder})' + (f' in namespace {namespace}' if namespace
                                                     else '') + '; two graphs in one '
                        'namespace on one domain would mix their messages. Unset ROS_DOMAIN_ID '
                        'to get a free one, choose another, or run in another namespace.')
            return
        ids = list(range(1, 101))
        random.shuffle(ids)
        for d in ids:
            if self._try(d):
                self.domain = d
                return
        raise RuntimeError('no free ROS_DOMAIN_ID')

    @staticmethod
    def path(domain: int, namespace: str = '') -> Path:
        ns = namespace.strip('/').replace('/', '.')
        return Path(f'/tmp/hexapod-ros-domain-{domain}' + (f'-{ns}' if ns else '') + '.lock')

    @classmethod
    def holder(cls, domain: int, namespace: str = '') -> int:
        """pid written by the process that holds `domain` (0 if unknown)."""
        words = LockFile.read(cls.path(domain, namespace)).split()
        return int(words[0]) if words and words[0].isdigit() else 0

    def _try(self, domain: int) -> bool:
        lock = LockFile(self.path(domain, self.namespace))
        if not lock.acquire():
            return False
        self.file = lock
        return True

    def env(self, base: Optional[Dict[str, str]] = None) -> Dict[str, str]:
        """Environment for child processes: this domain, the project's discovery defaults
        (ros_interface.local_discovery)."""
        from hexapod_interface.ros_interface import local_discovery
        env = dict(os.environ if base is None else base)
        env['ROS_DOMAIN_ID'] = str(self.domain)
        return local_discovery(env)

    def release(self) -> None:
        """Unlock, and remove the lock file (LockFile.release)."""
        if self.file is not None:
            self.file.release()
            self.file = None


class RosSession:
    """rclpy context + node + executor (ros_interface.make_executor) on one domain; close()
    ends them."""

    def __init__(self, node_name: str, domain: int, namespace: str = '') -> None:
        import rclpy
        from hexapod_interface.ros_interface import local_discovery, make_executor
        local_discovery(os.environ)     # as its children have them (DomainLock.env)
        self.context = rclpy.Context()
        # no log file of its own in ~/.ros/log (it logs to stdout and /rosout; the nodes it
        # starts log into the run's directory)
        rclpy.init(args=['--ros-args', '--disable-external-lib-logs'], context=self.context,
                   domain_id=domain)
        self.node = rclpy.create_node(node_name, namespace=namespace or None,
                                      context=self.context)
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
