"""The LX-16A protocol (hexapod_lx16a.protocol): packets, checksums, the parser fed in any
pieces; and the bus (bus.py) against a servo made of the same module's answers."""
import struct

from hexapod_lx16a import protocol as P
from hexapod_lx16a.bus import Bus
import pytest


def test_a_position_read_is_the_documented_bytes():
    # 0x55 0x55 ID=1 LEN=3 CMD=28, checksum ~(1 + 3 + 28) & 0xFF = 0xDF
    assert P.read_request(1, P.POS_READ) == bytes([0x55, 0x55, 1, 3, 28, 0xDF])


def test_a_move_carries_position_and_time_little_endian():
    pkt = P.move_time_write(5, 1000, 300)
    assert pkt[:5] == bytes([0x55, 0x55, 5, 7, P.MOVE_TIME_WRITE])
    assert struct.unpack('<HH', pkt[5:9]) == (1000, 300)
    assert pkt[9] == ~(5 + 7 + 1 + sum(pkt[5:9])) & 0xFF
    assert len(pkt) == pkt[3] + 3


@pytest.mark.parametrize('call', [lambda: P.move_time_write(1, 1001),
                                  lambda: P.move_time_write(1, -1),
                                  lambda: P.move_time_write(1, 500, 30001),
                                  lambda: P.encode(255, 1),
                                  lambda: P.read_request(P.BROADCAST_ID, P.POS_READ),
                                  lambda: P.id_write(1, 254),
                                  lambda: P.read_request(1, P.MOVE_TIME_WRITE)])
def test_out_of_range_packets_are_refused(call):
    with pytest.raises(ValueError):
        call()


@pytest.mark.parametrize('cmd,value', [(P.POS_READ, -12), (P.POS_READ, 1000),
                                       (P.VIN_READ, 7400), (P.TEMP_READ, 41),
                                       (P.ID_READ, 17), (P.ANGLE_OFFSET_READ, -125)])
def test_an_answer_decodes_to_its_value(cmd, value):
    pkt = P.answer(9, cmd, value)
    assert len(pkt) == P.answer_length(cmd)
    (got,) = P.Parser().feed(pkt)
    assert (got.servo_id, got.cmd, got.value()) == (9, cmd, value)


def test_a_request_is_not_an_answer():
    (echo,) = P.Parser().feed(P.read_request(3, P.POS_READ))
    assert echo.value() is None


def stream():
    return (P.answer(1, P.POS_READ, 250) + b'\x00\x55\x13' + P.move_time_write(2, 10, 0) +
            P.answer(3, P.VIN_READ, 7012) + P.load_or_unload(254, False))


def test_the_parser_fed_byte_by_byte_finds_what_a_whole_feed_finds():
    whole = P.Parser().feed(stream())
    parser, pieces = P.Parser(), []
    for b in stream():
        pieces += parser.feed(bytes([b]))
    assert pieces == whole
    assert [(p.servo_id, p.cmd) for p in whole] == [
        (1, P.POS_READ), (2, P.MOVE_TIME_WRITE), (3, P.VIN_READ), (254, P.LOAD_OR_UNLOAD_WRITE)]
    assert parser.checksum_errors == 0


def test_a_bad_checksum_is_dropped_and_counted_and_the_next_packet_found():
    bad = bytearray(P.answer(1, P.POS_READ, 250))
    bad[-1] ^= 0x01
    parser = P.Parser()
    got = []
    for b in bytes(bad) + P.answer(2, P.POS_READ, 300):
        got += parser.feed(bytes([b]))
    assert [(p.servo_id, p.value()) for p in got] == [(2, 300)]
    assert parser.checksum_errors == 1


def test_a_corrupted_length_does_not_hold_the_next_packet():
    bad = bytearray(P.answer(1, P.POS_READ, 250))
    bad[3] = 0xF0           # a LEN no packet of the protocol has
    parser = P.Parser()
    got = parser.feed(bytes(bad) + P.answer(2, P.TEMP_READ, 40))
    assert [(p.servo_id, p.value()) for p in got] == [(2, 40)]
    assert parser.framing_errors == 1


def test_a_header_inside_data_does_not_lose_the_packet():
    # id 0x55 makes three 0x55 in a row: the parser must start at the right pair
    pkt = P.answer(0x55, P.POS_READ, 0x5555)
    (got,) = P.Parser().feed(b'\x55' + pkt)
    assert (got.servo_id, got.value()) == (0x55, 0x5555)


def test_wire_time_is_ten_bits_a_byte():
    assert P.wire_seconds(14) == pytest.approx(14 * 10 / 115200)


class FakeServos:
    """A serial port with servos behind it (their answers: protocol.answer), optionally a
    one-wire echo, and servos that spoil or swallow answers."""

    def __init__(self, positions, echo=False, corrupt=(), silent=()):
        self.positions, self.echo = dict(positions), echo
        self.corrupt, self.silent = set(corrupt), set(silent)
        self.rx, self.parser, self.written = bytearray(), P.Parser(), []

    def write(self, data):
        if self.echo:
            self.rx += data
        for pkt in self.parser.feed(data):
            self.written.append(pkt)
            if pkt.cmd == P.POS_READ and pkt.servo_id in self.positions and \
                    pkt.servo_id not in self.silent:
                out = bytearray(P.answer(pkt.servo_id, P.POS_READ,
                                         self.positions[pkt.servo_id]))
                if pkt.servo_id in self.corrupt:
                    out[-1] ^= 0xFF
                    self.corrupt.discard(pkt.servo_id)      # once
                self.rx += out

    @property
    def in_waiting(self):
        return len(self.rx)

    def read(self, n):
        out = bytes(self.rx[:n])
        del self.rx[:n]
        return out

    def reset_input_buffer(self):
        self.rx.clear()


@pytest.mark.parametrize('echo', [False, True])
def test_the_bus_reads_every_servo_through_an_echo(echo):
    port = FakeServos({1: 100, 2: 900, 3: -5}, echo=echo)
    bus = Bus(port, timeout=0.005)
    assert bus.positions([1, 2, 3]) == {1: 100, 2: 900, 3: -5}
    assert bus.read_errors == 0
    assert bus.bytes == 3 * (6 + 8)


def test_a_spoiled_answer_is_retried_and_a_silent_servo_reported():
    port = FakeServos({1: 100, 2: 900}, corrupt=[1], silent=[2])
    bus = Bus(port, timeout=0.005)
    assert bus.positions([1, 2]) == {1: 100, 2: None}
    assert bus.read_errors == 3       # 1 once, 2 twice (read and retry)
    assert bus.parser.checksum_errors == 1


def test_goals_and_torque_go_out_as_one_write_each():
    port = FakeServos({})
    bus = Bus(port)
    bus.move([(1, 10), (2, 990)], 50)
    bus.load([1, 2], False)
    assert [(p.servo_id, p.cmd, p.params) for p in port.written] == [
        (1, P.MOVE_TIME_WRITE, struct.pack('<HH', 10, 50)),
        (2, P.MOVE_TIME_WRITE, struct.pack('<HH', 990, 50)),
        (1, P.LOAD_OR_UNLOAD_WRITE, b'\x00'), (2, P.LOAD_OR_UNLOAD_WRITE, b'\x00')]


def test_a_tick_of_18_servos_is_446_bytes_and_its_budget_sets_the_rate():
    from hexapod_lx16a.bus import DEFAULT_RATE, tick_budget, tick_bytes
    assert tick_bytes(18) == 18 * (6 + 8) + 18 * 10 + 14 == 446
    assert P.wire_seconds(446) == pytest.approx(0.0387, abs=1e-4)
    # 20 Hz leaves under 1 ms per read's round trip (a USB adapter's) and the host's 5 ms
    assert tick_budget(20.0, 18) - 0.005 / 19 < 0.001 < tick_budget(DEFAULT_RATE, 18) - \
        0.005 / 19
    with pytest.raises(ValueError):
        tick_budget(0.0, 18)
