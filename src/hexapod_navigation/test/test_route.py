"""Routes without ROS: parsing (errors naming the waypoint), the text form of the node's
parameter, and a square walked in order on the unicycle, each waypoint's outcome and time."""
import math

from hexapod_navigation.follower import Code, Goal, GoalFollower
from hexapod_navigation.kinematic import LatchedWalk, Unicycle
from hexapod_navigation.route import (describe_route, parse_route, parse_route_record,
                                      parse_route_text, route_record, RouteRunner, route_text,
                                      Waypoint)
import pytest

DT = 0.05
SQUARE = [[0.5, 0.0], [0.5, 0.5], [0.0, 0.5], [0.0, 0.0, 0.0]]


def test_a_route_parses_and_round_trips_as_text():
    route = parse_route(SQUARE)
    assert route[1] == Waypoint(0.5, 0.5) and route[3] == Waypoint(0.0, 0.0, 0.0)
    assert parse_route_text(route_text(route)) == route
    assert parse_route_text('  ') == ()


@pytest.mark.parametrize('value,match', [
    ([], 'route: must be a non-empty'),
    ('0 0', 'route: must be a non-empty'),
    ([[0.5, 0.0], [0.5]], r'route\[1\]'),
    ([[0.5, 0.0], [0.5, math.nan]], r'route\[1\]'),
    ([[0.5, True]], r'route\[0\]'),
    ([[1, 2, 3, 4]], r'route\[0\]'),
])
def test_a_bad_route_names_the_waypoint(value, match):
    with pytest.raises(ValueError, match=match):
        parse_route(value)


def test_a_leg_out_of_reach_names_the_bound():
    with pytest.raises(ValueError, match=r'route\[1\]: 6.000 m from the waypoint before, beyond '
                       'max_goal_distance 5 m'):
        parse_route([[0.0, 1.0], [6.0, 1.0]], max_leg=5.0)
    with pytest.raises(ValueError, match=r'route\[0\]: .* from the start'):
        parse_route([[9.0, 0.0]], max_leg=5.0)
    with pytest.raises(ValueError, match=r'\[1\]'):
        parse_route_text('0 0; 1 x')


def walk(runner, robot, seconds=200.0):
    results = []
    for k in range(int(seconds / DT)):
        cmd, new = runner.step(k * DT, robot.pose)
        results += new
        if runner.ended:
            return results
        robot.command(cmd.vx, cmd.wz)
        robot.step(DT)
    raise AssertionError('route not ended')


def test_a_square_is_walked_in_order_each_waypoint_reached_with_its_time():
    follower = GoalFollower()
    runner = RouteRunner(follower, parse_route(SQUARE), start_time=1.0)
    robot = LatchedWalk(start=0.5)             # the tripod's walk, at the gait's latency
    results = walk(runner, robot)
    assert [r.index for r in results] == [0, 1, 2, 3]
    assert all(r.outcome.reached for r in results)
    times = [r.outcome.t for r in results]
    assert times == sorted(times) and times[0] > 1.0 + 5.0      # 0.5 m at 0.1 m/s
    assert math.hypot(*robot.pose[:2]) <= 0.035 and abs(robot.pose[2]) <= 0.11
    assert 'reached at' in results[0].summary()
    record = parse_route_record(route_record(results))
    assert [r['reached'] for r in record] == [True] * 4 and record[3]['waypoint'] == [0, 0, 0]
    assert record[1]['t'] == round(times[1], 3) and record[0]['code'] == 'REACHED'


def test_an_unreachable_waypoint_is_recorded_and_the_rest_walked():
    follower = GoalFollower()
    runner = RouteRunner(follower, parse_route([[0.3, 0.0], [9.0, 0.0], [0.3, 0.3]]))
    results = walk(runner, Unicycle())
    assert [(r.index, r.outcome.reached) for r in results] == [(0, True), (1, False), (2, True)]
    assert results[1].outcome.code == Code.OUT_OF_REACH


def test_a_goal_from_elsewhere_preempts_the_route():
    follower = GoalFollower()
    runner = RouteRunner(follower, parse_route(SQUARE))
    robot = Unicycle()
    for k in range(20):
        runner.step(k * DT, robot.pose)
    before = follower.start(Goal(0.0, -0.5), 1.0, tag='action')
    results = runner.preempted(before)
    assert [(r.index, r.outcome.code) for r in results] == [(k, Code.PREEMPTED)
                                                            for k in range(4)]
    assert runner.ended and follower.tag == 'action'
    assert parse_route_record(route_record(results))[3]['distance'] is None   # not walked
    _, new = runner.step(1.05, robot.pose)
    assert new == [] and follower.tag == 'action'


def test_a_runs_summary_says_each_waypoints_end_and_what_the_odometry_left():
    follower = GoalFollower()
    route = parse_route([[0.3, 0.0], [9.0, 0.0], [0.3, 0.3, 1.5], [0.0, 0.0]])
    runner = RouteRunner(follower, route)
    robot = Unicycle()
    results = []
    for k in range(int(120.0 / DT)):            # long enough for the first three only
        cmd, new = runner.step(k * DT, robot.pose)
        results += new
        if len(results) == 3:
            break
        robot.command(cmd.vx, cmd.wz)
        robot.step(DT)
    record = parse_route_record(route_record(results))
    text = describe_route(record, len(route))
    assert text.startswith('route: 2 of 4 waypoints reached (0 (0.3, 0): reached at ')
    # the arrival error the estimate believed: what was left of it by the pose given
    left = math.hypot(robot.pose[0] - 0.3, robot.pose[1] - 0.3)
    assert record[2]['distance'] == pytest.approx(left, abs=1e-4) and left <= 0.03
    assert f"reached at {record[2]['t']:.2f} s, {1e3 * record[2]['distance']:.0f} mm and " \
        f"{abs(record[2]['heading']):.3f} rad of its yaw from it by the odometry" in text
    assert record[2]['heading'] == pytest.approx(1.5 - robot.pose[2], abs=1e-3)
    assert '1 (9, 0): not reached (OUT_OF_REACH: goal refused: ' in text
    assert text.endswith('; 1 not ended when the run did)')
    assert describe_route([], 4) == 'route: 0 of 4 waypoints reached (4 not ended when the run ' \
        'did)'
