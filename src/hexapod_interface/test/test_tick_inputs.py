"""The per-tick input assembly (tick_inputs.TickInputs), without ROS."""
from hexapod_interface.tick_inputs import TickInputs


def test_a_tick_is_complete_with_its_three_inputs_in_any_order():
    t = TickInputs()
    assert t.add(100, 'wrench', 'w', 0.0) is None
    assert t.add(100, 'joints', 'q', 0.1) is None
    assert t.add(100, 'target', 'x', 0.2) == {'wrench': 'w', 'joints': 'q', 'target': 'x'}
    assert t.overdue(99.0, 0.25) == []          # it is no longer held


def test_an_incomplete_tick_is_overdue_timeout_after_its_first_input():
    t = TickInputs()
    t.add(100, 'target', 'x', 10.0)
    t.add(100, 'joints', 'q', 10.2)
    assert t.overdue(10.24, 0.25) == []
    (ns, slot), = t.overdue(10.25, 0.25)
    assert ns == 100 and t.missing(slot) == ['wrench']
    assert t.overdue(20.0, 0.25) == []          # handed out once


def test_answering_a_tick_supersedes_older_ones_and_ignores_its_late_inputs():
    t = TickInputs()
    t.add(100, 'target', 'x', 0.0)
    t.add(200, 'target', 'x', 0.0)
    t.add(200, 'wrench', 'w', 0.0)
    assert t.add(200, 'joints', 'q', 0.0) is not None
    t.answer(200)
    assert t.overdue(99.0, 0.25) == []          # 100 was superseded
    assert t.add(100, 'wrench', 'w', 1.0) is None and t.add(200, 'target', 'x', 1.0) is None
    assert t.overdue(99.0, 0.25) == []          # late inputs of answered ticks: ignored
    assert t.add(300, 'target', 'x', 1.0) is None and t.answered == 200


def test_overdue_ticks_come_oldest_first():
    t = TickInputs()
    for ns in (300, 100, 200):
        t.add(ns, 'target', 'x', 0.0)
    assert [ns for ns, _ in t.overdue(1.0, 0.25)] == [100, 200, 300]
