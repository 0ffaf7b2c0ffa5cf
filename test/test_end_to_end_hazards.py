"""Hazards mid-mission on the simulator, the whole graph of sim.launch: a person standing on the
tape, a robot lifted, a stairwell's edge across the tape. The first two end with the mail
delivered, the cliff with the robot stopped and reporting; no forward command ever reaches the
wheels once the robot has reported a cliff (counted by the virtual Create, published on sim/hazards).
"""
import json
import threading
import xmlrpc.client

import pytest

from mailbot_sim.mission import MissionSpec, run

pytestmark = pytest.mark.timeout(900)


class HazardReports:
    def __init__(self, rospy):
        from std_msgs.msg import String
        self.items = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber("/sim/hazards", String, self._cb, queue_size=200)

    def _cb(self, msg):
        with self._lock:
            self.items.append(json.loads(msg.data))

    def close(self):
        self.sub.unregister()


def mission(ros_master, rospy_node, hazards, **spec):
    spec.setdefault("wall_timeout", 400.0)
    reports = HazardReports(rospy_node)
    try:
        result = run(MissionSpec(battery=0.9, hazards=hazards, **spec), emit=lambda line: None,
                     master_uri=ros_master.uri)
    finally:
        reports.close()
    master = xmlrpc.client.ServerProxy(ros_master.uri)
    assert not master.hasParam("/t", "/use_sim_time")[2]
    return result, reports.items


def whats(result):
    return [m.what for m in result.summary.milestones]


def test_a_person_on_the_tape_blocks_the_robot_then_the_mail_is_delivered(ros_master, rospy_node):
    # 45 sim s at x3: longer than blockedAfter(10) of the agent's (wall) clock
    r, reports = mission(ros_master, rospy_node,
                         "[{kind: obstacle, between: [post3, post4], at: 0.5, radius: 0.15, stays: 45}]")
    assert r.delivered, (r.reason, r.lines[-10:], r.launch_log)
    assert whats(r) == ["gotMail", "blocked", "delivered", "missionComplete"], r.lines
    assert [m.args for m in r.summary.milestones if m.what == "blocked"] == [("post4",)]
    assert any(rep["light"] for rep in reports), reports
    assert not any(rep["bump"][0] or rep["bump"][1] for rep in reports)   # stopped before touching


def test_a_robot_lifted_mid_mission_waits_then_delivers(ros_master, rospy_node):
    r, reports = mission(ros_master, rospy_node, "[{kind: lift, between: [post2, post3], at: 0.5, lasts: 6}]")
    assert r.delivered, (r.reason, r.lines[-10:], r.launch_log)
    assert whats(r) == ["gotMail", "lifted", "setDown", "delivered", "missionComplete"], r.lines
    lifted = [rep["lifted"] for rep in reports]
    assert [a for i, a in enumerate(lifted) if i == 0 or a != lifted[i - 1]] == [False, True, False]
    assert "cliff" not in whats(r)                  # a lift is no stair edge


def test_a_cliff_edge_stops_the_robot_which_backs_off_and_reports(ros_master, rospy_node):
    r, reports = mission(ros_master, rospy_node, "[{kind: cliff, between: [post3, post4], at: 0.5}]",
                         sim_timeout=100.0, wall_timeout=200.0)
    assert not r.delivered and "timeout" in r.reason
    assert whats(r) == ["gotMail", "cliff"], r.lines
    assert any(any(rep["cliffs"]) for rep in reports), reports
    assert not any(rep["lifted"] for rep in reports)
    assert reports[-1]["forward_commands_over_cliff"] == 0, reports
    assert not any(reports[-1]["cliffs"]), "it did not back off the edge"
