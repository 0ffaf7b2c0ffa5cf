"""Several robots in one simulated world: one Simulation each, stepped under one clock, and contacts.

Each robot keeps everything of its own (its virtual Create 2, line sensor, camera, battery, noise
streams); what they share is the map and the time. Two robots are discs `ROBOT_DIAMETER` wide, so
they touch when their centres are closer than that: each new touch of a pair is one collision,
counted and logged. The simulator does not push the bodies apart (the robot cannot feel another
one except by its bumper, which a real Create would report: out of scope here), so a collision is a
fact to count, never something the run depends on.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from mailbot_perception.maps import Map

from .hazards import Hazards
from .kinematics import Pose
from .sim import RobotBase, Samples, SimConfig, Simulation

_log = logging.getLogger("mailbot_sim.fleet")

ROBOT_DIAMETER = 0.34   # the Create 2's body, metres


@dataclass(frozen=True)
class Contact:
    """Two robots started touching at sim time t, their centres `distance` apart."""
    t: float
    a: str
    b: str
    distance: float

    def __str__(self) -> str:
        return f"t={self.t:.2f} s: {self.a} and {self.b} collided (centres {self.distance:.2f} m apart)"


class Contacts:
    """Robot-to-robot contact detection: one collision per pair each time it starts touching."""

    def __init__(self, diameter: float = ROBOT_DIAMETER, log: Optional[Callable[[str], None]] = None) -> None:
        if not diameter > 0:
            raise ValueError(f"robot diameter must be > 0, not {diameter}")
        self.diameter = diameter
        self.log = log if log is not None else _log.warning
        self.collisions: List[Contact] = []
        self._touching: set = set()

    @property
    def count(self) -> int:
        return len(self.collisions)

    def update(self, t: float, poses: Mapping[str, Pose]) -> List[Contact]:
        """The contacts that began now, given every robot's pose."""
        names = sorted(poses)
        new: List[Contact] = []
        touching = set()
        for i, a in enumerate(names):
            pa = poses[a]
            for b in names[i + 1:]:
                pb = poses[b]
                d = math.hypot(pa.x - pb.x, pa.y - pb.y)
                if d < self.diameter:
                    touching.add((a, b))
                    if (a, b) not in self._touching:
                        new.append(Contact(t, a, b, d))
        self._touching = touching
        for c in new:
            self.collisions.append(c)
            self.log(str(c))
        return new


@dataclass(frozen=True)
class RobotEntry:
    """One robot of the sim node's `~robots`: its name (namespace and agent), start post, battery."""
    name: str
    start: str
    battery: float = 0.8
    docked: bool = False


def default_starts(world_map: Map) -> List[str]:
    """Where robots start when not told: the map's docks first (one robot per dock), then its other posts."""
    return list(world_map.docks) + [p for p in world_map.posts if p not in world_map.docks]


def parse_robots(value, world_map: Map, battery: float = 0.8, starts: Sequence[str] = (),
                 batteries: Sequence[float] = ()) -> List[RobotEntry]:
    """The `~robots` parameter: a list of names or of {name, start, battery, docked} mappings, or a
    count (robots mailbot1..N, robot k on `starts[k]` with `batteries[k]` when given, as a launch
    file passes them); ValueError naming the entry and why for a bad one."""
    if isinstance(value, bool) or not isinstance(value, (int, list, tuple)):
        raise ValueError(f"~robots must be a count or a list of robots, not {value!r}")
    if isinstance(value, int):
        if value < 1:
            raise ValueError(f"~robots must be at least 1, not {value}")
        for what, given in (("~starts", starts), ("~batteries", batteries)):
            if len(given) > value:
                raise ValueError(f"{what} names {len(given)} robots but ~robots is {value}: {list(given)}")
        value = [dict({"name": f"mailbot{k + 1}"}, **({"start": starts[k]} if k < len(starts) else {}),
                      **({"battery": batteries[k]} if k < len(batteries) else {})) for k in range(value)]
    elif starts or batteries:
        raise ValueError("~starts and ~batteries go with a count of ~robots; give them in each robot's entry")
    free = [p for p in default_starts(world_map) if p not in {e.get("start") for e in value if isinstance(e, dict)}]
    out: List[RobotEntry] = []
    for k, item in enumerate(value):
        entry = {"name": item} if isinstance(item, str) else item
        where = f"~robots[{k}]"
        if not isinstance(entry, dict):
            raise ValueError(f"{where}: a robot is a name or a mapping with name, start, battery, docked; not {item!r}")
        unknown = sorted(set(entry) - {"name", "start", "battery", "docked"})
        if unknown:
            raise ValueError(f"{where}: unknown key {unknown[0]!r} (keys: name, start, battery, docked)")
        name = entry.get("name")
        if not isinstance(name, str) or not name.isidentifier() or not name[0].islower():
            raise ValueError(f"{where}: name {name!r} must be a lower-case identifier (a namespace and an agent name)")
        where = f"{where} ({name})"
        start = entry.get("start") if "start" in entry else (free.pop(0) if free else None)
        why = world_map.not_a_post(str(start)) if start is not None else "no post left to start on"
        if why:
            raise ValueError(f"{where}: start {why}")
        charge = entry.get("battery", battery)
        if isinstance(charge, bool) or not isinstance(charge, (int, float)) or not 0.0 <= charge <= 1.0:
            raise ValueError(f"{where}: battery must be a charge ratio in [0, 1], not {charge!r}")
        docked = entry.get("docked", False)
        if not isinstance(docked, bool):
            raise ValueError(f"{where}: docked must be true or false, not {docked!r}")
        out.append(RobotEntry(name, str(start), float(charge), docked))
    names = [r.name for r in out]
    if not out or len(set(names)) != len(names):
        raise ValueError(f"~robots: {'no robot given' if not out else f'robot names given twice: {names}'}")
    posts = [r.start for r in out]
    if len(set(posts)) != len(posts):
        raise ValueError(f"~robots: two robots start on the same post (they would start in collision): {posts}")
    return out


def robot_seed(seed: int, index: int) -> int:
    """Robot `index`'s noise seed: robot 0 keeps the run's seed (a fleet of one is the single robot)."""
    return seed if index == 0 else seed * 1009 + index * 7919


class FleetSimulation:
    """N robots on one map under one clock; `step(dt)` gives each robot's samples and the new contacts."""

    def __init__(self, world_map: Map, robots: Sequence[Tuple[str, RobotBase, Pose]],
                 config: SimConfig = SimConfig(), hazards: Optional[Hazards] = None,
                 diameter: float = ROBOT_DIAMETER, log: Optional[Callable[[str], None]] = None) -> None:
        if not robots:
            raise ValueError("a fleet needs at least one robot")
        names = [name for name, _, _ in robots]
        if len(set(names)) != len(names):
            raise ValueError(f"robot names given twice: {names}")
        # hazards are the tunnels', so every robot meets the same ones
        self.sims: Dict[str, Simulation] = {
            name: Simulation(world_map, robot, start, replace(config, seed=robot_seed(config.seed, k)), hazards)
            for k, (name, robot, start) in enumerate(robots)}
        self.contacts = Contacts(diameter, log)
        self.time = 0.0
        self.contacts.update(self.time, self.poses())   # robots started touching count too

    @property
    def names(self) -> List[str]:
        return list(self.sims)

    def poses(self) -> Dict[str, Pose]:
        return {name: sim.pose for name, sim in self.sims.items()}

    def step(self, dt: float) -> Tuple[Dict[str, Samples], List[Contact]]:
        out = {name: sim.step(dt) for name, sim in self.sims.items()}
        self.time = next(iter(self.sims.values())).time
        return out, self.contacts.update(self.time, self.poses())


__all__ = ["ROBOT_DIAMETER", "Contact", "Contacts", "FleetSimulation", "RobotEntry", "default_starts", "parse_robots",
           "robot_seed"]
