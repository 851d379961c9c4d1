"""The driver's side of the bus (bus.py, through the vendor's SDK) wired to the emulator's
servos (emulator.ServoBus) without a serial port: a port object hands each packet to the
emulator and its answers back, over a simulated robot whose joints a test sets (no MuJoCo).
Shared by the wire tests of this package."""
import os
from types import SimpleNamespace

import dynamixel_sdk as dxl
from hexapod_description.robot import JOINT_NAMES
from hexapod_dynamixel.bus import ServoBus as DriverBus
from hexapod_dynamixel.units import load_servo_config
from hexapod_dynamixel_emulator.emulator import _parser, ServoBus
import numpy as np


def emulator_args(**faults) -> SimpleNamespace:
    """The emulator's options at their command-line defaults, `faults` changed."""
    args = vars(_parser().parse_args(['--servo-link', 'x', '--sensor-link', 'y']))
    unknown = set(faults) - set(args)
    assert not unknown, f'not emulator options: {unknown}'
    return SimpleNamespace(**{**args, **faults})


class Sim:
    """What the emulator reads and sets of the simulation: joints at `q`, efforts `tau`."""

    def __init__(self, q, tau) -> None:
        n = len(JOINT_NAMES)
        self.data = SimpleNamespace(qpos=np.array(q, float), qvel=np.zeros(n),
                                    actuator_force=np.array(tau, float))
        self._qadr = self._vadr = self._act = list(range(n))
        self.targets = np.array(q, float)
        self.torque = [True] * n
        self.set = {}

    def set_torque(self, j, on):
        self.torque[j] = on

    def set_targets(self, targets):
        self.set = dict(targets)


class Port:
    """A serial port whose other end is the emulator's bus."""

    def __init__(self, bus) -> None:
        self.bus, self.is_using, self.rx = bus, False, bytearray()
        self.r, self.w = os.pipe()
        os.set_blocking(self.r, False)

    def clearPort(self):
        self.rx.clear()

    def writePort(self, packet):
        self.bus.handle(self.w, bytes(packet))
        try:
            self.rx += os.read(self.r, 65536)
        except BlockingIOError:
            pass
        return len(packet)

    def readPort(self, n):
        out = bytes(self.rx[:n])
        del self.rx[:n]
        return list(out)

    def getBytesAvailable(self):
        return len(self.rx)

    def setPacketTimeout(self, n):
        pass

    def setPacketTimeoutMillis(self, ms):
        pass

    def isPacketTimeout(self):
        return True


def rig(config_name, model=None, **faults):
    config = load_servo_config(config_name)
    if model is not None:      # the same robot on other servos of the protocol
        data = dict(protocol=1.0, model=model, stall_torque=2.5, joints={
            s.joint: dict(id=s.dxl_id, direction=s.direction, offset=s.offset)
            for s in config.servos.values()})
        config = load_servo_config(data)
    n = len(JOINT_NAMES)
    q = np.linspace(-0.3, 0.3, n) + np.array([s.offset for s in
                                              (config.servos[j] for j in JOINT_NAMES)])
    sim = Sim(q, np.linspace(-0.6, 0.6, n))
    emu = ServoBus(config, sim, emulator_args(**faults))
    port = Port(emu)
    servos = [config.servos[j] for j in JOINT_NAMES]
    bus = DriverBus(dxl, port, config.protocol, config.model, [s.dxl_id for s in servos])
    return config, sim, emu, bus, servos
