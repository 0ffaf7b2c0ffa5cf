"""The simulated floor of a map: tape segments from its edges, the line sensor over them, posts, dock."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from mailbot_perception.maps import Map, Post

from .kinematics import Pose, wrap

Reading = Tuple[int, int, int]  # left, centre, right; 0 = tape under the sensor, 1 = floor

CENTER: Reading = (1, 0, 1)
ACROSS: Reading = (0, 0, 0)
LOST: Reading = (1, 1, 1)


@dataclass(frozen=True)
class LineSensorGeometry:
    """Where the three reflectance sensors sit on the robot and how wide a tape they see.

    Defaults: bar 0.12 m ahead of the wheel axle, sensors 3 cm apart, 2.5 cm tape. A sensor reads the
    tape when its centre is within `tape_width / 2 + spot_radius` of the tape's centre line, so with the
    defaults the centred robot reads (1, 0, 1), a 1.3-4.7 cm drift lights a side sensor (with the
    centre between 1.3 and 1.7 cm) and beyond 4.7 cm the line is lost; there is no blind gap between
    sensors, as on the real bar where each diode sees a spot, not a point.
    """
    ahead: float = 0.12
    spacing: float = 0.03
    tape_width: float = 0.025
    spot_radius: float = 0.005

    @property
    def reach(self) -> float:
        return self.tape_width / 2.0 + self.spot_radius

    def sensor_points(self, pose: Pose) -> List[Tuple[float, float]]:
        """Map coordinates of the left, centre and right sensors."""
        return [pose.forward(self.ahead, self.spacing), pose.forward(self.ahead, 0.0),
                pose.forward(self.ahead, -self.spacing)]


class World:
    """Tape, posts and dock of one map, with the geometric queries the sensors need."""

    def __init__(self, world_map: Map, line: LineSensorGeometry = LineSensorGeometry(),
                 dock_radius: float = 0.3) -> None:
        self.map = world_map
        self.line = line
        self.dock_radius = dock_radius
        starts, ends = [], []
        for edge in world_map.edges:
            for p, q in zip(edge.tape, edge.tape[1:]):
                starts.append(p)
                ends.append(q)
        self._p0 = np.array(starts, dtype=float)
        self._d = np.array(ends, dtype=float) - self._p0
        self._len2 = np.maximum((self._d ** 2).sum(axis=1), 1e-12)
        self._posts: List[Post] = list(world_map.posts.values())
        self._post_xy = np.array([p.xy for p in self._posts], dtype=float)

    @property
    def segment_count(self) -> int:
        return len(self._p0)

    def distance_to_tape(self, points) -> np.ndarray:
        """Distance of each (x, y) point to the nearest tape centre line."""
        pts = np.asarray(points, dtype=float).reshape(-1, 1, 2)
        rel = pts - self._p0                                   # (k, n, 2)
        t = np.clip((rel * self._d).sum(axis=2) / self._len2, 0.0, 1.0)
        nearest = self._p0 + t[..., None] * self._d
        return np.sqrt(((pts - nearest) ** 2).sum(axis=2)).min(axis=1)

    def line_reading(self, pose: Pose) -> Reading:
        """The bar's raw (left, centre, right) reading at this pose, noise-free."""
        dist = self.distance_to_tape(self.line.sensor_points(pose))
        reach = self.line.reach
        return tuple(0 if d <= reach else 1 for d in dist)  # type: ignore[return-value]

    def posts_within(self, x: float, y: float, radius: float) -> List[Post]:
        """Posts whose point is within `radius` of (x, y), nearest first."""
        d2 = ((self._post_xy - (x, y)) ** 2).sum(axis=1)
        idx = np.nonzero(d2 <= radius * radius)[0]
        return [self._posts[i] for i in idx[np.argsort(d2[idx])]]

    def near_dock(self, pose: Pose) -> Optional[str]:
        """The dock post within `dock_radius` of the robot's centre, if any."""
        for name in self.map.docks:
            post = self.map.post(name)
            if math.hypot(post.x - pose.x, post.y - pose.y) <= self.dock_radius:
                return name
        return None

    def start_pose(self, post_name: str) -> Pose:
        """The robot's centre on `post_name`, heading along the post's first edge."""
        if self.map.not_a_post(post_name):
            raise ValueError(f"start post {self.map.not_a_post(post_name)}")
        post = self.map.post(post_name)
        neighbours = self.map.neighbours(post_name)
        if not neighbours:
            return Pose(post.x, post.y, 0.0)
        tape = self.map.edge(post_name, neighbours[0]).tape_from(post_name)
        return Pose(post.x, post.y, wrap(math.atan2(tape[1][1] - tape[0][1], tape[1][0] - tape[0][0])))
