"""Driver conformance suite: checks a driver node against the robot interface contract
(docs/robot_interface.md), with the driver in real-time mode.

    hexapod conformance --driver sim            # the MuJoCo bridge
    hexapod conformance --driver dynamixel      # the Dynamixel driver on the emulator
    hexapod conformance -- <argv of any driver> # yours
    python -m hexapod_conformance.conformance --driver dynamixel --servo-config phantomx
                                                # the Protocol 1.0 AX-12A robot, emulated
    python -m hexapod_conformance.conformance --driver lx16a
                                                # the LX-16A robot, emulated (12.5 Hz)

Checks, in order: what the driver says its robot has (/robot/capabilities, latched; a
driver that announces nothing, as the sim bridge, claims everything) against what it
publishes: each topic it claims published with its type and messages, none of those it
disclaims (an IMU, foot forces, a body pose); frames; /joint_states at the expected
rate with all 18 joints, finite; commands obeyed within a tolerance; malformed commands
rejected and counted in /diagnostics; out-of-range commands clamped (counted, never reached);
the command watchdog trips when commands stop (and the driver holds or disables torque, both
reported); clean shutdown on SIGINT. Each result says why it failed.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass
import math
import signal
import subprocess
import sys
import tempfile
import time
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from hexapod_description.robot import JOINT_NAMES, LEGS, load_robot
from hexapod_dynamixel.capabilities import Capabilities, parse_announcement, SIMULATOR
from hexapod_dynamixel.units import load_servo_config
from hexapod_interface import topics

from hexapod_bringup.graph import DRIVER_NODES, driver_node, NODE_KINDS
from hexapod_bringup.process_group import ProcessGroup
from hexapod_bringup.session import DomainLock, RosSession

EXPECTED_TYPES = topics.types('driver')     # what every driver publishes
# the topics a capability stands for: published when claimed, silent when not
CLAIMED_TOPICS = {'foot_force': [topics.wrench_topic(leg) for leg in LEGS],
                  'imu': [topics.IMU], 'body_pose': [topics.BODY_POSE]}


def claimed_topics(caps: Capabilities) -> Dict[str, bool]:
    """Each optional topic of the interface -> whether the capabilities claim it."""
    have = dict(foot_force=caps.foot_force != 'none', imu=caps.imu, body_pose=caps.body_pose)
    return {t: have[k] for k, ts in CLAIMED_TOPICS.items() for t in ts}


@dataclass(frozen=True)
class Setup:
    """A process the driver needs before it starts (the emulator of a robot), ready once
    every path of `ready` exists (the emulator's serial links)."""

    argv: Sequence[str]
    ready: Sequence[str] = ()


@dataclass
class Check:
    name: str
    ok: bool
    detail: str = ''


def stamp_seconds(stamp) -> float:
    """A builtin_interfaces/Time in seconds."""
    return stamp.sec + 1e-9 * stamp.nanosec


def stamp_rate(stamps: Sequence[float]) -> Tuple[float, float]:
    """A publisher's rate by its messages' header stamps (s, in the order received):
    (1 / the median period, the messages per second over the stamps' span); (0, 0) from
    fewer than 3. The publisher's own clock, not the listener's: a probe starved for a
    moment (a busy machine, a network) does not read as a slow driver, a driver whose ticks
    overrun does (the median), and one that skips some (the count over the span; a stall
    shortens the span itself, which the suite checks against its window)."""
    if len(stamps) < 3:
        return 0.0, 0.0
    periods = sorted(b - a for a, b in zip(stamps, stamps[1:]))
    median = periods[len(periods) // 2]
    span = stamps[-1] - stamps[0]
    return (1.0 / median if median > 0 else math.inf,
            (len(stamps) - 1) / span if span > 0 else math.inf)


class Probe:
    """What the suite sees of the driver."""

    def __init__(self, session: RosSession) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PoseStamped, WrenchStamped
        from hexapod_interface.ros_interface import INTERFACE_QOS, LATCHED_QOS
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import String
        self.s = session
        node = session.node
        self.states: List = []
        self.last: Dict[str, object] = {}
        self.diag: Dict[str, str] = {}
        self.changed: Dict[str, float] = {}     # key -> monotonic time its value last changed
        self.sent_at = 0.0                      # monotonic time of the last command sent
        node.create_subscription(JointState, topics.JOINT_STATES, self._on_state,
                                 INTERFACE_QOS)
        for topic, cls in [(topics.BODY_POSE, PoseStamped), (topics.IMU, Imu)] + [
                (topics.wrench_topic(leg), WrenchStamped) for leg in LEGS]:
            node.create_subscription(cls, topic, lambda m, t=topic: self.last.__setitem__(t, m),
                                     INTERFACE_QOS)
        node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag, 10)
        self.announced: List[str] = []
        node.create_subscription(String, topics.CAPABILITIES,
                                 lambda m: self.announced.append(m.data), LATCHED_QOS)
        self.pub = node.create_publisher(JointState, topics.JOINT_COMMANDS, INTERFACE_QOS)
        self.JointState = JointState

    def _on_state(self, msg) -> None:
        self.states.append((time.monotonic(), msg))
        del self.states[:-400]

    def _on_diag(self, msg) -> None:
        now = time.monotonic()
        for st in msg.status:
            for kv in st.values:
                if self.diag.get(kv.key) != kv.value:
                    self.changed[kv.key] = now
                self.diag[kv.key] = kv.value

    def counter(self, key: str) -> int:
        try:
            return int(float(self.diag.get(key, '0')))
        except ValueError:
            return 0

    def spin(self, seconds: float, each: Optional[Callable[[], None]] = None,
             until: Optional[Callable[[], bool]] = None) -> None:
        """Spin for `seconds` (or until `until()` is true), calling `each` every 50 ms."""
        end = time.monotonic() + seconds
        next_cmd = 0.0
        while time.monotonic() < end and not (until is not None and until()):
            if each is not None and time.monotonic() >= next_cmd:
                each()
                next_cmd = time.monotonic() + 0.05
            self.s.executor.spin_once(timeout_sec=0.02)

    def send(self, names: Sequence[str], positions: Sequence[float], velocity=()) -> None:
        msg = self.JointState(name=list(names), position=[float(p) for p in positions],
                              velocity=list(velocity))
        msg.header.stamp = self.s.node.get_clock().now().to_msg()
        self.pub.publish(msg)
        self.sent_at = time.monotonic()

    def positions(self) -> List[float]:
        return list(self.states[-1][1].position) if self.states else []


def run_suite(driver: Sequence[str], setup: Sequence[Setup] = (), rate: float = 20.0,
              tolerance: float = 0.05, command_timeout: float = 0.5,
              log_dir: str = '/tmp/hexapod-conformance', start_timeout: float = 30.0,
              robot: Optional[str] = None) -> List[Check]:
    """Start the setup processes (each once the one before is ready) and the driver on a
    fresh domain, run the checks, stop them. `robot`: the driver's robot file (its joint
    limits; None: the packaged robot.yaml)."""
    lock = DomainLock(use_env=False)
    group = ProcessGroup(log_dir, lock.env())
    session = RosSession('conformance', lock.domain)
    suite = _Suite(group, session, tolerance, command_timeout)
    suite.limits = load_robot(robot).limits
    try:
        if suite.start(driver, setup, start_timeout):
            suite.interface(rate)
            goal = suite.obeys()
            suite.malformed(goal)
            beyond = suite.out_of_range(goal)
            suite.watchdog(goal, beyond)
            suite.shutdown()
    finally:
        group.stop()
        session.close()
        lock.release()
    return suite.checks


class _Suite:
    """The checks, in order, each recorded as a Check (module docstring)."""

    def __init__(self, group: ProcessGroup, session: RosSession, tolerance: float,
                 command_timeout: float) -> None:
        self.group, self.session = group, session
        self.tolerance, self.command_timeout = tolerance, command_timeout
        self.checks: List[Check] = []
        self.probe: Optional[Probe] = None
        self.drv = None
        self.limits = load_robot().limits
        self.claimed: Dict[str, bool] = {}

    def check(self, name: str, ok: bool, detail: str = '') -> bool:
        self.checks.append(Check(name, bool(ok), detail))
        return bool(ok)

    def start(self, driver: Sequence[str], setup: Sequence[Setup],
              start_timeout: float) -> bool:
        from hexapod_dynamixel_emulator.links import wait_for_links
        group = self.group
        for k, s in enumerate(setup):
            name = f'setup{k}'
            proc = group.start(name, s.argv)
            if not wait_for_links(s.ready, lambda: proc.poll() is None, start_timeout):
                return self.check(f'setup process {" ".join(s.argv[1:3])} ready', False,
                                  f'no {", ".join(s.ready)} within {start_timeout:g} s (exit '
                                  f'code {proc.poll()}); log: {group.log_text(name)[-800:]}')
        drv = self.drv = group.start('driver', driver)
        probe = self.probe = Probe(self.session)
        probe.spin(0.1)
        deadline = time.monotonic() + start_timeout
        while time.monotonic() < deadline and len(probe.states) < 5 and drv.poll() is None:
            probe.spin(0.1)
        return self.check('driver starts and publishes /joint_states', len(probe.states) >= 5,
                          f'exit code {drv.poll()}; log: {group.log_text("driver")[-800:]}')

    def interface(self, rate: float) -> None:
        """Topics and types, the command subscriber, frames, the rate, the joints."""
        probe, node = self.probe, self.session.node
        probe.spin(1.5)
        self.claims()
        expected = {t: ty for t, ty in EXPECTED_TYPES.items() if self.claimed.get(t, True)}
        # published by someone (the probe's own subscriptions make the topics exist anyway)
        pubs = {t: sorted({i.topic_type for i in node.get_publishers_info_by_topic(t)})
                for t in expected}
        missing = [t for t, ty in expected.items() if pubs[t] != [ty]]
        self.check('every topic present with its type', not missing,
                   ('missing or wrong: ' + ', '.join(
                       f'{t} (published as {pubs[t] or "nothing"})' for t in missing))
                   if missing else f'{len(expected)} topics')
        subscribers = node.count_subscribers(topics.JOINT_COMMANDS)
        self.check(f'{topics.JOINT_COMMANDS} is subscribed', subscribers >= 1,
                   f'{subscribers} subscriptions')
        want = {t: w for t, w in topics.frames('driver').items() if self.claimed.get(t, True)}
        frames = {t: getattr(getattr(probe.last.get(t), 'header', None), 'frame_id', None)
                  for t in want}
        bad = [f'{t}: {frames[t]!r} != {w!r}' for t, w in want.items() if frames[t] != w]
        self.check('frames', not bad, '; '.join(bad) or 'every header frame as documented')
        n0, t0 = len(probe.states), time.monotonic()
        probe.spin(2.0)
        window = time.monotonic() - t0
        stamps = [stamp_seconds(m.header.stamp) for _, m in probe.states[n0:]]
        median, count = stamp_rate(stamps)
        covered = stamps[-1] - stamps[0] if len(stamps) > 1 else 0.0
        # every period near the rate, few skipped (the count over the span: 80 %; a driver that
        # skips every fourth tick fails), and no stall of
        # much of the window (the span; its edges are the probe's too, late on a busy machine)
        self.check(f'{topics.JOINT_STATES} at {rate:g} Hz (+-15%)',
                   abs(median - rate) <= 0.15 * rate and count >= 0.8 * rate and
                   covered >= 0.6 * window,
                   f'by the stamps: 1 / median period {median:.1f} Hz, {len(stamps)} '
                   f'messages over their span: {count:.1f} Hz, the span {covered:.2f} s of '
                   f'a {window:.2f} s window')
        js = probe.states[-1][1]
        self.check('all 18 joints, finite', list(js.name) == list(JOINT_NAMES) and
                   len(js.position) == len(js.velocity) == len(js.effort) == 18 and
                   all(math.isfinite(x) for x in list(js.position) + list(js.velocity)),
                   f'names {list(js.name)[:3]}..., lengths {len(js.position)}/'
                   f'{len(js.velocity)}/{len(js.effort)}')

    def claims(self) -> None:
        """What the driver says its robot has (none announced: everything, as the sim
        bridge has), against the messages that came: each claimed sensor heard, none of the
        disclaimed ones."""
        probe = self.probe
        if probe.announced:
            try:
                got = parse_announcement(probe.announced[-1])
            except ValueError as e:
                self.check('capabilities announced', False, str(e))
                return
            caps = Capabilities(**{k: got[k] for k in Capabilities.__dataclass_fields__})
            detail = ', '.join(f'{k} {v}' for k, v in got.items())
        else:
            caps, detail = SIMULATOR, f'none on {topics.CAPABILITIES}: every sensor claimed'
        self.check('capabilities announced', True, detail)
        self.claimed = claimed_topics(caps)
        unheard = [t for t, yes in self.claimed.items() if yes and t not in probe.last]
        uninvited = [t for t, yes in self.claimed.items() if not yes and t in probe.last]
        js = probe.states[-1][1] if probe.states else None
        efforts = list(js.effort) if js is not None else []
        effort_ok = (caps.effort == 'none') == (not any(efforts))
        self.check('the driver publishes what it claims, and nothing it disclaims',
                   not unheard and not uninvited and effort_ok,
                   f'claimed but silent: {unheard or "none"}; disclaimed but published: '
                   f'{uninvited or "none"}; effort {caps.effort}, '
                   f'{"some" if any(efforts) else "no"} nonzero efforts')

    def obeys(self) -> List[float]:
        """Commands obeyed: hold the current posture, lift one joint by 0.2 rad; the goal."""
        probe = self.probe
        goal = list(probe.positions())
        goal[JOINT_NAMES.index('lm_ctr')] += 0.2
        probe.spin(2.5, lambda: probe.send(JOINT_NAMES, goal), self._settled(goal))
        err = _error(probe.positions(), goal)
        self.check(f'commands obeyed within {self.tolerance:g} rad', err <= self.tolerance,
                   f'max error {err:.3f} rad')
        return goal

    def _settled(self, goal: List[float]) -> Callable[[], bool]:
        """True once five states in a row are within half the tolerance of `goal`."""
        probe, since = self.probe, time.monotonic()

        def settled() -> bool:
            recent = [js for t, js in probe.states[-5:] if t > since]
            return len(recent) == 5 and all(
                _error(list(js.position), goal) <= self.tolerance / 2 for js in recent)
        return settled

    def malformed(self, goal: List[float]) -> None:
        """Malformed commands: rejected whole and counted. Each carries a valid entry that
        would move lf_tc by 0.4 rad and follows a valid command holding it: a driver that
        applied the valid entries of a malformed message would move it."""
        probe = self.probe
        r0 = probe.counter('rejected_commands')
        jt = JOINT_NAMES.index('lf_tc')
        lure = goal[jt] + 0.4
        malformed = [(['lf_tc', 'lf_knee'], [lure, 0.0], ()),
                     (['lf_tc', 'lf_ctr'], [lure, float('nan')], ()),
                     (['lf_tc', 'lf_ctr'], [lure], ()),
                     (['lf_tc'], [lure], [1.0, 2.0]),
                     (['lf_tc', 'lf_tc'], [lure, lure], ())]
        moved = [0.0]

        def valid_then_malformed() -> None:
            probe.send(JOINT_NAMES, goal)
            for names, pos, vel in malformed:
                probe.send(names, pos, vel)
            if probe.states:
                moved[0] = max(moved[0], abs(probe.positions()[jt] - goal[jt]))
        probe.spin(2.5, valid_then_malformed)
        r1 = probe.counter('rejected_commands')
        finite = all(math.isfinite(x) for x in probe.positions())
        alive = self.drv.poll() is None
        self.check('malformed commands rejected whole and counted', r1 - r0 >= len(malformed)
                   and finite and moved[0] <= self.tolerance and alive,
                   f'rejected_commands {r0} -> {r1}, lf_tc moved {moved[0]:.3f} rad (a '
                   f'malformed message asked for +0.4), state finite {finite}, alive {alive}')

    def out_of_range(self, goal: List[float]) -> List[float]:
        """Out of range: clamped, counted, never reached; the posture asked for."""
        probe = self.probe
        limit = self.limits['tc'].upper
        c0 = probe.counter('clamped_joints')
        beyond = list(goal)
        k = JOINT_NAMES.index('rr_tc')
        beyond[k] = limit + 1.0
        probe.spin(2.5, lambda: probe.send(JOINT_NAMES, beyond))
        c1 = probe.counter('clamped_joints')
        pos = probe.positions()[k]
        self.check('out-of-range commands clamped and counted', c1 > c0 and
                   pos <= limit + self.tolerance, f'clamped_joints {c0} -> {c1}, rr_tc at '
                   f'{pos:.3f} rad (limit {limit:.3f})')
        return beyond

    def watchdog(self, goal: List[float], beyond: List[float]) -> None:
        """Commands stop: the watchdog trips after command_timeout (reported on /diagnostics
        at once), the driver holds or disables torque; it re-arms when commands resume."""
        probe, timeout = self.probe, self.command_timeout
        w0 = probe.counter('watchdog_trips')
        stopped = probe.sent_at
        probe.spin(timeout * 1.5 + 1.5)
        w1 = probe.counter('watchdog_trips')
        latency = probe.changed.get('watchdog_trips', 0.0) - stopped
        torque = probe.diag.get('torque_enabled')
        k = JOINT_NAMES.index('rr_tc')
        last = list(beyond)
        last[k] = self.limits['tc'].upper     # the posture last commanded, clamped
        drift = max(abs(a - b) for a, b in zip(probe.positions(), last))
        held = torque == 'False' or drift <= 0.1 + self.tolerance
        self.check('watchdog trips when commands stop, and the driver holds or disables '
                   'torque', w1 > w0 and held, f'watchdog_trips {w0} -> {w1}, torque_enabled '
                   f'{torque}, drift from the last posture {drift:.3f} rad')
        slow = timeout * 1.5 + 0.15
        self.check('watchdog trips on time: command_timeout after the last command',
                   w1 > w0 and timeout * 0.8 <= latency <= slow,
                   f'tripped {latency:.3f} s after the last command (command_timeout '
                   f'{timeout:g} s: {timeout * 0.8:.2f}-{slow:.2f} s expected)'
                   if w1 > w0 else 'no trip')
        probe.spin(2.5, lambda: probe.send(JOINT_NAMES, goal), self._settled(goal))
        err = _error(probe.positions(), goal)
        self.check('watchdog re-arms: commands obeyed again once they resume',
                   err <= self.tolerance and probe.counter('watchdog_trips') == w1,
                   f'max error {err:.3f} rad, watchdog_trips {w1} -> '
                   f'{probe.counter("watchdog_trips")}')

    def shutdown(self) -> None:
        self.drv.send_signal(signal.SIGINT)
        try:
            code = self.drv.wait(timeout=10)
        except subprocess.TimeoutExpired:
            code = None
        self.check('clean shutdown on SIGINT', code == 0, f'exit code {code}')


def _error(positions: Sequence[float], goal: Sequence[float]) -> float:
    return max(abs(a - b) for a, b in zip(positions, goal))


# shipped drivers that experiments do not start yet (not in graph.DRIVER_NODES), each
# checked on its emulator: kind -> (the driver's module, the emulator's)
EMULATED_DRIVERS = {'lx16a': ('hexapod_lx16a.driver_node', 'hexapod_dynamixel_emulator.lx16a')}
SUITE_DRIVERS = (*DRIVER_NODES, *EMULATED_DRIVERS)


def driver_commands(kind: str, links_dir: str, scene: str = 'flat', servo_config: str = ''
                    ) -> Tuple[List[Setup], List[str]]:
    """(setup processes, driver argv) for a shipped driver (an experiment's `driver`:
    hexapod_experiment DRIVERS, its node graph.DRIVER_NODES; or EMULATED_DRIVERS) in
    real-time mode; `servo_config` (dynamixel, lx16a): the robot's servo config (a path, or
    for dynamixel a packaged name), which the emulator and the driver both take (its robot
    file too)."""
    if kind not in SUITE_DRIVERS:
        raise ValueError(f'unknown driver {kind!r}; use {", ".join(SUITE_DRIVERS)} or -- '
                         '<argv>')
    py = sys.executable
    if kind in EMULATED_DRIVERS:
        driver, emulator = EMULATED_DRIVERS[kind]
        link = f'{links_dir}/{kind}'
        config = ['--servo-config', servo_config] if servo_config else []
        params = ['-p', f'servo_config:={servo_config}'] if servo_config else []
        return ([Setup([py, '-m', emulator, '--servo-link', link, '--scene', scene, *config],
                       (link,))],
                [py, '-m', driver, '--ros-args', '-p', f'port:={link}', *params])
    node = [py, '-m', NODE_KINDS[driver_node(kind)].module, '--ros-args']
    if kind == 'sim':
        return [], node + ['-p', 'mode:=realtime', '-p', f'scene:={scene}']
    servo, board = f'{links_dir}/dxl', f'{links_dir}/board'
    config = ['--servo-config', servo_config] if servo_config else []
    params = ['-p', f'servo_config:={servo_config}'] if servo_config else []
    return ([Setup([py, '-m', 'hexapod_dynamixel_emulator.emulator', '--servo-link', servo,
                    '--sensor-link', board, '--scene', scene, *config], (servo, board))],
            node + ['-p', f'port:={servo}', '-p', f'sensor_port:={board}', *params])


def report(checks: List[Check]) -> int:
    for c in checks:
        print(f'{"PASS" if c.ok else "FAIL"}  {c.name}' + (f': {c.detail}' if c.detail else ''))
    passed = sum(c.ok for c in checks)
    print(f'{passed} passed, {len(checks) - passed} failed')
    return 0 if checks and passed == len(checks) else 1


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The suite on a shipped driver, with a servo config (`hexapod conformance` takes no
    --servo-config yet): python -m hexapod_conformance.conformance --driver dynamixel
    --servo-config phantomx."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--driver', default='dynamixel', choices=SUITE_DRIVERS)
    parser.add_argument('--scene', default='flat')
    parser.add_argument('--servo-config', default='', help='a path or a packaged name')
    parser.add_argument('--rate', type=float, default=None,
                        help="the rate the driver runs at (Hz; default its own: 20, lx16a 12.5)")
    parser.add_argument('--tolerance', type=float, default=0.05)
    parser.add_argument('--command-timeout', type=float, default=0.5)
    a = parser.parse_args(argv)
    rate = a.rate or 20.0
    if a.driver == 'lx16a':
        from hexapod_lx16a.bus import DEFAULT_RATE
        from hexapod_lx16a.config import load_config
        robot, rate = load_config(a.servo_config).robot or None, a.rate or DEFAULT_RATE
    else:
        robot = (load_servo_config(a.servo_config).robot or None) if a.driver != 'sim' \
            else None
    with tempfile.TemporaryDirectory() as tmp:
        setup, driver = driver_commands(a.driver, tmp, a.scene, a.servo_config)
        if a.rate:                      # the driver runs at the rate the suite checks
            driver = driver + ['-p', f'control_rate:={a.rate}']
        checks = run_suite(driver, setup, rate=rate, tolerance=a.tolerance,
                           command_timeout=a.command_timeout, log_dir=f'{tmp}/logs',
                           robot=robot)
    return report(checks)


if __name__ == '__main__':
    sys.exit(main())
