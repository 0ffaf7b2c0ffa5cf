"""asl/mailbot.asl closed-loop through the SAVI core against the toy world of maps/analogue.yaml (Figure 6's mission)."""
from pathlib import Path

import pytest

from jasonpy import parse_message
from mailbot_agent.savi import PerceptionQueue, SaviLoop, build_agent
from mailbot_testing.toy_world import ToyWorld, run_closed_loop
from mailbot_perception.maps import load_map

REPO = Path(__file__).resolve().parents[4]
ASL = REPO / "asl" / "mailbot.asl"
MAP = REPO / "maps" / "analogue.yaml"
PRIORITIES = REPO / "asl" / "mailbot_priorities.asl"

MISSION = ["<m1,user,tell,BROADCAST,dockStation(post5)>",
           "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"]


class Mission:
    """The agent behind the SAVI core, the world driven by its actions, and what happened."""

    def __init__(self, battery: float, messages=MISSION, start: str = "post1", asl: Path = ASL) -> None:
        self.world = ToyWorld(load_map(MAP), start, battery=battery)
        self.actions, self.outbox = [], []
        self.events = []          # (cycle, what, where the robot was)
        self.agent = build_agent(asl, "0", ["user"], self._act, self.outbox.append)
        self.loop = SaviLoop(self.agent, PerceptionQueue())
        for m in messages:
            self.agent.arch.inbox.put(m)
        self.max_docked_battery = 0.0

    def _act(self, action: str) -> None:
        self.actions.append(action)
        self.events.append((self.agent.cycle, action, self.world.at_post))

    def step(self, percepts):
        before = len(self.actions)
        self.loop.cycle([" ".join(percepts)])
        if self.world.docked:
            self.max_docked_battery = max(self.max_docked_battery, self.world.battery)
        return self.actions[before:]

    def run(self, max_cycles=2000) -> int:
        return run_closed_loop(self.step, self.world, max_cycles,
                               until=lambda w: "mailUpdate(missionComplete,post1,post4)" in self.contents())

    def contents(self):
        return [str(parse_message(m).content) for m in self.outbox]

    def milestones(self):
        return [c for c in self.contents() if c.startswith(("mailUpdate(", "batteryLow("))]


def test_mission_completes_without_interruption():
    m = Mission(battery=1.0)
    cycles = m.run()
    assert m.milestones() == ["mailUpdate(gotMail,post1)", "mailUpdate(delivered,post4)",
                              "mailUpdate(missionComplete,post1,post4)"]
    assert m.world.at_post == "post4"
    assert cycles < 200
    assert "station(dock)" not in m.actions
    # every outbox message is the agent's own broadcast
    assert all(parse_message(o).receiver == "BROADCAST" and parse_message(o).sender == "0" for o in m.outbox)


def test_mission_completes_after_charging_when_the_battery_goes_low_on_the_way():
    # Figure 6: mail collected at post1, battery low on the way to post4, dock at post5, then delivery.
    m = Mission(battery=0.35)
    m.run()
    assert m.milestones() == ["mailUpdate(gotMail,post1)", "batteryLow(duringMission,post5)",
                              "mailUpdate(docked,post5)", "mailUpdate(undocked)",
                              "mailUpdate(resumingMission,post1,post4)", "mailUpdate(delivered,post4)",
                              "mailUpdate(missionComplete,post1,post4)"]
    docks = [(a, where) for _, a, where in m.events if a.startswith("station(")]
    assert docks == [("station(dock)", "post5"), ("station(undock)", "post5")]
    assert m.max_docked_battery > 0.99, "undocked before the battery was full"
    assert m.world.at_post == "post4" and not m.world.docked
    # the mission was interrupted on the way: after the mail, before reaching post4
    contents = m.contents()
    low = contents.index("batteryLow(duringMission,post5)")
    assert contents.index("mailUpdate(gotMail,post1)") < low
    assert "goTo(arrived,post4)" not in contents[:low]
    assert contents[low:].count("collectMail(alreadyHaveMail,post1)") == 1


def test_battery_low_with_no_dock_known_is_reported_and_the_mission_goes_on():
    m = Mission(battery=0.35, messages=MISSION[1:])
    m.run()
    ms = m.milestones()
    assert "batteryLow(noDockKnown)" in ms and "station(dock)" not in m.actions
    assert ms[-2:] == ["mailUpdate(delivered,post4)", "mailUpdate(missionComplete,post1,post4)"]
    assert m.world.at_post == "post4"


@pytest.mark.parametrize("start", ["post3", "post5"])
def test_mission_completes_from_other_start_posts(start):
    m = Mission(battery=1.0, start=start)
    m.run()
    assert m.milestones()[-1] == "mailUpdate(missionComplete,post1,post4)"
    assert m.world.at_post == "post4"


def test_a_line_lost_for_good_ends_in_a_failure_report_not_a_search_without_end():
    m = Mission(battery=1.0)
    m.step(["line(center)", "postPoint(post1,unknown)", "direction(post1,arrived)"])   # the mail collected
    for _ in range(5):
        m.step(["line(center)"])                                                       # off along the tape
    searched = 0
    for cycle in range(3000):
        acts = m.step(["line(lost)"])                                                  # and it is gone
        searched += acts.count("drive(spiral)")
        if "mailUpdate(failed,lineLost)" in m.contents():
            break
    else:
        pytest.fail(f"no failure reported after 3000 cycles of a lost line ({searched} spirals)")
    assert searched == 150 - 3                  # it did search, for lostLimit(150) plans (3 of them creeps)
    assert m.actions[-1] == "drive(stop)"       # and stands still
    after = [a for _ in range(50) for a in m.step(["line(lost)"])]
    assert after == [], after                   # nothing more: the mission was dropped, not wandered on
    assert "mailUpdate(failed,lineLost)" == m.milestones()[-1]


@pytest.mark.parametrize("asl", [ASL, PRIORITIES], ids=["mailbot", "priorities"])
def test_a_post_point_between_two_lost_lines_does_not_give_the_creeps_back(asl):
    # the count of creeps goes on over a post point: a line lost just after leaving a post (at a
    # turn) is searched for at once. Giving the next edge 3 creeps again (to spare make demo a
    # search when post5's code was missed for a frame) drove the tunnels' clean trials 5.6 cm off
    m = Mission(battery=1.0, asl=asl)
    m.step(["line(center)", "postPoint(post1,unknown)", "direction(post1,arrived)"])   # the mail collected

    def until(percepts, what):
        for _ in range(200):
            m.step(percepts)
            if what in m.contents()[-1]:
                return
        pytest.fail(f"no {what} in 200 cycles of {percepts}: {m.contents()[-5:]}")

    until(["line(center)"], "followPath(center)")
    until(["line(lost)"], "followPath(creep,1)")
    until(["line(lost)", "postPoint(post2,post1)"], "followPath(atPostPoint,post2,post1)")
    seen = len(m.contents())
    for _ in range(60):
        m.step(["line(lost)"])
    follows = [c for c in m.contents()[seen:] if c.startswith("followPath(")]
    assert follows[:3] == ["followPath(creep,2)", "followPath(lost)", "followPath(lost)"]
