"""The re-drive's bookkeeping (no ROS)."""
from hexapod_bringup.replay import RedriveResult


def test_a_redrive_tick_counts_timeouts_and_keeps_the_first_differences():
    joints = ('a', 'b')
    res = RedriveResult()
    res.add(0, {'a': 1.0, 'b': 2.0}, {'a': 1.0, 'b': 2.0}, joints)
    assert res.ok and (res.ticks, res.compared, res.identical) == (1, 1, 1)
    res.add(50_000_000, {'a': 1.0}, {'a': 1.0, 'b': 2.0}, joints)     # b never came
    assert res.timeouts == 1 and not res.ok
    assert res.differences == ["t = 0.050 s: {'b': (2.0, None)}"]
    res.add(100_000_000, {'a': 1.0, 'b': 2.0}, None, joints)          # nothing recorded
    assert (res.ticks, res.compared) == (3, 2)
    for k in range(20):
        res.add(k, {'a': 0.0, 'b': 0.0}, {'a': 1.0, 'b': 1.0}, joints)
    assert len(res.differences) == 10 and res.compared == 22
