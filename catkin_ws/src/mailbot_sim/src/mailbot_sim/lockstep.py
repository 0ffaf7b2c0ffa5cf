"""The whole robot in one process, in lockstep: the nodes' own cores under one simulated clock, no master.

What `launch/sim.launch` runs as a ROS graph, wired here by plain calls, each core exactly the class
its node wraps:

    Simulation (world, kinematics, line sensor, rendered camera frames)
      LoopbackCreate (the virtual Create 2's OI, bytes on an in-memory line)
        CreateDriver (the create_driver node's core) -> charge ratio at the node's 10 Hz
          battery_message (battery_translator)                      -> perceptions
      SensorCore (sensor_node: line + QR decoding + PostTracker) 10 Hz -> perceptions, postPoint
        Navigator (navigator)                                        -> perceptions
      SaviLoop + LatchedPerceptions / PerceptionQueue (reasoner, mailbot.asl) -> actions, outbox
        Translator (action_translator) 20 Hz -> cmd_vel / dock / undock / setDestination -> driver

Time is the simulator's clock in steps of `Rates.tick` (the sim node's /clock step); each node
ticks at its launch-file rate with a fixed phase, and a message is delivered as soon as it is
published, one reasoning cycle per perception message. Nothing reads the wall clock (the cycle's
own cost aside, which no decision uses), so the same spec gives the same run, bit for bit.
"""
from __future__ import annotations

import logging
import math
import random
import time
from collections import deque
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Deque, Dict, List, Optional, Tuple

import numpy as np

from create_driver.driver import CreateDriver, DriverConfig
from create_driver.odometry import Pose2D
from create_driver.virtual_create import LoopbackCreate, scaled_battery
from jasonpy import wire
from mailbot_actions.translation import Dock, SetDestination, Speeds, Translator, Undock, Velocity
from mailbot_agent.progress import MILESTONE, MissionWatch, describe_message, mission_messages
from mailbot_agent.savi import LatchedPerceptions, PerceptionQueue, SaviLoop, build_agent
from mailbot_common.share import share_dir
from mailbot_perception.battery import BadCharge, BatteryThresholds, ChargeFilter
from mailbot_perception.maps import Map, default_map_path, load_map
from mailbot_perception.navigation import Navigator, UnknownPost
from mailbot_perception.qr_camera import make_decoder
from mailbot_perception.sensor_core import SensorCore
from mailbot_perception.traffic_gate import Reserve, TrafficGate
from mailbot_report.mission_log import MissionLog

from .faults import Faults, FaultInjector
from .kinematics import Pose, wrap
from .sim import SimConfig, Simulation, next_tick
from .world import World

_log = logging.getLogger("mailbot_sim.lockstep")


def default_program() -> Path:
    return share_dir("mailbot_agent") / "asl" / "mailbot.asl"


@dataclass(frozen=True)
class Rates:
    """Periods (s) and phases (s into the period) of the nodes, as the launch files run them."""
    tick: float = 0.01              # mailbot_sim's /clock step
    driver: float = 0.1             # create_driver's loop_hz: odom and battery/charge_ratio
    driver_phase: float = 0.0
    sensor: float = 0.1             # sensor_node's ~rate
    sensor_phase: float = 0.03
    translator: float = 0.05        # action_translator's ~rate
    translator_phase: float = 0.01
    again: float = 0.1              # the navigator's ~again_period (only with a traffic manager)
    again_phase: float = 0.07


@dataclass(frozen=True)
class TrialSpec:
    """One lockstep run: the same knobs as mailbot_sim.mission.MissionSpec, plus the faults."""
    missions: Tuple[Tuple[str, str], ...] = (("post1", "post4"),)
    dock: str = "post5"
    map: Path = field(default_factory=default_map_path)
    asl: Path = field(default_factory=default_program)
    start: str = "post1"
    start_offset_m: float = 0.0       # the robot starts this far left of the tape...
    start_offset_deg: float = 0.0     # ...and turned this far left of its heading
    battery: float = 0.9
    drain_factor: float = 1.0
    charge_factor: float = 1.0
    line_flicker: float = 0.0
    qr_miss: float = 0.0
    wheel_slip: float = 0.0
    seed: int = 0
    faults: Faults = Faults()
    latency: float = 0.0              # sim s from a perception's publication to its delivery: a loaded graph
    decoder: str = "zxing"            # the sensor node's ~decoder
    perception: str = "latched"       # the launch files' default; "savi" is the paper's semantics
    latch_max_age: float = 0.25
    request_at: float = 1.0           # sim s when the first mission is sent (the nodes are up)
    gap_s: float = 2.0
    sim_timeout: float = 600.0
    speeds: Speeds = Speeds()
    rates: Rates = Rates()
    corridor_half_width: float = 0.4  # the centre farther than this from any tape is in a wall
    agent_name: str = "0"             # the reasoner's ~agent_name (the robot's name under the mail service)
    trusted: Tuple[str, ...] = ("user",)


@dataclass(frozen=True)
class Event:
    t: float
    what: str                   # gotMail, batteryLow, docked, undocked, resumingMission, delivered, ...
    args: Tuple[str, ...]
    pose: Optional[Tuple[float, float, float]] = None   # the robot's true x, y, yaw then (the bound's Midway)


@dataclass
class TrialResult:
    spec: TrialSpec
    delivered: bool                     # every mission of the spec completed
    completed: int
    reason: str
    sim_time: float                     # from the first request to the end
    wall_time: float
    distance_m: float                   # the true pose's path
    events: List[Event]                 # the milestones, in order
    post_points: List[str]              # each post the robot perceived itself on, in order
    wrong_deliveries: int               # `delivered` said while the robot stood on another post
    failed_reported: int                # mailUpdate(failed, ...) sent
    watchdog_overflows: int
    spiral_searches: int
    spiral_actions: int
    max_cross_track_m: float
    rms_cross_track_m: float
    wall_collisions: int                # times the centre left the corridor round the tape
    cycles: int
    actions: int
    frames: int                         # camera frames rendered and decoded
    charging_s: float                   # sim s on the dock
    trace_digest: str                   # a hash of every action and message with its sim time

    def line(self) -> str:
        """The mission's one-line story (progress of trials.py)."""
        story = " ".join(e.what for e in self.events)
        return (f"{'delivered' if self.delivered else 'FAILED'} in {self.sim_time:.1f} s sim "
                f"({self.wall_time:.2f} s wall): {story}; {self.reason}")


class Lockstep:
    """One run of a TrialSpec; `run()` once.

    `tap(topic, value)`, when set, sees what a node outside the robot would (the fleet's dispatcher):
    `outbox` texts, `postPoint` texts and `battery/charge_ratio` floats. `traffic`, when set, is the
    navigator node's `~traffic` question (`traffic_gate.Reserve`: the node's service client, here a
    call of the manager's core): the navigator goes through the node's own TrafficGate with it
    (None: no traffic management, as one robot)."""

    def __init__(self, spec: TrialSpec, decoder=None, emit: Optional[Callable[[str], None]] = None,
                 traffic: Optional[Reserve] = None) -> None:
        self.spec = spec
        self.emit = emit
        self.tap: Optional[Callable[[str, object], None]] = None
        self.now = 0.0
        self.map: Map = load_map(str(spec.map))
        world = World(self.map)
        start = _offset(world.start_pose(spec.start), spec.start_offset_m, spec.start_offset_deg)
        self.config = SimConfig(line_flicker=spec.line_flicker, qr_miss=spec.qr_miss, wheel_slip=spec.wheel_slip,
                                seed=spec.seed)
        self.robot = LoopbackCreate(charge_ratio=spec.battery, docked=False,
                                    battery=scaled_battery(spec.drain_factor, spec.charge_factor), auto_dock_s=None,
                                    pose=Pose2D(start.x, start.y, start.yaw), seed=spec.seed)
        self.sim = Simulation(self.map, self.robot, start, self.config)
        self.faults = FaultInjector(spec.faults, spec.seed)
        clock = lambda: self.now  # noqa: E731
        # sim.launch's driver parameters: undocking backs off the dock onto the tape, the agent turns
        self.driver = CreateDriver(self.robot.serial, DriverConfig(undock_turn_rad=0.0), clock=clock,
                                   log=self._logger("create_driver"))
        self.sensor = SensorCore(self.map, decoder if decoder is not None else make_decoder(spec.decoder),
                                 log=self._leveled("sensor_node"))
        self.thresholds = BatteryThresholds()
        self.charge_filter = ChargeFilter()       # battery_translator's
        self.battery_dropped = 0
        self.navigator = Navigator(self.map)
        self.gate = TrafficGate(self.navigator, traffic) if traffic is not None else None
        self.translator = Translator(spec.speeds, log=self._leveled("action_translator"))
        agent = build_agent(spec.asl, spec.agent_name, list(spec.trusted), self._on_action, self._on_outbox,
                            warn=self._logger("reasoner"), info=self._logger("reasoner"), debug=lambda m: None,
                            clock=clock)   # .wait in sim time: the same spec, the same run
        if spec.perception == "latched":
            queue: PerceptionQueue = LatchedPerceptions(spec.latch_max_age, clock)
        elif spec.perception == "savi":
            queue = PerceptionQueue(clock)
        else:
            raise ValueError(f"perception must be 'savi' or 'latched', not {spec.perception!r}")
        self.queue = queue
        self.loop = SaviLoop(agent, queue)
        self.agent = agent
        self.log = MissionLog()
        self.events: List[Event] = []
        self.post_points: List[str] = []
        self.wrong_deliveries = 0
        self.failed_reported = 0
        self.watch: Optional[MissionWatch] = None
        self.completed = 0
        self.cycles = 0
        self.frames = 0
        self._bus: Deque[Tuple[float, str, str]] = deque()   # (due, publisher, perceptions text), in publish order
        self._digest = Digest()
        self._cross: List[float] = []
        self._in_wall = False
        self.wall_collisions = 0
        self._docked_since: Optional[float] = None
        self.charging_s = 0.0
        r = spec.rates
        self._timers = [[r.driver_phase, r.driver, self._driver_tick],
                        [r.sensor_phase, r.sensor, self._sensor_tick],
                        [r.translator_phase, r.translator, self._translator_tick]]
        if self.gate is not None:
            self._timers.append([r.again_phase, r.again, self._again_tick])

    # ---------------------------------------------------------------- logging

    def _logger(self, node: str) -> Callable[[str], None]:
        return lambda msg: _log.debug("[%.2f] %s: %s", self.now, node, msg)

    def _leveled(self, node: str) -> Callable[[str, str], None]:
        return lambda level, msg: _log.debug("[%.2f] %s %s: %s", self.now, node, level, msg)

    def trace_digest(self) -> str:
        """The hash of this robot's actions, outbox and inbox so far, with their sim times."""
        return self._digest.hexdigest()

    # ---------------------------------------------------------------- the run

    def run(self) -> TrialResult:
        wall0 = time.perf_counter()
        spec = self.spec
        missions = list(spec.missions)
        next_request = spec.request_at
        next_id = 1
        reason = "sim timeout"
        t_end = spec.request_at + spec.sim_timeout
        tick = spec.rates.tick
        steps = 0
        while True:
            if self.watch is None:
                if not missions:
                    reason = "all missions delivered"
                    break
                if self.now + 1e-9 >= next_request:
                    sender, receiver = missions.pop(0)
                    self._send_mission(sender, receiver, next_id)
                    next_id += 2
            if self.now >= t_end:
                break
            steps += 1
            self.now = round(steps * tick, 9)   # no drift over tens of thousands of steps
            self._step(tick)
            if self.watch is not None and self.watch.failed is not None:
                reason = f"mission failed: {self.watch.failed}"
                break
            if self.watch is not None and self.watch.complete:
                self.watch = None
                self.completed += 1
                next_request = self.now + spec.gap_s
        self.driver.close()
        self.robot.close()
        return self._result(reason, time.perf_counter() - wall0)

    def _send_mission(self, sender: str, receiver: str, first_id: int) -> None:
        self.watch = MissionWatch(sender, receiver)
        for text in mission_messages(sender, receiver, self.spec.dock, first_id):
            self.log.add(self.now, "inbox", text)
            self._digest.add(self.now, "inbox", text)
            self.agent.arch.inbox.put(text)
        self._say(f"mission sent: collect at {sender}, deliver to {receiver}, dock at {self.spec.dock}")

    def _step(self, dt: float) -> None:
        out = self.sim.step(dt)
        now = self.now
        if out.docked_changed:
            self._docking_changed()
        if out.line is not None:
            self.sensor.on_raw(self.faults.line(out.line, now), now)
            self._track(now)
        if out.frame is not None and self.faults.camera_gives_frame(now):
            frame = out.frame                        # the renderer's buffer: the newest frame until the next
            self.frames += 1
            self.sensor.on_frame(lambda: frame, now)
        self.robot.service(now)
        self.driver.poll()
        self._drain()                                # what a loaded graph delivers only now (spec.latency)
        for timer in sorted(self._timers, key=lambda t: t[0]):
            if now + 1e-9 >= timer[0]:
                timer[0] = next_tick(timer[0], timer[1], now)
                timer[2](now)
                self._drain()

    # ---------------------------------------------------------------- the nodes

    def _driver_tick(self, now: float) -> None:
        latest = self.driver.latest
        if latest is None or latest is getattr(self, "_published", None) or not self.driver.connected:
            return
        self._published = latest
        # the topic is a Float32: the translator sees the ratio rounded to single precision
        ratio = float(np.float32(self.faults.charge(latest.state.charge_ratio)))
        self.log.add(now, "battery/charge_ratio", ratio)
        if self.tap is not None:
            self.tap("battery/charge_ratio", ratio)
        try:
            text = self.charge_filter.message(ratio, now, self.thresholds)
        except BadCharge as exc:
            self.battery_dropped += 1
            _log.debug("[%.2f] battery_translator: battery/charge_ratio: %s; no perception made", now, exc)
            return
        self._publish("/battery_translator", text)

    def _sensor_tick(self, now: float) -> None:
        out = self.sensor.tick(now)
        if out.post_point is not None:
            current = wire.parse_literal(out.post_point).args[0]
            if not self.post_points or self.post_points[-1] != str(current):
                self.post_points.append(str(current))
            if self.tap is not None:
                self.tap("postPoint", out.post_point)
            if out.facing is not None:                            # before postPoint, as the node
                try:
                    self.navigator.on_facing(out.facing)
                except (wire.WireError, UnknownPost):
                    pass
            self._publish("/sensor_node", out.perceptions)   # published after postPoint...
            self._navigator(out.post_point)                       # ...which the navigator answers
        elif out.perceptions is not None:
            self._publish("/sensor_node", out.perceptions)

    def _navigator(self, post_point: str) -> None:
        # as the navigator node: through the traffic gate when there is a manager (None: one robot)
        answer_for = self.gate.on_post_point if self.gate is not None else self.navigator.on_post_point
        try:
            text = answer_for(post_point).literal
        except (wire.WireError, UnknownPost):
            return
        self._publish("/navigator", text)

    def _again_tick(self, now: float) -> None:
        # the navigator node's ~again_period timer: the last post point answered again while it stands there
        try:
            answer = self.gate.again()
        except (wire.WireError, UnknownPost):
            return
        if answer is not None:
            self._publish("/navigator", answer.literal)

    def _translator_tick(self, now: float) -> None:
        self._command(self.translator.tick(now))

    def _publish(self, source: str, text: str) -> None:
        self._bus.append((self.now + self.spec.latency, source, text))

    def _drain(self) -> None:
        """Deliver what was published and is due, in order: each perception message is one reasoning cycle."""
        while self._bus and self._bus[0][0] <= self.now + 1e-9:
            _, source, text = self._bus.popleft()
            if source == "/sensor_node":
                try:
                    self._command(self.translator.on_perceptions(text, self.now))
                except wire.WireError:
                    pass
            self.queue.put(text, source)
            report = self.loop.step(0)
            if report is not None:
                self.cycles += 1

    def _on_action(self, text: str) -> None:
        self.log.add(self.now, "actions", text)
        self._digest.add(self.now, "actions", text)
        self._command(self.translator.on_action(text, self.now))

    def _command(self, commands) -> None:
        for c in commands:
            if isinstance(c, Velocity):
                self.driver.set_velocity(c.linear, c.angular)
            elif isinstance(c, Dock):
                self.driver.dock()
            elif isinstance(c, Undock):
                self.driver.undock()
            elif isinstance(c, SetDestination):
                try:
                    self.navigator.on_destination(c.post)
                except (wire.WireError, UnknownPost):
                    pass

    def _on_outbox(self, text: str) -> None:
        self.log.add(self.now, "outbox", text)
        self._digest.add(self.now, "outbox", text)
        if self.tap is not None:
            self.tap("outbox", text)
        try:
            progress = describe_message(text)
        except ValueError:
            return
        if progress.goal == "mailUpdate" and progress.what == "failed":
            self.failed_reported += 1
        if progress.level == MILESTONE:
            pose = self.sim.pose
            self.events.append(Event(self.now, progress.what if progress.goal == "mailUpdate" else progress.goal,
                                     progress.args, (pose.x, pose.y, pose.yaw)))
            self._say(progress.text)
            if progress.goal == "mailUpdate" and progress.what == "delivered" and progress.args:
                self._check_delivery(progress.args[0])
        if self.watch is not None:
            self.watch.feed(progress)

    # ---------------------------------------------------------------- measurements

    def _check_delivery(self, receiver: str) -> None:
        post = self.map.posts.get(receiver)
        pose = self.sim.pose
        if post is None or math.hypot(pose.x - post.x, pose.y - post.y) > 0.3:
            self.wrong_deliveries += 1

    def _track(self, now: float) -> None:
        pose = self.sim.pose
        d = float(self.sim.world.distance_to_tape([(pose.x, pose.y)])[0])
        self._cross.append(d)
        inside = d > self.spec.corridor_half_width
        if inside and not self._in_wall:
            self.wall_collisions += 1
        self._in_wall = inside

    def _docking_changed(self) -> None:
        if self.robot.docked:
            self._docked_since = self.now
        elif self._docked_since is not None:
            self.charging_s += self.now - self._docked_since
            self._docked_since = None

    def _say(self, text: str) -> None:
        if self.emit is not None:
            self.emit(f"[t={self.now:7.1f}s] {text}")

    def _result(self, reason: str, wall: float) -> TrialResult:
        s = self.log.summary()
        cross = self._cross or [0.0]
        return TrialResult(
            spec=self.spec, delivered=self.completed == len(self.spec.missions), completed=self.completed,
            reason=reason, sim_time=round(self.now - self.spec.request_at, 6), wall_time=wall,
            distance_m=self.sim.distance, events=self.events, post_points=self.post_points,
            wrong_deliveries=self.wrong_deliveries, failed_reported=self.failed_reported,
            watchdog_overflows=s.watchdog_overflows, spiral_searches=s.spiral_searches,
            spiral_actions=s.spiral_actions, max_cross_track_m=max(cross),
            rms_cross_track_m=math.sqrt(sum(c * c for c in cross) / len(cross)),
            wall_collisions=self.wall_collisions, cycles=self.cycles, actions=s.actions, frames=self.frames,
            charging_s=self.charging_s, trace_digest=self.trace_digest())


def _offset(pose: Pose, left_m: float, deg: float) -> Pose:
    x, y = pose.forward(0.0, left_m)
    return Pose(x, y, wrap(pose.yaw + math.radians(deg)))


class Digest:
    """A running hash of (sim time, topic, text): two runs with equal digests did the same things."""

    def __init__(self) -> None:
        import hashlib
        self._h = hashlib.sha256()

    def add(self, t: float, topic: str, text: str) -> None:
        self._h.update(f"{t:.6f} {topic} {text}\n".encode())

    def hexdigest(self) -> str:
        return self._h.hexdigest()


def run_trial(spec: TrialSpec, decoder=None, emit: Optional[Callable[[str], None]] = None) -> TrialResult:
    return Lockstep(spec, decoder, emit).run()


__all__ = ["Rates", "TrialSpec", "TrialResult", "Event", "Lockstep", "run_trial"]
