"""A run's outcome from what it left (outcome.problems), without ROS."""
from hexapod_bringup.outcome import Evidence, problems


def _stats(**over):
    stats = dict(ticks='600', sim_time='30.000', lockstep_timeouts='0', recorder_timeouts='0',
                 stale_commands='0', future_commands='0', physics_resets='0',
                 reset_requests='0', pause_requests='0', foreign_command_publishers='0',
                 commands_refused_intruded='0', watchdog_trips='0')
    stats.update({k: str(v) for k, v in over.items()})
    return stats


def test_a_whole_run_has_no_problem():
    assert problems(Evidence(30.0, 20.0, _stats(), bag_ticks=601, incomplete_ticks=0)) == []


def test_a_run_cut_short_from_the_domain_says_where_it_ended():
    # the hostile case: the driver told to stop at 20.15 s of a 60 s run
    got = problems(Evidence(60.0, 20.0, _stats(ticks=403, sim_time=20.15), bag_ticks=404))
    assert any('cut short' in p and '20.15 s of 60 s' in p for p in got), got
    assert any('404 ticks of 1201' in p for p in got), got


def test_every_altering_count_fails_the_run_by_name():
    for key, n, words in (('lockstep_timeouts', 196, 'lockstep timeouts'),
                          ('stale_commands', 966, 'stale commands'),
                          ('reset_requests', 1, '/sim/reset'),
                          ('physics_resets', 2, 'physics resets'),
                          ('pause_requests', 1, '/sim/pause'),
                          ('foreign_command_publishers', 10, 'foreign /joint_commands'),
                          ('commands_refused_intruded', 35, 'refused while a foreign')):
        got = problems(Evidence(30.0, 20.0, _stats(**{key: n}), bag_ticks=601))
        assert len(got) == 1 and got[0].startswith(f'{n} ') and words in got[0], (key, got)


def test_no_closing_statistics_incomplete_ticks_foreign_and_changed_parameters():
    got = problems(Evidence(30.0, 20.0, None, incomplete_ticks=3,
                            foreign=['/cmd_vel: 10 publishers'],
                            parameter_changes=['/leg_lf adaptive = False at 12.00 s']))
    assert len(got) == 4 and 'closing statistics' in got[0] and '3 incomplete' in got[1]
    assert 'foreign publisher: /cmd_vel' in got[2] and 'adaptive = False' in got[3]
    # an experiment that allows live changes: they are reported, not a failure
    assert problems(Evidence(30.0, 20.0, _stats(), live_parameters=True,
                             parameter_changes=['/leg_lf zeta = 0.5 at 3.00 s'])) == []
