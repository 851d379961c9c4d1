"""The share of a run's measured window on its terrain family's feature (no ROS): the feet in
contact over the feature's boxes (not over the ground, not over a platform it starts on)."""
import math

from hexapod_description.scenes import Box
from hexapod_studies.metrics import run_metrics
from hexapod_studies.terrain import Terrain, terrain_of
import numpy as np


def _run(features, over):
    """10 ticks, six feet in contact, `over` of them over x = 1 (on the box below)."""
    t = np.arange(10) * 0.05
    pos = np.zeros((10, 3))
    pos[:, 2] = 0.1
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (10, 1))
    feet = np.zeros((10, 6, 3))
    feet[:, :over, 0] = 1.0
    return run_metrics(t, pos, quat, feet, np.ones((10, 6), bool), features=features)


def test_the_share_counts_the_feet_over_the_feature():
    box = Terrain.of_boxes([Box('step', (1.0, 0.0, 0.01), (0.1, 0.1, 0.01))])
    assert math.isclose(_run(box, 2).feature_share, 2 / 6)
    assert _run(box, 0).feature_share == 0.0
    assert _run(Terrain.flat(), 6).feature_share == 0.0


def test_a_plateau_the_robot_starts_on_is_no_feature():
    config = dict(name='x', scene='slope:direction=1,difficulty=0.5')
    everything, feature = terrain_of(config), terrain_of(config, features=True)
    under = np.array([[0.0, 0.0]])          # the start: on the plateau
    assert everything.covers(under).all() and not feature.covers(under).any()
    on = terrain_of(dict(name='x', scene='slope:direction=1,difficulty=0.5,on=1'),
                    features=True)
    assert on.covers(under).all()           # started on the ramp itself
