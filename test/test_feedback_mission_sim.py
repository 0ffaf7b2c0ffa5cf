"""The paper's Figure 6 mission on the simulator in feedback mode (~action_feedback, asl/mailbot_feedback.asl).

Every action waits for the translator's answer: the mission must still deliver (battery low on the
way, dock, charge, resume), every request must be answered, and no turn may be requested again
while one is under way or just succeeded (SAVI's publish-and-succeed repeats them at every post).
"""
import xmlrpc.client
from pathlib import Path

import pytest

from mailbot_sim.mission import MissionSpec, run

REPO = Path(__file__).resolve().parents[1]
MOTIONS = ("drive(", "turn(", "station(")

pytestmark = pytest.mark.timeout(900)


def read_bag(bag):
    import rosbag
    requests, statuses = [], {}
    with rosbag.Bag(str(bag)) as b:
        for topic, msg, _ in b.read_messages(topics=["/action_requests", "/action_status"]):
            if topic == "/action_requests":
                requests.append((msg.id, msg.action))
            else:
                statuses[msg.id] = msg.status
    return requests, statuses


def repeated_turns(requests, statuses):
    """Turn requests that follow a turn among the motion requests with no failure of the first between."""
    motions = [(n, a) for n, a in requests if a.startswith(MOTIONS)]
    return [(a, b) for a, b in zip(motions, motions[1:])
            if a[1].startswith("turn(") and b[1].startswith("turn(") and statuses.get(a[0]) == 0]


def test_figure_6_delivers_in_feedback_mode_with_no_repeated_turn_requests(ros_master, rospy_node, tmp_path):
    from mailbot_agent.msg import ActionStatus
    master = xmlrpc.client.ServerProxy(ros_master.uri)
    spec = MissionSpec(missions=(("post1", "post4"),), dock="post5", start="post1", battery=0.28,
                       drain_factor=60.0, charge_factor=200.0, asl=REPO / "asl" / "mailbot_feedback.asl",
                       action_feedback=True, record_dir=tmp_path, wall_timeout=400.0)
    result = run(spec, emit=lambda line: None, master_uri=ros_master.uri)
    assert not master.hasParam("/t", "/use_sim_time")[2]
    assert result.delivered, (f"not delivered: {result.reason}; last progress: {result.lines[-8:]}; "
                              f"launch log: {result.launch_log}")
    story = [m.what for m in result.summary.milestones]
    for what in ("gotMail", "docked", "undocked", "resumingMission", "delivered"):
        assert what in story, story
    requests, statuses = read_bag(result.bag)
    turns = [a for _, a in requests if a.startswith("turn(")]
    assert turns, "the mission turned nowhere: the check below would pass on anything"
    assert repeated_turns(requests, statuses) == []
    # each request answered once (the last ones may still be under way when the mission ends)
    answered = [n for n, _ in requests if n in statuses]
    assert len(answered) >= len(requests) - 2 and len(set(n for n, _ in requests)) == len(requests)
    assert [n for n, a in requests if a == "station(dock)" and statuses.get(n) == ActionStatus.SUCCEEDED]


def test_the_repeated_turn_check_finds_repeats():
    # the check above on SAVI's pattern: a second turn(left) right after the first succeeded
    requests = [(1, "turn(left)"), (2, "setDestination(post2)"), (3, "turn(left)"), (4, "drive(forward)"),
                (5, "turn(right)"), (6, "turn(right)")]
    assert repeated_turns(requests, {1: 0, 3: 0, 4: 0, 5: 1}) == [((1, "turn(left)"), (3, "turn(left)"))]
