"""The simulation proper: one `step(dt)` moves the robot, docks it, and samples its sensors in sim time."""
from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Optional, Protocol, Tuple

import numpy as np

from mailbot_perception.maps import Map, Post

from .camera import CameraModel, CameraRenderer
from .hazards import Hazards, Sensed
from .kinematics import AXLE_M, Pose, integrate
from .world import LineSensorGeometry, Reading, World


class RobotBase(Protocol):
    """What the simulator needs of the robot's hardware: create_driver's VirtualCreate provides it."""

    @property
    def wheel_speeds(self) -> Tuple[float, float]: ...       # (left, right) m/s actually turning
    @property
    def seeking_dock(self) -> bool: ...
    @property
    def docked(self) -> bool: ...
    def set_docked(self, docked: bool) -> None: ...
    def step(self, dt: float) -> None: ...                   # encoders and battery over dt sim seconds
    def set_hazard_sensors(self, bump_left: bool, bump_right: bool, light_bits: int,
                           light_signals: Tuple[int, ...], cliffs: Tuple[bool, bool, bool, bool],
                           lifted: bool) -> None: ...


@dataclass(frozen=True)
class SimConfig:
    line: LineSensorGeometry = LineSensorGeometry()
    camera: CameraModel = CameraModel()
    code_size: float = 0.12          # printed QR sheet side, quiet zone included (m)
    line_period: float = 0.05        # sim seconds between line-sensor samples
    camera_period: float = 0.1       # sim seconds between camera frames (the paper's 10 Hz)
    physics_dt: float = 0.01         # longest single integration step
    line_flicker: float = 0.0        # probability that one sensor of a sample reads the wrong way
    qr_miss: float = 0.0             # probability that a frame with a code in view comes out unreadable
    dock_radius: float = 0.3         # Seek Dock within this distance of the dock post docks
    dock_time: float = 1.0           # sim seconds the Seek Dock manoeuvre takes
    undock_distance: float = 0.05    # moving this far from the docked spot breaks the contacts
    axle: float = AXLE_M
    seed: int = 0
    floor_texture: bool = True       # False: a plain floor (frames compress well: small bags)
    wheel_slip: float = 0.0          # std of each wheel's ground speed over its encoder speed (0.05: 5 %)
    slip_period: float = 0.25        # sim seconds one draw of the slip lasts (floor patches, not jitter)


@dataclass
class Samples:
    """Sensor samples that fell due during one step (None: not due)."""
    line: Optional[Reading] = None
    frame: Optional[np.ndarray] = None   # the renderer's buffer: copy or publish before the next step
    frame_post: Optional[str] = None     # the post whose code the frame shows
    docked_changed: bool = False


class Simulation:
    """World + robot pose + hardware; deterministic given the seed and the commands the robot receives."""

    def __init__(self, world_map: Map, robot: RobotBase, start: Pose,
                 config: SimConfig = SimConfig(), hazards: Optional[Hazards] = None) -> None:
        self.config = config
        self.hazards = hazards or Hazards()
        self.sensed = Sensed()
        self.world = World(world_map, config.line, config.dock_radius)
        self.robot = robot
        self.pose = start
        self.time = 0.0
        self.distance = 0.0
        self.camera = CameraRenderer(config.camera, config.code_size, seed=config.seed,
                                     floor_texture=config.floor_texture)
        self._rng = random.Random(config.seed)
        self._next_line = 0.0
        self._next_frame = 0.0
        self._seek_time = 0.0
        self._dock_spot: Optional[Tuple[float, float]] = (start.x, start.y) if robot.docked else None
        self.frames_with_code = 0
        self.frames_missed = 0
        # its own stream, so that turning slip on leaves the flicker and missed frames as they were
        self._slip_rng = random.Random(config.seed * 7919 + 1)
        self._slip = (1.0, 1.0)
        self._next_slip = 0.0

    # ---------------------------------------------------------------- time

    def step(self, dt: float) -> Samples:
        """Advance dt sim seconds (in physics_dt pieces) and return the sensor samples that fell due."""
        out = Samples()
        remaining = dt
        while remaining > 1e-12:
            h = min(self.config.physics_dt, remaining)
            out.docked_changed |= self._physics(h)
            remaining -= h
            self.time += h
        if self.time + 1e-9 >= self._next_line:
            out.line = self.line_reading()
            self._next_line = next_tick(self._next_line, self.config.line_period, self.time)
        if self.time + 1e-9 >= self._next_frame:
            out.frame, out.frame_post = self.camera_frame()
            self._next_frame = next_tick(self._next_frame, self.config.camera_period, self.time)
        return out

    def _physics(self, h: float) -> bool:
        if self.hazards:
            self._sense_hazards()
        left, right = self.robot.wheel_speeds
        self.robot.step(h)   # the encoders count the commanded turning; slip moves the body otherwise
        if self.config.wheel_slip > 0.0:
            left, right = self._slipped(left, right)
        if left or right:
            before = self.pose
            pose = integrate(self.pose, left, right, h, self.config.axle)
            if not self.hazards.blocks(pose, self.time):   # the robot cannot drive through a person
                self.pose = pose
                self.distance += math.hypot(self.pose.x - before.x, self.pose.y - before.y)
        return self._docking(h)

    def _sense_hazards(self) -> None:
        sensed = self.hazards.sense(self.pose, self.time)
        if sensed != self.sensed:
            self.sensed = sensed
            self.robot.set_hazard_sensors(sensed.bump_left, sensed.bump_right, sensed.light_bits,
                                          sensed.light_signals, sensed.cliffs, sensed.lifted)

    def _slipped(self, left: float, right: float) -> Tuple[float, float]:
        if self.time + 1e-9 >= self._next_slip:
            sigma = self.config.wheel_slip
            self._slip = (1.0 + self._slip_rng.gauss(0.0, sigma), 1.0 + self._slip_rng.gauss(0.0, sigma))
            self._next_slip = next_tick(self._next_slip, self.config.slip_period, self.time)
        return left * self._slip[0], right * self._slip[1]

    def _docking(self, h: float) -> bool:
        """Seek Dock near the dock post docks after dock_time; driving off the spot undocks."""
        robot = self.robot
        if robot.docked:
            spot = self._dock_spot
            if spot is not None and math.hypot(self.pose.x - spot[0], self.pose.y - spot[1]) > self.config.undock_distance:
                robot.set_docked(False)
                self._dock_spot = None
                return True
            return False
        if robot.seeking_dock and self.world.near_dock(self.pose):
            self._seek_time += h
            if self._seek_time >= self.config.dock_time:
                robot.set_docked(True)
                self._dock_spot = (self.pose.x, self.pose.y)
                self._seek_time = 0.0
                return True
        else:
            self._seek_time = 0.0
        return False

    # ---------------------------------------------------------------- sensors

    def line_reading(self) -> Reading:
        """The bar's reading now, each sensor flipped with probability line_flicker."""
        reading = self.world.line_reading(self.pose)
        p = self.config.line_flicker
        if p > 0.0:
            reading = tuple(v ^ 1 if self._rng.random() < p else v for v in reading)  # type: ignore[assignment]
        return reading

    def post_in_view(self) -> Optional[Post]:
        """The post whose whole code sheet the camera sees now, if any."""
        cx, cy, radius = self.camera.view_circle(self.pose)
        candidates = self.world.posts_within(cx, cy, radius)
        if not candidates:
            return None
        h = self.camera.homography(self.pose)
        for post in candidates:
            if self.camera.fully_in_view(self.pose, post, h):
                return post
        return None

    def camera_frame(self) -> Tuple[np.ndarray, Optional[str]]:
        """A frame now; a code in view is drawn unless this frame is a missed one (qr_miss)."""
        post = self.post_in_view()
        if post is not None:
            self.frames_with_code += 1
            if self.config.qr_miss > 0.0 and self._rng.random() < self.config.qr_miss:
                self.frames_missed += 1
                post = None
        return self.camera.render(self.pose, post), (post.name if post else None)


def next_tick(scheduled: float, period: float, now: float) -> float:
    """The next sample time after `now` on the period grid (skipping samples a long step jumped over)."""
    nxt = scheduled + period
    if nxt <= now + 1e-9:
        nxt = scheduled + period * (math.floor((now - scheduled) / period + 1e-9) + 1)
    return nxt
