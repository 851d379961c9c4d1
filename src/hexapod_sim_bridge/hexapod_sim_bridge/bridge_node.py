"""MuJoCo sim bridge node: the robot interface of docs/robot_interface.md, over a simulation.

Publishes, every control tick: /clock, /joint_states, /feet/<leg>/wrench, /body/pose, /imu,
and simulator ground truth on /sim/feet; subscribes /joint_commands. Lockstep mode advances
one control period once commands stamped with the current tick arrived for all 18 joints and,
with wait_for_recorder, once the recorder acknowledged the tick on /recorder/tick (the bag then
holds every message of every tick: hexapod_recording.ticks), or after lockstep_timeout of wall
time (counted, naming what was missing); realtime mode is paced by the wall clock.
"""
from __future__ import annotations

from collections import deque
from dataclasses import replace
import gc
import time
from typing import Dict, Optional

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hexapod_interface.ros_interface import declare as declare_parameter, declare_param
from hexapod_interface.ros_interface import COMMAND_READER_QOS, INTERFACE_QOS
from hexapod_interface.ros_interface import InterfacePublishers, guard_parameters
from hexapod_interface.ros_interface import matched, PublisherWatch
from hexapod_interface.ros_interface import RECORDED_TICK_TOPIC, reject_non_finite
from hexapod_interface.ros_interface import run_node, wait_for_acks
from hexapod_interface.command_filter import CommandFilter
from hexapod_description.parameters import CONTROL_RATE, FORCE_THRESHOLD, RUN_DURATION
from hexapod_description.robot import JOINT_NAMES, LEGS
from hexapod_description.stamps import sec_nanosec, stamp_ns
from hexapod_interface.topics import CLOCK, JOINT_COMMANDS, relative
from hexapod_interface.topics import SIM_FEET, SIM_FOOT_LOADS, SIM_JOINT_WORK, SIM_PAUSE
from hexapod_interface.topics import SIM_RESET
from hexapod_msgs.msg import FeetGroundTruth, FootLoads, JointWork
import numpy as np
import rclpy
from rclpy.executors import Executor
from rclpy.node import Node
from rcl_interfaces.msg import SetParametersResult
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Header
from std_srvs.srv import SetBool, Trigger

from .parameters import BRIDGE_PARAMETERS, MODES, PHYSICS_DT, REALISM_PARAMETERS, REALISM_SEED
from .realism import Realism, SensorModel
from .sim_core import ground_truth_messages, make_sim


def _stamp(ns: int) -> Time:
    sec, nanosec = sec_nanosec(ns)
    return Time(sec=sec, nanosec=nanosec)


class SimBridge(Node):

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_kwargs.pop('node_name', 'sim_bridge'), **node_kwargs)
        ro = dict(read_only=True)

        def declare(*args, **kwargs):
            return declare_parameter(self, *args, **kwargs)

        self.scene = declare('scene', 'flat', 'scene spec (flat, paper_blocks, rough:seed=N,'
                             'max_height=H, slope:angle_deg=A) or path to an MJCF .xml', **ro)
        robot_file = declare('robot_file', '', 'robot parameter YAML; empty: the packaged '
                             'hexapod_description robot.yaml', **ro)
        physics_dt = declare_param(self, PHYSICS_DT)
        rate = declare_param(self, CONTROL_RATE)
        self.mode = declare('mode', 'lockstep', 'lockstep or realtime', **ro)
        v = {p.name: declare_param(self, p) for p in BRIDGE_PARAMETERS}
        realism = Realism(**{p.name: declare_param(self, p) for p in REALISM_PARAMETERS})
        realism_seed = declare_param(self, REALISM_SEED)
        self.lockstep_timeout, self.command_timeout = v['lockstep_timeout'], v['command_timeout']
        interpolation = v['command_interpolation']
        self.ground_truth, self.stats_period = v['publish_ground_truth'], v['stats_period']
        self.paused = declare('start_paused', False, 'start paused; resume with /sim/pause '
                              '(data: false)', **ro)
        self.duration = declare_param(self, RUN_DURATION)
        self.wait_for_subscribers = declare(
            'wait_for_subscribers', 1, 'lockstep: publish the first tick only once '
            '/joint_states has this many matched subscriptions (earlier sensors would be '
            'lost)', **ro)
        self.wait_for_wrench_subscribers = declare(
            'wait_for_wrench_subscribers', 0, 'lockstep: and every /feet/<leg>/wrench this many',
            **ro)
        self.wait_for_sensor_subscribers = declare(
            'wait_for_sensor_subscribers', 0, 'lockstep: and /clock, /imu, /sim/feet, '
            '/sim/foot_loads, /sim/joint_work this many (e.g. a recorder)', **ro)
        self.wait_for_imu_subscribers = declare(
            'wait_for_imu_subscribers', 0, 'lockstep: and /imu at least this many (a planner '
            'with posture control, a recorder)', **ro)
        self.wait_for_pose_subscribers = declare(
            'wait_for_pose_subscribers', 0, 'lockstep: and /body/pose this many (the state '
            'publisher, a recorder)', **ro)
        self.wait_for_command_publishers = declare(
            'wait_for_command_publishers', 0, 'lockstep: and the /joint_commands subscription '
            'this many matched publishers (a tick sent earlier could lose its commands)', **ro)
        self.wait_for_recorder = declare(
            'wait_for_recorder', False, 'lockstep: a tick is done only once the recorder '
            f'acknowledged it on {RECORDED_TICK_TOPIC} (lossless recording at any rate)', **ro)
        # only what /sim/foot_loads reports crossings against: the legs' force_threshold
        force_threshold = declare_param(self, replace(FORCE_THRESHOLD, read_only=True))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        guard_parameters(self)

        if self.mode not in MODES:
            raise ValueError(f'parameter mode must be one of {MODES}, got {self.mode!r}')
        self.sim = make_sim(self.scene, 1.0 / rate, interpolation, physics_dt,
                            robot_file or None, v['start_pose'], realism)
        self.sim.force_threshold = force_threshold
        self.sensors = SensorModel(realism, realism_seed,
                                   self.sim.servo.resolution if self.sim.servo else 0.0)
        self.period_ns = int(round(1e9 / rate))
        self.filter = CommandFilter(self.sim.limits)
        self.tick = 0
        self.pending: Dict[str, float] = {}
        self.stats = dict(ticks=0, lockstep_timeouts=0, recorder_timeouts=0, stale_commands=0,
                          future_commands=0, late_ticks=0, watchdog_trips=0,
                          reset_requests=0, pause_requests=0, commands_refused_intruded=0)
        self._recorded = -1     # stamp (ns) of the last tick the recorder acknowledged
        self.waiting_for = ''   # what the last tick lacked when it timed out ('' once one
        # completes again)
        self._last_command_wall: Optional[float] = None
        self._watchdog_tripped = False
        self._wall_start = time.monotonic()
        self._sim_start = 0.0
        self._throttle: Dict[str, float] = {}
        self._tick_wall: deque = deque(maxlen=100_000)   # wall time of each tick, for jitter
        # wall seconds spent stepping the physics and publishing the sensors, summed
        self._spent = dict(physics=0.0, publish=0.0)

        qos = INTERFACE_QOS
        self.out = InterfacePublishers(self, LEGS, JOINT_NAMES)
        self.pub_clock = self.create_publisher(Clock, relative(CLOCK), qos)
        self.pub_feet = self.create_publisher(FeetGroundTruth, relative(SIM_FEET), qos)
        self.pub_loads = self.create_publisher(FootLoads, relative(SIM_FOOT_LOADS), qos)
        self.pub_work = self.create_publisher(JointWork, relative(SIM_JOINT_WORK), qos)
        # the graph's command publishers (the six legs); more matched: a foreign one
        self.command_publishers = PublisherWatch(self.wait_for_command_publishers or None)
        self.sub_cmd = self.create_subscription(
            JointState, relative(JOINT_COMMANDS), self._on_command, COMMAND_READER_QOS,
            event_callbacks=self.command_publishers.callbacks())
        self.sub_recorded = self.create_subscription(
            Header, RECORDED_TICK_TOPIC, self._on_recorded, qos) \
            if self.wait_for_recorder and self.mode == 'lockstep' else None
        self.create_service(Trigger, relative(SIM_RESET), self._on_reset)
        self.create_service(SetBool, relative(SIM_PAUSE), self._on_pause)
        self._next_stats = time.monotonic() + self.stats_period
        self.get_logger().info(
            f'scene {self.scene}, {self.mode}, control {rate:g} Hz, physics dt {physics_dt:g} s '
            f'({self.sim.substeps} substeps), interpolation {interpolation}'
            + (', paused' if self.paused else ''))

    # ----------------------------------------------------------------- parameters, services
    def _on_set_parameters(self, params) -> SetParametersResult:
        result = reject_non_finite(params)
        if result.successful:
            for p in params:
                if p.name == 'lockstep_timeout':
                    setattr(self, p.name, p.value)
        return result

    def _on_reset(self, request, response):
        self.stats['reset_requests'] += 1
        self.sim.reset()
        self.pending.clear()
        response.success, response.message = True, 'reset to the standing keyframe'
        self.get_logger().info(response.message)
        return response

    def _on_pause(self, request, response):
        if request.data and not self.paused:
            self.stats['pause_requests'] += 1
        self.paused = bool(request.data)
        response.success, response.message = True, 'paused' if self.paused else 'running'
        self.get_logger().info(response.message)
        return response

    # ----------------------------------------------------------------------------- commands
    def _warn(self, key: str, text: str, period: float = 2.0) -> None:
        now = time.monotonic()
        if now >= self._throttle.get(key, 0.0):
            self._throttle[key] = now + period
            self.get_logger().warning(text)

    def _on_command(self, msg: JointState) -> None:
        if self.command_publishers.intruded:
            self.stats['commands_refused_intruded'] += 1
            self._warn('intruded', f'command refused: {self.command_publishers.current} '
                       f'publishers on /joint_commands, the graph has '
                       f'{self.command_publishers.expected} (counted '
                       f'{self.stats["commands_refused_intruded"]})')
            return
        if self.mode == 'lockstep':
            stamp = stamp_ns(msg.header.stamp)
            current = self.tick * self.period_ns
            if stamp < current:
                self.stats['stale_commands'] += 1
                self._warn('stale', f'stale command stamped {stamp * 1e-9:.3f} s at tick '
                           f'{current * 1e-9:.3f} s (rejected; counted '
                           f'{self.stats["stale_commands"]})')
                return
            if stamp > current:
                self.stats['future_commands'] += 1
                self._warn('future', f'command stamped {stamp * 1e-9:.3f} s ahead of tick '
                           f'{current * 1e-9:.3f} s (rejected)')
                return
        res = self.filter.check(msg.name, msg.position, msg.velocity, msg.effort)
        if not res.ok:
            self._warn(res.reason.split(':')[0], f'rejected command: {res.reason} (counted '
                       f'{self.filter.rejected_total})')
            return
        if res.clamped:
            self._warn('clamped', f'clamped to joint limits: {", ".join(res.clamped)}')
        self.pending.update(res.targets)
        self._last_command_wall = time.monotonic()
        if self._watchdog_tripped:
            self._watchdog_tripped = False
            self.get_logger().info('commands resumed')

    def _on_recorded(self, msg: Header) -> None:
        self._recorded = max(self._recorded, stamp_ns(msg.stamp))

    # -------------------------------------------------------------------------------- ticks
    def _apply_and_advance(self) -> None:
        self._tick_wall.append(time.monotonic())    # the tick starts: its period is from here
        t0 = time.perf_counter()
        self.sim.set_targets(self.pending)
        self.pending = {}
        ok = self.sim.advance()
        self._spent['physics'] += time.perf_counter() - t0
        if not ok:
            self.get_logger().error('physics diverged; reset to the standing keyframe '
                                    f'(count {self.sim.physics_resets})')
        self.tick += 1
        self.stats['ticks'] += 1

    def publish_tick(self) -> None:
        t0 = time.perf_counter()
        self._publish_tick()
        self._spent['publish'] += time.perf_counter() - t0

    def _publish_tick(self) -> None:
        s = self.sensors.apply(self.sim.snapshot())     # a less ideal robot (realism.py)
        stamp = _stamp(self.tick * self.period_ns)
        self.pub_clock.publish(Clock(clock=stamp))
        self.out.publish_joints(stamp, s.position.tolist(), s.velocity.tolist(),
                                s.effort.tolist())
        self.out.publish_feet(stamp, s.foot_force, s.foot_torque)
        self.out.publish_pose(stamp, s.base_position, s.base_quat)
        self.out.publish_imu(stamp, s.imu_quat, s.imu_gyro, s.imu_accel)
        if self.ground_truth:
            feet, loads, work = ground_truth_messages(stamp, s, self.sim)
            self.pub_feet.publish(feet)
            self.pub_loads.publish(loads)
            self.pub_work.publish(work)

    def real_time_factor(self) -> float:
        wall = time.monotonic() - self._wall_start
        return (self.sim.time - self._sim_start) / wall if wall > 0 else 0.0

    def stats_items(self) -> Dict[str, str]:
        items = {k: str(v) for k, v in self.stats.items()}
        items.update(waiting_for=self.waiting_for,
                     rejected_commands=str(self.filter.rejected_total),
                     clamped_joints=str(self.filter.clamped),
                     accepted_commands=str(self.filter.accepted),
                     physics_resets=str(self.sim.physics_resets),
                     foreign_command_publishers=str(self.command_publishers.foreign),
                     sim_time=f'{self.sim.time:.3f}',
                     real_time_factor=f'{self.real_time_factor():.3f}')
        items.update({f'rejected_{k}': str(v) for k, v in self.filter.rejected.items()})
        ticks = max(self.stats['ticks'], 1)
        items.update({f'{k}_ms_per_tick': f'{v * 1e3 / ticks:.4f}'
                      for k, v in self._spent.items()})
        if len(self._tick_wall) > 2:
            dt = np.diff(np.array(self._tick_wall)) * 1e3
            items.update(tick_period_median_ms=f'{np.median(dt):.3f}',
                         tick_period_p99_ms=f'{np.percentile(dt, 99):.3f}',
                         tick_period_max_ms=f'{dt.max():.3f}')
        return items

    def publish_stats(self) -> None:
        status = DiagnosticStatus(name='sim_bridge', hardware_id='mujoco')
        bad = self.stats['lockstep_timeouts'] + self.stats['recorder_timeouts'] + \
            self.filter.rejected_total + self.stats['stale_commands'] + \
            self.stats['watchdog_trips']
        status.level = DiagnosticStatus.WARN if bad else DiagnosticStatus.OK
        status.message = 'counted bad input or timeouts' if bad else 'ok'
        status.values = [KeyValue(key=k, value=v) for k, v in self.stats_items().items()]
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = _stamp(self.tick * self.period_ns)
        self.out.diagnostics.publish(arr)

    def _done(self) -> bool:
        return self.duration > 0 and self.tick * self.period_ns >= self.duration * 1e9

    def _ready(self) -> bool:
        if self.mode != 'lockstep':
            return True
        sensors = self.wait_for_sensor_subscribers
        return matched([(self.out.joint_states, self.wait_for_subscribers),
                        *((p, self.wait_for_wrench_subscribers) for p in self.out.wrench.values()),
                        (self.pub_clock, sensors),
                        (self.out.imu, max(sensors, self.wait_for_imu_subscribers)),
                        (self.out.pose, self.wait_for_pose_subscribers),
                        (self.pub_feet, sensors if self.ground_truth else 0),
                        (self.pub_loads, sensors if self.ground_truth else 0),
                        (self.pub_work, sensors if self.ground_truth else 0),
                        (self.sub_cmd, self.wait_for_command_publishers),
                        *(((self.sub_recorded, 1),) if self.sub_recorded else ())])

    def _tick_done(self) -> bool:
        """The current lockstep tick has its 18 joint commands (and its acknowledgement)."""
        return len(self.pending) >= len(JOINT_NAMES) and (
            self.sub_recorded is None or self._recorded >= self.tick * self.period_ns)

    def _tick_missing(self) -> str:
        """What the current lockstep tick still waits for: legs (no command for some of their
        joints) and the recorder; '' when the tick is done."""
        missing = sorted({j.split('_')[0] for j in JOINT_NAMES if j not in self.pending})
        what = [f'legs {" ".join(missing)}'] if missing else []
        if self.sub_recorded is not None and self._recorded < self.tick * self.period_ns:
            what.append('recorder')
        return '; '.join(what)

    def run(self, executor: Executor) -> None:
        """Main loop (lockstep or realtime) until shutdown or the end of the run (duration)."""
        period = self.period_ns * 1e-9
        published = False
        deadline = 0.0
        if self.mode == 'realtime':
            # what exists now (the model, the node) never needs collecting: a full collection
            # of it would delay a tick by milliseconds
            gc.collect()
            gc.freeze()
        while rclpy.ok(context=self.context):
            now = time.monotonic()
            if now >= self._next_stats:
                self._next_stats = now + self.stats_period
                self.publish_stats()
            if self.paused or not published and not self._ready():
                executor.spin_once(timeout_sec=0.05)
                deadline = time.monotonic() + (self.lockstep_timeout
                                               if self.mode == 'lockstep' else period)
                continue
            if not published:
                self._wall_start, self._sim_start = time.monotonic(), self.sim.time
                self.publish_tick()
                published = True
                deadline = time.monotonic() + (self.lockstep_timeout
                                               if self.mode == 'lockstep' else period)
                continue
            if self.mode == 'lockstep':
                if self._tick_done():
                    self.waiting_for = ''
                else:
                    if now < deadline:
                        executor.spin_once(timeout_sec=min(deadline - now, 0.1))
                        continue
                    missing = self.waiting_for = self._tick_missing()
                    key = 'lockstep_timeouts' if missing.startswith('legs') \
                        else 'recorder_timeouts'
                    self.stats[key] += 1
                    self._warn('timeout', f'lockstep timeout at {self.sim.time:.3f} s: no '
                               f'answer from {missing} (counted {self.stats[key]})')
                if self._done():
                    break   # the last tick was answered (or timed out): nothing to advance
                self._apply_and_advance()
                self.publish_tick()
                deadline = time.monotonic() + self.lockstep_timeout
            else:
                if now < deadline:
                    executor.spin_once(timeout_sec=deadline - now)
                    continue
                if self._done():
                    break
                if now - deadline > period:
                    self.stats['late_ticks'] += 1
                    deadline = now
                self._check_watchdog(now)
                self._apply_and_advance()
                self.publish_tick()
                deadline += period
        self.publish_stats()
        if rclpy.ok(context=self.context):
            wait_for_acks(self)   # the last tick reaches every subscriber before we exit

    def _check_watchdog(self, now: float) -> None:
        if self._last_command_wall is None or self._watchdog_tripped:
            return
        if now - self._last_command_wall > self.command_timeout:
            self._watchdog_tripped = True
            self.stats['watchdog_trips'] += 1
            self.pending.clear()
            self.get_logger().warning(
                f'no command for {now - self._last_command_wall:.2f} s (> command_timeout '
                f'{self.command_timeout:g} s): holding the last commanded posture')
            self.publish_stats()        # a trip is on /diagnostics at once

    def log_stats(self) -> None:
        self.get_logger().info('stats: ' + ', '.join(f'{k}={v}' for k, v in
                                                     self.stats_items().items()))


def main(args=None) -> int:
    return run_node(SimBridge, 'sim_bridge', args)


if __name__ == '__main__':
    raise SystemExit(main())
