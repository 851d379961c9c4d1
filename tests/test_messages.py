"""The messages between the planner and a leg: FootTarget -> LegTarget (planner) -> LegTick
(leg), and LegOutput -> LegState; no ROS process."""
from hexapod_description.kinematics import LegKinematics
from hexapod_description.robot import load_robot
from hexapod_leg_controller.leg import LegController, LegParams
import numpy as np

ROBOT = load_robot()


def _leg():
    return LegController(LegKinematics(ROBOT, 'lm'), LegParams(), 0.05)


def test_a_planner_target_reaches_the_controller_unchanged_and_its_output_the_state():
    """FootTarget -> LegTarget (planner) -> LegTick (leg), and LegOutput -> LegState."""
    from builtin_interfaces.msg import Time
    from hexapod_gait_planner.gait import GaitParams, GaitPlanner
    from hexapod_gait_planner.messages import leg_target
    from hexapod_leg_controller.messages import leg_state, leg_tick
    from hexapod_description.robot import LEGS
    planner = GaitPlanner(GaitParams(), {leg: ROBOT.standing_foot(leg) for leg in LEGS})
    target = planner.target('lm', 1.3)
    msg = leg_target('lm', Time(sec=1, nanosec=300_000_000), target)
    assert msg.leg == 'lm' and msg.header.frame_id == 'base_link'
    tick = leg_tick(msg, 1.3)
    assert (tick.phase, tick.progress, tick.index) == (target.phase, target.progress,
                                                       target.index)
    np.testing.assert_array_equal(tick.position, target.position)
    np.testing.assert_array_equal(tick.stance_velocity, target.stance_velocity)
    leg = _leg()
    kin = LegKinematics(ROBOT, 'lm')
    out = leg.step(tick, [0, 0, 2.0], kin.ik(target.position).angles)
    s = leg_state('lm', msg.header.stamp, out.joint_targets, out, missing=False)
    assert s.phase == out.phase and s.contact == out.contact and not s.inputs_missing
    assert s.impedance_offset == out.impedance_offset
    assert [s.commanded_foot_position.x, s.commanded_foot_position.y,
            s.commanded_foot_position.z] == out.commanded_position.tolist()
    held = leg_state('lm', msg.header.stamp, out.joint_targets, None, missing=True)
    assert held.inputs_missing and list(held.joint_targets) == out.joint_targets.tolist()
