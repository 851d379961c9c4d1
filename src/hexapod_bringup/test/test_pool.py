"""run_many one at a time (jobs 1, in this process): each run once, in order, its result where
its run was, on_done as each ends (two at a time: the sweep's and the campaigns' tests)."""
from pathlib import Path

from hexapod_bringup.pool import run_many


def test_one_at_a_time_runs_each_in_order_and_reports_each():
    calls, done = [], []

    def fn(run, bag, composed=False, progress=True):
        calls.append((run, bag, composed, progress))
        return f'{run} into {bag.name}'
    runs = [(name, Path(f'/bags/{name}')) for name in ('case1', 'case2', 'case3')]
    got = run_many(runs, 1, composed=True, progress=False, fn=fn,
                   on_done=lambda k, r: done.append((k, r)))
    assert got == ['case1 into case1', 'case2 into case2', 'case3 into case3']
    assert calls == [(name, bag, True, False) for name, bag in runs]
    assert done == list(enumerate(got))
