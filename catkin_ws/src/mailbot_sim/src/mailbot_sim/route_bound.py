"""The lower bound of a mission's time: what a robot that never strays would need.

The route is the A* route through the places the mission took the robot to, in order (start, then
sender, dock, receiver as its milestones say); the bound is its tape length at the forward speed,
plus every turn in place at the turn rate (at a post where the route bends, and the about-turn where
it doubles back), plus the time spent docking, on the dock and backing off it.
"""
from __future__ import annotations

import math
from typing import List, Optional, Sequence

from mailbot_actions.translation import Speeds
from mailbot_perception.maps import Map, bearing
from mailbot_perception.navigation import plan_route

DOCK_MANOEUVRE_S = 1.0 + 0.25 / 0.1 + math.pi / 1.0   # Seek Dock, back off 0.25 m at 0.1 m/s, turn round at 1 rad/s


def route_posts(map_: Map, places: Sequence[str]) -> List[str]:
    """The posts the robot passes going through `places` in order (each place once where legs meet)."""
    posts: List[str] = [places[0]] if places else []
    for a, b in zip(places, places[1:]):
        if a != b:
            posts += plan_route(map_, a, b)[1:]
    return posts


def _turn(heading: float, leg: float) -> float:
    return abs(math.atan2(math.sin(leg - heading), math.cos(leg - heading)))


def route_seconds(map_: Map, posts: Sequence[str], speeds: Speeds = Speeds(),
                  heading: Optional[float] = None) -> float:
    """Driving and turning time along the post sequence `posts`, starting with `heading` (radians)."""
    total = 0.0
    for a, b in zip(posts, posts[1:]):
        edge = map_.edge(a, b)
        tape = edge.tape_from(a)
        total += edge.length / speeds.forward
        leg = bearing(tape[0], tape[1])
        if heading is not None:
            total += _turn(heading, leg) / speeds.turn_angular
        heading = bearing(tape[-2], tape[-1])
    return total


def mission_bound(map_: Map, places: Sequence[str], charging_s: float, dockings: int,
                  speeds: Speeds = Speeds(), heading: Optional[float] = None) -> float:
    """The mission's lower bound in seconds (see the module docstring)."""
    return (route_seconds(map_, route_posts(map_, places), speeds, heading) + charging_s
            + dockings * DOCK_MANOEUVRE_S)
