"""The orchestrator's hang watch (hexapod_bringup.monitor), on synthetic reports."""
from hexapod_bringup.monitor import RunMonitor, topic_owner

NODES = ['gait_planner', 'leg_lf', 'leg_lr']


def _lockstep():
    m = RunMonitor('sim_bridge', NODES, hang_timeout=10.0, lockstep=True)
    m.start(0.0)
    return m


def test_a_healthy_run_has_no_verdict():
    m = _lockstep()
    for k in range(100):
        m.tick(k * 0.05, k * 0.01)
        assert m.verdict(k * 0.01) is None
    assert m.ticks == 100 and abs(m.sim_time - 4.95) < 1e-9


def test_stuck_clock_names_the_driver_after_hang_timeout():
    m = _lockstep()
    m.tick(0.0, 0.1)
    assert m.verdict(10.0) is None
    assert m.verdict(10.2)[0] == 'sim_bridge'


def test_a_leg_the_bridge_keeps_waiting_for_is_named_after_half_the_timeout():
    m = _lockstep()
    for k in range(8):
        m.tick(k * 0.05, float(k))            # one tick a second: each one timed out
        m.diagnostics('sim_bridge', {'waiting_for': 'legs lr'}, float(k))
    assert m.verdict(4.9) is None
    culprit, message = m.verdict(5.0)
    assert culprit == 'leg_lr' and 'leg_lr hangs' in message


def test_one_slow_tick_is_not_a_hang():
    m = _lockstep()
    m.diagnostics('sim_bridge', {'waiting_for': 'legs lr'}, 0.0)
    m.diagnostics('sim_bridge', {'waiting_for': ''}, 1.0)     # the next tick completed
    m.tick(0.05, 5.5)
    assert m.verdict(6.0) is None


def test_the_recorder_names_what_it_lacks_and_a_silent_recorder_is_named_itself():
    m = _lockstep()
    for k in range(7):
        m.tick(k * 0.05, float(k))
        m.diagnostics('recorder', {'waiting_for': '/legs/lf/target /legs/rr/target'}, k)
        m.diagnostics('sim_bridge', {'waiting_for': 'recorder'}, float(k))
    assert m.verdict(6.0)[0] == 'gait_planner'
    m = _lockstep()
    for k in range(7):
        m.tick(k * 0.05, float(k))
        m.diagnostics('sim_bridge', {'waiting_for': 'recorder'}, float(k))
    assert m.verdict(6.0)[0] == 'recorder'


def test_real_time_names_a_node_whose_output_stopped():
    m = RunMonitor('driver', NODES, hang_timeout=10.0, lockstep=False)
    m.start(0.0)
    for k in range(200):
        t = k * 0.05
        m.tick(t, t)
        for n in NODES:
            if n != 'leg_lf' or t < 2.0:
                m.output(n, t)
    culprit, message = m.verdict(9.95)
    assert culprit == 'leg_lf' and 'no output' in message


def test_topic_owners():
    assert topic_owner('/legs/lm/target', 'sim_bridge') == 'gait_planner'
    assert topic_owner('/legs/lm/state', 'sim_bridge') == 'leg_lm'
    assert topic_owner('/imu', 'driver') == 'driver'
