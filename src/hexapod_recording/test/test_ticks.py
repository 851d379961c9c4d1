"""Tick bookkeeping of the lossless lockstep barrier (hexapod_recording.ticks), without ROS."""
from hexapod_recording.ticks import incomplete_ticks, parse_counts, TickLedger
import pytest

EXPECTED = {'/clock': 1, '/joint_commands': 6}


def test_a_tick_completes_with_its_last_expected_message():
    ledger = TickLedger(EXPECTED)
    assert ledger.add('/clock', 0) is None
    for _ in range(5):
        assert ledger.add('/joint_commands', 0) is None
    assert ledger.add('/diagnostics', 0) is None          # not a tick topic
    assert ledger.add('/joint_commands', 0) == 0
    assert ledger.complete == 1 and not ledger.pending()


def test_a_superseded_tick_is_closed_as_incomplete_with_what_it_lacks():
    ledger = TickLedger(EXPECTED)
    ledger.add('/clock', 0)
    ledger.add('/joint_commands', 0)
    ledger.add('/clock', 50)
    assert [p.missing for p in ledger.pending()] == [{'/joint_commands': 5},
                                                     {'/joint_commands': 6}]
    for _ in range(6):
        done = ledger.add('/joint_commands', 50)
    assert done == 50
    assert [(g.stamp, g.missing) for g in ledger.incomplete] == [(0, {'/joint_commands': 5})]
    # a late message of a closed tick can no longer complete it
    assert ledger.add('/joint_commands', 0) is None


def test_check_bag_names_each_incomplete_tick():
    msgs = [('/clock', 0), *[('/joint_commands', 0)] * 6, ('/clock', 50),
            *[('/joint_commands', 50)] * 4]
    gaps = incomplete_ticks(msgs, EXPECTED, [0, 50, 100])
    assert [(g.stamp, g.missing) for g in gaps] == [
        (50, {'/joint_commands': 2}), (100, {'/clock': 1, '/joint_commands': 6})]
    assert incomplete_ticks(msgs[:7], EXPECTED, [0]) == []


@pytest.mark.parametrize('entry', ['clock:1', '/clock', '/clock:0', '/clock:x', ':3'])
def test_malformed_counts_are_refused_by_name(entry):
    with pytest.raises(ValueError, match='topic:n'):
        parse_counts([entry])
