"""Two agents running asl/mailbot.asl (and its priorities variant) on one T of single-lane tapes.

Each robot is the toy world of the safety tests with its navigator behind a TrafficGate, both asking
one TrafficManager: the robots cross each other's way, one perceives direction(_,wait) and waits,
the deadlock at the junction is broken, both missions complete, and the robots never meet.
"""
from pathlib import Path

import pytest

from jasonpy import parse_message
from mailbot_agent.savi import PerceptionQueue, SaviLoop, build_agent
from mailbot_perception.maps import load_map
from mailbot_perception.navigation import Navigator
from mailbot_perception.traffic_gate import Grant, TrafficGate
from mailbot_service.traffic import TrafficManager
from mailbot_testing.toy_world import ToyWorld

REPO = Path(__file__).resolve().parents[4]
MAP = REPO / "maps" / "analogue.yaml"
CYCLE_S = 0.1


class GatedNavigator:
    """What ToyWorld asks its navigator, answered through the gate (as the navigator node does)."""

    def __init__(self, gate: TrafficGate) -> None:
        self.gate = gate

    def set_destination(self, name: str) -> None:
        self.gate.nav.set_destination(name)

    def direction(self, current: str, previous: str):
        return self.gate.on_post_point(f"postPoint({current},{previous})")


class Robot:
    def __init__(self, name, asl, tm, start, sender, receiver, clock):
        self.name = name
        self.world = ToyWorld(tm.map, start)

        def reserve(at, nxt, dest):
            a = tm.reserve(name, at, nxt, dest)
            return Grant(a.granted, a.next, a.route, a.reason)
        self.world.navigator = GatedNavigator(TrafficGate(Navigator(tm.map), reserve))
        self.outbox, self.actions = [], []
        self.waiting_actions = []      # what it did in the cycles it perceived direction(_,wait)
        self.agent = build_agent(asl, name, ["user"], self.actions.append, self.outbox.append)
        self.agent.clock = clock
        self.loop = SaviLoop(self.agent, PerceptionQueue())
        for m in (f"<m1,user,tell,{name},dockStation(post5)>",
                  f"<m2,user,achieve,{name},collectAndDeliverMail({sender},{receiver})>"):
            self.agent.arch.inbox.put(m)
        self.done = f"mailUpdate(missionComplete,{sender},{receiver})"

    def cycle(self) -> None:
        self.actions.clear()
        percepts = self.world.percepts()
        self.loop.cycle([" ".join(percepts)])
        if any(p.endswith(",wait)") for p in percepts):
            self.waiting_actions.extend(self.actions)
        for action in list(self.actions):
            self.world.act(action)
        self.world.tick()

    def contents(self):
        return [str(parse_message(m).content) for m in self.outbox]

    def finished(self) -> bool:
        return self.done in self.contents()

    def place(self):
        """("post", P) standing on P, or ("edge", {A, B}, B) on the tape from A towards B."""
        w = self.world
        return ("post", w.position) if w.edge_to is None else ("edge", frozenset((w.position, w.edge_to)), w.edge_to)


def meet(a: Robot, b: Robot) -> bool:
    pa, pb = a.place(), b.place()
    if pa[0] == pb[0] == "post":
        return pa[1] == pb[1]
    if pa[0] == pb[0] == "edge":
        return pa[1] == pb[1]
    on_edge, on_post = (pa, pb) if pa[0] == "edge" else (pb, pa)
    return on_edge[2] == on_post[1]      # driving into the post the other stands on


@pytest.mark.parametrize("asl", ["mailbot.asl", "mailbot_priorities.asl"])
def test_two_agents_cross_on_single_lane_tapes_without_meeting(asl):
    tm = TrafficManager(load_map(MAP))
    now = [0.0]
    a = Robot("mailbot1", REPO / "asl" / asl, tm, "post1", "post1", "post4", lambda: now[0])
    b = Robot("mailbot2", REPO / "asl" / asl, tm, "post4", "post4", "post1", lambda: now[0])
    met = 0
    for _ in range(3000):
        for r in (a, b):
            if not r.finished():
                r.cycle()
        met += meet(a, b)
        now[0] += CYCLE_S
        if a.finished() and b.finished():
            break
    assert a.finished() and b.finished()
    assert met == 0
    waited = [r.name for r in (a, b) if any(c.startswith("goTo(wait,") for c in r.contents())]
    assert waited
    assert tm.counts.deadlocks == 1 and tm.counts.backoffs == 1
    # a waiting robot stands still: while its navigator says wait it only stops
    waiting = a.waiting_actions + b.waiting_actions
    assert "drive(stop)" in waiting and set(waiting) == {"drive(stop)"}
