"""The odometry's core without ROS: its rotations, its inputs, a robot standing, walking in a
kinematic world with its feet fixed, and a foot that slips."""
import math

from hexapod_description.kinematics import hexapod_kinematics
from hexapod_description.robot import LEGS, load_robot
from hexapod_state_estimation.estimator import ESTIMATOR_PARAMETERS, G, ImuReading, kabsch
from hexapod_state_estimation.estimator import matrix_quat, quat_matrix, rot_z, so3_exp
from hexapod_state_estimation.estimator import so3_log, StateEstimator, yaw_of
import numpy as np
import pytest

ROBOT = load_robot(None)
KIN = hexapod_kinematics(ROBOT)
T_NS = 50_000_000
LOAD = ROBOT.total_mass * G / 3


def _joints(feet_body: np.ndarray) -> np.ndarray:
    """The 18 joint angles (LEGS order) that put each foot at feet_body (6, 3) in base_link."""
    out = []
    for leg, p in zip(LEGS, feet_body):
        result = KIN[leg].ik(np.asarray(p, float))
        assert bool(result.reachable), (leg, p)
        out.extend(result.angles)
    return np.array(out)


def _level_imu(yaw_rate: float = 0.0, bias=(0.0, 0.0, 0.0), quat=None) -> ImuReading:
    return ImuReading(np.array([0.0, 0.0, yaw_rate]) + bias, np.array([0.0, 0.0, G]),
                      np.array([1.0, 0.0, 0.0, 0.0]) if quat is None else quat)


def _standing() -> np.ndarray:
    return np.array([ROBOT.standing_foot(leg) for leg in LEGS])


def test_rotations_round_trip():
    rng = np.random.default_rng(3)
    for _ in range(50):
        w = rng.normal(size=3) * rng.uniform(0, 3)
        r = so3_exp(w)
        assert np.allclose(r @ r.T, np.eye(3)) and np.isclose(np.linalg.det(r), 1)
        assert np.allclose(so3_exp(so3_log(r)), r, atol=1e-9)
        assert np.allclose(quat_matrix(matrix_quat(r)), r, atol=1e-9)
    half_turn = so3_exp(np.array([0.0, math.pi, 0.0]))
    assert np.allclose(quat_matrix(matrix_quat(half_turn)), half_turn, atol=1e-9)
    assert math.isclose(yaw_of(rot_z(0.7) @ so3_exp(np.array([0.1, 0.0, 0.0]))), 0.7)


def test_kabsch_recovers_a_turn_of_the_feet():
    feet = _standing()
    turn = so3_exp(np.array([0.02, -0.01, 0.05]))
    a = feet - feet.mean(axis=0)
    assert np.allclose(kabsch(a, a @ turn.T), turn, atol=1e-12)


def test_a_robot_standing_still_stays_where_odom_began():
    est = StateEstimator(ROBOT, {})
    q, loads = _joints(_standing()), [LOAD / 2] * 6
    for k in range(100):
        e = est.tick(k * T_NS, q, loads, _level_imu())
    height = -float(np.mean(_standing()[:, 2]))
    assert np.allclose(e.position, [0.0, 0.0, height], atol=1e-9)
    assert np.allclose(e.quat, [1, 0, 0, 0], atol=1e-9) and np.allclose(e.velocity, 0)
    assert e.stance == LEGS and est.counts.refused == 0
    assert np.all(np.linalg.eigvalsh(e.pose_covariance) > 0)


def test_the_legs_hold_the_yaw_against_a_gyro_bias():
    """Standing, the gyro reads 0.01 rad/s of yaw that is not there: the feet, fixed on the
    ground, say so; the yaw stays within 0.2 deg after 20 s and the bias is learnt."""
    est = StateEstimator(ROBOT, {})
    q, loads = _joints(_standing()), [LOAD / 2] * 6
    for k in range(401):
        e = est.tick(k * T_NS, q, loads, _level_imu(bias=(0.0, 0.0, 0.01)))
    assert abs(math.degrees(yaw_of(quat_matrix(e.quat)))) < 0.2
    assert abs(est.bias[2] - 0.01) < 0.002


def _walk(est: StateEstimator, ticks: int, v: np.ndarray, yaw_rate: float,
          slip_at: int = -1, bias=(0.0, 0.0, 0.0)):
    """A torso moving at v (odom) and turning at yaw_rate over three feet of a tripod fixed
    on level ground, the other three in the air (no load); the estimate of each tick."""
    feet0 = _standing()
    tripod = [0, 4, 2]                           # lf rm lr
    world = feet0.copy()                         # odom, with the torso at its origin at k = 0
    out = []
    for k in range(ticks):
        t = k * T_NS * 1e-9
        r, p = rot_z(yaw_rate * t), v * t
        body = (world - p) @ r                   # R^T (x - p), row-wise
        if k == slip_at:
            world[tripod[0]] += [0.01, 0.0, 0.0]
        feet = feet0.copy()
        feet[tripod] = body[tripod]
        loads = [LOAD if i in tripod else 0.0 for i in range(6)]
        imu = _level_imu(yaw_rate, bias, quat=matrix_quat(r))
        out.append((p, r, est.tick(k * T_NS, _joints(feet), loads, imu)))
    return out


def test_walking_on_fixed_feet_is_followed():
    """Feet that stay where they stand give the torso's motion: a 20 mm/s walk, turning at
    2 deg/s, for 1 s. The feet's spheres do not roll here, the estimator expects them to
    (about 1 mm over a 15 mm step: it is corrected on the real robot, tests/test_odometry.py),
    so the error allowed is that roll."""
    est = StateEstimator(ROBOT, {})
    v, w = np.array([0.02, 0.005, 0.0]), math.radians(2)
    (p0, _, e0), *_, (p, r, e) = _walk(est, 21, v, w)
    moved = e.position - e0.position
    assert np.linalg.norm(moved[:2] - p[:2]) < 0.002, (moved, p)
    assert abs(yaw_of(quat_matrix(e.quat)) - yaw_of(r)) < math.radians(0.05)
    assert est.counts.updates == 20


def test_a_bias_prior_learns_an_unknown_bias_while_walking_in_a_second():
    """Walking on a tripod (never still), the gyro reads 0.004 rad/s of yaw that is not
    there: O5's gain alone (1/k_b = 3.3 s) has learnt a quarter of it after 1 s, and the yaw
    went on by what it missed; with a prior (O5b) it is learnt within 5 % in that second and
    the yaw kept to a fifth of that."""
    v, w, bias = np.array([0.02, 0.0, 0.0]), math.radians(2), (0.0, 0.0, 0.004)
    errors = {}
    for prior in (0.0, 0.01):
        est = StateEstimator(ROBOT, dict(bias_prior=prior))
        *_, (_, r, e) = _walk(est, 21, v, w, bias=bias)
        errors[prior] = abs(yaw_of(quat_matrix(e.quat)) - yaw_of(r))
        learnt = est.bias[2] / bias[2]
        assert (0.95 < learnt < 1.05) if prior else (0.15 < learnt < 0.35), (prior, learnt)
    assert errors[0.01] < errors[0.0] / 5, errors


def test_a_slipping_foot_is_left_out():
    """One foot of three slides 10 mm in a tick: out of that tick, the torso not moved."""
    est = StateEstimator(ROBOT, {})
    *_, (_, _, e) = _walk(est, 12, np.zeros(3), 0.0, slip_at=6)
    assert est.counts.slip_rejected == 1 and est.counts.updates == 11
    assert np.linalg.norm(e.position[:2]) < 1e-4


@pytest.mark.parametrize('change, words', [
    (dict(joints=[0.0] * 17), 'joint positions: 17 values'),
    (dict(joints=[float('nan')] * 18), 'joint positions: not finite'),
    (dict(loads=[1e9] * 6), 'foot loads: beyond'),
    (dict(imu=ImuReading(np.array([500.0, 0, 0]), np.array([0, 0, G]))), 'gyro: beyond'),
    (dict(imu=ImuReading(np.zeros(3), np.array([0, 0, G]), np.array([2.0, 0, 0, 0]))),
     'not a unit quaternion'),
])
def test_bad_inputs_are_refused_and_change_nothing(change, words):
    est = StateEstimator(ROBOT, {})
    good = dict(joints=_joints(_standing()), loads=[LOAD / 2] * 6, imu=_level_imu())
    before = est.tick(0, **good)
    with pytest.raises(ValueError, match=words):
        est.tick(T_NS, **{**good, **change})
    assert est.counts.refused == 1 and est.counts.ticks == 1
    after = est.tick(T_NS, **good)
    assert np.allclose(after.position, before.position)


def test_attitude_imu_needs_an_orientation():
    est = StateEstimator(ROBOT, {'attitude': 'imu'})
    imu = ImuReading(np.zeros(3), np.array([0.0, 0.0, G]))
    with pytest.raises(ValueError, match='attitude is imu'):
        est.tick(0, _joints(_standing()), [LOAD] * 6, imu)
    tilt = StateEstimator(ROBOT, {})            # the default does without one
    assert tilt.tick(0, _joints(_standing()), [LOAD] * 6, imu).stance == ()


@pytest.mark.parametrize('name, value', [('leg_rate_gain', 2.0), ('attitude', 'magic'),
                                         ('slip_tolerance', float('nan')),
                                         ('accel_prediction', 1)])
def test_bad_parameters_are_refused_by_name(name, value):
    assert name in {p.name for p in ESTIMATOR_PARAMETERS}
    with pytest.raises(ValueError, match=name):
        StateEstimator(ROBOT, {name: value})
