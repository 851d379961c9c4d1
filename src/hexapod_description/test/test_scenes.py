"""Terrain families: reproducible, validated, and never inside the robot at its start (real
MuJoCo contacts at the standing keyframe)."""
import mujoco
import numpy as np
import pytest

from hexapod_description.mjcf import build_mjcf
from hexapod_description.robot import LEGS, load_robot
from hexapod_description.scenes import DIFFICULTY, make_scene, parse_scene_spec, SCENES

ROBOT = load_robot()
FEET = {leg: tuple(ROBOT.standing_foot(leg)[:2]) for leg in LEGS}
SEEDS = range(50)
# every family, with difficulty spread over [0, 1] along the seeds
FAMILIES = ['blocks:seed={s},difficulty={d}', 'rough:seed={s},difficulty={d}',
            'slope:direction=0,seed={s},difficulty={d}', 'slope:direction=1,difficulty={d}',
            'slope:direction=2,difficulty={d}', 'stairs:direction=0,difficulty={d}',
            'stairs:direction=1,seed={s},difficulty={d}',
            # started on the feature (on=1) and the frontier's families
            'slope:direction=0,on=1,seed={s},difficulty={d}', 'slope:direction=1,on=1,seed={s}',
            'slope:direction=2,on=1,difficulty={d}', 'rough:on=1,seed={s},difficulty={d}',
            'blocks:on=1,seed={s},difficulty={d}', 'stones:seed={s},difficulty={d}',
            'gaps:seed={s},difficulty={d}', 'obstacles:seed={s},difficulty={d}',
            'steep:seed={s},difficulty={d}', 'steep:direction=2,seed={s},difficulty={d}',
            'ice:seed={s},difficulty={d}']


def _keyframe(spec):
    """(robot-terrain contacts as (robot geom, terrain geom, distance), each foot sphere's
    distance to the nearest terrain geom) at the standing keyframe."""
    m = mujoco.MjModel.from_xml_string(build_mjcf(ROBOT, spec))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key('stand').id)
    mujoco.mj_forward(m, d)
    robot = {g for g in range(m.ngeom) if m.geom_bodyid[g] != 0}
    contacts = []
    for c in d.contact[:d.ncon]:
        for g, other in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
            if g in robot and other not in robot:
                contacts.append((m.geom(g).name, m.geom(other).name, float(c.dist)))
    terrain = [g for g in range(m.ngeom) if g not in robot]
    fromto = np.zeros(6)
    gaps = {leg: min(mujoco.mj_geomDistance(m, d, m.geom(f'{leg}_foot_geom').id, t, 0.05,
                                            fromto) for t in terrain) for leg in LEGS}
    return contacts, gaps


@pytest.mark.parametrize('family', FAMILIES)
def test_no_robot_geom_penetrates_the_terrain_at_the_start(family):
    for seed in SEEDS:
        spec = family.format(s=seed, d=seed / (len(SEEDS) - 1))
        contacts, gaps = _keyframe(spec)
        for geom, terrain, dist in contacts:
            assert geom.endswith('_foot_geom') and dist > -1e-3, (spec, geom, terrain, dist)
        # and it stands: every foot on the terrain, none hanging
        assert all(abs(gap) < 1e-3 for gap in gaps.values()), (spec, gaps)


def test_the_robot_stands_on_a_raised_start():
    # stairs down and slope down start on a landing: the robot is placed on it
    for spec in ('stairs:direction=1,difficulty=1', 'slope:direction=1,difficulty=1'):
        start = make_scene(spec, FEET).start_height
        assert start > 0.03
        contacts, gaps = _keyframe(spec)
        assert all(abs(gap) < 1e-3 for gap in gaps.values()), (spec, gaps)
        assert not [c for c in contacts if c[2] < -1e-3], contacts


@pytest.mark.parametrize('family', ['blocks', 'rough', 'slope', 'stairs'])
def test_same_seed_same_terrain_other_seed_other_terrain(family):
    a = make_scene(f'{family}:seed=7,difficulty=0.5', FEET)
    assert make_scene(f'{family}:seed=7,difficulty=0.5', FEET) == a
    assert make_scene(f'{family}:seed=8,difficulty=0.5', FEET) != a
    assert a.boxes


def test_difficulty_maps_to_the_dimensions_and_explicit_values_win():
    lo, hi = DIFFICULTY['stairs']['rise']
    assert parse_scene_spec('stairs:difficulty=0')[1]['rise'] == lo
    assert parse_scene_spec('stairs:difficulty=1')[1]['rise'] == hi
    assert parse_scene_spec('stairs:difficulty=1,rise=0.02')[1]['rise'] == 0.02
    steep = make_scene('slope:difficulty=1', FEET).boxes[0]
    gentle = make_scene('slope:difficulty=0', FEET).boxes[0]
    assert abs(steep.pitch) > abs(gentle.pitch) > 0
    tall = max(b.half_size[2] for b in make_scene('rough:seed=1,difficulty=1', FEET).boxes)
    low = max(b.half_size[2] for b in make_scene('rough:seed=1,difficulty=0', FEET).boxes)
    assert tall > 2 * low


@pytest.mark.parametrize('spec,words', [
    ('moon', 'unknown scene'), ('rough:heigth=0.02', "unknown parameter 'heigth'"),
    ('rough:difficulty=1.5', 'difficulty must be in [0, 1]'),
    ('blocks:count=2.5', 'count must be an integer'), ('slope:angle_deg=60', 'angle_deg'),
    ('stairs:direction=3', 'direction'), ('paper_blocks:difficulty=1', 'unknown parameter'),
    ('rough:max_height=nan', 'finite'), ('rough:seed', 'not key=value'),
])
def test_bad_specs_are_refused_by_name(spec, words):
    with pytest.raises(ValueError, match=words.replace('[', r'\[').replace(']', r'\]')):
        make_scene(spec, FEET)


def test_every_family_is_covered():
    assert {f.partition(':')[0] for f in FAMILIES} | {'flat', 'paper_blocks'} == set(SCENES)


def test_the_paper_scene_is_unchanged():
    boxes = make_scene('paper_blocks', FEET).boxes
    assert len(boxes) == 6 and all(b.quat() == (1.0, 0.0, 0.0, -0.0) for b in boxes)
    np.testing.assert_allclose([b.pos[2] for b in boxes], 0.01)


def test_split_difficulty_separates_the_terrain_from_its_difficulty():
    from hexapod_description.scenes import split_difficulty
    assert split_difficulty('rough:seed=3,difficulty=0.5') == ('rough:seed=3', 0.5)
    assert split_difficulty('slope:difficulty=1') == ('slope', 1.0)
    assert split_difficulty('paper_blocks') == ('paper_blocks', None)
    with pytest.raises(ValueError, match='difficulty'):
        split_difficulty('rough:difficulty=2')


# ---- families the robot starts on (on=1): the measured window on the feature

def _standing_feet():
    from hexapod_description.robot import LEGS, load_robot
    robot = load_robot()
    return {leg: tuple(robot.standing_foot(leg)[:2]) for leg in LEGS}


@pytest.mark.parametrize('direction,pitch,roll', [(0, -1, 0), (1, 1, 0), (2, 0, 1)])
def test_a_slope_started_on_stands_the_robot_on_it_at_rest(direction, pitch, roll):
    """Up, down and across: the torso starts parallel to the slope (pitch -a, +a, roll +a),
    its six feet on it, and a second of physics holding the posture moves it under 2 mm."""
    import math

    import mujoco
    from hexapod_description.mjcf import build_mjcf
    from hexapod_description.scenes import make_scene
    scene = make_scene(f'slope:direction={direction},angle_deg=15,on=1', _standing_feet())
    a = math.radians(15)
    assert math.isclose(scene.start_pitch, pitch * a)
    assert math.isclose(scene.start_roll, roll * a)
    m = mujoco.MjModel.from_xml_string(build_mjcf(scene=scene))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    d.ctrl[:] = d.qpos[7:]
    start = d.qpos[:3].copy()
    for _ in range(1000):
        mujoco.mj_step(m, d)
    feet = {m.geom(f'{leg}_foot_geom').id for leg in ('lf', 'lm', 'lr', 'rf', 'rm', 'rr')}
    touching = {g for c in d.contact[:d.ncon] for g in (c.geom1, c.geom2)} & feet
    assert touching == feet and np.linalg.norm(d.qpos[:3] - start) < 0.002


def test_a_slope_seed_changes_its_angle_not_where_it_is():
    from hexapod_description.scenes import make_scene
    feet = _standing_feet()
    ramps = [make_scene(f'slope:angle_deg=10,on=1,seed={s}', feet).boxes[0] for s in range(20)]
    angles = np.degrees([-b.pitch for b in ramps])
    assert angles.min() >= 9.0 and angles.max() <= 11.0 and np.ptp(angles) > 1.0
    assert len({round(b.pos[0], 9) for b in ramps}) > 1       # the ramp's run follows it
    assert make_scene('slope:angle_deg=10,on=1,seed=3', feet) == \
        make_scene('slope:angle_deg=10,on=1,seed=3', feet)


@pytest.mark.parametrize('family', ['rough:difficulty=0.5', 'blocks:difficulty=0.5,count=200'])
def test_rough_and_blocks_started_on_clear_only_the_standing_feet(family):
    from hexapod_description.scenes import FOOT_CLEARANCE, Footprint, make_scene
    feet = _standing_feet()
    on = make_scene(family + ',on=1', feet)
    clear = Footprint.of(feet)
    assert any(clear.overlaps(b) for b in on.boxes)     # terrain under the robot's body
    for x, y in feet.values():
        foot = Footprint(x - FOOT_CLEARANCE, x + FOOT_CLEARANCE, y - FOOT_CLEARANCE,
                         y + FOOT_CLEARANCE)
        assert not any(foot.overlaps(b) for b in on.boxes)
    assert not any(clear.overlaps(b) for b in make_scene(family, feet).boxes)


def test_platforms_are_named_and_on_is_checked():
    from hexapod_description.scenes import make_scene
    feet = _standing_feet()
    assert make_scene('slope:direction=1', feet).platforms == ('plateau',)
    assert make_scene('stairs:direction=1', feet).platforms == ('step_0',)
    assert make_scene('stairs:direction=0', feet).platforms == ()
    with pytest.raises(ValueError, match='on must be 0'):
        make_scene('slope:on=2', feet)


def test_ice_is_slippery_where_it_is_and_only_there():
    """Every foot on ice (cover 1): each contact's sliding friction is the ice's mu, above
    the feet's own priority; with no ice (cover 0), the feet's."""
    for cover, mu in ((1.0, 0.05), (0.0, ROBOT.foot_friction[0])):
        m = mujoco.MjModel.from_xml_string(build_mjcf(ROBOT, f'ice:cover={cover},mu=0.05'))
        d = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, d, m.key('stand').id)
        for _ in range(200):
            mujoco.mj_step(m, d)
        feet = [c for c in d.contact[:d.ncon]
                if m.geom(c.geom1).name.endswith('_foot_geom') or
                m.geom(c.geom2).name.endswith('_foot_geom')]
        assert len(feet) >= 6 and all(np.isclose(c.friction[0], mu) for c in feet), cover


@pytest.mark.parametrize('family', ['stones', 'gaps', 'obstacles', 'steep', 'ice'])
def test_a_frontier_family_grows_harder_with_its_difficulty(family):
    from hexapod_description.scenes import DIFFICULTY
    easy = parse_scene_spec(f'{family}:difficulty=0')[1]
    hard = parse_scene_spec(f'{family}:difficulty=1')[1]
    assert easy.keys() == hard.keys() == DIFFICULTY[family].keys()
    assert easy != hard
    make_scene(f'{family}:difficulty=1,seed=4', FEET)        # and it builds
