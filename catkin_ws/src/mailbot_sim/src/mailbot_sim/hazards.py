"""What the tunnels put in the robot's way, simulated: obstacles on the tape, cliff edges, a lift.

Each comes as one mapping of the sim's `~hazards` list (YAML), placed on the map by coordinates
(`x`, `y`) or on the tape (`between: [postA, postB]`, `at`: 0..1 along that edge):

    {kind: obstacle, between: [post3, post4], at: 0.5, radius: 0.2, stays: 15}
        a person (or, with a long `stays`, a cart) standing there from sim time `start` (0); it
        leaves `stays` seconds after the robot first senses it (never, if `stays` is not given)
    {kind: cliff, between: [post3, post4], at: 0.7, depth: 0.4, width: 1.0}
        a stairwell: no floor in a depth x width rectangle there, `depth` along the edge
    {kind: lift, between: [post3, post4], at: 0.3, lasts: 4}   (or `start: 40` in sim seconds)
        someone picks the robot up when it first passes there (or at that time) and puts it down
        where it was `lasts` seconds later

`sense(pose, time)` gives what the Create's sensors report (bumpers, light bumper bits and
signals, the four cliff sensors, the wheel drops), as the real robot's packets carry them.
Geometry of a Create 2: 0.17 m radius; the light bumper sees about 12 cm ahead of the bumper in six
sectors; the cliff sensors sit under the bumper's front edge. No rospy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, List, Mapping, Optional, Sequence, Tuple

from mailbot_perception.maps import Map

from .kinematics import Pose, wrap

ROBOT_RADIUS = 0.17
LIGHT_RANGE = 0.12
CONTACT = 0.005
# light bumper sectors, left to right (degrees off the heading: lower, upper bound)
LIGHT_SECTORS = ((50, 90), (20, 50), (0, 20), (-20, 0), (-50, -20), (-90, -50))
# cliff sensors: (angle off the heading in degrees, distance from the centre in m), left to right
CLIFF_SENSORS = ((70, 0.155), (22, 0.16), (-22, 0.16), (-70, 0.155))


class HazardError(ValueError):
    """A `~hazards` entry that cannot be placed: says which entry and why."""


@dataclass
class Obstacle:
    x: float
    y: float
    radius: float = 0.2
    start: float = 0.0
    stays: Optional[float] = None     # s after first sensed; None = for good
    first_sensed: Optional[float] = None

    def present(self, now: float) -> bool:
        if now < self.start:
            return False
        return self.first_sensed is None or self.stays is None or now < self.first_sensed + self.stays


@dataclass(frozen=True)
class CliffEdge:
    cx: float
    cy: float
    ux: float                         # unit vector along `depth`
    uy: float
    depth: float
    width: float

    def contains(self, x: float, y: float) -> bool:
        dx, dy = x - self.cx, y - self.cy
        along = dx * self.ux + dy * self.uy
        across = -dx * self.uy + dy * self.ux
        return abs(along) <= self.depth / 2 and abs(across) <= self.width / 2


@dataclass
class Lift:
    lasts: float
    start: Optional[float] = None     # sim time, or None: when the robot first passes (x, y)
    x: float = 0.0
    y: float = 0.0
    began: Optional[float] = None

    def active(self, pose: Pose, now: float) -> bool:
        if self.began is None:
            due = (now >= self.start) if self.start is not None else \
                math.hypot(pose.x - self.x, pose.y - self.y) < 0.1
            if not due:
                return False
            self.began = now
        return now < self.began + self.lasts


@dataclass(frozen=True)
class Sensed:
    bump_left: bool = False
    bump_right: bool = False
    light_bits: int = 0
    light_signals: Tuple[int, ...] = (0,) * 6
    cliffs: Tuple[bool, bool, bool, bool] = (False,) * 4
    lifted: bool = False


@dataclass
class Hazards:
    obstacles: List[Obstacle] = field(default_factory=list)
    cliffs: List[CliffEdge] = field(default_factory=list)
    lifts: List[Lift] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.obstacles or self.cliffs or self.lifts)

    def sense(self, pose: Pose, now: float) -> Sensed:
        lifted = any(lift.active(pose, now) for lift in self.lifts)
        if lifted:
            return Sensed(cliffs=(True,) * 4, lifted=True)   # nothing under any sensor
        bump_left = bump_right = False
        bits, signals = 0, [0] * 6
        for ob in self.obstacles:
            if not ob.present(now):
                continue
            dx, dy = ob.x - pose.x, ob.y - pose.y
            dist = math.hypot(dx, dy)
            gap = dist - ob.radius - ROBOT_RADIUS
            bearing = math.degrees(wrap(math.atan2(dy, dx) - pose.yaw))
            half = math.degrees(math.asin(min(1.0, ob.radius / max(dist, 1e-6))))
            if gap > LIGHT_RANGE or abs(bearing) - half > 90:
                continue
            if ob.first_sensed is None:
                ob.first_sensed = now
            for i, (lo, hi) in enumerate(LIGHT_SECTORS):
                if bearing - half <= hi and bearing + half >= lo:
                    bits |= 1 << i
                    signals[i] = max(signals[i], int(4095 * (1.0 - max(0.0, gap) / LIGHT_RANGE)))
            if gap <= CONTACT:
                bump_left |= bearing > -15
                bump_right |= bearing < 15
        cliffs = tuple(any(edge.contains(*pose.forward(r * math.cos(math.radians(a)), r * math.sin(math.radians(a))))
                           for edge in self.cliffs) for a, r in CLIFF_SENSORS)
        return Sensed(bump_left, bump_right, bits, tuple(signals), cliffs)  # type: ignore[arg-type]

    def blocks(self, pose: Pose, now: float) -> bool:
        """True if the robot's body would overlap an obstacle there (it cannot drive through)."""
        return any(ob.present(now) and math.hypot(ob.x - pose.x, ob.y - pose.y) < ob.radius + ROBOT_RADIUS
                   for ob in self.obstacles)


# ---------------------------------------------------------------- reading ~hazards

_KEYS = {"obstacle": {"radius", "start", "stays"}, "cliff": {"depth", "width"}, "lift": {"lasts", "start"}}


def parse_hazards(entries: Any, world_map: Map) -> Hazards:
    """Hazards from the `~hazards` list; HazardError naming the entry (its index and kind) if bad."""
    if entries in (None, ""):
        return Hazards()
    if not isinstance(entries, list):
        raise HazardError(f"~hazards must be a list of mappings, not {type(entries).__name__}")
    out = Hazards()
    for i, entry in enumerate(entries):
        where = f"~hazards[{i}]"
        if not isinstance(entry, Mapping) or entry.get("kind") not in _KEYS:
            raise HazardError(f"{where}: needs kind: obstacle, cliff or lift (got {entry!r})")
        kind = entry["kind"]
        unknown = set(entry) - _KEYS[kind] - {"kind", "x", "y", "between", "at"}
        if unknown:
            raise HazardError(f"{where} ({kind}): unknown key(s) {', '.join(sorted(unknown))}")
        try:
            _add(out, kind, entry, world_map)
        except (TypeError, ValueError) as e:
            raise HazardError(f"{where} ({kind}): {e}") from None
    return out


def _number(entry: Mapping, key: str, default: Optional[float] = None, positive: bool = False) -> Optional[float]:
    value = entry.get(key, default)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{key} must be a finite number, not {value!r}")
    if positive and value <= 0:
        raise ValueError(f"{key} must be positive, not {value}")
    return float(value)


def _place(entry: Mapping, world_map: Map, need_place: bool = True) -> Optional[Tuple[float, float, float, float]]:
    """(x, y, ux, uy): the point and the direction of the tape there (x axis for coordinates)."""
    if "between" in entry:
        between = entry["between"]
        if not (isinstance(between, Sequence) and len(between) == 2):
            raise ValueError(f"between must be two post names, not {between!r}")
        for name in between:
            why = world_map.not_a_post(str(name))
            if why is not None:
                raise ValueError(f"between: {why}")
        a, b = (world_map.post(str(n)) for n in between)
        if str(between[1]) not in world_map.neighbours(str(between[0])):
            raise ValueError(f"between: no edge {between[0]} - {between[1]} on map '{world_map.name}'")
        at = _number(entry, "at", 0.5)
        if not 0.0 <= at <= 1.0:
            raise ValueError(f"at must be in 0..1 along the edge, not {at}")
        length = math.hypot(b.x - a.x, b.y - a.y)
        return a.x + (b.x - a.x) * at, a.y + (b.y - a.y) * at, (b.x - a.x) / length, (b.y - a.y) / length
    if "x" in entry or "y" in entry:
        return _number(entry, "x"), _number(entry, "y"), 1.0, 0.0
    if need_place:
        raise ValueError("needs a place: x and y, or between: [postA, postB] with at")
    return None


def _add(out: Hazards, kind: str, entry: Mapping, world_map: Map) -> None:
    if kind == "obstacle":
        x, y, _, _ = _place(entry, world_map)
        out.obstacles.append(Obstacle(x, y, _number(entry, "radius", 0.2, positive=True),
                                      _number(entry, "start", 0.0), _number(entry, "stays", None, positive=True)))
    elif kind == "cliff":
        x, y, ux, uy = _place(entry, world_map)
        out.cliffs.append(CliffEdge(x, y, ux, uy, _number(entry, "depth", 0.4, positive=True),
                                    _number(entry, "width", 1.0, positive=True)))
    else:
        place = _place(entry, world_map, need_place=False)
        start = _number(entry, "start", None)
        if (place is None) == (start is None):
            raise ValueError("needs either a place (x, y or between/at) or a start time, not both")
        lift = Lift(_number(entry, "lasts", 3.0, positive=True), start)
        if place is not None:
            lift.x, lift.y = place[0], place[1]
        out.lifts.append(lift)
