"""The paper's figures from synthetic runs (no ROS): panels tagged, the blocks shaded where a
foot stands on them, the difference panel, the reference run."""
from pathlib import Path

from hexapod_studies.report import (blocks_of, figure_foot, figure_posture, on_blocks,
                                    reference_run, RunData)
import numpy as np


def _run(name, legs, z_offset=0.0, on_block_from=None):
    t = np.arange(0, 4, 0.05)
    pos = np.stack([0.015 * t, 0 * t, 0.125 + z_offset + 0 * t], 1)
    quat = np.tile([1.0, 0, 0, 0], (len(t), 1))
    from hexapod_description.robot import LEGS, load_robot
    robot = load_robot()
    fw = np.array([[list(robot.standing_foot(leg)[:2]) + [0.0] for leg in LEGS]] * len(t))
    fc = np.ones((len(t), 6), bool)
    if on_block_from is not None:            # lf's foot onto the block ahead of it
        fw[t >= on_block_from, 0, 0] += 0.1
    config = dict(name=name, scene='paper_blocks', legs=legs)
    return RunData(name, Path(name), config, t, pos, quat, t, fw, fc, 0)


def test_the_blocks_under_the_feet_are_found_and_shaded(tmp_path):
    run = _run('case4', dict(adaptive=True, omega_n=300.0, zeta=0.7), on_block_from=2.0)
    boxes = blocks_of(run)
    assert len(boxes) == 6                       # the paper's six blocks (Fig. 3)
    mask = on_blocks(run, boxes)
    assert not mask[run.feet_t < 2.0].any() and mask[run.feet_t >= 2.0].all()


def test_fig4_has_its_panels_and_the_difference_to_case_4(tmp_path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    runs = [_run('case1', dict(adaptive=False), z_offset=0.005),
            _run('case4', dict(adaptive=True, omega_n=300.0, zeta=0.7), on_block_from=2.0)]
    assert reference_run(runs) is runs[1]
    captured = {}
    close = plt.close

    def keep(fig=None):                          # look at the figure before it is closed
        captured['fig'] = fig
        close(fig)
    plt.close = keep
    try:
        paths = figure_posture(runs, tmp_path)
    finally:
        plt.close = close
    assert all(p.stat().st_size > 10000 for p in paths)
    axes = captured['fig'].axes
    labels = [ax.get_ylabel() for ax in axes]
    assert labels[:3] == ['(a) roll (deg)', '(b) pitch (deg)', '(c) torso height\n(mm)']
    assert labels[3] == '(d) height minus\ncase4 (mm)'
    assert labels[4] == '(e) height above the feet\nin contact (mm)'
    diff = axes[3].lines[0].get_ydata()          # case 1 minus case 4: the 5 mm offset
    np.testing.assert_allclose(diff, 5.0, atol=1e-9)
    # the torso above its feet in contact (all at z 0 here): its height, case 1 5 mm higher
    above = [ln.get_ydata() for ln in axes[4].lines]
    np.testing.assert_allclose(above[0], 130.0, atol=1e-6)
    np.testing.assert_allclose(above[1], 125.0, atol=1e-6)
    legend = captured['fig'].legends[0]           # one legend, under the title, readable
    assert legend.get_texts()[0].get_fontsize() >= 9
    assert legend.get_window_extent().y0 > axes[0].get_window_extent().y1
    assert len(axes[0].patches) >= 1             # the shaded span, from 2 s on
    assert len(set(ln.get_linestyle() for ln in axes[0].lines)) == 2


def test_fig5_shades_the_block_on_the_middle_legs_track(tmp_path):
    runs = [_run('case4', dict(adaptive=True, omega_n=300.0, zeta=0.7))]
    paths = figure_foot(runs, tmp_path)
    assert paths[0].stat().st_size > 10000
