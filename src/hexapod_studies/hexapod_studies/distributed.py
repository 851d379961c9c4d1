"""Campaign and tuning runs as Ray tasks: the local pool's interface
(hexapod_bringup.pool.run_many) over a Ray cluster, or a local Ray without an address.

Each run is one task of one CPU on some worker; there it is the same call as in the local
pool (the run's function: campaign.execute, campaign.fast_row), so it takes its own locked ROS
domain on its worker, and its bag is written at the path the driver gives (shared storage on a
cluster: docs/ray.md). Results come back to the driver as each task ends (on_done: a
campaign appends it to results.jsonl at once, so nothing finished is lost). A worker lost in
the middle of a run gives that run back to Ray's queue (max_retries); one lost more often than
that is reported as interrupted (None), which a resumed campaign runs again. An address with
no cluster behind it is one line (RayUnreachable), not a traceback.
"""
from __future__ import annotations

from pathlib import Path
import socket
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

RETRIES = 3       # a run whose worker died is run again this many times


class RayUnreachable(RuntimeError):
    """--ray ADDRESS: nothing answers there."""


# an HTTP/2 client's connection preface and empty SETTINGS frame: a gRPC server (a Ray head's
# GCS) answers with its own SETTINGS frame (9 bytes of header, type 4)
_H2_PREFACE = b'PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n' + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])


def _probe(address: str, timeout: float = 5.0) -> None:
    """A Ray head's GCS port answers at `address` (host:port) as a gRPC server does, or
    RayUnreachable; ray.init itself waits minutes on a dead address, and hangs on a port
    where something else listens."""
    host, _, port = address.rpartition(':')
    if not host or not port.isdigit():
        raise RayUnreachable(f'--ray {address}: not HOST:PORT (the head\'s GCS address, e.g. '
                             '10.0.0.5:6379)')
    try:
        conn = socket.create_connection((host, int(port)), timeout=timeout)
    except OSError as e:
        raise RayUnreachable(f'--ray {address}: no Ray cluster answers there ({e.strerror or e})'
                             ) from None
    head = b''
    with conn:
        try:
            conn.sendall(_H2_PREFACE)
            while len(head) < 9:
                more = conn.recv(9 - len(head))
                if not more:
                    break
                head += more
        except OSError:             # a timeout: nothing answered
            pass
    if len(head) < 9 or head[3] != 4:
        raise RayUnreachable(f'--ray {address}: not a Ray head (what listens there does not '
                             'answer as its GCS, a gRPC server, does; give the head\'s address,'
                             ' e.g. 10.0.0.5:6379)')


def _call(fn: Callable[..., Any], run: Any, bag: str, composed: bool) -> Any:
    return fn(run, Path(bag), composed=composed, progress=False)


class RayRunner:
    """run_many's interface on Ray: started once (a local Ray of `jobs` CPUs without an
    address), each call's runs submitted at once and gathered as they end, closed at the end
    (a local Ray shut down; a cluster's left running)."""

    def __init__(self, address: Optional[str], jobs: int) -> None:
        import ray
        if address:
            _probe(address)
        self.local = not address
        ray.init(address=address or None, num_cpus=jobs if self.local else None,
                 include_dashboard=False, log_to_driver=False, ignore_reinit_error=True,
                 configure_logging=False)
        self.cpus = int(ray.cluster_resources().get('CPU', 0))
        self._remote = ray.remote(num_cpus=1, max_retries=RETRIES)(_call)

    def __call__(self, runs: Sequence[Tuple[Any, Path]], jobs: int = 1, composed: bool = True,
                 progress: bool = False, fn: Optional[Callable[..., Any]] = None,
                 on_done: Optional[Callable[[int, Any], None]] = None) -> List[Any]:
        import ray
        if fn is None:
            from hexapod_bringup.orchestrator import run_experiment as fn
        pending: Dict[Any, int] = {self._remote.remote(fn, run, str(bag), composed): k
                                   for k, (run, bag) in enumerate(runs)}
        results: Dict[int, Any] = {}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                k = pending.pop(ref)
                try:
                    results[k] = ray.get(ref)
                except (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError,
                        ray.exceptions.TaskCancelledError):
                    results[k] = None        # lost more than RETRIES times: run it again
                if on_done is not None:
                    on_done(k, results[k])
        return [results[k] for k in range(len(runs))]

    def close(self) -> None:
        import ray
        if self.local:
            ray.shutdown()
