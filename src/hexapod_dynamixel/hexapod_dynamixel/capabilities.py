"""What a robot has: the capabilities a driver announces (on /robot/capabilities, latched,
a std_msgs/String holding this YAML) and an experiment's needs are checked against; no ROS.

    foot_force: measured     # measured (load cells) | estimated (from joint effort:
                             #   hexapod_description.leg_statics) | none
    imu: true                # an IMU on /imu
    effort: measured         # joint effort in /joint_states: measured | estimated | none
    position: measured       # joint positions: measured (encoders) | commanded (no feedback)
    body_pose: false         # a torso pose input (motion capture) on /body/pose

A servo config (servos.yaml) says what its robot's hardware has; the driver announces it,
with effort and position from the servo model. Why a YAML string and not a KeyValue list:
the announcement is one latched message a user reads with `hexapod topic echo` and a
program parses with one yaml.safe_load, typed (booleans stay booleans); a diagnostic
KeyValue list would be strings only, and /diagnostics is a stream, not a latched statement.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any, Dict, List, Mapping

import yaml

FEEDBACK = ('measured', 'estimated', 'none')
POSITION = ('measured', 'commanded')


@dataclass(frozen=True)
class Capabilities:
    foot_force: str = 'measured'
    imu: bool = True
    effort: str = 'measured'
    position: str = 'measured'
    body_pose: bool = False

    def to_yaml(self, **extra: Any) -> str:
        """The announcement: these fields, and `extra` (who announces: robot, driver)."""
        return yaml.safe_dump({**extra, **asdict(self)}, sort_keys=False)

    def missing(self, needs: Mapping[str, str]) -> List[str]:
        """The needs (capability -> why) this robot does not meet, each as 'what (why)'."""
        have = {'foot_force': self.foot_force != 'none', 'imu': self.imu,
                'effort': self.effort != 'none', 'position': self.position == 'measured',
                'body_pose': self.body_pose}
        unknown = set(needs) - set(have)
        if unknown:
            raise ValueError(f'unknown capabilities needed: {sorted(unknown)}')
        return [f'{k} ({why})' for k, why in needs.items() if not have[k]]


SIMULATOR = Capabilities(body_pose=True)   # the MuJoCo bridge measures everything


def parse_capabilities(data: Mapping[str, Any], where: str = 'capabilities'
                       ) -> Capabilities:
    """A capabilities mapping (missing keys at their defaults); ValueError naming the key."""
    if not isinstance(data, Mapping):
        raise ValueError(f'{where}: capabilities must be a mapping, got {data!r}')
    names = {f.name for f in fields(Capabilities)}
    unknown = set(data) - names
    if unknown:
        raise ValueError(f'{where}: capabilities: unknown keys {sorted(unknown)}; known: '
                         f'{sorted(names)}')
    values: Dict[str, Any] = dict(data)
    for key, allowed in (('foot_force', FEEDBACK), ('effort', FEEDBACK),
                         ('position', POSITION)):
        if key in values and values[key] not in allowed:
            raise ValueError(f'{where}: capabilities.{key} must be one of {allowed}, got '
                             f'{values[key]!r}')
    for key in ('imu', 'body_pose'):
        if key in values and not isinstance(values[key], bool):
            raise ValueError(f'{where}: capabilities.{key} must be true or false, got '
                             f'{values[key]!r}')
    caps = Capabilities(**values)
    if caps.foot_force == 'estimated' and caps.effort == 'none':
        raise ValueError(f'{where}: capabilities.foot_force estimated is estimated from the '
                         'joint effort, and effort is none')
    return caps


def parse_announcement(text: str) -> Dict[str, Any]:
    """A /robot/capabilities message's YAML: its capabilities checked, the rest kept."""
    data = yaml.safe_load(text)
    if not isinstance(data, Mapping):
        raise ValueError(f'capabilities announcement is not a YAML mapping: {text[:80]!r}')
    names = {f.name for f in fields(Capabilities)}
    caps = parse_capabilities({k: v for k, v in data.items() if k in names}, 'announcement')
    return {**data, **asdict(caps)}
