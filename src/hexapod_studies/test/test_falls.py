"""Falls, stumbles and recoveries (falls.py) and the terrain under the robot (terrain.py), on
constructed runs: a 20 deg side slope walked on, a push survived, a crouch on stairs up, a
real tip-over, a torso resting on a block, a lying start; no ROS, no simulation."""
import math

from hexapod_description.robot import LEGS, load_robot
from hexapod_description.robot_state import quat_rotate, rpy_quat
from hexapod_studies.falls import assess, body_clearance, BodyShape, FallCriteria
from hexapod_studies.falls import tilt_events
from hexapod_studies.metrics import run_metrics
from hexapod_studies.terrain import Terrain, terrain_of
import numpy as np
import pytest

ROBOT = load_robot()
DT = 0.05


def _terrain(spec):
    return terrain_of(dict(name='x', scene=spec))


def _run(t, terrain, x, y, clearance, roll=None, underside=False):
    """Torso poses over t walking to x (y fixed) at `clearance` of its centre above the terrain
    under it (`underside`: of its underside above the highest terrain under its disc, level),
    rolled by `roll` (rad), and its feet on the terrain below their standing footholds
    (contact ground truth: all six)."""
    roll = np.zeros_like(t) if roll is None else roll
    quat = np.array([rpy_quat(r, 0.0, 0.0) for r in roll])
    pos = np.stack([x, y + 0 * t, 0 * t], 1)
    if underside:
        disc = pos[:, None, :2] + BodyShape.of(ROBOT).disc[None, :, :2]
        pos[:, 2] = terrain.height(disc).max(axis=1) + ROBOT.body_thickness / 2 + clearance
    else:
        pos[:, 2] = terrain.height(pos) + clearance
    feet = np.zeros((len(t), 6, 3))
    for k, leg in enumerate(LEGS):
        feet[:, k] = pos + np.array([quat_rotate(q, ROBOT.standing_foot(leg)) for q in quat])
    feet[:, :, 2] = terrain.height(feet) + ROBOT.foot_radius
    return pos, quat, feet, np.ones((len(t), 6), bool)


def _ray_heights(spec, xy):
    """The terrain's height under each point as MuJoCo's ray test finds it in the scene's
    model (the robot's own geoms passed through)."""
    import mujoco
    from hexapod_description.mjcf import build_mjcf
    model = mujoco.MjModel.from_xml_string(build_mjcf(ROBOT, spec))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    out = []
    for x, y in xy:
        z, geom = 1.0, np.zeros(1, np.int32)
        while True:
            d = mujoco.mj_ray(model, data, np.array([x, y, z]), np.array([0.0, 0.0, -1.0]),
                              None, 1, -1, geom)
            if d < 0 or model.geom_bodyid[geom[0]] == 0:
                out.append(z - d if d >= 0 else 0.0)
                break
            z = z - d - 1e-6                  # a robot geom: look on below it
    return np.array(out)


@pytest.mark.parametrize('spec', ['slope:direction=2,angle_deg=20,seed=77',
                                  'slope:direction=0,angle_deg=15,seed=3',
                                  'slope:direction=1,angle_deg=10,seed=4',
                                  'stairs:direction=0,difficulty=1,seed=5',
                                  'stairs:direction=1,difficulty=1,seed=6',
                                  'rough:difficulty=0.8,seed=7', 'blocks:difficulty=1,seed=8',
                                  'paper_blocks'])
def test_the_terrain_height_is_what_mujoco_finds(spec):
    rng = np.random.default_rng(0)
    xy = np.column_stack([rng.uniform(-0.4, 1.2, 300), rng.uniform(-0.45, 0.45, 300)])
    np.testing.assert_allclose(_terrain(spec).height(xy), _ray_heights(spec, xy), atol=1e-6)


def test_a_20_degree_side_slope_walked_along_its_foot_is_no_fall():
    """Issue 30: seed 77, its left feet 85 mm above its right, the torso 15 mm above their
    median and 100 mm above the downhill ones: the old criterion's fall. Its body stands
    61 mm above the slope beneath it, tilted 12 deg: it walks on."""
    terrain = _terrain('slope:direction=2,angle_deg=20,seed=77')
    t = np.arange(0, 60, DT)
    pos, quat, feet, fc = _run(t, terrain, 0.7 + 0.005 * t, 0.0, 0.11,
                               math.radians(12.0) * np.ones_like(t))
    up, down = feet[:, LEGS.index('lm'), 2], feet[:, LEGS.index('rm'), 2]
    assert np.all(up - down > 0.06)                  # the uphill feet well above the others
    m = run_metrics(t, pos, quat, feet, fc, terrain=terrain)
    assert not m.fell and m.stumbles == 0
    assert m.min_clearance_mm > 40


def test_a_push_it_survives_is_a_stumble_with_its_peak():
    """Issue 30: a 30 N push (seed 57), peak 34.7 deg then 2.4 deg, walking on."""
    t = np.arange(0, 20, DT)
    roll = np.radians(2.4) + np.radians(32.3) * np.exp(-((t - 8.0) / 0.25) ** 2)
    pos, quat, feet, fc = _run(t, Terrain.flat(), 0.015 * t, 0.0, 0.126, roll)
    m = run_metrics(t, pos, quat, feet, fc, terrain=Terrain.flat())
    assert not m.fell and m.tilt_stumbles == 1 and m.stumbles >= 1
    assert m.stumble_peak_deg == pytest.approx(34.7, abs=0.1)


def test_a_crouch_on_stairs_up_is_a_sag_not_a_fall():
    """Issue 30: the stairs-up "falls": the underside 29 mm above the step, walking on (here
    on the top landing, where nothing of the body overhangs a higher step)."""
    terrain = _terrain('stairs:direction=0,difficulty=1,seed=5')
    t = np.arange(0, 30, DT)
    x = 1.0 + 0.003 * t
    sink = np.clip((t - 10.0) / 5.0, 0.0, 1.0)           # crouches from 10 to 15 s
    under = 0.106 - sink * (0.106 - 0.029)               # to its underside 29 mm up
    pos, quat, feet, fc = _run(t, terrain, x, 0.0, under, underside=True)
    m = run_metrics(t, pos, quat, feet, fc, terrain=terrain)
    assert not m.fell and m.sags == 1
    assert 20 < m.sag_min_mm <= 29.5 and m.min_clearance_mm == m.sag_min_mm


def test_a_tip_over_is_a_fall_when_it_crossed_the_tilt():
    t = np.arange(0, 10, DT)
    roll = np.clip((t - 4.0) * 1.0, 0.0, math.radians(75))    # onto its side, and stays
    pos, quat, feet, fc = _run(t, Terrain.flat(), 0.015 * t, 0.0, 0.126, roll)
    m = run_metrics(t, pos, quat, feet, fc, terrain=Terrain.flat())
    assert m.fell and m.fell_how == 'tilt'
    assert m.fell_at == pytest.approx(4.0 + math.radians(30), abs=DT + 1e-9)
    over = np.clip((t - 4.0) * 1.0, 0.0, None)                  # over its back
    pos, quat, feet, fc = _run(t, Terrain.flat(), 0.015 * t, 0.0, 0.126, over)
    m = run_metrics(t, pos, quat, feet, fc, terrain=Terrain.flat())
    assert m.fell and m.fell_how == 'tilt' and m.max_tilt_deg == pytest.approx(180, abs=0.5)


def test_upside_down_is_a_fall_at_once():
    t = np.arange(0, 4, DT)
    roll = math.pi + 0.01 * np.sin(5 * t)
    pos, quat, _, _ = _run(t, Terrain.flat(), 0 * t, 0.0, 0.126, roll)
    v = assess(t, quat, None)
    assert (v.fell_at, v.fell_how) == (0.0, 'upside down')


def test_a_tilt_back_too_late_is_a_fall_and_one_at_the_end_is_judged_by_the_last_tick():
    c = FallCriteria()
    t = np.arange(0, 20, DT)
    slow = np.where((t >= 5) & (t < 5 + c.recover_s + 1), 40.0, 1.0)    # back after 4 s
    assert tilt_events(t, slow, c)[1] == int(round(5 / DT))
    quick = np.where((t >= 5) & (t < 6), 40.0, 1.0)
    events, fell = tilt_events(t, quick, c)
    assert fell is None and [(e.start, e.end, e.peak) for e in events] == [
        (pytest.approx(5.0), pytest.approx(6.0), 40.0)]
    still = np.where(t >= 19, 40.0, 1.0)                 # tilted when the run ends: down
    assert tilt_events(t, still, c)[1] == int(round(19 / DT))
    easing = np.where(t >= 19, 40.0, 1.0)
    easing[-3:] = 20.0                                   # coming back when it ends
    events, fell = tilt_events(t, easing, c)
    assert fell is None and math.isnan(events[0].end)


def test_on_a_side_slope_recovered_means_back_to_the_tilt_it_walked_at():
    t = np.arange(0, 20, DT)
    tilt = np.full_like(t, 22.0)                         # walks tilted 22 deg
    tilt[(t >= 8) & (t < 8.5)] = 38.0
    tilt[(t >= 8.5) & (t < 9)] = 27.5                    # within 5 deg of 22: back
    assert tilt_events(t, tilt)[1] is None
    tilt[(t >= 8.5)] = 29.0                              # below 30 but 7 deg over: down
    assert tilt_events(t, tilt)[1] == int(round(8 / DT))


def test_a_torso_resting_on_a_block_is_a_fall_with_its_feet_on_the_ground():
    """High-centred: its centre 60 mm above the feet (the old criterion: standing), its
    underside on a 40 mm block for the rest of the run."""
    from hexapod_description.scenes import Box
    terrain = Terrain.of_boxes([Box('b', (0.3, 0.0, 0.02), (0.05, 0.05, 0.02))])
    t = np.arange(0, 10, DT)
    pos, quat, feet, fc = _run(t, Terrain.flat(), 0.3 + 0 * t, 0.0, 0.126)
    pos[t >= 4, 2] = 0.04 + 0.02                         # its underside on the block
    m = run_metrics(t, pos, quat, feet, fc, terrain=terrain)
    assert m.fell and m.fell_how == 'body contact' and m.fell_at == pytest.approx(4.0)
    brief = pos.copy()
    brief[t >= 5, 2] = 0.126                             # lifted off after 1 s: a sag
    m = run_metrics(t, brief, quat, feet, fc, terrain=terrain)
    assert not m.fell and m.sags == 1 and m.sag_min_mm == pytest.approx(0.0, abs=1e-9)
    late = pos.copy()
    late[t < 9, 2] = 0.126                               # touching for the last second only
    m = run_metrics(t, late, quat, feet, fc, terrain=terrain)
    assert not m.fell and m.sags == 1


def test_a_leg_on_the_terrain_counts_as_the_body():
    """Rolled 25 deg on flat ground (no tilt fall), its lower coxae and femurs are nearer the
    ground than its torso: the clearance is theirs."""
    t = np.arange(0, 1, DT)
    pos, quat, feet, _ = _run(t, Terrain.flat(), 0 * t, 0.0, 0.07,
                              math.radians(25) * np.ones_like(t))
    torso = body_clearance(ROBOT, Terrain.flat(), pos, quat)
    whole = body_clearance(ROBOT, Terrain.flat(), pos, quat, feet)
    assert np.all(whole < torso - 0.01)


def test_a_lying_start_is_measured_from_when_it_stood_up():
    t = np.arange(0, 10, DT)
    rise = np.clip((t - 0.5) / 2.9, 0.0, 1.0)
    centre = ROBOT.lying_body_height + rise * (ROBOT.standing_body_height
                                               - ROBOT.lying_body_height)
    pos, quat, feet, fc = _run(t, Terrain.flat(), 0.01 * np.clip(t - 3.4, 0, None), 0.0,
                               centre)
    m = run_metrics(t, pos, quat, feet, fc, settle=0.5, terrain=Terrain.flat(), lying=True)
    assert not m.fell
    assert m.measured_from == pytest.approx(0.5 + 0.9 * 2.9, abs=DT + 1e-9)
    assert m.height_p2p_mm < 0.1 * 106 + 1                # the last tenth of the rise only
    m = run_metrics(t, pos, quat, feet, fc, settle=0.5, terrain=Terrain.flat())
    assert m.sags == 1 and not m.fell                     # a standing start: its rise a sag
    flat = np.full_like(t, ROBOT.lying_body_height)
    pos, quat, feet, fc = _run(t, Terrain.flat(), 0 * t, 0.0, flat)
    m = run_metrics(t, pos, quat, feet, fc, settle=0.5, terrain=Terrain.flat(), lying=True)
    assert m.fell and m.fell_how == 'never stood up' and m.fell_at == pytest.approx(0.5)


def test_bad_points_are_refused_by_name():
    with pytest.raises(ValueError, match='terrain height: points'):
        Terrain.flat().height(np.zeros((3, 4)))


def test_standing_parallel_to_a_steep_slope_is_no_fall_and_tipping_off_it_is():
    """A 35 deg side slope stood on (steep, across): the torso rolled 35 deg all run, parallel
    to it, walks on (tilted from the world, not from where it stands); rolled 35 + 40 deg, it
    is down. The inclination under it is the ramp's, 0 beside it."""
    terrain = _terrain('steep:direction=2,angle_deg=35,angle_jitter=0,seed=0')
    a = math.radians(35.0)
    assert terrain.inclination(np.array([[0.0, 0.0]]))[0] == pytest.approx(a)
    assert terrain.inclination(np.array([[5.0, 0.0]]))[0] == 0.0      # off it: the plane
    t = np.arange(0, 20, DT)
    pos, quat, feet, fc = _run(t, terrain, 0.015 * t, 0.0, 0.126, a * np.ones_like(t))
    m = run_metrics(t, pos, quat, feet, fc, terrain=terrain)
    assert not m.fell and m.max_tilt_deg == pytest.approx(35.0, abs=0.1)
    roll = a + np.clip((t - 5.0) * 1.0, 0.0, math.radians(40))
    pos, quat, feet, fc = _run(t, terrain, 0.015 * t, 0.0, 0.126, roll)
    m = run_metrics(t, pos, quat, feet, fc, terrain=terrain)    # (its side meets the slope
    assert m.fell and 5.0 < m.fell_at <= 5.0 + math.radians(30) + DT   # first, or it tilted)
