"""The navigator's rule (paper section 5.4): A* to the destination, then which way to go at this post.

The heading is the direction the robot arrived in (previous -> current), the next leg the direction
it must leave in (current -> next post of the A* route). Where an edge has a curved tape, both are
taken from the tape at the post (the line the robot actually follows), otherwise from the posts'
coordinates. The clockwise angle from heading to leg gives the answer: within 45 degrees forward,
45-135 right, 135-225 behind, else left. At the first post seen (PREVIOUS `unknown`) the heading is
the tape the robot faces along, told by the sensor node's ``facing(POST,DEG)`` (`on_facing`: read
from the post's QR code); without it the answer is forward, as the paper's navigator said.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Collection, List, Optional, Tuple

import astar
from jasonpy import wire

from .code_heading import parse_facing
from .maps import Map, Point, bearing
from .post_tracker import UNKNOWN

WAIT = "wait"    # the traffic manager holds the next edge or post for another robot (traffic_gate)
DIRECTIONS = ("forward", "right", "behind", "left", "arrived", WAIT)


class UnknownPost(ValueError):
    """A post name that is not on the map."""


def direction_for_turn(heading: float, leg: float) -> str:
    """forward/right/behind/left for the turn from `heading` to `leg` (radians, counter-clockwise)."""
    clockwise = math.degrees(heading - leg) % 360.0
    if clockwise <= 45.0 or clockwise >= 315.0:
        return "forward"
    if clockwise < 135.0:
        return "right"
    if clockwise <= 225.0:
        return "behind"
    return "left"


# what the action translator turns before a centred line counts as the new one (turn_min_angle, 0.6 rad)
TURN_MIN_DEG = 34.0


def sweep_order(map_: Map, previous: str, current: str, turn: str) -> List[Tuple[float, str]]:
    """The tapes at `current` (their far posts), arriving from `previous`, in the order a turn in
    place to `turn` ("left" or "right") sweeps onto them, each with the degrees swept; a tape within
    TURN_MIN_DEG of the start is met only after a full turn (+360)."""
    heading = _arrival_heading(map_, previous, current)
    order = []
    for n in map_.neighbours(current):
        cw = math.degrees(heading - _departure_bearing(map_, current, n)) % 360.0
        swept = cw if turn == "right" else (360.0 - cw) % 360.0
        order.append((swept + 360.0 if swept < TURN_MIN_DEG else swept, n))
    return sorted(order)


def turn_that_reaches(map_: Map, previous: str, current: str, target: str) -> Optional[str]:
    """"left" or "right": the turn in place (the action translator's turn(D), which stops at the first
    tape it sweeps onto) that leaves `current` on the tape to `target`, arriving from `previous`;
    None when each turn meets another tape first (tapes on both sides of the way back)."""
    if target not in map_.neighbours(current):
        return None
    for turn in ("left", "right"):
        swept, first = sweep_order(map_, previous, current, turn)[0]
        if swept < 360.0 and first == target:
            return turn
    return None


def turn_direction(map_: Map, previous: str, current: str, nxt: str) -> str:
    """The navigator's forward/right/behind/left at `current`, arriving from `previous`, for `nxt`."""
    return direction_for_turn(_arrival_heading(map_, previous, current), _departure_bearing(map_, current, nxt))


class _MapSearch(astar.AStar):
    def __init__(self, map_: Map, avoid: Collection[str] = ()) -> None:
        self.map = map_
        self.avoid = frozenset(avoid)
        # Costs need not be metres (the analogue map's are 1 per 1.5 m edge): scale the straight-line
        # heuristic by the cheapest cost per metre so it never overestimates and A* stays optimal.
        ratios = [e.cost / math.dist(map_.post(e.a).xy, map_.post(e.b).xy) for e in map_.edges
                  if math.dist(map_.post(e.a).xy, map_.post(e.b).xy) > 0]
        self.per_metre = min(ratios) if ratios else 0.0

    def neighbors(self, node):
        return [n for n in self.map.neighbours(node) if n not in self.avoid]

    def distance_between(self, n1, n2) -> float:
        return self.map.edge(n1, n2).cost

    def heuristic_cost_estimate(self, current, goal) -> float:
        return self.per_metre * math.dist(self.map.post(current).xy, self.map.post(goal).xy)


def plan_route(map_: Map, start: str, goal: str, avoid: Collection[str] = ()) -> List[str]:
    """The cheapest post sequence from start to goal, both included, through none of the posts `avoid`
    (the traffic manager's way round a post another robot holds); UnknownPost when there is none."""
    for name in (start, goal):
        if name not in map_.posts:
            raise UnknownPost(f"'{name}' is not a post of map '{map_.name}'")
    path = _MapSearch(map_, avoid).astar(start, goal)
    if path is None:  # the loader refuses disconnected maps; kept for maps built in code and for `avoid`
        raise UnknownPost(f"no route from '{start}' to '{goal}' on map '{map_.name}'"
                          + (f" avoiding {', '.join(sorted(avoid))}" if avoid else ""))
    return list(path)


def _arrival_heading(map_: Map, previous: str, current: str) -> float:
    edge = map_.edge(previous, current)
    if edge is not None:
        tape = edge.tape_from(previous)
        return bearing(tape[-2], tape[-1])
    return bearing(map_.post(previous).xy, map_.post(current).xy)


def _departure_bearing(map_: Map, current: str, nxt: str) -> float:
    tape = map_.edge(current, nxt).tape_from(current)
    return bearing(tape[0], tape[1])


FACING_SNAP_DEG = 30.0   # a facing estimate farther than this from every tape of the post is not used


def facing_tape(map_: Map, current: str, yaw: float) -> Optional[float]:
    """The departure bearing of the tape at `current` nearest to `yaw` (the robot stands on a post
    facing along one of its tapes), None when none is within FACING_SNAP_DEG."""
    best = None
    for n in map_.neighbours(current):
        leg = _departure_bearing(map_, current, n)
        off = abs(math.degrees(math.atan2(math.sin(leg - yaw), math.cos(leg - yaw))))
        if off <= FACING_SNAP_DEG and (best is None or off < best[0]):
            best = (off, leg)
    return None if best is None else best[1]


@dataclass(frozen=True)
class Direction:
    destination: str
    direction: str
    route: Tuple[str, ...] = ()

    @property
    def literal(self) -> str:
        return str(wire.literal("direction", self.destination, self.direction))


NO_DESTINATION = Direction(UNKNOWN, UNKNOWN)


def parse_post_point(text: str) -> Tuple[str, str]:
    """(current, previous) from a `postPoint` message, ``postPoint(C,P)``; WireError for anything else."""
    lit = wire.parse_literal(text)
    if lit.functor != "postPoint" or len(lit.args) != 2 or lit.neg:
        raise wire.WireError(f"expected postPoint(CURRENT,PREVIOUS), got {text!r}")
    return wire.atom_arg(lit, 0), wire.atom_arg(lit, 1)


def parse_destination(text: str) -> str:
    """The post name of a `setDestination` message: ``post4`` (or ``"post4"``); WireError otherwise."""
    return wire.parse_atom(text)


class Navigator:
    """Holds the destination; answers each post point with a Direction."""

    def __init__(self, map_: Map) -> None:
        self.map = map_
        self.destination: Optional[str] = None
        # a route the traffic manager chose (round a robot, or backing off): followed while the robot
        # is on it, before its last post; A* from there on
        self.detour: Optional[Tuple[str, ...]] = None
        self.facing: Optional[Tuple[str, float]] = None   # (post, yaw) from the last facing(POST,DEG)

    def on_facing(self, text: str) -> None:
        """A ``facing(POST,DEG)`` message; WireError / UnknownPost for one that names no post."""
        post, yaw = parse_facing(text)
        if post not in self.map.posts:
            raise UnknownPost(f"facing: '{post}' is not a post of map '{self.map.name}'")
        self.facing = (post, yaw)

    def follow(self, route) -> None:
        self.detour = tuple(route) if len(route) >= 2 else None

    def set_destination(self, name: str) -> None:
        """Raises UnknownPost (and keeps the old destination) for a name that is not a post."""
        if name not in self.map.posts:
            raise UnknownPost(f"destination '{name}' is not a post of map '{self.map.name}'")
        if name != self.destination:
            self.detour = None
        self.destination = name

    def on_destination(self, text: str) -> str:
        """A `setDestination` message; WireError / UnknownPost (the old destination kept) if it is no post."""
        name = parse_destination(text)
        self.set_destination(name)
        return name

    def on_post_point(self, text: str) -> Direction:
        """The answer to a `postPoint` message; WireError / UnknownPost for one that names no post."""
        return self.direction(*parse_post_point(text))

    def direction(self, current: str, previous: str = UNKNOWN) -> Direction:
        if self.destination is None:
            return NO_DESTINATION
        if current not in self.map.posts:
            raise UnknownPost(f"post point '{current}' is not a post of map '{self.map.name}'")
        route = self._route(current)
        if len(route) == 1:
            return Direction(self.destination, "arrived", route)
        if previous == UNKNOWN or previous not in self.map.posts or previous == current:
            heading = self._facing_at(current)
            if heading is None:
                return Direction(self.destination, "forward", route)
        else:
            heading = _arrival_heading(self.map, previous, current)
        leg = _departure_bearing(self.map, current, route[1])
        return Direction(self.destination, direction_for_turn(heading, leg), route)

    def knows_facing(self, current: str) -> bool:
        """Whether a facing(POST,DEG) for `current` was heard (answers there need no previous post)."""
        return self._facing_at(current) is not None

    def _facing_at(self, current: str) -> Optional[float]:
        if self.facing is None or self.facing[0] != current:
            return None
        return facing_tape(self.map, current, self.facing[1])

    def _route(self, current: str) -> Tuple[str, ...]:
        if self.detour and current in self.detour[:-1]:
            return self.detour[self.detour.index(current):]
        self.detour = None
        return tuple(plan_route(self.map, current, self.destination))


def route_points(map_: Map, route) -> List[Point]:
    """The route as the tape polyline the robot follows (for rviz's Path)."""
    if not route:
        return []
    points: List[Point] = [map_.post(route[0]).xy]
    for a, b in zip(route, route[1:]):
        points.extend(map_.edge(a, b).tape_from(a)[1:])
    return points
