"""The LX-16A driver's bus (hexapod_lx16a.bus) and its bring-up scan wired to the emulator's
servos (lx16a.Lx16aBus) without a serial port: each write handed to the emulator, its answers
read back from a pipe, over a simulated robot whose joints a test sets (wire_rig.Sim, no
MuJoCo); no wire time (--baud 0)."""
import math
import os
from types import SimpleNamespace

from hexapod_description.robot import JOINT_NAMES, load_robot
from hexapod_dynamixel.units import joint_limits
from hexapod_dynamixel_emulator.lx16a import _parser, Lx16aBus
from hexapod_lx16a import protocol as P
from hexapod_lx16a.bringup import scan
from hexapod_lx16a.bus import Bus
from hexapod_lx16a.config import load_config
import pytest
from wire_rig import Sim


class PipePort:
    """A pyserial-like port whose other end is the emulator's bus."""

    def __init__(self, emu) -> None:
        self.emu, self.rx = emu, bytearray()
        self.r, self.w = os.pipe()
        os.set_blocking(self.r, False)

    def write(self, data):
        self.emu.handle(self.w, bytes(data))
        try:
            self.rx += os.read(self.r, 65536)
        except BlockingIOError:
            pass

    @property
    def in_waiting(self):
        return len(self.rx)

    def read(self, n):
        out = bytes(self.rx[:n])
        del self.rx[:n]
        return out

    def reset_input_buffer(self):
        self.rx.clear()


def rig(q=None, **options):
    """(driver's bus, emulator's bus, sim, config) at the joints `q` (default: 0.3 rad off
    every servo's centre), the emulator's options at their defaults but `options`."""
    cfg = load_config()
    if q is None:
        q = [s.offset + 0.3 for s in cfg.ordered()]
    args = vars(_parser().parse_args(['--servo-link', 'x', '--baud', '0']))
    assert not set(options) - set(args), options
    sim = Sim(q, [0.0] * len(JOINT_NAMES))
    emu = Lx16aBus(cfg, sim, SimpleNamespace(**{**args, **options}))
    return Bus(PipePort(emu), timeout=0.001), emu, sim, cfg


def test_positions_read_are_the_simulated_joints():
    bus, _, sim, cfg = rig()
    read = bus.positions([s.servo_id for s in cfg.ordered()])
    for s, q in zip(cfg.ordered(), sim.data.qpos):
        assert s.to_angle(read[s.servo_id]) == pytest.approx(q, abs=0.5 / 238.7)


@pytest.mark.parametrize('echo', [False, True])
def test_health_reads_carry_the_units(echo):
    bus, _, _, cfg = rig(echo=echo, voltage=7.9, temperature=[(3, 61.0)])
    assert bus.health(3, P.VIN_READ) == pytest.approx(7.9)
    assert bus.health(3, P.TEMP_READ) == 61.0
    assert bus.read_errors == 0


def test_a_move_ramps_over_its_time_and_an_unload_frees_the_joint():
    bus, emu, sim, cfg = rig()
    s = cfg.servos['lm_ctr']
    j = JOINT_NAMES.index('lm_ctr')
    bus.move([(s.servo_id, 800)], time_ms=0)
    emu.apply()
    assert sim.set['lm_ctr'] == pytest.approx(s.to_angle(800))
    bus.load([s.servo_id], False)
    assert sim.torque[j] is False
    bus.move([(s.servo_id, 700)], time_ms=0)     # a move loads the servo (docstring)
    assert sim.torque[j] is True


def test_a_corrupted_answer_is_retried_and_a_missing_servo_is_none():
    bus, _, _, cfg = rig(corrupt_every=2, missing_id=[5])
    read = bus.positions([1, 2, 5])
    assert read[1] is not None and read[2] is not None and read[5] is None
    assert bus.parser.checksum_errors >= 1


def test_the_scan_names_a_missing_a_reversed_and_a_hot_servo():
    q = [load_config().servos[j].offset + 0.3 for j in JOINT_NAMES]
    q[JOINT_NAMES.index('lr_fti')] = 0.0    # 90 deg from its centre: reversed, -180 deg
    bus, _, _, cfg = rig(q, missing_id=[4], reverse_id=[9], temperature=[(12, 90.0)])
    limits = joint_limits(load_robot(cfg.robot or None))
    lines, problems = scan(bus, cfg, limits)
    assert len(lines) == 19
    text = '\n'.join(problems)
    assert 'lm_tc (id 4) not answering' in text
    assert 'lr_fti at -180.0 deg, outside its limits' in text   # id 9 turned the other way
    assert 'rf_fti at 90 C' in text
    assert len(problems) == 3, text


def test_a_healthy_robot_scans_clean_and_its_angles_are_the_joints():
    q = [0.1 if j.endswith('_tc') else -0.2 if j.endswith('_ctr') else -1.0
         for j in JOINT_NAMES]
    bus, _, _, cfg = rig(q)
    lines, problems = scan(bus, cfg, joint_limits(load_robot(cfg.robot or None)))
    assert problems == []
    assert lines[3].split()[:2] == ['lf_fti', '3']
    assert float(lines[3].split()[3]) == pytest.approx(math.degrees(-1.0), abs=0.25)


def test_one_servo_alone_is_found_and_renumbered_by_broadcast():
    others = [s.servo_id for s in load_config().ordered() if s.servo_id != 7]
    bus, emu, _, _ = rig(missing_id=others)
    assert bus.read(P.BROADCAST_ID, P.ID_READ) == 7
    bus.set_id(P.BROADCAST_ID, 30)
    assert bus.read(P.BROADCAST_ID, P.ID_READ) == 30
    assert bus.read(30, P.POS_READ) is not None and bus.read(7, P.POS_READ) is None


def test_a_timed_move_ramps_from_the_last_goal_to_the_new_one():
    bus, emu, _, cfg = rig()
    i = cfg.servos['rf_tc'].servo_id
    start = emu.goal(i, 0.0)
    bus.move([(i, 900)], time_ms=200)
    a, b, t0, duration = emu.ramp[i]
    assert (a, b, duration) == (start, 900, 0.2)
    assert emu.goal(i, t0 + 0.05) == pytest.approx(start + (900 - start) / 4)
    assert emu.goal(i, t0 + 0.3) == 900
