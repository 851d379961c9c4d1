"""Command validation policy, without ROS or MuJoCo."""
import math

import pytest

from hexapod_interface.command_filter import CommandFilter

LIMITS = {'lf_tc': (-0.5, 0.5), 'lf_ctr': (-1.0, 1.0), 'lf_fti': (-2.0, 0.0)}


def test_valid_partial_command_is_accepted():
    f = CommandFilter(LIMITS)
    res = f.check(['lf_ctr', 'lf_tc'], [0.2, -0.1])
    assert res.ok and res.targets == {'lf_ctr': 0.2, 'lf_tc': -0.1}
    assert f.accepted == 1 and f.rejected_total == 0


def test_beyond_limit_is_clamped_and_counted():
    f = CommandFilter(LIMITS)
    res = f.check(['lf_tc', 'lf_fti'], [3.0, -7.0])
    assert res.ok and res.targets == {'lf_tc': 0.5, 'lf_fti': -2.0}
    assert res.clamped == ('lf_tc', 'lf_fti') and f.clamped == 2


@pytest.mark.parametrize('names,pos,vel,eff,reason', [
    (['lf_tc'], [math.nan], (), (), 'non_finite'),
    (['lf_tc'], [math.inf], (), (), 'non_finite'),
    (['lf_tc'], [-math.inf], (), (), 'non_finite'),
    (['lf_knee'], [0.0], (), (), 'unknown_joint'),
    (['lf_tc', 'lf_tc'], [0.0, 0.1], (), (), 'duplicate_joint'),
    (['lf_tc', 'lf_ctr'], [0.0], (), (), 'length_mismatch'),
    (['lf_tc'], [0.0], [0.0, 1.0], (), 'length_mismatch'),
    (['lf_tc'], [0.0], (), [1.0, 2.0], 'length_mismatch'),
    ([], [], (), (), 'empty'),
])
def test_bad_messages_are_rejected_whole(names, pos, vel, eff, reason):
    f = CommandFilter(LIMITS)
    res = f.check(names, pos, vel, eff)
    assert not res.ok and res.reason.startswith(reason) and res.targets == {}
    assert f.rejected[reason] == 1 and f.accepted == 0


def test_one_bad_value_rejects_the_whole_message():
    f = CommandFilter(LIMITS)
    res = f.check(['lf_tc', 'lf_ctr'], [0.1, math.nan])
    assert not res.ok and res.targets == {}
