"""The conformance suite's rate, by the driver's stamps (no ROS): a late listener does not
read as a slow driver; overrunning and skipping ticks do."""
import math

from hexapod_conformance.conformance import stamp_rate


def test_steady_ticks_read_their_rate_whenever_they_were_received():
    stamps = [100.0 + 0.05 * k for k in range(41)]
    assert all(math.isclose(r, 20.0, rel_tol=1e-9) for r in stamp_rate(stamps))


def test_ticks_that_overrun_read_slow():
    stamps = [0.09 * k for k in range(20)]          # a 90 ms tick of a 50 ms timer
    median, span = stamp_rate(stamps)
    assert math.isclose(median, 1 / 0.09) and math.isclose(span, 1 / 0.09)


def test_skipped_ticks_show_in_the_count_not_the_median():
    stamps = [0.05 * k for k in range(41) if k % 4 != 3]   # every fourth tick skipped
    median, count = stamp_rate(stamps)
    assert math.isclose(median, 20.0) and count < 0.8 * 20.0
    bursts = [0.05 * k for k in range(41) if (k // 3) % 2 == 0]   # three on, three off
    assert stamp_rate(bursts)[1] < 0.8 * 20.0


def test_too_few_or_repeated_stamps():
    assert stamp_rate([1.0, 1.05]) == (0.0, 0.0)
    assert stamp_rate([1.0, 1.0, 1.0]) == (math.inf, math.inf)
