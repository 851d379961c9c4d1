"""Body posture control (posture.py) and the planner's use of it, without ROS."""
import math

import numpy as np
import pytest

from hexapod_description.robot import LEGS, load_robot
from hexapod_gait_planner.adaptation import AdaptationParams
from hexapod_gait_planner.gait import GaitParams, GaitPlanner, STANCE, SWING
from hexapod_gait_planner.parameters import POSTURE_PARAMETERS, posture_params
from hexapod_gait_planner.posture import (BodyTwist, clearance, plane_height,
                                          PostureController, PostureParams, relative_tilt,
                                          roll_pitch, walk_plane)

ROBOT = load_robot()
HOME = {leg: ROBOT.standing_foot(leg) for leg in LEGS}
FEET = np.array([HOME[leg] for leg in LEGS])
H0 = -float(FEET[:, 2].mean())


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def quat(roll=0.0, pitch=0.0):
    """w, x, y, z of R_y(pitch) R_x(roll)."""
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), \
        math.sin(pitch / 2)
    return (cp * cr, cp * sr, sp * cr, -sp * sr)


def seen_from(feet_world, r, p):
    """The feet in base_link of a torso at attitude r, position p."""
    return (feet_world - p) @ r     # r^T (f - p), row-wise


def test_the_walk_plane_and_clearance_of_a_tilted_torso_over_flat_ground():
    """(P1) on exact geometry: feet on z = 0 seen from a torso 0.13 m up, rolled 4 deg and
    pitched 6 deg: the clearance is the height along the normal, the relative tilt is the
    torso's own."""
    world = FEET.copy()
    world[:, 2] = 0.0
    r = rot_y(math.radians(6)) @ rot_x(math.radians(4))
    feet = seen_from(world, r, np.array([0.0, 0.0, 0.13]))
    plane = walk_plane(feet)
    assert clearance(plane) == pytest.approx(0.13, abs=1e-9)   # along the ground's normal
    roll, pitch = relative_tilt(plane)
    assert (math.degrees(roll), math.degrees(pitch)) == pytest.approx((4.0, 6.0), abs=0.05)
    assert roll_pitch(quat(math.radians(4), math.radians(6))) == pytest.approx(
        (math.radians(4), math.radians(6)), abs=1e-12)


def test_no_plane_from_too_few_or_collinear_feet():
    assert walk_plane(FEET[:2]) is None
    line = np.array([[0.1 * k, 0.0, -0.1] for k in range(4)])
    assert walk_plane(line) is None
    assert walk_plane(np.array([[0, 0, -0.1], [0.1, 0, -0.1], [0, np.nan, -0.1]])) is None
    c = PostureController(PostureParams(), H0)
    twist = c.update(FEET, [5.0, 5.0] + [0.0] * 4, quat(0.1, 0.0))
    assert twist.vz == 0.0 and c.plane is None
    assert twist.wx < 0            # levelling still acts, towards level


def test_the_twist_drives_height_and_tilt_back_with_the_right_signs_and_limits():
    p = PostureParams()
    c = PostureController(p, H0)
    low = FEET + np.array([0.0, 0.0, 0.01])       # the torso 1 cm too low over its feet
    assert c.update(low, [4.0] * 6, quat()).vz == pytest.approx(p.height_gain * 0.01)
    assert c.update(FEET + [0, 0, 0.5], [4.0] * 6, quat()).vz == p.max_height_rate
    # rolled left side up and pitched nose down over level ground: rotate back
    r = rot_y(0.05) @ rot_x(0.04)
    world = FEET.copy()
    world[:, 2] = 0.0
    t = c.update(seen_from(world, r, np.array([0, 0, H0])), [4.0] * 6, quat(0.04, 0.05))
    assert t.wx == pytest.approx(-p.level_gain * 0.04) and \
        t.wy == pytest.approx(-p.level_gain * 0.05)
    assert c.update(FEET, [4.0] * 6, quat(1.0, -1.0)).wx == -p.max_tilt_rate


def test_levelling_follows_a_slope_steeper_than_max_tilt():
    """(P4): on a 30 deg slope up with max_tilt 20 deg, the torso is brought to 10 deg of
    pitch, not level."""
    p = PostureParams(max_tilt=math.radians(20))
    slope = math.radians(30)
    world = FEET.copy()
    world[:, 2] = np.tan(slope) * world[:, 0]          # rising ahead
    for pitch_deg, expected_sign in ((-30.0, +1), (-10.0, 0), (0.0, -1)):
        pitch = math.radians(pitch_deg)   # ZYX pitch: nose up is negative
        feet = seen_from(world, rot_y(pitch), np.array([0, 0, H0]))
        twist = PostureController(p, H0).update(feet, [4.0] * 6, quat(0.0, pitch))
        assert np.sign(round(twist.wy, 9)) == expected_sign, pitch_deg


def test_a_foot_fixed_in_the_world_moves_in_base_link_at_the_foot_velocity():
    """(P5) against a finite difference of a rigid motion."""
    twist = BodyTwist(0.02, 0.1, -0.2)
    p = np.array([0.15, -0.1, -0.11])
    dt = 1e-6
    w = np.array([twist.wx, twist.wy, 0.0])
    angle = np.linalg.norm(w) * dt
    k = w / np.linalg.norm(w)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    rot = np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx
    moved = rot.T @ (p - np.array([0, 0, twist.vz * dt]))
    np.testing.assert_allclose((moved - p) / dt, twist.foot_velocity(p), atol=1e-6)


def test_posture_parameters_are_refused_out_of_range_naming_the_key():
    with pytest.raises(ValueError, match='height_gain'):
        posture_params({'height_gain': -1.0})
    with pytest.raises(ValueError, match='max_tilt'):
        PostureParams(max_tilt=float('nan')).validate()
    with pytest.raises(ValueError, match='level_gain'):
        PostureParams(level_gain=True).validate()
    fields = set(PostureParams.__dataclass_fields__) | set(AdaptationParams.__dataclass_fields__)
    assert {p.name for p in POSTURE_PARAMETERS} == {'posture_control', 'height_offset',
                                                    'stride_adaptation', *fields}


def test_the_planner_without_posture_calls_is_the_papers_bit_for_bit():
    """move_feet(None) / no calls leave every target exactly as the paper's planner gives."""
    a, b = GaitPlanner(GaitParams(), HOME), GaitPlanner(GaitParams(), HOME)
    for k in range(400):
        b.move_feet(None, 0.05)
        for leg in LEGS:
            ta, tb = a.target(leg, k * 0.05), b.target(leg, k * 0.05)
            assert ta.position.tobytes() == tb.position.tobytes()
            assert ta.stance_velocity.tobytes() == tb.stance_velocity.tobytes()


def test_moving_the_feet_carries_stance_feet_and_footholds_continuously():
    """With a constant rise twist, every stance foot and every foothold descends at v_z in
    base_link, the stance velocities say so, and the targets stay continuous: no step from
    one tick to the next differs from the one before by more than the paper's own do, plus
    the twist's (no jump at a phase change)."""
    dt = 0.01
    plain, moved = GaitPlanner(GaitParams(), HOME), GaitPlanner(GaitParams(), HOME)
    twist = BodyTwist(0.01, 0.0, 0.0)
    moved.set_walk_plane(lambda x, y: -H0)      # the ground where the home feet stand
    last = {}
    steps_plain = {leg: [] for leg in LEGS}
    steps_moved = {leg: [] for leg in LEGS}
    for k in range(1, 500):
        t = k * dt
        moved.move_feet(twist.foot_velocity, dt)
        for leg in LEGS:
            a, b = plain.target(leg, t), moved.target(leg, t)
            np.testing.assert_allclose(b.stance_velocity - a.stance_velocity,
                                       twist.foot_velocity(b.position), atol=1e-12)
            if leg in last:
                steps_plain[leg].append(a.position - last[leg][0])
                steps_moved[leg].append(b.position - last[leg][1])
            last[leg] = (a.position, b.position)

    def jerk(steps):
        return max(np.abs(np.diff(np.array(s), axis=0)).max() for s in steps.values())
    assert jerk(steps_moved) <= jerk(steps_plain) + 2 * twist.vz * dt
    # a stance foot has gone down with the torso's rise since its stance began, from the
    # foothold the swing put on the plane, itself moved down since the swing began
    for leg in LEGS:
        b = moved.target(leg, 499 * dt)
        if b.phase == STANCE and b.index >= 4:
            elapsed = b.progress * b.duration
            assert b.position[2] == pytest.approx(-H0 - twist.vz * (1.0 + elapsed), abs=1e-9)


def test_a_swing_ends_on_the_walk_plane_given_at_its_lift_off():
    planner = GaitPlanner(GaitParams(), HOME)
    planner.set_walk_plane(lambda x, y: plane_height((0.1, -0.05, -0.1), x, y))
    planner.move_feet(BodyTwist().foot_velocity, 0.01)
    for leg in LEGS:
        for k in range(300):
            tgt = planner.target(leg, k * 0.01)
        if tgt.phase == SWING:
            end = tgt.phase_end
            assert end[2] == pytest.approx(0.1 * end[0] - 0.05 * end[1] - 0.1, abs=1e-12)


def test_a_body_pose_command_sets_the_references_and_is_refused_out_of_bounds():
    from hexapod_description.kinematics import LegKinematics
    from hexapod_gait_planner.body import BodyController
    from hexapod_gait_planner.posture import BodyPose, euler_zyx
    planner = GaitPlanner(GaitParams(), HOME)
    kin = {leg: LegKinematics(ROBOT, leg) for leg in LEGS}
    c = PostureController(PostureParams(), H0)
    body = BodyController(planner, kin, posture=c)
    body.command_pose(BodyPose(0.02, 0.1, -0.05, 0.1))
    # 2 cm higher: over feet at the standing clearance the torso rises
    assert c.update(FEET, [4.0] * 6, quat()).vz == pytest.approx(
        min(p_gain() * 0.02, PostureParams().max_height_rate))
    t = c.update(FEET, [4.0] * 6, quat(), dt=0.05)
    assert t.wx > 0 and t.wy < 0 and t.wz > 0       # towards roll 0.1, pitch -0.05, yaw 0.1
    assert c.yaw == pytest.approx(0.05 * t.wz)
    for bad, words in ((BodyPose(height=0.05), 'height'), (BodyPose(roll=float('nan')),
                                                           'not finite'),
                       (BodyPose(yaw=-1.0), 'yaw')):
        with pytest.raises(ValueError, match=words):
            body.command_pose(bad)
    assert c.reference == BodyPose(0.02, 0.1, -0.05, 0.1)       # a refusal changes nothing
    # within the bounds, but high and rolled: the left middle leg cannot reach its foot
    far = BodyPose(height=0.03, roll=0.25, pitch=0.25)
    assert not far.problem()
    with pytest.raises(ValueError, match='leg lm cannot reach its foot under it'):
        body.command_pose(far)
    w, x, y, z = 0.9, 0.1, -0.2, 0.3
    n = math.sqrt(w * w + x * x + y * y + z * z)
    r, p, yw = euler_zyx((w / n, x / n, y / n, z / n))
    np.testing.assert_allclose(BodyPose(0, r, p, yw).rotation(),
                               _rot_of((w / n, x / n, y / n, z / n)), atol=1e-12)


def p_gain():
    return PostureParams().height_gain


def _rot_of(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_a_yawed_footprint_turns_the_new_footholds():
    planner = GaitPlanner(GaitParams(), HOME)
    planner.footprint_yaw = 0.2
    for leg in LEGS:
        for k in range(300):
            tgt = planner.target(leg, k * 0.01)
        if tgt.phase == SWING:
            h = HOME[leg] + np.array([0.0075, 0.0, 0.0])
            c, s = math.cos(0.2), math.sin(0.2)
            np.testing.assert_allclose(tgt.phase_end[:2], [c * h[0] + s * h[1],
                                                           -s * h[0] + c * h[1]], atol=1e-12)
