"""asl/mailbot.asl's safety plans closed-loop against the toy world: an obstacle on the tape, a cliff,
a robot lifted, each mid-mission. The agent's clock (its .wait timers) is moved 0.1 s per cycle."""
from pathlib import Path

from jasonpy import parse_message
from mailbot_agent.savi import PerceptionQueue, SaviLoop, build_agent
from mailbot_testing.toy_world import ToyWorld
from mailbot_perception.maps import load_map

REPO = Path(__file__).resolve().parents[4]
ASL = REPO / "asl" / "mailbot.asl"
MAP = REPO / "maps" / "analogue.yaml"
CYCLE_S = 0.1
MISSION = ["<m1,user,tell,BROADCAST,dockStation(post5)>",
           "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"]
DONE = "mailUpdate(missionComplete,post1,post4)"


class Mission:
    """The world grows hazards: `hazard(cycle)` gives the extra percepts of that cycle. While one is
    perceived, forward motion does not move the robot (the driver's safety stop)."""

    def __init__(self, hazard) -> None:
        self.world = ToyWorld(load_map(MAP), "post1", battery=1.0)
        self.hazard = hazard
        self.now = 0.0
        self.actions = []              # (cycle, action, extra percepts of that cycle)
        self.outbox = []
        self.agent = build_agent(ASL, "0", ["user"], self._act, self.outbox.append)
        self.agent.clock = lambda: self.now
        self.loop = SaviLoop(self.agent, PerceptionQueue())
        for m in MISSION:
            self.agent.arch.inbox.put(m)
        self.cycle = 0
        self._extra = []

    def _act(self, action: str) -> None:
        self.actions.append((self.cycle, action, tuple(self._extra)))
        moving_forward = action in ("drive(forward)", "drive(left)", "drive(right)", "drive(spiral)")
        if moving_forward and self._extra:
            return                     # the driver takes the forward part out
        self.world.act(action)

    def run(self, max_cycles=3000) -> None:
        for self.cycle in range(max_cycles):
            self._extra = list(self.hazard(self.cycle, self))
            self.loop.cycle([" ".join(self.world.percepts() + self._extra)])
            self.world.tick()
            self.now += CYCLE_S
            if DONE in self.contents():
                return

    def contents(self):
        return [str(parse_message(m).content) for m in self.outbox]

    def milestones(self):
        return [c for c in self.contents() if c.startswith("mailUpdate(")]


def on_edge_to(post, start_after=0):
    """The first cycle the robot is on an edge leading to `post` (after start_after)."""
    marks = {}

    def first(cycle, m):
        if "at" not in marks and cycle > start_after and m.world.edge_to == post:
            marks["at"] = cycle
        return marks.get("at")
    return first


def test_obstacle_standing_long_is_reported_once_then_the_mail_is_delivered():
    edge = on_edge_to("post4")
    mark = {}

    def hazard(cycle, m):
        start = edge(cycle, m)
        if start is not None and cycle < start + 150:      # 15 s of a person on the tape
            mark.setdefault("start", cycle)
            return ["obstacle(front)"]
        return []
    m = Mission(hazard)
    m.run()
    assert m.milestones() == ["mailUpdate(gotMail,post1)", "mailUpdate(blocked,post4)",
                              "mailUpdate(delivered,post4)", DONE]
    blocked = [c for c, a, extra in m.actions if extra]
    assert blocked and {a for c, a, extra in m.actions if extra} == {"drive(stop)"}
    # it looked again every second, reported at the 10th and went on waiting until the way cleared
    waits = [c for c in m.contents() if c.startswith("waitForWay(")]
    assert waits[:10] == [f"waitForWay(waiting,{t})" for t in range(10)]
    assert waits[-1].startswith("waitForWay(clear,") and int(waits[-1][17:-1]) > 10


def test_obstacle_that_moves_on_soon_is_not_reported():
    edge = on_edge_to("post4")

    def hazard(cycle, m):
        start = edge(cycle, m)
        return ["obstacle(front)"] if start is not None and cycle < start + 40 else []   # 4 s
    m = Mission(hazard)
    m.run()
    assert m.milestones() == ["mailUpdate(gotMail,post1)", "mailUpdate(delivered,post4)", DONE]
    assert "followPath(blocked)" in m.contents()


def test_obstacle_beside_the_tape_does_not_stop_the_mission():
    m = Mission(lambda cycle, m: ["obstacle(left)"] if 30 < cycle < 60 else [])
    m.run()
    assert m.milestones()[-1] == DONE and "followPath(blocked)" not in m.contents()


def test_cliff_backs_off_reports_and_stops_the_mission():
    edge = on_edge_to("post4")

    def hazard(cycle, m):
        start = edge(cycle, m)
        # the edge stays under the front sensors until the robot has backed off
        backed = any(a == "drive(backward)" for _, a, _ in m.actions)
        return ["cliff(front)"] if start is not None and not backed else []
    m = Mission(hazard)
    m.run(max_cycles=400)
    assert m.milestones() == ["mailUpdate(gotMail,post1)", "mailUpdate(cliff,front)"]
    after = [a for c, a, _ in m.actions if c >= min(c for c, _, e in m.actions if e)]
    assert after[0] == "drive(backward)" and after.count("drive(backward)") == 1
    assert "drive(forward)" not in after and "drive(stop)" in after
    assert DONE not in m.contents()


def test_lifted_stops_everything_until_set_down_then_the_mission_goes_on():
    edge = on_edge_to("post4")

    def hazard(cycle, m):
        start = edge(cycle, m)
        return ["lifted"] if start is not None and start + 5 <= cycle < start + 60 else []
    m = Mission(hazard)
    m.run()
    assert m.milestones() == ["mailUpdate(gotMail,post1)", "mailUpdate(lifted)", "mailUpdate(setDown)",
                              "mailUpdate(delivered,post4)", DONE]
    lifted = [a for c, a, extra in m.actions if extra]
    # one cycle may still finish an action begun before it heard; after that only stops
    assert lifted and set(lifted[1:]) == {"drive(stop)"}
