"""Protocol 1.0 and the AX/MX control tables without hardware: the emulator's packets against
the official SDK's own builder and parser, the units, the servo configs and capabilities."""
import math
import struct

import dynamixel_sdk as dxl
from hexapod_description.robot import JOINT_NAMES
from hexapod_dynamixel import protocol1 as P1
from hexapod_dynamixel.capabilities import Capabilities, parse_announcement
from hexapod_dynamixel.capabilities import parse_capabilities
from hexapod_dynamixel.models import MODELS, signed10, unsigned10
from hexapod_dynamixel.units import load_servo_config, ServoMap
import pytest


class Port:
    """What the SDK needs of a port: writes are kept, reads come from `rx`."""

    def __init__(self, rx: bytes = b'') -> None:
        self.sent, self.rx, self.is_using = b'', bytearray(rx), False

    def clearPort(self):
        pass

    def writePort(self, packet):
        self.sent += bytes(packet)
        return len(packet)

    def readPort(self, n):
        out = bytes(self.rx[:n])
        del self.rx[:n]
        return list(out)

    def setPacketTimeout(self, n):
        pass

    def isPacketTimeout(self):
        return True

    def getBytesAvailable(self):
        return len(self.rx)


def test_instruction_packets_as_the_sdk_builds_them():
    ph = dxl.PacketHandler(1.0)
    port = Port()
    ph.write2ByteTxOnly(port, 7, 30, 0x1FF)
    param = [1, *struct.pack('<H', 100), 2, *struct.pack('<H', 1000)]
    ph.syncWriteTxOnly(port, 30, 2, param, len(param))
    ph.bulkReadTx(port, [6, 1, 36, 6, 2, 36], 6)
    write, sync, bulk = P1.Parser().feed(port.sent)
    assert (write.dxl_id, write.inst, write.params) == (7, P1.WRITE, bytes([30, 0xFF, 1]))
    addr, n, items = P1.parse_sync_write(sync.params)
    assert (sync.dxl_id, addr, n) == (P1.BROADCAST_ID, 30, 2)
    assert [(i, struct.unpack('<H', d)[0]) for i, d in items] == [(1, 100), (2, 1000)]
    assert P1.parse_bulk_read(bulk.params) == [(1, 36, 6), (2, 36, 6)]


def test_status_packets_read_by_the_sdk():
    ph = dxl.PacketHandler(1.0)
    data = struct.pack('<HHH', 512, unsigned10(-30), unsigned10(200))
    port = Port(P1.status(4, P1.ERR_OVERLOAD, data))
    got, result, err = ph.readRx(port, 4, 6)
    assert result == dxl.COMM_SUCCESS and err == P1.ERR_OVERLOAD and bytes(got) == data
    bad = bytearray(P1.status(4, 0, data))
    bad[-1] ^= 0xFF
    assert ph.readRx(Port(bytes(bad)), 4, 6)[1] == dxl.COMM_RX_CORRUPT


def test_servo_parser_hands_on_a_bad_checksum_and_the_parser_drops_it():
    good = P1.build(3, P1.PING)
    bad = bytearray(P1.build(4, P1.PING))
    bad[-1] ^= 0x55
    assert [p.dxl_id for p in P1.Parser().feed(bytes(bad) + good)] == [3]
    servo = P1.ServoParser()
    pkts = servo.feed(bytes(bad) + good)
    assert [(p.dxl_id, p.checksum_ok) for p in pkts] == [(4, False), (3, True)]
    assert servo.dropped == 1


def test_ax12a_units_ten_bits_over_300_degrees():
    ax = MODELS['ax12a']
    s = ServoMap('lf_ctr', 2, -1, 0.1, ax)
    assert s.to_ticks(0.1) == 512
    assert s.to_ticks(10.0) == 0 and s.to_ticks(-10.0) == 1023     # the servo's range
    step = math.radians(300) / 1024
    for a in (-2.0, 0.1, 1.3):
        assert s.to_angle(s.to_ticks(a)) == pytest.approx(a, abs=step)
    assert signed10(0x400 | 100) == -100 and signed10(100) == 100
    assert signed10(unsigned10(-5000)) == -1023          # saturated, the sign kept
    pos, speed, load = ax.decode(ax.encode(700, -12, 345))
    assert (pos, speed, load) == (700, -12, 345)


def test_packaged_phantomx_servo_config():
    c = load_servo_config('phantomx')
    assert (c.protocol, c.model.name, c.robot) == (1.0, 'ax12a', 'phantomx')
    assert c.baudrate == 1_000_000
    assert set(c.servos) == set(JOINT_NAMES) and len({s.dxl_id for s in c.servos.values()}) == 18
    assert c.capabilities.foot_force == 'none' and not c.capabilities.imu
    s = c.servos['lm_ctr']
    assert c.effort(s, 1023) == pytest.approx(s.direction * 1.5)     # 100 % of stall torque
    assert c.effort(s, c.effort_units(s, 0.4)) == pytest.approx(0.4, abs=1.5 / 1023)
    x = load_servo_config('')       # the packaged X-series one
    assert (x.protocol, x.model.name) == (2.0, 'xm430_w350')
    assert x.capabilities.foot_force == 'measured'


@pytest.mark.parametrize('change, key', [
    (dict(model='ax99'), 'model'), (dict(protocol=2.0), 'protocol'),
    (dict(protocol=3), 'protocol'), (dict(stall_torque=0), 'stall_torque'),
    (dict(capabilities=dict(imu='yes')), 'capabilities.imu'),
    (dict(capabilities=dict(foot_force='load cells')), 'capabilities.foot_force'),
    (dict(capabilities=dict(lidar=True)), 'unknown keys')])
def test_bad_servo_configs_name_the_key(change, key):
    data = dict(protocol=1.0, model='ax12a', stall_torque=1.5,
                joints={'lf_tc': dict(id=1)})
    data.update(change)
    with pytest.raises(ValueError, match=key):
        load_servo_config(data)


def test_capabilities_announced_and_checked():
    caps = parse_capabilities(dict(foot_force='none', imu=False))
    text = caps.to_yaml(robot='phantomx', driver='dynamixel_driver')
    got = parse_announcement(text)
    assert got['robot'] == 'phantomx' and got['imu'] is False and got['effort'] == 'measured'
    needs = dict(foot_force='legs.adaptive', imu='posture.posture_control')
    assert caps.missing(needs) == ['foot_force (legs.adaptive)',
                                   'imu (posture.posture_control)']
    assert Capabilities().missing(needs) == []
    with pytest.raises(ValueError, match='lidar'):
        caps.missing(dict(lidar='x'))


def test_a_late_status_answering_the_model_read_is_no_answer_not_a_crash():
    """dynamixel-sdk's Protocol 1.0 ping READs the model number after the ping's status; an
    earlier exchange's late status (no parameters) in its place made the SDK index an empty
    list: ServoBus.ping says "no answer" and a retry (its input cleared) asks again."""
    from hexapod_dynamixel.bus import ServoBus
    from hexapod_dynamixel.models import model
    late = P1.status(2) + P1.status(2)              # the ping's status, then a stale one
    bus = ServoBus(dxl, Port(late), 1.0, model('ax12a'), [2])
    with pytest.raises(IndexError):                 # the SDK alone
        dxl.PacketHandler(1.0).ping(Port(late), 2)
    assert bus.ping(2) is None
    bus.port = Port(P1.status(2) + P1.status(2, params=struct.pack('<H', 12)))
    assert bus.ping(2) == 12                        # a whole answer: the AX-12A's number
