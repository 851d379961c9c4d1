"""case4_climbing (the reflexes, a raised torso, stride adaptation: docs/posture.md) on the
fast path, where the raised torso first met its legs' reach."""
from hexapod_experiment.experiment import load_experiment, parse_experiment
from hexapod_experiment.experiment import resolve_experiment
from hexapod_studies.fast import FastRun


def test_the_climbing_walk_holds_where_a_foot_reaches_into_a_pit():
    """case4_climbing on stepping stones (0.75, seed 1): at 5 s a stance foot's target left
    what the leg takes (0.34 m from its mount) while the height loop raised the torso over a
    foot in a gap, and the walk ended; held, and kept at the edge, it goes on."""
    d = load_experiment(resolve_experiment('case4_climbing')).to_dict()
    d.update(seed=1, duration=7.0, scene='stones:difficulty=0.75')
    run = FastRun(parse_experiment(d), every_state=False)
    run.run()
    assert run.planner.body.reach_holds > 0
    assert run.planner.body.adaptation.touchdowns > 10
