"""The lower bound of a mission's time: what a robot that never strays would need.

The route is the A* route through the places the mission took the robot to, in order (start, then
sender, dock, receiver as its milestones say); the bound is its tape length at the forward speed,
plus every turn in place at the turn rate (at a post where the route bends, and the about-turn where
it doubles back), plus the time spent docking, on the dock and backing off it.

A battery that runs low between posts is a place of its own (`Midway`: where on which edge, driven
which way): the robot got there on its way and must go from there to the dock, on along the edge or
back after an about-turn, whichever is shorter. Without it the bound went from the last milestone
straight to the dock, as if the battery had run low there, and missed the way out and back that no
robot can save (a mission whose battery ran low a minute out of the sender was 1.6x that bound).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple, Union

from mailbot_actions.translation import Speeds
from mailbot_perception.maps import Map, bearing
from mailbot_perception.navigation import plan_route

DOCK_MANOEUVRE_S = 1.0 + 0.25 / 0.1 + math.pi / 1.0   # Seek Dock, back off 0.25 m at 0.1 m/s, turn round at 1 rad/s
ON_POST_M = 0.1   # a Midway this close to its edge's start is on the post: the robot turns there as it likes


@dataclass(frozen=True)
class Midway:
    """A point on the tape of the edge a-b, `s` metres from a, passed driving from a toward b."""
    a: str
    b: str
    s: float


Place = Union[str, Midway]


def route_posts(map_: Map, places: Sequence[str]) -> List[str]:
    """The posts the robot passes going through `places` in order (each place once where legs meet)."""
    posts: List[str] = [places[0]] if places else []
    for a, b in zip(places, places[1:]):
        if a != b:
            posts += plan_route(map_, a, b)[1:]
    return posts


def _turn(heading: float, leg: float) -> float:
    return abs(math.atan2(math.sin(leg - heading), math.cos(leg - heading)))


def _drive(map_: Map, posts: Sequence[str], speeds: Speeds,
           heading: Optional[float]) -> Tuple[float, Optional[float]]:
    """(seconds, heading on arrival) driving and turning along the post sequence `posts`."""
    total = 0.0
    for a, b in zip(posts, posts[1:]):
        edge = map_.edge(a, b)
        tape = edge.tape_from(a)
        total += edge.length / speeds.forward
        leg = bearing(tape[0], tape[1])
        if heading is not None:
            total += _turn(heading, leg) / speeds.turn_angular
        heading = bearing(tape[-2], tape[-1])
    return total, heading


def route_seconds(map_: Map, posts: Sequence[str], speeds: Speeds = Speeds(),
                  heading: Optional[float] = None) -> float:
    """Driving and turning time along the post sequence `posts`, starting with `heading` (radians)."""
    return _drive(map_, posts, speeds, heading)[0]


def _bearing_at(tape: Sequence[Tuple[float, float]], s: float) -> float:
    """The tape's heading `s` metres along it."""
    for p, q in zip(tape, tape[1:]):
        step = math.dist(p, q)
        if s <= step or q == tape[-1]:
            return bearing(p, q)
        s -= step
    return bearing(tape[-2], tape[-1])


def _to_midway(map_: Map, start: str, m: Midway, speeds: Speeds,
               heading: Optional[float]) -> Tuple[float, Optional[float]]:
    """From post `start` to the point `m`, arriving on its edge from m.a."""
    t, heading = _drive(map_, route_posts(map_, [start, m.a]), speeds, heading)
    tape = map_.edge(m.a, m.b).tape_from(m.a)
    if heading is not None:
        t += _turn(heading, bearing(tape[0], tape[1])) / speeds.turn_angular
    return t + m.s / speeds.forward, _bearing_at(tape, m.s)


def _from_midway(map_: Map, m: Midway, goal: str, speeds: Speeds,
                 heading: Optional[float]) -> Tuple[float, Optional[float]]:
    """From the point `m` to post `goal`: on to m.b, or an about-turn there and back to m.a."""
    edge = map_.edge(m.a, m.b)
    tape = edge.tape_from(m.a)
    ahead = (edge.length - m.s) / speeds.forward
    t_on, h_on = _drive(map_, route_posts(map_, [m.b, goal]), speeds, bearing(tape[-2], tape[-1]))
    back = math.pi / speeds.turn_angular + m.s / speeds.forward
    t_back, h_back = _drive(map_, route_posts(map_, [m.a, goal]), speeds, bearing(tape[1], tape[0]))
    options = [(ahead + t_on, h_on), (back + t_back, h_back)]
    if m.s <= ON_POST_M:
        t_post, h_post = _drive(map_, route_posts(map_, [m.a, goal]), speeds, heading)
        options.append((m.s / speeds.forward + t_post, h_post))
    return min(options, key=lambda x: x[0])


def places_seconds(map_: Map, places: Sequence[Place], speeds: Speeds = Speeds(),
                   heading: Optional[float] = None) -> float:
    """Driving and turning time through `places` (posts, and Midway points each followed by a post)."""
    seq = [p for i, p in enumerate(places)
           if not isinstance(p, Midway) or (i + 1 < len(places) and not isinstance(places[i + 1], Midway))]
    if not seq:
        return 0.0
    if isinstance(seq[0], Midway):
        raise ValueError("a route starts at a post")
    total, here = 0.0, seq[0]
    run: List[str] = [here]
    for place in seq[1:]:
        if isinstance(place, Midway):
            t, heading = _drive(map_, route_posts(map_, run), speeds, heading)
            t2, heading = _to_midway(map_, run[-1], place, speeds, heading)
            total += t + t2
            run, here = [], place
        elif isinstance(here, Midway):
            t, heading = _from_midway(map_, here, place, speeds, heading)
            total += t
            run, here = [place], place
        else:
            run.append(place)
            here = place
    if run:
        total += _drive(map_, route_posts(map_, run), speeds, heading)[0]
    return total


def locate(map_: Map, x: float, y: float, yaw: float) -> Midway:
    """The point of the tape nearest (x, y), on its edge driven the way `yaw` points."""
    best: Optional[Tuple[float, Midway]] = None
    for edge in map_.edges:
        done = 0.0
        for p, q in zip(edge.tape, edge.tape[1:]):
            step = math.dist(p, q)
            u = 0.0 if step == 0 else max(0.0, min(1.0, ((x - p[0]) * (q[0] - p[0]) + (y - p[1]) * (q[1] - p[1]))
                                                 / (step * step)))
            d = math.hypot(x - (p[0] + u * (q[0] - p[0])), y - (p[1] + u * (q[1] - p[1])))
            if best is None or d < best[0]:
                s = done + u * step
                forward = math.cos(yaw - bearing(p, q)) >= 0.0
                best = (d, Midway(edge.a, edge.b, s) if forward else Midway(edge.b, edge.a, edge.length - s))
            done += step
    if best is None:
        raise ValueError("a map without edges")
    return best[1]


def mission_bound(map_: Map, places: Sequence[Place], charging_s: float, dockings: int,
                  speeds: Speeds = Speeds(), heading: Optional[float] = None) -> float:
    """The mission's lower bound in seconds (see the module docstring)."""
    return places_seconds(map_, places, speeds, heading) + charging_s + dockings * DOCK_MANOEUVRE_S
