"""Start, watch and stop a group of node processes (no rclpy import).

Used by the orchestrator and by the integration tests, so that every process a run starts is
ended by its pid, whatever happens to the run.
"""
from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import time
from typing import Dict, List, Mapping, Optional, Sequence


class ProcessGroup:
    """Named child processes, each in its own session, with its output in a log file."""

    def __init__(self, log_dir: Path, env: Optional[Mapping[str, str]] = None) -> None:
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.env: Dict[str, str] = dict(os.environ if env is None else env)
        self.procs: Dict[str, subprocess.Popen] = {}
        self._logs: Dict[str, object] = {}
        self._cpu: Dict[str, float] = {}    # CPU seconds of reaped processes

    def start(self, name: str, argv: Sequence[str],
              env: Optional[Mapping[str, str]] = None) -> subprocess.Popen:
        """Start argv as process `name`; stdout and stderr go to <log_dir>/<name>.log."""
        if name in self.procs:
            raise ValueError(f'process {name!r} already started')
        log = open(self.log_dir / f'{name}.log', 'wb')
        full_env = dict(self.env)
        if env:
            full_env.update(env)
        # the child dies with us (ros_interface.die_with_parent, called by every node's main)
        full_env['HEXAPOD_PARENT_PID'] = str(os.getpid())
        proc = subprocess.Popen(list(argv), stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env=full_env,
                                start_new_session=True)
        self.procs[name] = proc
        self._logs[name] = log
        return proc

    def log_text(self, name: str) -> str:
        path = self.log_dir / f'{name}.log'
        return path.read_text(errors='replace') if path.exists() else ''

    def peak_memory(self) -> Dict[str, int]:
        """Peak resident memory (VmHWM, bytes) of each live process."""
        out = {}
        for n, p in self.procs.items():
            if self.poll(n) is not None:
                continue
            try:
                for line in Path(f'/proc/{p.pid}/status').read_text().splitlines():
                    if line.startswith('VmHWM:'):
                        out[n] = int(line.split()[1]) * 1024
            except OSError:
                pass
        return out

    def poll(self, name: str) -> Optional[int]:
        """Exit code of process `name`, None while it runs. Reaps it with wait4 so that its
        CPU time stays known after it exited (cpu_seconds)."""
        proc = self.procs[name]
        if proc.returncode is None:
            try:
                pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            except ChildProcessError:       # reaped elsewhere (Popen.wait)
                return proc.poll()
            if pid == proc.pid:
                proc.returncode = os.waitstatus_to_exitcode(status)
                self._cpu[name] = usage.ru_utime + usage.ru_stime
        return proc.returncode

    def cpu_seconds(self) -> Dict[str, float]:
        """User + system CPU seconds of each process so far (live ones from /proc)."""
        out = dict(self._cpu)
        tick = os.sysconf('SC_CLK_TCK')
        for n, p in self.procs.items():
            if n in out or self.poll(n) is not None:
                continue
            try:
                fields = Path(f'/proc/{p.pid}/stat').read_text().rsplit(')', 1)[1].split()
                out[n] = (int(fields[11]) + int(fields[12])) / tick
            except (OSError, IndexError, ValueError):
                pass
        return out

    def dead(self) -> List[str]:
        """Names of processes that have exited, in start order."""
        return [n for n in self.procs if self.poll(n) is not None]

    def stop(self, names: Optional[Sequence[str]] = None, timeout: float = 5.0) -> Dict[str, int]:
        """Stop processes: SIGINT, then SIGTERM, then SIGKILL of the process group.

        Returns the exit code of each stopped process.
        """
        targets = [n for n in (names or list(self.procs)) if n in self.procs]
        for n in targets:     # a stopped (SIGSTOP) process would not see SIGINT
            if self.poll(n) is None:
                try:
                    os.killpg(self.procs[n].pid, signal.SIGCONT)
                except ProcessLookupError:
                    pass
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            alive = [n for n in targets if self.poll(n) is None]
            if not alive:
                break
            for n in alive:
                try:
                    os.killpg(self.procs[n].pid, sig)
                except ProcessLookupError:
                    pass
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline and any(self.poll(n) is None for n in alive):
                time.sleep(0.02)
        codes = {}
        for n in targets:
            proc = self.procs[n]
            code = self.poll(n)
            codes[n] = -9 if code is None else code   # None: SIGKILL did not work
            # children the node may have left in its group
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            log = self._logs.pop(n, None)
            if log is not None:
                log.close()
        return codes

    def __enter__(self) -> 'ProcessGroup':
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
