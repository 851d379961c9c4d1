"""A less ideal robot (realism.py): sensor noise, bias, quantisation and a push; no ROS."""
import math

import numpy as np
import pytest

from hexapod_sim_bridge.realism import Realism, SensorModel
from hexapod_sim_bridge.sim_core import make_sim


def _snapshot():
    return make_sim('flat', 0.05).snapshot()


def test_the_ideal_robot_is_untouched():
    s = _snapshot()
    assert SensorModel(Realism(), 7).apply(s) is s


def test_noise_bias_and_quantisation_as_configured_and_seeded():
    r = Realism(force_noise_n=0.3, force_bias_n=0.2, gyro_noise=0.01, accel_noise=0.05,
                encoder_resolution=0.002)
    s = _snapshot()
    model = SensorModel(r, 42)
    draws = [model.apply(s) for _ in range(4000)]
    force = np.array([d.foot_force for d in draws]) - s.foot_force     # (n, 6, 3)
    # a bias per foot and axis, constant over the run; the noise about it
    np.testing.assert_allclose(force.mean(axis=0), model.force_bias, atol=0.03)
    assert force.std(axis=0).mean() == pytest.approx(0.3, rel=0.05)
    assert np.array([d.imu_gyro - s.imu_gyro for d in draws]).std() == pytest.approx(
        0.01, rel=0.05)
    assert np.array([d.imu_accel - s.imu_accel for d in draws]).std() == pytest.approx(
        0.05, rel=0.05)
    q = draws[0].position
    np.testing.assert_allclose(q / 0.002, np.round(q / 0.002), atol=1e-9)
    assert np.abs(q - s.position).max() <= 0.001 + 1e-12
    np.testing.assert_array_equal(draws[0].imu_quat, s.imu_quat)     # orientation exact
    # the same seed, the same run
    again = SensorModel(r, 42)
    np.testing.assert_array_equal(again.apply(s).foot_force, draws[0].foot_force)
    assert not np.array_equal(SensorModel(r, 43).apply(s).foot_force, draws[0].foot_force)


def test_a_push_moves_the_torso_its_way_during_its_window_only():
    r = Realism(push_time=0.2, push_force_n=40.0, push_duration=0.1, push_direction_deg=90.0)
    assert r.push_force(0.19) == (0.0, 0.0) and r.push_force(0.31) == (0.0, 0.0)
    fx, fy = r.push_force(0.25)
    assert abs(fx) < 1e-9 and fy == pytest.approx(40.0)
    pushed, still = make_sim('flat', 0.05, realism=r), make_sim('flat', 0.05)
    for _ in range(12):
        pushed.advance()
        still.advance()
    dy = pushed.snapshot().base_position[1] - still.snapshot().base_position[1]
    assert dy > 0.002, dy
    assert abs(still.snapshot().base_position[1]) < 1e-4


@pytest.mark.parametrize('bad,words', [
    (dict(force_noise_n=-0.1), 'force_noise_n'), (dict(gyro_noise=math.nan), 'gyro_noise'),
    (dict(push_force_n=1e6), 'push_force_n')])
def test_nonsense_is_refused_naming_it(bad, words):
    with pytest.raises(ValueError, match=words):
        Realism(**bad).validate()


# ----------------------------------------------------------------------- servo models
def test_a_servo_model_is_applied_to_every_joint_and_limits_its_speed():
    from hexapod_description.robot import load_robot
    xm = load_robot().servo_model('xm430_w350')
    sim = make_sim('flat', 0.05, realism=Realism(servo='xm430_w350'))
    m, dof, act = sim.model, sim._vadr, sim._act
    np.testing.assert_array_equal(m.dof_armature[dof], xm.armature)
    np.testing.assert_array_equal(m.dof_damping[dof], xm.damping)
    np.testing.assert_array_equal(m.actuator_gainprm[act, 0], xm.kp)
    ideal = make_sim('flat', 0.05)
    assert ideal.model.dof_armature[dof][0] != xm.armature     # the MJCF's own (Table 1)
    # the torque-speed line: full at rest, none at the no-load speed in its direction
    lo, hi = xm.torque_range(np.array([0.0, xm.no_load_speed, -xm.no_load_speed / 2]))
    np.testing.assert_allclose(hi, [xm.torque_limit, 0.0, xm.torque_limit])
    np.testing.assert_allclose(lo, [-xm.torque_limit, -xm.torque_limit,
                                    -xm.torque_limit / 2])
    # a big step on a swinging joint (the robot hung up: no ground): never above no-load
    for s in (sim, ideal):
        s.data.qpos[2] += 0.5
        s.model.opt.gravity[:] = 0.0
        s.set_targets({'lf_ctr': 1.2})
    speeds = {}
    for name, s in (('xm', sim), ('ideal', ideal)):
        v = []
        for _ in range(6):
            s.advance()
            v.append(abs(s.snapshot().velocity[1]))
        speeds[name] = max(v)
    assert speeds['xm'] <= xm.no_load_speed
    assert speeds['ideal'] > 2 * speeds['xm']


def test_the_servo_model_sets_the_encoder_resolution_unless_the_realism_does():
    s = _snapshot()
    q = SensorModel(Realism(servo='ax12a'), 0, encoder_resolution=0.0051132).apply(s).position
    np.testing.assert_allclose(q / 0.0051132, np.round(q / 0.0051132), atol=1e-9)
    mine = SensorModel(Realism(servo='ax12a', encoder_resolution=0.001), 0, 0.0051132)
    assert mine.resolution == 0.001


def test_an_unknown_servo_model_is_refused():
    with pytest.raises(ValueError, match='servo'):
        Realism(servo='mx64').validate()


# ---------------------------------------------------------------------------- latency
def _drive(sim, targets):
    """The snapshots of `sim` driven tick by tick through `targets` (a list of dicts)."""
    out = [sim.snapshot()]
    for t in targets:
        sim.set_targets(t)
        sim.advance()
        out.append(sim.snapshot())
    return out


def _wiggle(n=12):
    return [{'lf_ctr': 0.3 * math.sin(k), 'rm_fti': -0.5 + 0.2 * math.cos(k)}
            for k in range(n)]


@pytest.mark.parametrize('interpolation', ['hold', 'linear'])
def test_a_command_latency_of_a_period_is_the_ideal_robot_a_tick_behind(interpolation):
    """Commands late by exactly one control period: the robot moves as the ideal one given
    each tick's commands a tick later, bit for bit."""
    late = make_sim('flat', 0.05, interpolation,
                    realism=Realism(command_latency_ms=50.0))
    ideal = make_sim('flat', 0.05, interpolation)
    targets = _wiggle()
    a = _drive(late, targets)
    b = _drive(ideal, [{}] + targets[:-1])
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x.position, y.position)
        np.testing.assert_array_equal(x.base_position, y.base_position)


def test_a_sensor_latency_reports_older_sensors_and_keeps_the_truth_now():
    late = make_sim('flat', 0.05, realism=Realism(sensor_latency_ms=100.0))
    ideal = make_sim('flat', 0.05)
    targets = _wiggle()
    a, b = _drive(late, targets), _drive(ideal, targets)
    for k in range(len(a)):
        old = b[max(k - 2, 0)]
        np.testing.assert_array_equal(a[k].position, old.position)
        np.testing.assert_array_equal(a[k].foot_force, old.foot_force)
        np.testing.assert_array_equal(a[k].imu_gyro, old.imu_gyro)
        np.testing.assert_array_equal(a[k].base_position, b[k].base_position)   # the truth
    # a latency within a period: the readings of that many physics steps before the tick
    part = make_sim('flat', 0.05, realism=Realism(sensor_latency_ms=7.0))
    fine = make_sim('flat', 0.001)        # the same physics, a tick per step
    part.set_targets(targets[0])
    fine.set_targets(targets[0])
    part.advance()
    for _ in range(50 - 7):
        fine.advance()
    np.testing.assert_array_equal(part.snapshot().position, fine.snapshot().position)


def test_a_latency_that_is_not_whole_physics_steps_is_refused():
    with pytest.raises(ValueError, match='sensor_latency_ms: 0.5 ms is not a whole number'):
        make_sim('flat', 0.05, realism=Realism(sensor_latency_ms=0.5))


# ------------------------------------------------------------------ the world, the legs
def test_payload_and_mass_scale_change_the_robots_mass():
    base = make_sim('flat', 0.05)
    mass = base.model.body_subtreemass[base._base]
    heavy = make_sim('flat', 0.05, realism=Realism(payload_kg=0.5, mass_scale=1.2))
    assert heavy.model.body_subtreemass[heavy._base] == pytest.approx(1.2 * mass + 0.5)
    for _ in range(10):
        heavy.advance()
        base.advance()
    assert heavy.snapshot().foot_force[:, 2].sum() == pytest.approx(
        (1.2 * mass + 0.5) * 9.81, rel=0.05)


def test_a_payload_the_legs_cannot_hold_is_refused_naming_it():
    with pytest.raises(ValueError, match='payload_kg: 6 kg is more than the legs can hold'):
        make_sim('flat', 0.05, realism=Realism(payload_kg=6.0))
    make_sim('flat', 0.05, realism=Realism(payload_kg=6.0, servo='xm430_w350'))


def test_ground_friction_lets_the_robot_slide_down_a_slope():
    slid = {}
    for mu in (0.1, 1.0):
        sim = make_sim('flat', 0.05, realism=Realism(ground_friction=mu))
        a = math.radians(15.0)           # the ground as a 15 deg slope: gravity tilted
        sim.model.opt.gravity[:] = (-9.81 * math.sin(a), 0.0, -9.81 * math.cos(a))
        x0 = sim.snapshot().base_position.copy()
        for _ in range(20):
            sim.advance()
        slid[mu] = float(np.linalg.norm(sim.snapshot().base_position[:2] - x0[:2]))
    assert slid[0.1] > 0.05 and slid[1.0] < 0.005, slid


@pytest.mark.parametrize('failure', ['limp', 'locked'])
def test_a_leg_fails_at_its_time(failure):
    sim = make_sim('flat', 0.05, realism=Realism(leg_failure=failure, failed_leg='rf',
                                                 failure_time=0.2))
    joints = [i for i, j in enumerate(sim.limits) if j.startswith('rf_')]
    for _ in range(3):
        sim.advance()
    assert not sim.leg_failed
    before = sim.snapshot().position[joints]
    for _ in range(3):
        sim.advance()
    assert sim.leg_failed
    if failure == 'limp':
        assert np.abs(sim.snapshot().effort[joints]).max() == 0.0
    else:        # deaf to commands: holds where it was
        sim.set_targets({'rf_ctr': 1.0, 'rf_fti': -2.0})
        for _ in range(6):
            sim.advance()
        assert np.abs(sim.snapshot().position[joints] - before).max() < 0.02
        assert np.abs(sim.data.ctrl[sim._act[joints]] - sim._locked_at).max() == 0.0


def test_the_imu_bias_is_constant_over_a_run():
    s = _snapshot()
    model = SensorModel(Realism(gyro_bias=0.02, accel_bias=0.1), 5)
    a, b = model.apply(s), model.apply(s)
    np.testing.assert_array_equal(a.imu_gyro, b.imu_gyro)
    np.testing.assert_allclose(a.imu_gyro - s.imu_gyro, model.gyro_bias)
    assert np.abs(model.gyro_bias).max() > 0 and np.abs(model.accel_bias).max() > 0


# ------------------------------------------------------------------- randomised worlds
def test_a_world_is_drawn_within_its_ranges_the_same_for_a_seed():
    from hexapod_sim_bridge.realism import check_ranges, draw_world
    ranges = check_ranges(dict(force_noise_n=[0.1, 0.5], sensor_latency_ms=[2.5, 20.0],
                               ground_friction=[0.4, 1.0]))
    worlds = [draw_world(ranges, seed, 0.001) for seed in range(50)]
    assert worlds[3] == draw_world(ranges, 3, 0.001)
    assert len({w['force_noise_n'] for w in worlds}) == 50
    for w in worlds:
        assert 0.1 <= w['force_noise_n'] <= 0.5 and 0.4 <= w['ground_friction'] <= 1.0
        steps = w['sensor_latency_ms'] / 1.0
        assert 3 <= round(steps) <= 20 and abs(steps - round(steps)) < 1e-9


@pytest.mark.parametrize('ranges,words', [
    (dict(force_noise_n=[0.5, 0.1]), 'force_noise_n: the range .* is inverted'),
    (dict(force_noise_n=[0.3, 0.3]), 'force_noise_n: the range .* is empty'),
    (dict(force_noise_n=[-1.0, 0.3]), 'force_noise_n must be'),
    (dict(servo=['ideal', 'ax12a']), 'servo: not a number to draw'),
    (dict(wobble=[0, 1]), 'wobble: not a number'),
    (dict(payload_kg=[0.1]), r'payload_kg: a range is \[low, high\]')])
def test_a_bad_range_is_refused_naming_its_key(ranges, words):
    from hexapod_sim_bridge.realism import check_ranges
    with pytest.raises(ValueError, match=words):
        check_ranges(ranges)


def test_a_latency_range_without_a_whole_step_is_refused():
    from hexapod_sim_bridge.realism import draw_world
    with pytest.raises(ValueError, match='holds no whole physics step'):
        draw_world({'command_latency_ms': (2.2, 2.8)}, 0, 0.001)
