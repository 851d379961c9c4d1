"""The driver's bus (bus.py, through the vendor's SDK) against the emulator's servos, both
protocols, without ROS or a serial port: a port object hands each packet to the emulator
and its answers back, over a simulated robot that stands still (no MuJoCo: wire_rig.py)."""
import struct

import dynamixel_sdk as dxl
from hexapod_dynamixel import protocol1 as P1
from hexapod_dynamixel.units import load_servo_config
import pytest
from wire_rig import rig


@pytest.mark.parametrize('name, model', [('phantomx', None), ('phantomx', 'mx28'),
                                         ('', None)])
def test_a_tick_read_and_written_through_the_sdk(name, model):
    config, sim, emu, bus, servos = rig(name, model)
    assert all(bus.ping(s.dxl_id) == config.model.number for s in servos)
    read = bus.read()       # AX: a READ each; MX: one BULK_READ; X: one SYNC_READ
    assert read is not None and set(read) == {s.dxl_id for s in servos}
    step = 1.0 / config.model.ticks_per_rad
    for k, s in enumerate(servos):
        pos, vel, effort = s.model.decode(read[s.dxl_id][0])
        assert s.to_angle(pos) == pytest.approx(sim.data.qpos[k], abs=step)
        assert config.effort(s, effort) == pytest.approx(sim.data.actuator_force[k],
                                                         abs=0.01)
    goals = [(s.dxl_id, s.to_ticks(0.1 + s.offset)) for s in servos]
    assert bus.write_goals(goals)
    emu.apply()
    assert sim.set['lf_tc'] == pytest.approx(0.1, abs=step)
    assert bus.torque(False) == 0 and not any(sim.torque)


def test_ax_faults_are_the_status_error_bits():
    config, sim, emu, bus, servos = rig('phantomx', overload_id=servos_id('lm_ctr'))
    emu.apply()             # overload_after 0: at once
    read = bus.read()
    err = read[servos_id('lm_ctr')][1]
    assert err & P1.ERR_OVERLOAD and bus.hardware_error(5, err) == err
    assert P1.error_names(err) == ['overload']
    # a goal beyond the AX's 0-1023 is refused with the range bit
    result, err = bus.ph.write2ByteTxRx(bus.port, 1, config.model.goal_position, 2000)
    assert result == dxl.COMM_SUCCESS and err & P1.ERR_RANGE
    # a bad checksum is answered with the checksum bit
    pkt = bytearray(P1.build(1, P1.PING))
    pkt[-1] ^= 0x01
    bus.port.writePort(pkt)
    (status,) = P1.Parser().feed(bytes(bus.port.rx))
    assert status.inst & P1.ERR_CHECKSUM


def servos_id(joint):
    return load_servo_config('phantomx').servos[joint].dxl_id


def test_an_ax_answers_no_bulk_read():
    config, sim, emu, bus, servos = rig('phantomx')
    param = [6, 1, 36]
    bus.ph.bulkReadTx(bus.port, param, len(param))
    assert bus.port.rx == bytearray()       # the MX's instruction: an AX is silent
    bus.port.is_using = False               # (the SDK waits for the answers that never come)
    data, result, _ = bus.ph.readTxRx(bus.port, 1, 0, 2)
    assert struct.unpack('<H', bytes(data))[0] == 12        # AX-12A's model number
