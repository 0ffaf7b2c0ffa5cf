"""fleet_chaos's plan, without ROS: seeded kill points, a reasoner killed only while its robot holds
mail work, every kill accounted for."""
from mailbot_sim.fleet_chaos import DISPATCHER, REASONER, chaos_plan


def test_the_same_seed_draws_the_same_points_and_a_kill_of_each_target_inside_the_run():
    a, b = chaos_plan(3, 6), chaos_plan(3, 6)
    assert [(k.target, k.after_changes) for k in a.kills] == [(k.target, k.after_changes) for k in b.kills]
    assert sorted(k.target for k in a.kills) == [DISPATCHER, REASONER]
    # 6 requests make 30 state changes; every kill lands before the last fifth of them
    assert all(2 <= k.after_changes < 24 for k in a.kills)
    assert len({k.after_changes for k in a.kills}) == 2


def test_nothing_is_due_before_its_point_and_kills_come_in_order():
    plan = chaos_plan(1, 6)
    first, second = plan.kills
    busy = {"mailbot2": "carrying"}
    assert plan.due(first.after_changes - 1, busy) is None
    assert plan.due(first.after_changes, busy) is first
    first.pid = 10
    assert plan.due(second.after_changes - 1, busy) is None
    assert plan.due(second.after_changes, busy) is second


def test_a_reasoner_is_killed_only_on_a_robot_collecting_or_carrying():
    plan = chaos_plan(1, 6)
    kill = next(k for k in plan.kills if k.target == REASONER)
    for k in plan.kills:
        if k is not kill:
            k.pid = k.new_pid = 1      # the other kill already made
    assert plan.due(100, {}) is None
    assert plan.due(100, {"mailbot1": "assigned"}) is None
    assert plan.due(100, {"mailbot1": "assigned", "mailbot3": "collecting"}).node == "/mailbot3/reasoner"


def test_done_only_when_every_kill_was_made_and_its_node_came_back():
    plan = chaos_plan(2, 6)
    assert not plan.done and all("not made" in line for line in plan.lines())
    for k in plan.kills:
        k.node, k.pid = "/dispatcher", 100
    assert not plan.done and all("NOT respawned" in line for line in plan.lines())
    for k in plan.kills:
        k.new_pid = 200
    assert plan.done and all("respawned as pid 200" in line for line in plan.lines())
