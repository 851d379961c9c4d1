"""The walk's velocity command: refused, clamped, followed within the accelerations (no ROS)."""
import math

from hexapod_gait_planner.velocity import REFUSE_FACTOR, VelocityCommand, VelocityLimits
import pytest

LIMITS = VelocityLimits(max_linear=0.05, max_angular=0.4, max_linear_accel=0.1,
                        max_angular_accel=1.0)


@pytest.mark.parametrize('command,words', [
    ((math.nan, 0.0, 0.0), 'not finite'), ((0.0, math.inf, 0.0), 'not finite'),
    ((1e308, 0.0, 0.0), 'more than'), ((0.0, 0.0, -4.5), 'more than'),
])
def test_nonsense_is_refused_whole_and_changes_nothing(command, words):
    v = VelocityCommand(LIMITS, (0.015, 0.0, 0.0))
    with pytest.raises(ValueError, match=words):
        v.command(*command)
    assert v.target == (0.015, 0.0, 0.0)
    assert v.step(0.05) == (0.015, 0.0, 0.0)


def test_a_wrong_frame_is_refused():
    v = VelocityCommand(LIMITS)
    with pytest.raises(ValueError, match="frame 'odom'"):
        v.command(0.01, 0.0, 0.0, frame='odom')
    assert v.command(0.01, 0.0, 0.0, frame='base_link') == (0.01, 0.0, 0.0)


def test_beyond_the_speed_limits_is_clamped_and_followed_within_the_accelerations():
    v = VelocityCommand(LIMITS)
    assert v.command(0.2, -0.2, 2.0) == (0.05, -0.05, 0.4)        # within 10 x: clamped
    track = [v.step(0.05) for _ in range(20)]
    # 0.1 m/s^2 x 50 ms = 5 mm/s a tick; 1 rad/s^2 x 50 ms = 0.05 rad/s a tick
    assert track[0] == pytest.approx((0.005, -0.005, 0.05))
    steps = [max(abs(b - a) for a, b in zip(p, q)) for p, q in zip([(0, 0, 0)] + track, track)]
    assert max(steps[:-1]) <= 0.05 + 1e-12
    assert track[9] == pytest.approx((0.05, -0.05, 0.4))            # there after 10 ticks
    assert track[-1] == track[9]                                    # and stays
    assert REFUSE_FACTOR * LIMITS.max_linear == pytest.approx(0.5)


def test_a_stop_ramps_down_and_hold_keeps_what_is_walked():
    v = VelocityCommand(LIMITS, (0.05, 0.0, 0.0))
    v.stop()
    assert [round(v.step(0.1)[0], 9) for _ in range(6)] == [0.04, 0.03, 0.02, 0.01, 0.0, 0.0]
    v.command(0.05, 0.0, 0.0)
    v.step(0.1)
    v.hold()
    assert v.step(0.1) == v.current == pytest.approx((0.01, 0.0, 0.0))


def test_limits_that_make_no_sense_are_refused():
    for bad in (dict(max_linear=0.0), dict(max_angular_accel=math.nan)):
        with pytest.raises(ValueError):
            VelocityLimits(**bad).validate()
