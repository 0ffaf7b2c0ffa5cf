"""Lockstep is not a second implementation: one seeded mission on the ROS graph and in lockstep agree.

The graph (sim.launch: mailbot_sim, create_driver on the virtual Create 2's pty, sensor_node,
navigator, battery_translator, action_translator, reasoner) runs sped up against the wall clock,
lockstep runs the same cores under its own clock; scheduling differs, so what must agree is the
story: the milestones in order and the post points the robot saw itself on.
"""
import threading

import pytest

from mailbot_agent.progress import MILESTONE, describe_message
from mailbot_sim.lockstep import TrialSpec, run_trial
from mailbot_sim.mission import MissionSpec, run

pytestmark = pytest.mark.timeout(900)

FIGURE6 = dict(missions=(("post1", "post4"),), dock="post5", start="post1", battery=0.28, drain_factor=60.0,
               charge_factor=200.0, seed=4)


def milestones(outbox_texts):
    out = []
    for text in outbox_texts:
        p = describe_message(text)
        if p.level == MILESTONE:
            out.append((p.what if p.goal == "mailUpdate" else p.goal, p.args))
    return out


def distinct(points):
    out = []
    for p in points:
        if not out or out[-1] != p:
            out.append(p)
    return out


def test_figure_6_on_the_graph_and_in_lockstep_has_the_same_milestones_and_post_points(ros_master, rospy_node):
    from std_msgs.msg import String
    from mailbot_perception.navigation import parse_post_point
    lock = threading.Lock()
    outbox, points = [], []

    def keep(store, value):
        with lock:
            store.append(value)

    subs = [rospy_node.Subscriber("/outbox", String, lambda m: keep(outbox, m.data), queue_size=1000),
            rospy_node.Subscriber("/postPoint", String, lambda m: keep(points, parse_post_point(m.data)[0]),
                                  queue_size=1000)]
    try:
        graph = run(MissionSpec(rate_factor=3.0, wall_timeout=400.0, **FIGURE6), emit=lambda line: None,
                    master_uri=ros_master.uri)
    finally:
        for s in subs:
            s.unregister()
    assert graph.delivered, f"graph run not delivered: {graph.reason}; {graph.lines[-8:]}"
    lockstep = run_trial(TrialSpec(**FIGURE6))
    assert lockstep.delivered, lockstep.line()

    with lock:
        graph_story, graph_points = milestones(outbox), distinct(points)
    lockstep_story = [(e.what, e.args) for e in lockstep.events]
    whats = [w for w, _ in graph_story]
    for needed in ("gotMail", "batteryLow", "docked", "delivered"):   # the story is there at all
        assert needed in whats, graph_story
    assert lockstep_story == graph_story
    assert lockstep.post_points == graph_points
