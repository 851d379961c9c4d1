"""Runs many experiments (or any run function), `jobs` at a time: each run has its own ROS
domain and processes; with jobs > 1 each is driven from a spawned worker process."""
from __future__ import annotations

import os
from pathlib import Path
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple


def run_many(runs: Sequence[Tuple[Any, Path]], jobs: int, composed: bool = False,
             progress: bool = True, fn: Optional[Callable[..., Any]] = None,
             on_done: Optional[Callable[[int, Any], None]] = None) -> List[Any]:
    """fn(run, bag, composed=, progress=) for each (run, bag), `jobs` at a time (each run has
    its own ROS domain and processes; with jobs > 1 each is driven from a spawned worker
    process). fn defaults to orchestrator.run_experiment (runs: Experiments). Results in the
    order of `runs`; on_done(index, result) as each one ends (default: print its message)."""
    if fn is None:
        from hexapod_bringup.orchestrator import run_experiment as fn

    started = time.monotonic()

    def done(k: int, result: Any) -> None:
        if on_done is not None:
            on_done(k, result)
            return
        # as each ends (several run at once): how many are done, and when the rest will be
        n = len(results)
        left = (time.monotonic() - started) / n * (len(runs) - n)
        eta = f'; ETA {left:.0f} s' if n < len(runs) else ''
        print(f'[{n}/{len(runs)} done] {result.message}{eta}', flush=True)
    results: Dict[int, Any] = {}
    if jobs <= 1 or len(runs) <= 1:
        for k, (run, bag) in enumerate(runs):
            results[k] = fn(run, bag, composed=composed, progress=progress)
            done(k, results[k])
        return [results[k] for k in range(len(runs))]
    import concurrent.futures as cf
    import functools
    import multiprocessing as mp
    import signal
    from hexapod_interface.ros_interface import die_with_parent
    # a worker whose parent dies gets SIGINT: its run stops its graph as for Ctrl-C
    init = functools.partial(die_with_parent, os.getpid(), signal.SIGINT)
    pool = cf.ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context('spawn'),
                                  initializer=init)
    try:
        futures = {pool.submit(_in_worker, os.getpid(), fn, run, bag, composed): k
                   for k, (run, bag) in enumerate(runs)}
        for future in cf.as_completed(futures):
            k = futures[future]
            results[k] = future.result()
            done(k, results[k])
    finally:
        # Ctrl-C (or any error): the queued runs are not started; the running ones were
        # interrupted by the same SIGINT (one process group) and stop their graphs
        pool.shutdown(wait=True, cancel_futures=True)
    return [results[k] for k in range(len(runs))]


def _in_worker(parent: int, fn: Callable[..., Any], run: Any, bag: Path,
               composed: bool) -> Any:
    """fn in a pool worker; a worker whose parent died (its run was interrupted by
    die_with_parent's SIGINT) exits instead of taking the next run."""
    result = fn(run, bag, composed=composed, progress=False)
    if os.getppid() != parent:
        os._exit(1)
    return result
