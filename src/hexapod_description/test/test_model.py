"""The generated MJCF/URDF against robot.yaml and the kinematics, with real MuJoCo."""
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from hexapod_description.cli import main as cli_main
from hexapod_description.kinematics import hexapod_kinematics
from hexapod_description.mjcf import build_mjcf, build_urdf
from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_description.scenes import PAPER_BLOCK_SIZE, SCENES

ROBOT = load_robot()


def _model(scene: str = 'flat') -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(build_mjcf(ROBOT, scene))


def test_total_mass_and_link_lengths():
    m = _model()
    assert m.body_subtreemass[m.body('base_link').id] == pytest.approx(1.347, rel=0.01)
    for leg in LEGS:
        assert np.linalg.norm(m.body(f'{leg}_femur').pos) == pytest.approx(ROBOT.coxa.length)
        assert np.linalg.norm(m.body(f'{leg}_tibia').pos) == pytest.approx(ROBOT.femur.length)
        assert np.linalg.norm(m.body(f'{leg}_foot').pos) == pytest.approx(ROBOT.tibia.length)
        np.testing.assert_allclose(m.body(f'{leg}_coxa').pos, ROBOT.mount_position(leg),
                                   atol=1e-9)
    assert [m.joint(i).name for i in range(1, m.njnt)] == list(JOINT_NAMES)
    assert [m.actuator(i).name for i in range(m.nu)] == [f'{j}_servo' for j in JOINT_NAMES]


def test_ik_agrees_with_mujoco_kinematics():
    m = _model()
    d = mujoco.MjData(m)
    kin = hexapod_kinematics(ROBOT)
    rng = np.random.default_rng(7)
    for _ in range(50):
        targets = {}
        for leg in LEGS:
            k = kin[leg]
            p = ROBOT.standing_foot(leg) + rng.uniform(-0.03, [0.03, 0.03, 0.06], 3)
            res = k.ik(p)
            assert bool(res.reachable), res.reason()
            targets[leg] = p
            for j, a in zip(('tc', 'ctr', 'fti'), res.angles):
                d.qpos[m.joint(f'{leg}_{j}').qposadr[0]] = a
        d.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]   # base_link at the world origin
        mujoco.mj_kinematics(m, d)
        for leg in LEGS:
            assert np.abs(d.site(f'{leg}_foot').xpos - targets[leg]).max() < 1e-4
            # site frame orientation is the one kinematics.foot_rotation documents
            res = kin[leg].ik(targets[leg])
            np.testing.assert_allclose(d.site(f'{leg}_foot').xmat.reshape(3, 3),
                                       kin[leg].foot_rotation(res.angles), atol=1e-9)


def test_standing_posture_holds_for_5_s():
    m = _model()
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key('stand').id)
    mujoco.mj_forward(m, d)
    z0 = d.qpos[2]
    feet0 = np.array([d.site(f'{leg}_foot').xpos.copy() for leg in LEGS])
    heights = []
    for _ in range(int(round(5.0 / m.opt.timestep))):
        mujoco.mj_step(m, d)
        heights.append(d.qpos[2])
    feet = np.array([d.site(f'{leg}_foot').xpos for leg in LEGS])
    assert np.abs(np.array(heights) - z0).max() < 2e-3
    assert np.linalg.norm((feet - feet0)[:, :2], axis=1).max() < 1e-3
    assert all(w.number == 0 for w in d.warning), [w.number for w in d.warning]
    # the foot force sensors carry the weight (MuJoCo reports the parent's force on the foot,
    # so the load a foot puts on the leg is minus the reading)
    load = sum(-d.sensor(f'{leg}_foot_force').data[2] for leg in LEGS)
    assert load == pytest.approx(ROBOT.total_mass * 9.81, rel=0.02)


@pytest.mark.parametrize('spec', ['flat', 'paper_blocks', 'rough:seed=3,max_height=0.03',
                                  'slope:angle_deg=12'])
def test_every_scene_compiles_and_stands(spec):
    m = _model(spec)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    z0 = float(d.qpos[2])
    for _ in range(200):
        mujoco.mj_step(m, d)
    assert np.isfinite(d.qpos).all()
    # it stands: the torso within 1 cm of its keyframe height, tilted less than 5 deg
    x, y = d.qpos[4:6]
    tilt = np.degrees(np.arccos(1 - 2 * (x * x + y * y) / (d.qpos[3:7] ** 2).sum()))
    assert abs(d.qpos[2] - z0) < 0.01 and tilt < 5.0, (d.qpos[2] - z0, tilt)
    assert {'flat', 'paper_blocks', 'rough', 'slope'} <= set(SCENES)


def test_paper_scene_has_six_blocks_of_the_stated_size_off_the_standing_feet():
    m = _model('paper_blocks')
    blocks = [i for i in range(m.ngeom) if m.geom(i).name.startswith('block')]
    assert len(blocks) == 6
    for i in blocks:
        np.testing.assert_allclose(2 * m.geom_size[i], PAPER_BLOCK_SIZE)
        assert m.geom_pos[i][2] == pytest.approx(PAPER_BLOCK_SIZE[2] / 2)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    touching = {m.geom(c.geom1).name for c in d.contact[:d.ncon]} | {
        m.geom(c.geom2).name for c in d.contact[:d.ncon]}
    assert not any(n.startswith('block') for n in touching)


def test_rough_is_deterministic_per_seed_and_bounded():
    a, b, c = (build_mjcf(ROBOT, f'rough:seed={s},max_height=0.025') for s in (5, 5, 6))
    assert a == b and a != c
    m = mujoco.MjModel.from_xml_string(a)
    heights = [2 * m.geom_size[i][2] for i in range(m.ngeom) if m.geom(i).name.startswith('cell')]
    assert heights and max(heights) <= 0.025 + 1e-9


def test_slope_has_the_requested_angle():
    m = _model('slope:angle_deg=15')
    q = m.geom('ramp').quat
    assert 2 * np.degrees(np.arcsin(abs(q[2]))) == pytest.approx(15.0)


@pytest.mark.parametrize('spec,match', [('moon', 'unknown scene'),
                                        ('rough:seed', 'not key=value'),
                                        ('rough:bumpiness=3', 'rough'),
                                        ('slope:angle_deg=nan', 'finite'),
                                        ('slope:angle_deg=80', 'angle_deg')])
def test_bad_scene_specs_are_named(spec, match):
    with pytest.raises(ValueError, match=match):
        build_mjcf(ROBOT, spec)


def test_urdf_matches_the_yaml():
    root = ET.fromstring(build_urdf(ROBOT).split('\n', 1)[1])
    joints = {j.get('name'): j for j in root.findall('joint')}
    revolute = [n for n, j in joints.items() if j.get('type') == 'revolute']
    assert revolute == list(JOINT_NAMES)
    for leg in LEGS:
        x = float(joints[f'{leg}_ctr'].find('origin').get('xyz').split()[0])
        assert x == pytest.approx(ROBOT.coxa.length)
        x = float(joints[f'{leg}_foot_joint'].find('origin').get('xyz').split()[0])
        assert x == pytest.approx(ROBOT.tibia.length)
    mass = sum(float(m.get('value')) for m in root.iter('mass'))
    assert mass == pytest.approx(ROBOT.total_mass)


def test_cli_exports_and_reports_errors(tmp_path, capsys):
    assert cli_main(['mjcf', '--scene', 'paper_blocks', '-o', str(tmp_path / 's.xml')]) == 0
    mujoco.MjModel.from_xml_path(str(tmp_path / 's.xml'))
    assert cli_main(['urdf', '-o', str(tmp_path / 'h.urdf')]) == 0
    assert (tmp_path / 'h.urdf').read_text().startswith('<?xml')
    assert cli_main(['mjcf', '--scene', 'nowhere']) == 2
    assert 'unknown scene' in capsys.readouterr().err
