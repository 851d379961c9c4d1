"""The gait planner's core: everything the planner decides, one tick at a time; no ROS.

The planner node (planner_node.py), the composed graph and the in-process path of studies
(hexapod_studies.fast) all call this object alike: the node only declares the parameters,
converts messages and calls it. Per tick t_k (`tick`): the walk's velocity one tick closer to
the /cmd_vel command (stale after cmd_vel_timeout of sim time: a stop), then the body
behaviours beyond the paper (body.BodyController: the tip-over guard, then posture control)
from the tick's body inputs, then either the stand-up / sit-down transition's feet
(standup.StandSit) or the gait's targets (gait.GaitPlanner), one FootTarget per leg. Between
ticks it takes the commands of its topics and services (`command_velocity`,
`command_body_pose`, `stand_up`, `sit_down`, `set_gait`), each refused with the reason. Its
status (what /diagnostics carries) comes with a tick when one is due: every second of sim
time, and at once when the guard trips or a transition changes phase.

What the node logs comes back as `Event`s (level, text), so that a log line is decided here
too and the fast path can keep or drop them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from hexapod_description.kinematics import LegKinematics
from hexapod_description.parameters import defaults, Param
from hexapod_description.robot import LEGS, RobotParams
import numpy as np

from .adaptation import StrideAdaptation
from .body import BodyController, Senses
from .gait import FootTarget, GaitPlanner, HALT_SETTLE, STANCE
from .guard import TipOverGuard
from .parameters import CORE_PARAMETERS, GAIT_PARAMETERS, gait_params, GUARD_PARAMETERS
from .parameters import adaptation_params, check_posture, guard_params, POSTURE_PARAMETERS
from .posture import BodyPose, euler_zyx, PostureController
from .standup import StandSit
from .velocity import VelocityCommand, VelocityLimits

OK, WARN, ERROR = 0, 1, 2             # diagnostic_msgs/DiagnosticStatus levels
Event = Tuple[str, str]               # (logger level: info, warning, error; text)
STATUS_PERIOD = 1.0                   # s of sim time between two status reports
# the counts of what the planner served its users: a status at the next tick when one
# changed, so that the last status has them all (a run's summary says them)
SERVED = ('rejected_cmd_vel', 'accepted_body_pose', 'rejected_body_pose',
          'stand_up_requests', 'sit_down_requests')


@dataclass(frozen=True)
class BodyReading:
    """A tick's body inputs besides the joints: each foot's normal load (N, LEGS order; 0
    where not listened to) and the IMU's orientation (w, x, y, z) and angular velocity."""

    loads: Sequence[float]
    imu_quat: Sequence[float]
    imu_gyro: Sequence[float]


@dataclass
class PlannerStatus:
    """The planner's /diagnostics status (name gait_planner)."""

    level: int
    message: str
    values: Dict[str, str]


@dataclass
class PlannerOutput:
    """One tick's answer: a target per leg (LEGS order), the statuses due (none, or one; two
    when a transition changes phase on a tick a report was due), and what to log."""

    targets: Dict[str, FootTarget]
    statuses: List[PlannerStatus] = field(default_factory=list)
    events: List[Event] = field(default_factory=list)


class PlannerCore:

    def __init__(self, robot: RobotParams, values: Mapping[str, Any]) -> None:
        """The planner of `robot` with parameter values (CORE_PARAMETERS, missing ones at
        their defaults, others ignored); ValueError naming the parameter when one is
        refused."""
        v = defaults(CORE_PARAMETERS)
        v.update((k, x) for k, x in values.items() if k in v)
        home = {leg: robot.standing_foot(leg) for leg in LEGS}
        self.planner = GaitPlanner(gait_params(_section(GAIT_PARAMETERS, v)), home)
        self.kin = {leg: LegKinematics(robot, leg) for leg in LEGS}
        self.cmd_vel_timeout = float(v['cmd_vel_timeout'])
        section = _section(POSTURE_PARAMETERS, v)
        checked = check_posture(section)
        posture = PostureController(checked, -float(np.mean([h[2] for h in home.values()]))) \
            if v['posture_control'] else None
        guard = TipOverGuard(guard_params(_section(GUARD_PARAMETERS, v))) \
            if v['tip_over_guard'] else None
        adaptation = StrideAdaptation(adaptation_params(section)) \
            if v['stride_adaptation'] else None
        self.body = BodyController(self.planner, self.kin, posture, guard, adaptation) \
            if posture or guard else None
        if v['height_offset']:
            try:
                self.body.command_pose(BodyPose(float(v['height_offset'])))
            except ValueError as e:
                raise ValueError(f'height_offset {v["height_offset"]:g}: {e}') from None
        lying = v['start_pose'] == 'lying'
        self.standsit = StandSit(self.kin, np.array([home[leg] for leg in LEGS]),
                                 float(robot.lying_foot(LEGS[0])[2]), v['max_joint_speed'],
                                 lying=lying) if lying or v['stand_sit'] else None
        self._stand_up_at_start = lying
        self.velocity = VelocityCommand(VelocityLimits(
            v['max_linear_speed'], v['max_angular_speed'], v['max_linear_accel'],
            v['max_angular_accel']), self.planner.velocity)
        self.counts = dict(inputs_missing=0, inputs_invalid=0, rejected_cmd_vel=0,
                           accepted_body_pose=0, rejected_body_pose=0, stand_up_requests=0,
                           sit_down_requests=0)
        self._commanded = False            # a /cmd_vel was taken: the walk follows commands
        self._cmd_vel_at: Optional[float] = None    # sim time of the newest one taken
        self._last_t: Optional[float] = None
        self._feet: Optional[np.ndarray] = None    # FK of the last tick's joints (stand / sit)
        self._index = 0                    # the newest phase index sent
        self._reported: Optional[float] = None
        self._served: Tuple[int, ...] = ()        # the SERVED counts last reported
        self._events: List[Event] = []
        self._statuses: List[PlannerStatus] = []

    # ------------------------------------------------------------------------ what it needs
    @property
    def posture(self) -> Optional[PostureController]:
        return None if self.body is None else self.body.posture

    @property
    def body_keys(self) -> Tuple[str, ...]:
        """The inputs a tick waits for besides the joints: each leg's wrench with posture
        control, the IMU with either body behaviour; () without them."""
        if self.body is None:
            return ()
        return (*(LEGS if self.posture is not None else ()), 'imu')

    @property
    def reports(self) -> bool:
        """The planner has a status to report (/diagnostics)."""
        return self.body is not None or self.standsit is not None

    @property
    def mode(self) -> str:
        return 'walking' if self.standsit is None else self.standsit.mode

    # ------------------------------------------------------------------------ commands
    def command_velocity(self, vx: float, vy: float, wz: float, frame: str = '',
                         refuse: str = '') -> str:
        """A /cmd_vel (base_link): '' when taken, else why not (counted). `refuse`: a reason
        the caller found (a foreign publisher)."""
        why = refuse
        if not why:
            try:
                self.velocity.command(vx, vy, wz, frame)
            except ValueError as e:
                why = str(e)
        if why:
            self.counts['rejected_cmd_vel'] += 1
            return f'/cmd_vel refused: {why} (count {self.counts["rejected_cmd_vel"]})'
        self._commanded = True
        self._cmd_vel_at = self._last_t if self._last_t is not None else 0.0
        return ''

    def command_body_pose(self, frame: str, position: Sequence[float],
                          quat_wxyz: Sequence[float], refuse: str = '') -> str:
        """A /cmd_body_pose: the torso's height (position z) and attitude (ZYX) over its feet,
        in base_link: '' when taken, else why not (counted)."""
        why = refuse or self._pose_problem(frame, position, quat_wxyz)
        if not why:
            try:
                roll, pitch, yaw = euler_zyx(quat_wxyz)
                self.body.command_pose(BodyPose(float(position[2]), roll, pitch, yaw))
                self.counts['accepted_body_pose'] += 1
                return ''
            except ValueError as e:
                why = str(e)
        self.counts['rejected_body_pose'] += 1
        return f'/cmd_body_pose refused: {why} (count {self.counts["rejected_body_pose"]})'

    def _pose_problem(self, frame: str, position: Sequence[float],
                      quat_wxyz: Sequence[float]) -> str:
        if self.posture is None:
            return 'posture control is off'
        if frame != 'base_link':
            return f'frame {frame!r}, not base_link'
        if not all(np.isfinite(quat_wxyz)) or \
                abs(float(np.linalg.norm(quat_wxyz)) - 1.0) > 1e-3:
            return 'orientation not a finite unit quaternion'
        x, y = position[0], position[1]
        if not all(np.isfinite((x, y))) or abs(x) > 1e-9 or abs(y) > 1e-9:
            return 'only a height (position.z) is a body offset'
        return ''

    def stand_up(self) -> Tuple[bool, str]:
        """/stand_up: (taken, the answer's message)."""
        self.counts['stand_up_requests'] += 1
        try:
            if self.standsit is None:
                raise ValueError('this planner offers no stand-up (start_pose standing, '
                                 'stand_sit false)')
            if self._feet is None:
                raise ValueError('no joint states yet')
            end = self.standsit.stand_up(self._last_t, self._feet)
            return True, f'standing up, up at {end:.2f} s'
        except ValueError as e:
            return False, f'stand-up refused: {e}'

    def sit_down(self) -> Tuple[bool, str]:
        """/sit_down: (taken, the answer's message); the walk halts, then the torso lowers."""
        self.counts['sit_down_requests'] += 1
        try:
            if self.standsit is None:
                raise ValueError('this planner offers no sit-down (start_pose standing, '
                                 'stand_sit false)')
            self.standsit.sit_down(self._last_t or 0.0, after=HALT_SETTLE)
            self.planner.halt(self._last_t or 0.0)      # the feet put down, then the torso
            return True, 'sitting down'
        except ValueError as e:
            return False, f'sit-down refused: {e}'

    def set_gait(self, gait: str) -> str:
        """The gait parameter set to `gait`: the switch's log line (ValueError when refused).
        The gait already walked cancels a switch still pending: the parameter and the walk
        never disagree."""
        pending = self.planner.switch
        at = self.planner.request_gait(gait, self._last_t or 0.0)
        if self.planner.switch is None:
            return f'gait {gait}: the switch to {pending[0]} cancelled' if pending else \
                f'gait {gait}: walked already'
        return f'gait {self.planner.params.gait} -> {gait} at {at:.2f} s (every foot on the ' \
            'ground)'

    # ------------------------------------------------------------------------ the tick
    def tick(self, t: float, joints: Optional[Mapping[str, np.ndarray]],
             body: Optional[BodyReading] = None) -> PlannerOutput:
        """Every leg's target of tick t. `joints`: each leg's three angles (None when the
        tick's /joint_states lacked some); `body`: the tick's body inputs (None: missing, the
        tick answered without them, counted when the body behaviours need them)."""
        self._events, self._statuses = [], []
        dt = self._advance_time(t)
        if self._cmd_vel_at is not None and t - self._cmd_vel_at > self.cmd_vel_timeout:
            self.velocity.stop()
            self._cmd_vel_at = None
            self._log('info', '/cmd_vel stale: slowing to step in place')
        if self._commanded and dt > 0:
            self._follow(dt)
        if self.body is not None:
            tripped = self.body.trip
            self.body.step(t, dt, self._senses(joints, body))
            if self.body.trip is not tripped:
                self._log('error', f'tip-over guard: {self.body.trip.describe()}; walk '
                          'halted, body lowered')
            self._status(t, now=self.body.trip is not tripped)
        targets = None
        if self.standsit is not None:
            self._status(t)
            targets = self._transition(t, joints)
        if targets is None:
            targets = {leg: self.planner.target(leg, t) for leg in LEGS}
            self._index = max([self._index, *(x.index for x in targets.values())])
        return PlannerOutput(targets, self._statuses, self._events)

    def _advance_time(self, t: float) -> float:
        dt = 0.0 if self._last_t is None else t - self._last_t
        if self._last_t is not None and t < self._last_t:
            self._log('warning', 'time went backwards: gait restarted')
            self.planner.reset()
            if self.body is not None:
                self.body.forget_swings()
        self._last_t = t
        return dt

    def _senses(self, joints: Optional[Mapping[str, np.ndarray]],
                body: Optional[BodyReading]) -> Optional[Senses]:
        """The body controller's inputs of the tick (None, counted, when missing or
        unusable)."""
        if body is None:
            self.counts['inputs_missing'] += 1
            return None
        problem = '/joint_states without every leg\'s joints'
        if joints is not None:
            senses = Senses(joints, list(body.loads), tuple(body.imu_quat),
                            tuple(body.imu_gyro))
            problem = senses.problem()
        if problem:
            self.counts['inputs_invalid'] += 1
            self._log('warning', f'body inputs refused: {problem} (count '
                      f'{self.counts["inputs_invalid"]})')
            return None
        return senses

    def _transition(self, t: float, joints: Optional[Mapping[str, np.ndarray]]
                    ) -> Optional[Dict[str, FootTarget]]:
        """Stand-up / sit-down: this tick's targets when a transition (or lying) has the
        feet, else None. A stand-up that ends here starts the walk."""
        if joints is not None:
            self._feet = np.array([self.kin[leg].fk(joints[leg]) for leg in LEGS])
        if self._feet is None:
            return None
        if self._stand_up_at_start:
            self._stand_up_at_start = False
            end = self.standsit.stand_up(t, self._feet)
            self._log('info', f'lying: standing up, up at {end:.2f} s')
        before = self.standsit.mode
        pos, vel, done = self.standsit.step(t, self._feet)
        if pos is None:
            return None
        if self.standsit.mode != before or done:     # a new phase for the legs
            self._index += 1
            self._status(t, now=True)
        if done:
            self.planner.restart(t, dict(zip(LEGS, pos)), self._index + 1)
            if self.body is not None:
                self.body.forget_swings()
            self._log('info', f'standing at {t:.2f} s: walking')
        height = self.planner.params.step_height
        return {leg: FootTarget(STANCE, 0.0, self._index, 0.0, pos[k], pos[k].copy(), vel[k],
                                height, 0.0) for k, leg in enumerate(LEGS)}

    def _follow(self, dt: float) -> None:
        """The walk's velocity one tick closer to the command (VelocityCommand.step); one the
        gait cannot step (a stroke beyond MAX_STROKE) is held where it was."""
        before = self.velocity.current
        v = self.velocity.step(dt)
        if v == before:
            return
        try:
            self.planner.set_body_velocity(*v)
        except ValueError as e:
            self.velocity.current = before
            self.velocity.hold()
            self.counts['rejected_cmd_vel'] += 1
            self._log('warning', f'/cmd_vel held at {before}: {e}')

    # ------------------------------------------------------------------------ reports
    def _log(self, level: str, text: str) -> None:
        self._events.append((level, text))

    def _status(self, t: float, now: bool = False) -> None:
        """The status at t, when one is due (every STATUS_PERIOD of sim time, when a SERVED
        count changed, or `now`)."""
        c = self.counts
        served = tuple(c[k] for k in SERVED)
        if not now and self._reported is not None and t - self._reported < STATUS_PERIOD \
                and served == self._served:
            return
        self._reported, self._served = t, served
        trip = None if self.body is None else self.body.trip
        level = ERROR if trip else WARN if c['inputs_missing'] or c['inputs_invalid'] else OK
        mode = self.mode
        message = f'tip-over guard: {trip.describe()}; walk halted' if trip else (
            'halted' if mode == 'walking' and self.planner.halted_at is not None else mode)
        values = {k: c[k] for k in ('inputs_missing', 'inputs_invalid', 'rejected_cmd_vel',
                                    'accepted_body_pose', 'rejected_body_pose')}
        if self.standsit is not None:
            values.update(stand_up_requests=c['stand_up_requests'],
                          sit_down_requests=c['sit_down_requests'])
        if trip:
            values.update(halted_at=f'{trip.time:.3f}', roll=f'{trip.roll:.4f}',
                          pitch=f'{trip.pitch:.4f}', tilt_rate=f'{trip.tilt_rate:.3f}')
        if self.posture is not None:
            ref = self.posture.reference
            values['body_pose'] = (f'{ref.height:.4f} {ref.roll:.4f} {ref.pitch:.4f} '
                                   f'{ref.yaw:.4f}')
            if self.posture.clearance is not None:
                values['clearance'] = f'{self.posture.clearance:.4f}'
        self._statuses.append(PlannerStatus(level, message,
                                            {k: str(x) for k, x in values.items()}))


def _section(table: Sequence[Param], values: Mapping[str, Any]) -> Dict[str, Any]:
    """The values of one section's parameters (gait, posture, guard)."""
    return {p.name: values[p.name] for p in table}
