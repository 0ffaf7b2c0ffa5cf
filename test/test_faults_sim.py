"""Faults mid-mission on the whole graph of sim.launch; each mission still ends with the mail delivered.

The robot collects at post1 and delivers to post4 (post1 -> post2 -> post3 -> post4). Each fault is
done by a `FaultPlan` (test/support/mailbot_testing/mid_mission.py) a few simulated seconds after
the robot's first post point at a post (or after the turn there): mid-edge, the serial cable pulled
(the simulator's pty closed and reopened), the camera gone, the sensor node or the navigator killed
with SIGKILL and respawned by roslaunch, the battery translator stopped; mid-turn, the action
translator killed. The assertions are on what the nodes and roslaunch logged, the post points and
the milestones, never on how long anything took.
"""
import os
import re
import xmlrpc.client

import pytest

from mailbot_sim.mission import MissionSpec, run
from mailbot_testing.mid_mission import FaultPlan

pytestmark = pytest.mark.timeout(900)

ROUTE = ["post1", "post2", "post3", "post4"]


def assert_route(plan):
    """post1, post2, post3 in order, and post4 last. On this loaded machine the robot now and then
    overshoots the right turn at post3 (with or without a fault) and comes back by way of post5 or
    post2: a line-following matter, not the fault's, so a detour between post3 and post4 is allowed."""
    visited = plan.posts_visited()
    assert visited[:3] == ROUTE[:3] and visited[-1] == "post4", plan.post_points


def mission_with(ros_master, rospy_node, plan_steps, **spec):
    """Run post1 -> post4 with the plan's faults; returns (result, plan)."""
    spec.setdefault("wall_timeout", 400.0)
    plan = FaultPlan(rospy_node, ros_master.uri)
    plan_steps(plan)
    plan.start()
    try:
        result = run(MissionSpec(battery=0.9, start="post1", **spec), emit=lambda line: None,
                     master_uri=ros_master.uri)
    finally:
        plan.stop()
    assert not xmlrpc.client.ServerProxy(ros_master.uri).hasParam("/t", "/use_sim_time")[2]
    assert plan.error is None, plan.error
    for step in plan.steps:
        assert step.done_at is not None, (f"{step.name} never happened", plan.posts_visited(), result.lines[-8:])
    assert result.delivered, (f"not delivered: {result.reason}", [s.notes for s in plan.steps],
                              plan.posts_visited(), result.lines[-10:], result.launch_log)
    assert [m.what for m in result.summary.milestones] == ["gotMail", "delivered", "missionComplete"], result.lines
    return result, plan


def assert_respawned(result, step, node):
    notes = step.notes
    assert notes[0].startswith(f"killed {node}") and notes[1].startswith(f"respawned {node}"), notes
    old = int(notes[0].rsplit(" ", 1)[1])
    text = result.launch_log.read_text(errors="replace")
    # roslaunch's own account: the SIGKILLed process (exit code -9) died and was restarted
    died = re.search(rf"\[({node[1:]}-\d+)\] process has died \[pid {old}, exit code -9", text)
    assert died and f"[{died.group(1)}] restarting process" in text, text[-3000:]


def logged_in_order(plan, *expected):
    """True when (node, text) lines were logged in this order, each after the one before."""
    at = 0
    for node, text in expected:
        while at < len(plan.log) and not (plan.log[at][0] == node and text in plan.log[at][1]):
            at += 1
        if at == len(plan.log):
            return False
        at += 1
    return True


MID_EDGE = 5.0   # sim s after the first post point at post2: its turn is over, post3 is 5 s away


def test_the_serial_cable_pulled_for_3_s_mid_edge_the_driver_reconnects_and_the_mail_is_delivered(
        ros_master, rospy_node):
    r, plan = mission_with(ros_master, rospy_node, lambda plan: plan.at(
        "post2", MID_EDGE, lambda p: (p.sim_fault("cable", 3.0), p.wait_sim(3.5)), "cable pulled"))
    assert plan.steps[0].last_post_at_fire == "post2", plan.posts_visited()    # mid-edge post2 -> post3
    # the driver noticed the port gone, said so, and connected again once it was back
    assert logged_in_order(plan, ("/mailbot_sim", "serial cable pulled"), ("/create_driver", "read failed"),
                           ("/mailbot_sim", "plugged back in"), ("/create_driver", "connected (attempt")), plan.log
    assert_route(plan)


def _niceness(plan, node):
    return os.getpriority(os.PRIO_PROCESS, plan.pid_of(node))


def test_the_camera_gone_for_5_s_mid_edge_and_the_mail_is_delivered(ros_master, rospy_node):
    nice = {}

    def camera_gone(p):
        # sim.launch's ~sim_nice: the simulator yields the CPU to the robot's nodes (a loaded machine
        # slows the world down, rather than the robot answering late what the world showed it)
        nice.update((node, _niceness(p, node)) for node in ("/mailbot_sim", "/sensor_node", "/reasoner"))
        p.sim_fault("camera", 5.0)
        p.wait_sim(5.5)

    r, plan = mission_with(ros_master, rospy_node, lambda plan: plan.at("post2", MID_EDGE - 2.0, camera_gone,
                                                                        "camera gone"))
    assert nice["/mailbot_sim"] == min(19, nice["/sensor_node"] + 10) and nice["/sensor_node"] == nice["/reasoner"], nice
    assert logged_in_order(plan, ("/mailbot_sim", "camera gone"), ("/sensor_node", "camera: no frame"),
                           ("/mailbot_sim", "camera back"), ("/sensor_node", "camera: frames again")), plan.log
    assert_route(plan)


# what a respawned node must be connected on before it has rejoined the mission
TOPICS = {"/sensor_node": ("/line_sensor/raw", "/camera/image_raw", "/perceptions", "/postPoint"),
          "/navigator": ("/postPoint", "/setDestination", "/perceptions"),
          "/action_translator": ("/actions", "/perceptions", "/cmd_vel")}


@pytest.mark.parametrize("node, resumed", [
    ("/sensor_node", "resumed: last post post2, before it post1"),   # else postPoint(post3,unknown): straight on
    ("/navigator", "resumed: destination post4"),                   # else direction(unknown,unknown) at post3
])
def test_a_node_killed_mid_edge_is_respawned_rejoins_the_mission_and_the_mail_is_delivered(
        ros_master, rospy_node, node, resumed):
    # Killed once the turn at post2 is over (the sensor node killed mid-turn would leave the turn
    # without the line to end on), at x1.5: roslaunch brings a node back, connected, in 2-3 s wall
    # here, before the robot is at post3 (about 7 sim s on); the test checks that it was.
    r, plan = mission_with(ros_master, rospy_node, lambda plan: plan.at(
        "post2", 0.5, lambda p: p.kill_and_await_respawn(node, p.steps[0], TOPICS[node]), f"{node} killed",
        after_log=("/action_translator", "turn(left) ended")), rate_factor=1.5)
    step = plan.steps[0]
    at_post3 = next(t for t, p in plan.post_points if p == "post3")
    assert step.done_at < at_post3, (f"the machine was too slow for this test: {node} was connected again "
                                     f"at t={step.done_at:.1f} s, after the robot reached post3 at t={at_post3:.1f} s")
    assert_respawned(r, step, node)
    assert len(plan.logged(node, resumed)) == 1, plan.logged(node, "")
    assert_route(plan)
    if node == "/sensor_node":
        # the new tracker knew the robot came from post2: the navigator could tell a turn from straight on
        first = next(text for t, text in plan.post_point_texts if t >= step.fired_at and "post3" in text)
        assert first == "postPoint(post3,post2)", plan.post_point_texts
    else:
        # the new navigator's first answer already went to post4: no direction(unknown,unknown) after the kill
        answers = [text for t, text in plan.directions if t >= step.fired_at]
        assert answers and answers[0] == "direction(post4,right)", answers
        assert "direction(unknown,unknown)" not in answers, answers


def test_the_battery_translator_stopped_for_10_s_and_the_mail_is_delivered(ros_master, rospy_node):
    # from the end of the turn at post2 on: the robot reaches post3 and turns there without it
    r, plan = mission_with(ros_master, rospy_node, lambda plan: plan.at(
        "post2", 0.5, lambda p: p.pause("/battery_translator", 10.0, p.steps[0]), "battery stopped",
        after_log=("/action_translator", "turn(left) ended")), rate_factor=1.5)
    assert [n.split(" pid")[0] for n in plan.steps[0].notes] == ["stopped /battery_translator",
                                                                 "continued /battery_translator"]
    # continued, it says how long its readings (and the agent's battery perceptions) were missing
    assert plan.logged("/battery_translator", "battery/charge_ratio: no message handled for"), \
        plan.logged("/battery_translator", "")
    at_post3 = next(t for t, p in plan.post_points if p == "post3")
    assert plan.steps[0].fired_at < at_post3 < plan.steps[0].done_at, (plan.steps[0], plan.post_points)
    assert_route(plan)


def test_the_action_translator_killed_mid_turn_is_respawned_and_the_new_one_finishes_the_turn(
        ros_master, rospy_node):
    # The translator keeps no state worth saving: the agent asks for turn(right) again every cycle
    # while direction(post4,right) holds, and the new translator turns on from where the robot is
    # until the line is centred under it.
    r, plan = mission_with(ros_master, rospy_node, lambda plan: plan.at(
        "post3", 1.0, lambda p: p.kill_and_await_respawn("/action_translator", p.steps[0], TOPICS["/action_translator"]),
        "translator killed"),
        rate_factor=1.5)
    step = plan.steps[0]
    assert_respawned(r, step, "/action_translator")
    ended = [i for i, (n, m) in enumerate(plan.log) if n == "/action_translator" and "turn(right) ended" in m]
    assert ended and ended[0] >= step.log_at_fire, "the kill was not mid-turn"   # the new one ended it
    assert "line centred" in plan.log[ended[0]][1], plan.log[ended[0]]
    assert_route(plan)
