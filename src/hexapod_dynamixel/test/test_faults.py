"""The driver's safety decisions (faults.py) without ROS or a bus: the health limits from
the e-Manual, each fault's reason and its first-reason-kept rule, the watchdog's torque."""
import math

from hexapod_dynamixel.faults import fault_names, HealthLimits, Safety
from hexapod_dynamixel.models import MODELS
from hexapod_dynamixel import protocol1 as P1
import pytest


def _safety(**kw):
    return Safety(HealthLimits.of(MODELS['ax12a']), kw.get('timeout', 0.5),
                  kw.get('failed', 5))


def test_the_limits_are_each_models_specified_range():
    ax, xm = HealthLimits.of(MODELS['ax12a']), HealthLimits.of(MODELS['xm430_w350'])
    assert (ax.min_voltage, ax.max_voltage, ax.max_temperature) == (9.0, 12.0, 70.0)
    assert (xm.min_voltage, xm.max_voltage, xm.max_temperature) == (10.0, 14.8, 80.0)
    assert HealthLimits.of(MODELS['mx28']).max_temperature == 80.0
    for m in MODELS.values():       # the servo's own alarm is wider than its spec
        assert m.alarm_voltage[0] <= m.voltage_range[0] < m.voltage_range[1] <= \
            m.alarm_voltage[1]


@pytest.mark.parametrize('bad', [dict(max_temperature=math.nan), dict(min_voltage=13.0),
                                 dict(min_voltage=-1.0), dict(max_voltage=math.inf),
                                 dict(max_temperature=0.0)])
def test_absurd_limits_are_refused(bad):
    with pytest.raises(ValueError, match='health limits'):
        HealthLimits(**{**dict(max_temperature=70.0, min_voltage=9.0, max_voltage=12.0),
                        **bad})


def test_violations_name_the_reading_and_the_limit():
    lim = HealthLimits(70.0, 9.0, 12.0)
    assert lim.violations(11.1, 45) == ''
    assert lim.violations(8.4, 45) == 'under-voltage: 8.4 V < 9 V'
    assert lim.violations(12.6, 45) == 'over-voltage: 12.6 V > 12 V'
    assert lim.violations(11.1, 70) == 'overheating: 70 C >= 70 C'


def test_a_health_fault_goes_safe_once_and_keeps_its_first_reason():
    s = _safety()
    assert s.health_reading('lf_ctr', 4, 11.5, 40) is None and not s.faulted
    why = s.health_reading('lf_ctr', 4, 8.5, 40)
    assert why == 'servo 4 (lf_ctr) under-voltage: 8.5 V < 9 V' and s.faulted == why
    assert s.health_reading('lf_fti', 6, 11.0, 75) is None        # already safe
    assert s.faulted == why and 'overheating' in s.health_faults['lf_fti']
    values = s.values()
    assert values['limit_min_voltage_v'] == '9' and values['limit_max_temperature_c'] == '70'
    assert values['limit_command_timeout_s'] == '0.5' and values['limit_max_failed_ticks'] == '5'
    assert values['health_fault_lf_ctr'].startswith('under-voltage')
    assert values['min_voltage_v'] == '8.5 (lf_ctr)' and values['max_temperature_c'] == \
        '75 (lf_fti)'


def test_failed_ticks_and_hardware_errors():
    s = _safety(failed=3)
    assert [s.bus_tick(False) for _ in range(2)] == [None, None]
    assert s.bus_tick(True) is None and s.failed_in_row == 0       # a good tick resets
    reasons = [s.bus_tick(False) for _ in range(3)]
    assert reasons[:2] == [None, None] and reasons[2] == '3 bus ticks in a row failed'
    t = _safety()
    names = fault_names(1.0, P1.ERR_OVERHEATING | P1.ERR_RANGE)
    assert names == 'overheating'            # the instruction bits are not faults
    assert t.hardware_error('lm_ctr', 16, names) == 'servo 16 (lm_ctr) reports overheating'
    assert t.hardware_error('lm_ctr', 16, names) is None            # reported once
    assert t.values()['hardware_error_lm_ctr'] == 'overheating'


def test_the_watchdog_switches_the_torque_off_and_back_on():
    s = _safety(timeout=0.5)
    assert s.watchdog(None, True) is None               # no command yet: as it is
    assert s.watchdog(0.2, True) is None
    assert s.watchdog(0.6, True) is False               # a dead commander: off
    assert s.watchdog(0.6, False) is None
    assert s.watchdog(0.1, False) is True               # commands again: on
    s.health_reading('rr_fti', 11, 11.0, 90)
    assert s.watchdog(0.1, False) is None               # faulted: stays off
