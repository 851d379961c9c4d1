"""One leg's low-level controller (Sect. 3, Fig. 2): the planner's nominal foot position,
the reactive contact behaviour, the impedance model of eq. (6) and the IK of eqs. (1)-(4).
No ROS: the node feeds it one tick at a time.

Reactive offset. The commanded foot is p = p_nom + o + (0, 0, z), with o the reactive offset
and z the impedance offset. After an early touchdown the foot holds the touchdown point (its
measured position, FK of the joint states, on the tick the load crossed the threshold) and
moves with the stance feet (the planner's stance velocity), so it does not slide; o is then
whatever separates it from the nominal swing. A planned stance keeps the offset it starts
with (the foot stays at the height where it touched, e.g. on a block); a swing blends the
offset it lifts off with back to zero (smoothstep), so the next foothold is nominal again.

Impedance. In executed stance with the foot loaded, eq. (6) is driven by F_z, the z component
of the force the foot applies on the ground (the opposite of the measured load N), so that
z -> -F_z / K = N / K: the virtual spring gives way upwards under load. Otherwise F_z = 0 and
z relaxes to 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional

from hexapod_description.kinematics import LegKinematics, TARGET_REACH_MARGIN
import numpy as np

from .contact import ContactParams, ContactStateMachine, STANCE, SWING
from .elevator import ElevatorParams, ElevatorReflex
from .impedance import ImpedanceFilter

NORMAL_AXES = ('tibia', 'base_z')


@dataclass(frozen=True)
class LegParams:
    adaptive: bool = True
    omega_n: float = 300.0           # rad/s, Table 1
    zeta: float = 0.7                # Table 1
    # kg: the paper's value (Sect. 4: "one third of the system total mass, i.e. 0.4491 kg");
    # robot.yaml's 1.347 kg / 3 is 0.4490 (tested to agree within 0.05 %), kept as printed so
    # that Table 1's runs are the paper's
    virtual_mass: float = 0.4491
    contact: ContactParams = field(default_factory=ContactParams)
    normal_axis: str = 'tibia'       # 'tibia': force z of the foot sensor; 'base_z': vertical
    ground_search_depth: float = 0.0  # m; 0 disables the late-touchdown ground search
    ground_search_speed: float = 0.05  # m/s
    elevator: ElevatorParams = field(default_factory=ElevatorParams)   # elevator.py; off

    def validate(self) -> 'LegParams':
        self.contact.validate()
        self.elevator.validate()
        if self.normal_axis not in NORMAL_AXES:
            raise ValueError(f'normal_axis must be one of {NORMAL_AXES}')
        if not (math.isfinite(self.ground_search_depth) and self.ground_search_depth >= 0):
            raise ValueError('ground_search_depth must be >= 0')
        if not (math.isfinite(self.ground_search_speed) and self.ground_search_speed > 0):
            raise ValueError('ground_search_speed must be > 0')
        return self


@dataclass
class LegTick:
    """The planner's target for one tick (hexapod_msgs/LegTarget without the header)."""

    time: float
    phase: int
    progress: float
    index: int
    position: np.ndarray
    stance_velocity: np.ndarray


@dataclass
class LegOutput:
    planned_phase: int
    phase: int
    contact: bool
    normal_force: float
    early_touchdown: bool
    touchdown_event: bool
    impedance_offset: float
    reactive_offset: np.ndarray
    commanded_position: np.ndarray
    joint_targets: np.ndarray
    ik_reachable: bool


def _finite(values) -> bool:
    return all(map(math.isfinite, values))


def _floats(values) -> list:
    """The numbers of a vector as Python floats (an array's tolist: the same values)."""
    return values.tolist() if isinstance(values, np.ndarray) and values.ndim == 1 \
        else [float(x) for x in values]


def _square(x) -> float:
    """sum(v * v for v in x), from the first element on."""
    return sum(v * v for v in x) if len(x) != 3 else x[0] * x[0] + x[1] * x[1] + x[2] * x[2]


def smoothstep(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * (3.0 - 2.0 * s)


@dataclass(frozen=True)
class InputLimits:
    """The physical range of a leg's inputs (docs/robot_interface.md): an input outside it is
    refused whole and counted, as a NaN is; a finite but absurd value (1e308) would overflow
    the stance integration and the impedance state. A foot target lies within `reach_margin`
    m of the leg's workspace sphere (l1 + l2 + l3 around the mount), moves at most
    `max_speed` m/s in stance, with a phase progress in [0, 1]; a foot force is at most
    `max_force` N (the robot weighs 13 N); a joint angle is within `max_angle` rad."""

    max_speed: float = 1.0
    max_force: float = 1000.0
    max_angle: float = 2 * math.pi
    reach_margin: float = TARGET_REACH_MARGIN


class LegController:

    def __init__(self, kinematics: LegKinematics, params: LegParams, dt: float) -> None:
        self.kin = kinematics
        self.params = params.validate()
        self.dt = dt
        self.contact = ContactStateMachine(params.contact, params.adaptive)
        self.elevator = ElevatorReflex(params.elevator)
        self.impedance = ImpedanceFilter(params.virtual_mass, params.omega_n, params.zeta, dt)
        self._index: Optional[int] = None
        self._offset_start = np.zeros(3)
        self._prev: Optional[np.ndarray] = None      # reactive point of the previous tick
        self._prev_offset = np.zeros(3)              # its offset from that tick's nominal
        self._prev_early = False                     # it was an early-touchdown stance
        self._stance_velocity = np.zeros(3)
        self._prev_time: Optional[float] = None
        self._searching = False
        self._search_floor = 0.0
        self._mount = [float(x) for x in kinematics.mount]

    def input_problem(self, tick: Optional[LegTick] = None, force: Optional[np.ndarray] = None,
                      joints: Optional[np.ndarray] = None,
                      limits: InputLimits = InputLimits()) -> str:
        """Why an input is outside its physical range ('' when it is not), per InputLimits.
        (Plain floats, not numpy: three numbers each, checked on every input of every tick.)"""
        if tick is not None:
            pos, vel = _floats(tick.position), _floats(tick.stance_velocity)
            if not (_finite(pos) and _finite(vel) and math.isfinite(tick.progress)):
                return 'non-finite target'
            # (kin.target_radius with the default margin; limits may set another)
            reach = self.kin.l1 + self.kin.r_max + limits.reach_margin
            rel = [p - m for p, m in zip(pos, self._mount)]
            # (the max first: a norm of 1e308 overflows)
            if max(map(abs, rel)) > reach or math.sqrt(_square(rel)) > reach:
                return f'target foot position beyond the leg\'s reach ({reach:.2f} m)'
            if max(map(abs, vel)) > limits.max_speed or \
                    math.sqrt(_square(vel)) > limits.max_speed:
                return f'stance velocity above {limits.max_speed:g} m/s'
            if not -1e-6 <= tick.progress <= 1.0 + 1e-6:     # to rounding
                return 'phase progress outside [0, 1]'
        if force is not None:
            f = _floats(force)
            if not _finite(f):
                return 'non-finite foot force'
            if max(map(abs, f)) > limits.max_force:
                return f'foot force above {limits.max_force:g} N'
        if joints is not None:
            q = _floats(joints)
            if not _finite(q):
                return 'non-finite joint angles'
            if max(map(abs, q)) > limits.max_angle:
                return f'joint angle beyond {limits.max_angle:g} rad'
        return ''

    def normal_load(self, force: np.ndarray, joints: np.ndarray) -> float:
        """The foot's normal load (N, > 0 pressing) from its sensor force (foot frame)."""
        if self.params.normal_axis == 'tibia':
            return float(force[2])
        return float((self.kin.foot_rotation(joints) @ force)[2])

    def _normal_and_lift(self, tick: LegTick, force: np.ndarray, joints: np.ndarray
                         ) -> tuple:
        """The normal load the contact machine sees (0 on an elevator strike: elevator.py)
        and the elevator's lift of this tick (0 when it is off, or in case 1)."""
        normal = self.normal_load(force, joints)
        if not (self.elevator.enabled and self.params.adaptive):
            return normal, 0.0
        load = self.kin.foot_rotation(joints) @ force          # base_link (E1)
        lift, strike = self.elevator.update(tick.phase, tick.index, tick.progress, load)
        return (0.0 if strike else normal), lift

    def step(self, tick: LegTick, force: np.ndarray, joints: np.ndarray,
             checked: bool = False) -> LegOutput:
        """One control tick. force: foot sensor force (3,) in {leg}_foot; joints (3,);
        `checked`: the caller refused every input with an input_problem already."""
        force = np.asarray(force, float)
        joints = np.asarray(joints, float)
        problem = '' if checked else self.input_problem(tick, force, joints)
        if problem:
            raise ValueError(f'leg input refused: {problem}')
        normal, lift = self._normal_and_lift(tick, force, joints)
        ev = self.contact.update(tick.phase, tick.index, tick.progress, normal)
        nominal = np.asarray(tick.position, float)
        dt = self.dt if self._prev_time is None else max(tick.time - self._prev_time, 1e-9)
        if not self.params.adaptive:
            react, z = nominal, 0.0
        else:
            if tick.index != self._index:
                # a new planned phase starts with the offset the last one ended with; after an
                # early touchdown, with the touched-down foot carried on at stance velocity
                self._index = tick.index
                if self._prev_early:
                    self._offset_start = self._prev + self._stance_velocity * dt - nominal
                else:
                    self._offset_start = self._prev_offset.copy()
                self._searching = (tick.phase == STANCE and self.params.ground_search_depth > 0
                                   and not ev.contact)
                self._search_floor = self._offset_start[2] - self.params.ground_search_depth
            if ev.touchdown_event:
                # stop where the foot touched: its measured position (FK of the joints); the
                # last command is already past it by the servo's lag
                react = self.kin.fk(joints)
            elif ev.early_touchdown:
                react = self._prev + np.asarray(tick.stance_velocity, float) * dt
            elif tick.phase == SWING:
                react = nominal + self._offset_start * (1.0 - smoothstep(tick.progress))
                if lift:
                    react = react + np.array([0.0, 0.0, lift])     # the elevator (E2)
            else:
                if self._searching:
                    if ev.contact:
                        self._searching = False
                    else:
                        self._offset_start[2] = max(
                            self._offset_start[2] - self.params.ground_search_speed * dt,
                            self._search_floor)
                react = nominal + self._offset_start
            loaded = ev.phase == STANCE and ev.contact
            z = self.impedance.step(-normal if loaded else 0.0)
        offset = react - nominal
        self._prev, self._prev_time = react.copy(), tick.time
        self._prev_offset = offset
        self._prev_early = bool(self.params.adaptive and ev.early_touchdown)
        self._stance_velocity = np.asarray(tick.stance_velocity, float)
        x, y, h = react.tolist()
        cmd = np.array([x + 0.0, y + 0.0, h + z])      # react + (0, 0, z), element by element
        ik = self.kin.ik(cmd)
        return LegOutput(tick.phase, ev.phase, ev.contact, normal, ev.early_touchdown,
                         ev.touchdown_event, z, offset.copy(), cmd, ik.angles,
                         not (ik.out_of_reach or ik.beyond_limits))
