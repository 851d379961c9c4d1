"""The navigation study's arrival errors from synthetic messages (no simulator): the truth
put in the odom frame aligned at the first tick, the errors at each waypoint's end; a run's
sensors taken from an odometry condition."""
import math

from geometry_msgs.msg import PoseStamped
from hexapod_experiment.experiment import parse_experiment
from hexapod_navigation.follower import Code, Outcome
from hexapod_navigation.route import Waypoint, WaypointResult
from hexapod_studies.navigation import experiment_dict, odometry_condition
from hexapod_studies.navigation import route_length, SQUARE, summarize, waypoint_errors
from nav_msgs.msg import Odometry
import pytest


def _set(pose, x, y, yaw, ns):
    pose.position.x, pose.position.y = float(x), float(y)
    pose.orientation.w, pose.orientation.z = math.cos(yaw / 2), math.sin(yaw / 2)
    return ns


def _messages(truth_xyyaw, odom_xy):
    """Ticks 0.1 s apart: the truth (world) and the estimate (odom, yaw 0)."""
    truth, odom = [], []
    for k, ((tx, ty, tyaw), (ox, oy)) in enumerate(zip(truth_xyyaw, odom_xy)):
        ns = k * 100_000_000
        t, o = PoseStamped(), Odometry()
        for m in (t, o):
            m.header.stamp.sec, m.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        _set(t.pose, tx, ty, tyaw, ns)
        _set(o.pose.pose, ox, oy, 0.0, ns)
        truth.append((ns, t))
        odom.append((ns, o))
    return odom, truth


def _result(k, x, y, t, reached=True):
    code = Code.REACHED if reached else Code.NO_PROGRESS
    return WaypointResult(k, Waypoint(x, y), Outcome(reached, code, '', 0.0, 0.0, t, t))


def test_the_truth_is_aligned_at_the_first_tick_and_measured_at_the_end():
    # the truth starts at (2, 1) facing +y in world: odom's +x is world's +y
    truth = [(2.0, 1.0, math.pi / 2), (2.0, 1.25, math.pi / 2), (2.0, 1.52, math.pi / 2)]
    odom = [(0.0, 0.0), (0.25, 0.0), (0.5, 0.01)]
    o, t = _messages(truth, odom)
    rows = waypoint_errors([_result(0, 0.5, 0.0, 0.2), _result(1, 0.5, 0.5, math.nan, False)],
                           o, t, 2.0)
    first, second = rows
    assert math.isclose(first['truth_x'], 0.52, abs_tol=1e-9)
    assert math.isclose(first['truth_y'], 0.0, abs_tol=1e-9)
    assert math.isclose(first['err_truth'], 0.02, abs_tol=1e-9)
    assert math.isclose(first['err_odom'], 0.01, abs_tol=1e-9)
    assert first['within'] and first['reached']          # 20 mm <= 5 % of 2 m
    assert math.isclose(first['yaw_err'], 0.0, abs_tol=1e-9)
    assert math.isnan(second['err_truth']) and not second['within']


def test_the_end_time_takes_the_tick_at_or_before_it():
    o, t = _messages([(0, 0, 0), (0.3, 0, 0), (0.6, 0, 0)], [(0, 0), (0.3, 0), (0.6, 0)])
    (row,) = waypoint_errors([_result(0, 0.5, 0.0, 0.15)], o, t, 2.0)
    assert math.isclose(row['truth_x'], 0.3) and math.isclose(row['err_truth'], 0.2)
    assert not row['within']                               # 200 mm > 100 mm


def test_the_square_is_two_metres_and_a_family_summarised():
    assert math.isclose(route_length(SQUARE), 2.0)
    rows = [dict(family='flat', seed=s, index=0, reached=True, within=e <= 0.1,
                 err_truth=e, err_odom=0.01) for s, e in enumerate((0.02, 0.04, 0.2))]
    (s,) = summarize(rows, 2.0)
    assert (s['runs'], s['waypoints'], s['within'], s['reached']) == (3, 3, 2, 3)
    assert math.isclose(s['truth_median'], 0.04) and math.isclose(s['truth_max'], 0.2)


def test_runs_are_written_and_read_back(tmp_path):
    from hexapod_studies.navigation import read_rows, write
    rows = [dict(family='flat', seed=0, index=k, wx=0.5, wy=0.0, reached=True, code='REACHED',
                 t=7.0, err_truth=0.03 * (k + 1), err_odom=0.02, yaw_err=-1.5,
                 within=True, error='') for k in range(2)]
    text = write(tmp_path, rows)
    assert '| flat | 1 | 0 | 2 | 2 | 2 (100 %) | 45 | 60 | 20 | 20 | 2 / 2 | met |' in text
    back = read_rows(tmp_path / 'runs.csv')
    assert back[1]['err_truth'] == 0.06 and back[0]['reached'] is True
    assert math.isnan(back[0]['truth_x'])


def test_a_run_takes_the_sensors_of_an_odometry_condition_by_name():
    sensors = odometry_condition('mems_imu_mean_prior')
    exp = parse_experiment(experiment_dict('flat', 3, 10.0, condition=sensors))
    assert exp.estimator['bias_prior'] == 0.01 and exp.realism['gyro_bias'] == 0.005
    assert exp.realism['imu_filter'] == 'mean' and exp.route
    assert odometry_condition('') == {}
    with pytest.raises(ValueError, match='those: ideal'):
        odometry_condition('mems')
