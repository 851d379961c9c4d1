"""Wire formats without hardware: Dynamixel 2.0 packets against the official SDK's own CRC
and packet builder, the sensor-board frames, and the unit conversions."""
import random
import struct

import dynamixel_sdk as dxl
from hexapod_dynamixel import protocol as P
from hexapod_dynamixel.sensor_board import frame, FrameParser, REQUEST, Sample, SAMPLE
from hexapod_dynamixel.units import load_servo_config, ServoMap
import numpy as np
import pytest


def test_crc_equals_the_sdk():
    ph = dxl.PacketHandler(2.0)
    rng = random.Random(1)
    for n in (1, 7, 64, 300):
        data = bytes(rng.randrange(256) for _ in range(n))
        assert P.crc16(data) == ph.updateCRC(0, list(data), len(data))


def test_packets_round_trip_with_byte_stuffing():
    params = bytes([0xFF, 0xFF, 0xFD, 0x01, 0x02])
    pkt = P.build(7, P.WRITE, params)
    assert b'\xff\xff\xfd\xfd' in pkt[7:]
    (got,) = P.Parser().feed(b'\x00\x13' + pkt)
    assert (got.dxl_id, got.inst, got.params) == (7, P.WRITE, params)


def test_parser_drops_a_bad_crc_and_keeps_going():
    good, bad = P.status(3, 0, b'\x01'), bytearray(P.status(4, 0, b'\x02'))
    bad[-1] ^= 0xFF
    parser = P.Parser()
    pkts = parser.feed(bytes(bad) + good)
    assert [p.dxl_id for p in pkts] == [3] and parser.dropped == 1


def test_sync_write_as_the_sdk_builds_it():
    # what GroupSyncWrite sends, parsed by the emulator's parser
    ph = dxl.PacketHandler(2.0)

    class Port:
        is_using = False
        sent = b''

        def clearPort(self):
            pass

        def writePort(self, packet):
            Port.sent += bytes(packet)
            return len(packet)
    port = Port()
    param = [1, *struct.pack('<i', 1000), 2, *struct.pack('<i', 3000)]
    ph.syncWriteTxOnly(port, P.GOAL_POSITION, 4, param, len(param))
    (pkt,) = P.Parser().feed(Port.sent)
    addr, n, items = P.parse_sync(pkt.params, write=True)
    assert (pkt.dxl_id, addr, n) == (P.BROADCAST_ID, P.GOAL_POSITION, 4)
    assert [(i, struct.unpack('<i', d)[0]) for i, d in items] == [(1, 1000), (2, 3000)]


def test_sensor_frames_round_trip_and_reject_corruption():
    s = Sample(123, 3, np.arange(18.0).reshape(6, 3), -np.arange(18.0).reshape(6, 3),
               np.array([1.0, 0, 0, 0]), np.array([0.1, 0.2, 0.3]), np.array([0, 0, 9.81]),
               np.array([0, 0, 0.12, 1, 0, 0, 0]))
    f = frame(SAMPLE, 9, s.encode())
    parser = FrameParser()
    (got,) = parser.feed(b'\x11' + frame(REQUEST, 8)[:3] + f)[-1:]
    d = Sample.decode(got.payload)
    np.testing.assert_allclose(d.force, s.force)
    np.testing.assert_allclose(d.pose, s.pose, atol=1e-6)
    broken = bytearray(f)
    broken[10] ^= 0x55
    assert parser.feed(bytes(broken)) == [] and parser.dropped >= 1


def test_units_and_servo_map():
    s = ServoMap('lf_fti', 3, -1, -1.5708)
    for a in (-2.5, -1.5708, 0.3):
        assert s.to_angle(s.to_ticks(a)) == pytest.approx(a, abs=2 * np.pi / 4096)
    assert s.to_ticks(100.0) in (0, 4095)          # never outside the servo's range
    cfg = load_servo_config({'joints': {'a': {'id': 1}, 'b': {'id': 2, 'direction': -1}}})
    assert cfg.servos['b'].direction == -1
    with pytest.raises(ValueError):
        load_servo_config({'joints': {'a': {'id': 1}, 'b': {'id': 1}}})
