"""A minimal closed-loop world for running an agent program without ROS (tests, asl debugging).

It is the small simulator the conformance traces were recorded against (conformance README,
section 4), on any map: posts a few `drive(forward)` steps apart, `postPoint(cur,prev)` and the
real navigator's `direction(DEST,DIR)` perceived while standing on a post, `line(center)` on edges,
`turn(D)` leaving a post onto the edge on side D, a battery that drains with every motion step and
charges only while docked. The real sensors, navigator and robot are exercised by the ROS tests;
this is the agent's world at the level of its own percepts and actions.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

from jasonpy import wire
from mailbot_perception.battery import battery_literals
from mailbot_perception.line_sensor import line_literal
from mailbot_perception.maps import Map, bearing
from mailbot_perception.navigation import Navigator, direction_for_turn
from mailbot_perception.post_tracker import PostPoint

ON_THE_LINE = line_literal((1, 0, 1))

UNKNOWN = "unknown"


@dataclass
class ToyWorld:
    map: Map
    position: str                    # the post the robot stands on, or the post it left
    previous: str = UNKNOWN          # the post before `position`
    steps_per_edge: int = 4
    battery: float = 1.0
    drain_per_step: float = 0.01
    charge_per_cycle: float = 0.05
    dock: Optional[str] = None
    edge_to: Optional[str] = None    # while on an edge: the post it leads to
    edge_step: int = 0
    docked: bool = False
    log: List[str] = field(default_factory=list)
    refused: List[str] = field(default_factory=list)   # actions that are not ground literals, and why

    def __post_init__(self) -> None:
        self.navigator = Navigator(self.map)
        self.dock = self.dock or self.map.dock

    # -- what the agent perceives ----------------------------------------------------------------
    def percepts(self) -> List[str]:
        literals = list(battery_literals(max(0.0, min(1.0, self.battery))))
        if self.edge_to is None:
            d = self.navigator.direction(self.position, self.previous)
            literals = [ON_THE_LINE, PostPoint(self.position, self.previous).literal, d.literal] + literals
        else:
            literals = [ON_THE_LINE] + literals
        return literals

    @property
    def at_post(self) -> Optional[str]:
        return self.position if self.edge_to is None else None

    # -- what the agent's actions do -------------------------------------------------------------
    def act(self, action: str) -> None:
        self.log.append(action)
        try:
            lit = wire.parse_literal(action)
            name, arg = lit.functor, wire.atom_arg(lit, 0) if lit.args else ""
        except wire.WireError as err:   # as the action translator: refused, the world unchanged
            self.refused.append(str(err))
            return
        if name == "setDestination":
            self.navigator.set_destination(arg)
        elif name == "drive" and arg in ("forward", "left", "right", "spiral"):
            self._drive()
        elif name == "turn":
            if self.edge_to is None:
                self._leave_post(arg)
            else:
                self._drive()
        elif name == "station":
            self.docked = arg == "dock" and self.at_post == self.dock

    def tick(self) -> None:
        """One reasoning cycle's worth of world time."""
        if self.docked:
            self.battery = min(1.0, self.battery + self.charge_per_cycle)

    def _drive(self) -> None:
        if self.docked:
            return
        self.battery -= self.drain_per_step
        if self.edge_to is None:
            self._leave_post("forward")
            return
        self.edge_step += 1
        if self.edge_step >= self.steps_per_edge:
            self.previous, self.position = self.position, self.edge_to
            self.edge_to, self.edge_step = None, 0

    def _leave_post(self, side: str) -> None:
        # A turn keeps turning until the line is centred again: the first edge met sweeping that way.
        # turn(around) sweeps counter-clockwise past the left to the line behind
        sweep = {"left": ("left", "behind", "right"), "right": ("right", "behind", "left"),
                 "around": ("behind", "right")}.get(side, (side,))
        for s in sweep:
            nxt = self._edge_on_side(s)
            if nxt is not None:
                self.edge_to, self.edge_step = nxt, 0
                return

    def _edge_on_side(self, side: str) -> Optional[str]:
        here = self.map.post(self.position).xy
        if self.previous == UNKNOWN:
            # No heading yet: "forward" is the first edge of the post, as when a robot is put down on it.
            options = self.map.neighbours(self.position)
            return options[0] if side == "forward" and options else None
        heading = bearing(self.map.post(self.previous).xy, here)
        for n in self.map.neighbours(self.position):
            if direction_for_turn(heading, bearing(here, self.map.post(n).xy)) == side:
                return n
        return None


def run_closed_loop(agent, world: ToyWorld, max_cycles: int, until=None) -> int:
    """Cycle `agent` against `world` until `until(agent, world)` is true; returns the cycles run.

    `agent` is a callable: this cycle's percepts (literal strings) -> the actions it executed (strings),
    e.g. one cycle of a `mailbot_agent.savi.SaviLoop` whose action publisher collects them.
    """
    for n in range(1, max_cycles + 1):
        for action in agent(world.percepts()):
            world.act(action)
        world.tick()
        if until is not None and until(world):
            return n
    return max_cycles

