"""The sim bridge node's core: everything the simulated robot decides, one tick at a time; no
ROS.

The bridge node (bridge_node.py), the composed graph and the in-process path of studies
(hexapod_studies.fast) all call this object alike: the node declares the parameters, waits
for the tick's commands (and the recorder) on the wall clock, converts messages and calls it.
A tick k is at sim time t_k = k T: `sense` gives its sensors (realism.SensorModel over
sim_core.SimCore's snapshot), `command` takes a joint command (refused when foreign, stale or
ahead of the tick in lockstep, or by the command filter; clamped to the joint limits),
`complete` says whether the tick has its 18 commands, `advance` steps the physics one
control period with them (a diverged simulation is reset and counted) and `done` whether the
run's duration is reached. The watchdog (`watchdog`) and the counts (`stats`) are here too.
"""
from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from hexapod_description.leg_statics import FootForceEstimator
from hexapod_description.parameters import CONTROL_RATE, defaults, FORCE_THRESHOLD
from hexapod_description.parameters import RUN_DURATION
from hexapod_description.robot import JOINT_NAMES
from hexapod_interface.command_filter import CommandFilter

from .parameters import BRIDGE_PARAMETERS, MODES, PHYSICS_DT, REALISM_PARAMETERS, REALISM_SEED
from .realism import Realism, SensorModel
from .sim_core import make_sim, Snapshot

Warning = Tuple[str, str]          # (throttle key, text) of a warning to log
STAT_KEYS = ('ticks', 'lockstep_timeouts', 'recorder_timeouts', 'stale_commands',
             'future_commands', 'late_ticks', 'watchdog_trips', 'reset_requests',
             'pause_requests', 'commands_refused_intruded')
# every parameter BridgeCore is built from, with its default
CORE_DEFAULTS: Dict[str, Any] = dict(
    scene='flat', robot_file='', mode='lockstep',
    **defaults((PHYSICS_DT, CONTROL_RATE, RUN_DURATION, REALISM_SEED, FORCE_THRESHOLD)),
    **defaults(BRIDGE_PARAMETERS), **defaults(REALISM_PARAMETERS))


class BridgeCore:

    def __init__(self, values: Mapping[str, Any]) -> None:
        """The simulated robot of parameter values (CORE_DEFAULTS' keys, missing ones at
        their defaults; others ignored); ValueError naming what is refused."""
        v = {**CORE_DEFAULTS, **{k: x for k, x in values.items() if k in CORE_DEFAULTS}}
        if v['mode'] not in MODES:
            raise ValueError(f'parameter mode must be one of {MODES}, got {v["mode"]!r}')
        self.mode, self.duration = v['mode'], v['duration']
        self.lockstep = self.mode == 'lockstep'
        realism = Realism(**{p.name: v[p.name] for p in REALISM_PARAMETERS})
        self.sim = make_sim(v['scene'], 1.0 / v['control_rate'], v['command_interpolation'],
                            v['physics_dt'], v['robot_file'] or None, v['start_pose'], realism)
        self.sim.force_threshold = v['force_threshold']
        servo = self.sim.robot.servo_model(realism.servo)
        self.sensors = SensorModel(
            realism, v['realism_seed'], servo.resolution, servo.effort_resolution,
            FootForceEstimator(self.sim.robot, servo) if realism.foot_force == 'estimated'
            else None)
        self.period_ns = int(round(1e9 / v['control_rate']))
        self.filter = CommandFilter(self.sim.limits)
        self.command_timeout = v['command_timeout']
        self.tick = 0
        self.pending: Dict[str, float] = {}
        self.stats = {k: 0 for k in STAT_KEYS}
        self.watchdog_tripped = False
        self._last_command: Optional[float] = None     # wall time of the last command taken

    @property
    def stamp_ns(self) -> int:
        """The current tick's stamp (ns of sim time)."""
        return self.tick * self.period_ns

    def sense(self) -> Snapshot:
        """The current tick's sensors, as the robot reports them (realism.py)."""
        return self.sensors.apply(self.sim.snapshot())

    def command(self, names: Sequence[str], position: Sequence[float],
                velocity: Sequence[float] = (), effort: Sequence[float] = (),
                stamp_ns: Optional[int] = None, intruded: str = '',
                now: Optional[float] = None) -> List[Warning]:
        """A joint command (stamped `stamp_ns`; `intruded`: why the caller refuses it, a
        foreign publisher matched; `now`: wall time, for the watchdog): taken into the tick's
        targets unless refused. Returns the warnings to log."""
        if intruded:
            self.stats['commands_refused_intruded'] += 1
            return [('intruded', f'command refused: {intruded} (counted '
                     f'{self.stats["commands_refused_intruded"]})')]
        if self.lockstep and stamp_ns is not None and stamp_ns != self.stamp_ns:
            key = 'stale_commands' if stamp_ns < self.stamp_ns else 'future_commands'
            self.stats[key] += 1
            at = f'stamped {stamp_ns * 1e-9:.3f} s'
            return [('stale', f'stale command {at} at tick {self.stamp_ns * 1e-9:.3f} s '
                     f'(rejected; counted {self.stats[key]})')] if key == 'stale_commands' \
                else [('future', f'command {at} ahead of tick {self.stamp_ns * 1e-9:.3f} s '
                       '(rejected)')]
        res = self.filter.check(names, position, velocity, effort)
        if not res.ok:
            return [(res.reason.split(':')[0], f'rejected command: {res.reason} (counted '
                     f'{self.filter.rejected_total})')]
        self.pending.update(res.targets)
        self._last_command = now
        out = [('clamped', f'clamped to joint limits: {", ".join(res.clamped)}')] \
            if res.clamped else []
        if self.watchdog_tripped:
            self.watchdog_tripped = False
            out.append(('', 'commands resumed'))
        return out

    @property
    def complete(self) -> bool:
        """The current tick has a command for every joint."""
        return len(self.pending) >= len(JOINT_NAMES)

    def missing_legs(self) -> List[str]:
        """The legs with a joint the current tick has no command for."""
        return sorted({j.split('_')[0] for j in JOINT_NAMES if j not in self.pending})

    def advance(self) -> bool:
        """Step one control period with the tick's commands (a joint without one holds its
        last target); False when the physics diverged (reset to the start, counted)."""
        self.sim.set_targets(self.pending)
        self.pending = {}
        ok = self.sim.advance()
        self.tick += 1
        self.stats['ticks'] += 1
        return ok

    def done(self) -> bool:
        """The run's duration is reached (the current tick is its last)."""
        return self.duration > 0 and self.stamp_ns >= self.duration * 1e9

    def reset(self) -> None:
        """/sim/reset: back to the start keyframe (counted)."""
        self.stats['reset_requests'] += 1
        self.sim.reset()
        self.pending.clear()

    def watchdog(self, now: float) -> Optional[str]:
        """Real time: no command for command_timeout wall seconds trips the watchdog once
        (the last commanded posture held, counted); its warning, else None."""
        if self._last_command is None or self.watchdog_tripped or \
                now - self._last_command <= self.command_timeout:
            return None
        self.watchdog_tripped = True
        self.stats['watchdog_trips'] += 1
        self.pending.clear()
        return (f'no command for {now - self._last_command:.2f} s (> command_timeout '
                f'{self.command_timeout:g} s): holding the last commanded posture')

    @property
    def bad(self) -> int:
        """Counted bad input and timeouts (a WARN status)."""
        s = self.stats
        return s['lockstep_timeouts'] + s['recorder_timeouts'] + self.filter.rejected_total + \
            s['stale_commands'] + s['watchdog_trips']

    def counts(self) -> Dict[str, str]:
        """The counts the bridge reports, as /diagnostics values."""
        items = {k: str(v) for k, v in self.stats.items()}
        items.update(rejected_commands=str(self.filter.rejected_total),
                     clamped_joints=str(self.filter.clamped),
                     accepted_commands=str(self.filter.accepted),
                     physics_resets=str(self.sim.physics_resets))
        items.update({f'rejected_{k}': str(v) for k, v in self.filter.rejected.items()})
        return items
