"""A touchdown's detection latency from the physics steps' ground truth (/sim/foot_loads, no
ROS): a foot sensor's detection the tick after the crossing, an estimate's some ticks later,
and a detection with the foot in the air none."""
import math

from hexapod_msgs.msg import FootLoads
from hexapod_studies.report import touchdown_detections
import pytest

NAN = float('nan')


def _loads(rows, threshold=1.0):
    """rows: per tick (ns), leg 0's (crossing time s or NaN, peak load N)."""
    out = []
    for ns, (crossing, peak) in rows:
        m = FootLoads(threshold=threshold, crossing_time=[crossing] + [NAN] * 5,
                      peak_load=[peak] + [0.0] * 5)
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        out.append((ns, m))
    return out


PERIOD = 50_000_000
# leg 0 lands at 0.112 s (in the period ending at tick 3) and stays loaded
ROWS = [(0, (NAN, 0.0)), (PERIOD, (NAN, 0.0)), (2 * PERIOD, (NAN, 0.0)),
        (3 * PERIOD, (0.112, 2.5)), (4 * PERIOD, (NAN, 4.0)), (5 * PERIOD, (NAN, 4.5))]


@pytest.mark.parametrize('tick,latency', [(3, 0.150 - 0.112), (5, 0.250 - 0.112)])
def test_the_latency_runs_from_the_crossing_however_late_the_detection(tick, latency):
    (got, peak), = touchdown_detections([(tick * PERIOD, 0)], _loads(ROWS))
    assert math.isclose(got, latency, abs_tol=1e-12) and peak == 2.5


def test_a_detection_in_the_air_has_no_latency():
    rows = ROWS[:3] + [(3 * PERIOD, (NAN, 0.2))]       # never above the threshold
    assert touchdown_detections([(3 * PERIOD, 0)], _loads(rows)) == []
    assert touchdown_detections([(3 * PERIOD, 1)], _loads(ROWS)) == []   # another leg
    assert touchdown_detections([(9 * PERIOD, 0)], _loads(ROWS)) == []   # no such tick
