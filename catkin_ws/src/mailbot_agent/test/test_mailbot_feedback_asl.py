"""asl/mailbot_feedback.asl on the feedback core (no ROS): a failed turn is tried once more, a failed dock reported."""
from pathlib import Path

from mailbot_agent.feedback import SUCCEEDED, TIMED_OUT, build_feedback_agent
from mailbot_agent.savi import PerceptionQueue, SaviLoop

REPO = Path(__file__).resolve().parents[4]
PROGRAM = REPO / "asl" / "mailbot_feedback.asl"


class Robot:
    """The agent's world: steady perceptions, and every request answered by `policy(action)`."""

    def __init__(self, percepts, policy):
        self.requests, self.outbox = [], []
        self.percepts, self.policy = percepts, policy
        self.agent = build_feedback_agent(PROGRAM, "0", ["user"], lambda a: None, self.outbox.append,
                                          lambda n, a: self.requests.append((n, a)), timeout=1000.0)
        self.queue = PerceptionQueue()
        self.loop = SaviLoop(self.agent, self.queue)
        self.answered = 0

    def run(self, cycles):
        for _ in range(cycles):
            self.queue.put(self.percepts)
            self.loop.step(timeout=1)
            for n, action in self.requests[self.answered:]:
                self.loop.arch.answer(n, *self.policy(action))
            self.answered = len(self.requests)

    def actions(self):
        return [a for _, a in self.requests]

    def said(self, what):
        return [m for m in self.outbox if what in m]


def test_a_failed_turn_is_tried_once_more_then_the_navigation_goes_on():
    def policy(action):
        return (TIMED_OUT, "turn timed out after 8.0 s") if action.startswith("turn") else (SUCCEEDED, "")
    robot = Robot("direction(post2,left) line(center) battery(ok)", policy)
    robot.agent.arch.inbox.put("<m1,user,achieve,0,goTo(post2,1)>")
    robot.run(40)
    acts = robot.actions()
    # turn, its failure, one retry, then the path is followed and goTo re-evaluated (another turn)
    assert acts[:2] == ["turn(left)", "turn(left)"]
    assert robot.said("goTo(turnFailed,post2,left,") and robot.said("mailUpdate(turnFailedTwice,left,")
    assert acts[2] == "drive(forward)"
    assert "turn timed out after 8.0 s" in robot.said("turnFailed,post2")[0]


def test_a_turn_that_succeeds_is_not_repeated():
    robot = Robot("direction(post2,left) line(center) battery(ok)", lambda a: (SUCCEEDED, ""))
    robot.agent.arch.inbox.put("<m1,user,achieve,0,goTo(post2,1)>")
    robot.run(16)   # followPath(center) takes 4 steps a drive: broadcast, tapeEnd, drive, subgoal
    acts = robot.actions()
    assert acts[0] == "turn(left)" and acts[1:4] == ["drive(forward)"] * 3
    assert not robot.said("turnFailed")


def test_a_dock_the_create_never_confirms_is_reported_and_tried_again():
    def policy(action):
        return (TIMED_OUT, "the Create did not report charging within 30 s") if action == "station(dock)" \
            else (SUCCEEDED, "")
    robot = Robot("direction(post5,arrived) postPoint(post5,post4) battery(low)", policy)
    robot.agent.arch.inbox.put("<m1,user,tell,0,dockStation(post5)>")
    robot.run(60)
    docks = [a for a in robot.actions() if a == "station(dock)"]
    reports = robot.said("mailUpdate(stationFailed,dock,post5,")
    assert len(docks) >= 2 and len(reports) >= 1 and "did not report charging" in reports[0]
    assert not robot.said("mailUpdate(docked")
