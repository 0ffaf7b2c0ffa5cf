"""The traffic manager's core: reservations, waits granted on release, deadlocks found and broken."""
import random

import pytest

from mailbot_perception.maps import parse_map
from mailbot_perception.navigation import plan_route
from mailbot_service.traffic import TrafficError, TrafficManager, edge_resource, overshoot, post_resource


def square():
    """a - b - c - d - a, a ring of four posts 1 m apart (two ways between any two)."""
    return parse_map({"name": "square", "posts": [
        {"name": "a", "x": 0.0, "y": 0.0}, {"name": "b", "x": 1.0, "y": 0.0},
        {"name": "c", "x": 1.0, "y": 1.0}, {"name": "d", "x": 0.0, "y": 1.0}],
        "edges": [{"from": "a", "to": "b"}, {"from": "b", "to": "c"}, {"from": "c", "to": "d"},
                  {"from": "d", "to": "a"}], "docks": []})


def triangle_with_spurs():
    """x, y, z in a triangle, each with a dead-end spur (xs, ys, zs) to back off into."""
    posts = [{"name": "x", "x": 0.0, "y": 0.0}, {"name": "y", "x": 2.0, "y": 0.0}, {"name": "z", "x": 1.0, "y": 2.0},
             {"name": "xs", "x": -1.0, "y": -1.0}, {"name": "ys", "x": 3.0, "y": -1.0}, {"name": "zs", "x": 1.0, "y": 3.0}]
    edges = [("x", "y"), ("y", "z"), ("z", "x"), ("x", "xs"), ("y", "ys"), ("z", "zs")]
    return parse_map({"name": "tri", "posts": posts, "edges": [{"from": a, "to": b} for a, b in edges], "docks": []})


def test_a_free_edge_is_granted_and_held_with_both_posts(analogue):
    tm = TrafficManager(analogue)
    answer = tm.reserve("r1", "post1", "post2", "post4")
    assert answer.granted and answer.next == "post2" and not answer.rerouted
    assert tm.holding("r1") == {post_resource("post1"), edge_resource("post1", "post2"), post_resource("post2")}
    # asking again is the same grant, not a second one
    assert tm.reserve("r1", "post1", "post2", "post4").granted
    assert tm.counts.granted == 1


def test_arriving_releases_the_post_and_edge_behind(analogue):
    tm = TrafficManager(analogue)
    tm.reserve("r1", "post4", "post3")
    tm.reserve("r1", "post3", "post5")             # straight on: nothing kept behind
    # post4 behind and post2 beside: held (not waited for) while it leaves post3, as every way out
    assert tm.holding("r1") == {post_resource("post3"), edge_resource("post3", "post5"), post_resource("post5"),
                                post_resource("post4"), post_resource("post2")}
    assert tm.reserve("r1", "post5").granted
    assert tm.holding("r1") == {post_resource("post5")}


def test_a_held_post_makes_the_other_wait_and_is_granted_once_released(analogue):
    tm = TrafficManager(analogue)
    tm.reserve("r1", "post2", "post3", "post4")
    answer = tm.reserve("r2", "post1", "post2", "post3")
    assert not answer.granted
    assert "post2 is held by r1" in answer.reason
    assert tm.waits_for("r2") == {"r1"}
    tm.reserve("r1", "post3", "post4", "post4")        # r1 at post3 turns: it keeps post2 until post4
    assert tm.waits_for("r2") == {"r1"}
    tm.reserve("r1", "post4", "", "post4")             # now post2 and the edge behind are free
    assert tm.holding("r2") >= {edge_resource("post1", "post2"), post_resource("post2")}
    assert tm.reserve("r2", "post1", "post2", "post3").granted
    assert tm.counts.waits == 1 and tm.counts.deadlocks == 0


def test_waiters_are_served_in_the_order_they_asked(analogue):
    tm = TrafficManager(analogue)
    tm.reserve("r1", "post3")                          # stands at the junction
    assert not tm.reserve("r2", "post4", "post3").granted
    assert not tm.reserve("r3", "post5", "post3").granted
    assert not tm.reserve("r2", "post4", "post3").granted   # asking again keeps r2 first
    tm.reserve("r1", "post3", "post2")
    tm.reserve("r1", "post2")                          # r1 has left the junction
    assert tm.reserve("r2", "post4", "post3").granted
    assert not tm.reserve("r3", "post5", "post3").granted


def test_a_new_plan_at_the_same_post_gives_back_the_old_grant(analogue):
    tm = TrafficManager(analogue)
    tm.reserve("r1", "post3", "post4")
    assert tm.reserve("r1", "post3", "post5").granted
    assert edge_resource("post3", "post4") not in tm.holding("r1")
    assert tm.reserve("r2", "post2", "post3").granted is False      # post3 itself is still r1's
    assert tm.reserve("r3", "post1").granted
    assert tm.reserve("r4", "post4").granted                         # post4 was freed


def test_release_frees_everything_and_serves_the_waiter(analogue):
    tm = TrafficManager(analogue)
    tm.reserve("r1", "post2", "post1")
    assert not tm.reserve("r2", "post3", "post2").granted
    tm.release("r1")
    assert tm.holding("r1") == set()
    assert tm.reserve("r2", "post3", "post2").granted


def test_head_on_on_a_single_tape_backs_one_robot_off_the_others_way(analogue):
    tm = TrafficManager(analogue)
    # r1 at post2 for post4, r2 at post3 for post1: each wants the post the other stands on
    tm.reserve("r1", "post2")
    assert not tm.reserve("r2", "post3", "post2", "post1").granted
    answer = tm.reserve("r1", "post2", "post3", "post4")
    # r1 could only back off to post1, which is on r2's way: it waits, and says why
    assert not answer.granted and answer.deadlock and "deadlock" in answer.reason
    assert tm.counts.deadlocks == 1 and tm.counts.unbroken == 1
    answer = tm.reserve("r2", "post3", "post2", "post1")          # r2 asks again: it can leave the way
    assert answer.granted and answer.deadlock and answer.route == ("post3", "post5")
    assert "broken" in answer.reason and tm.counts.backoffs == 1
    answer = tm.reserve("r2", "post5", "post3", "post1")          # a plain wait is no deadlock's answer
    assert not answer.granted and not answer.deadlock
    tm.reserve("r2", "post5", "post3", "post1")                   # r2 backed off to post5: post3 is r1's
    assert tm.reserve("r1", "post2", "post3", "post4").granted
    assert tm.counts.deadlocks == 1


def test_a_deadlock_on_a_ring_is_broken_by_a_route_the_other_way_round():
    tm = TrafficManager(square())
    assert tm.reserve("r1", "d", "a", "c").granted                 # r1 on its way to a, not parked there
    assert not tm.reserve("r2", "b", "a", "d").granted
    answer = tm.reserve("r1", "a", "b", "c")
    assert answer.granted and answer.next == "d" and answer.route == ("a", "d", "c")
    assert tm.counts.reroutes == 1 and tm.counts.deadlocks == 1
    tm.reserve("r1", "d", "c", "c")                                # r1 took the other way, turning at d
    assert not tm.reserve("r2", "b", "a", "d").granted             # so it keeps a until it is at c
    tm.reserve("r1", "c", "", "c")
    assert tm.reserve("r2", "b", "a", "d").granted


def test_a_three_robot_cycle_is_found_and_broken():
    tm = TrafficManager(triangle_with_spurs())
    for robot, post in (("r1", "x"), ("r2", "y"), ("r3", "z")):
        tm.reserve(robot, post)
    assert not tm.reserve("r1", "x", "y", "y").granted
    assert not tm.reserve("r2", "y", "z", "z").granted
    assert tm.counts.deadlocks == 0                                 # a chain so far, not a cycle
    answer = tm.reserve("r3", "z", "x", "x")
    assert answer.granted and answer.route == ("z", "zs")
    assert "r3 -> r1 -> r2 -> r3" in answer.reason
    assert tm.counts.deadlocks == 1 and tm.counts.backoffs == 1


@pytest.mark.parametrize("at,next,destination,message", [
    ("post9", "", "", "post 'post9' is not a post of map 'analogue'"),
    ("post1", "post3", "", "no edge post1-post3"),
    ("post1", "post2", "lab", "destination 'lab' is not a post"),
])
def test_bad_requests_are_refused_and_change_nothing(analogue, at, next, destination, message):
    tm = TrafficManager(analogue)
    tm.reserve("r1", "post2")
    with pytest.raises(TrafficError, match=message):
        tm.reserve("r2", at, next, destination)
    assert dict(tm.holders) == {post_resource("post2"): {"r1"}} and tm.holding("r2") == set()


def drive(map_, starts, goals, steps=400):
    """Robots taking one edge per step on the manager's grants; (arrived, most robots on one post or
    tape at once, the manager's counts)."""
    tm = TrafficManager(map_)
    at, goal = dict(starts), dict(goals)
    for robot, post in at.items():     # each robot's first post point, before anyone moves
        tm.reserve(robot, post)
    detour = {}
    arrived, worst = set(), 1
    for _ in range(steps):
        moves = {}
        for robot in sorted(at):
            here = at[robot]
            if here == goal[robot]:
                tm.release(robot)
                arrived.add(robot)
                continue
            way = detour.get(robot)
            route = way[way.index(here):] if way and here in way[:-1] else plan_route(map_, here, goal[robot])
            answer = tm.reserve(robot, here, route[1], goal[robot])
            if answer.granted:
                detour[robot] = answer.route or None
                moves[robot] = answer.next
        edges = [frozenset((at[robot], nxt)) for robot, nxt in moves.items()]
        worst = max(worst, max((edges.count(e) for e in edges), default=1))   # two on one tape at once
        for robot, nxt in moves.items():
            at[robot] = nxt
        for robot in arrived:
            at.pop(robot, None)
        on_post = {}
        for robot, post in at.items():
            on_post.setdefault(post, []).append(robot)
        worst = max([worst] + [len(v) for v in on_post.values()])
        if not at:
            break
    return arrived, worst, tm.counts


def test_two_robots_crossing_the_t_both_arrive_without_meeting(analogue):
    arrived, worst, counts = drive(analogue, {"r1": "post1", "r2": "post4"}, {"r1": "post4", "r2": "post1"})
    assert arrived == {"r1", "r2"} and worst == 1
    assert counts.deadlocks >= 1 and counts.unbroken <= counts.deadlocks * 2


@pytest.mark.parametrize("robots", [3, 6])
def test_robots_on_the_tunnels_all_arrive_and_never_meet(tunnels, robots):
    deadlocks = 0
    for seed in range(40):
        rnd = random.Random(seed)
        picks = rnd.sample(sorted(tunnels.posts), 2 * robots)
        starts = {f"r{i}": picks[i] for i in range(robots)}
        goals = {f"r{i}": picks[robots + i] for i in range(robots)}
        arrived, worst, counts = drive(tunnels, starts, goals)
        assert (seed, arrived, worst) == (seed, set(starts), 1)
        deadlocks += counts.deadlocks
    assert deadlocks > 0        # the seeds do make robots face each other


def test_a_robot_parked_on_the_next_post_is_gone_round_not_waited_for_forever(tunnels):
    tm = TrafficManager(tunnels)
    tm.reserve("parked", "t36", "", "t36")              # delivered at t36 and stays there
    answer = tm.reserve("carrier", "t26", "t36", "t35")
    assert answer.granted and answer.next != "t36" and answer.route[0] == "t26" and answer.route[-1] == "t35"
    assert "t36" not in answer.route and tm.counts.reroutes == 1 and tm.counts.deadlocks == 0
    assert post_resource(answer.next) in tm.holding("carrier")


def test_a_parked_robot_on_the_destination_itself_is_waited_for(tunnels):
    tm = TrafficManager(tunnels)
    tm.reserve("parked", "t36", "", "")
    assert not tm.reserve("carrier", "t26", "t36", "t36").granted and tm.counts.reroutes == 0


def test_a_robot_on_its_way_through_the_next_post_is_waited_for_not_gone_round(tunnels):
    tm = TrafficManager(tunnels)
    assert tm.reserve("passing", "t46", "t36", "t26").granted      # holds t36 on a grant: it moves on
    assert not tm.reserve("carrier", "t26", "t36", "t35").granted and tm.counts.reroutes == 0


def test_a_robot_parked_at_a_dead_end_approach_is_asked_once_to_give_way_off_the_waiters_way(tunnels):
    # the fleet demo's stall: mailbot1 delivered at t00, the only way to the mailroom (a dead end)
    tm = TrafficManager(tunnels)
    tm.reserve("mailbot1", "t00", "", "")
    answer = tm.reserve("mailbot2", "t01", "t00", "mailroom")
    assert not answer.granted and "asked mailbot1 to give way to t10" in answer.reason
    [ask] = tm.take_give_ways()
    assert (ask.robot, ask.to, ask.waiter) == ("mailbot1", "t10", "mailbot2")
    assert ask.to not in plan_route(tunnels, "t01", "mailroom")
    tm.reserve("mailbot2", "t01", "t00", "mailroom")           # asking again asks nobody again
    assert tm.take_give_ways() == [] and tm.counts.give_ways == 1
    assert tm.standing_give_ways() == [ask]                     # but it stands, for the node to repeat
    # it goes: the waiter has the way once it left t00
    assert tm.reserve("mailbot1", "t00", "t10", "t10").granted
    assert not tm.reserve("mailbot2", "t01", "t00", "mailroom").granted
    tm.reserve("mailbot1", "t10", "", "t10")
    assert ("post", "t00") in tm.holding("mailbot2") and tm.standing_give_ways() == []


def test_an_ask_to_give_way_lapses_when_its_waiter_stops_waiting(tunnels):
    tm = TrafficManager(tunnels)
    tm.reserve("mailbot1", "t00", "", "")
    tm.reserve("mailbot2", "t01", "t00", "mailroom")
    assert [a.robot for a in tm.standing_give_ways()] == ["mailbot1"]
    tm.reserve("mailbot2", "t01", "t11", "t12")                 # a new plan: it no longer needs t00
    assert tm.standing_give_ways() == []


def test_the_aside_post_is_reached_without_crossing_the_waiters_way_or_another_robot(tunnels):
    tm = TrafficManager(tunnels)
    tm.reserve("third", "t10", "", "")                        # t10, the nearest aside, is taken
    tm.reserve("mailbot1", "t00", "", "")
    tm.reserve("mailbot2", "t01", "t00", "mailroom")
    # from t00 every other way passes t01 (the waiter), t10 (taken) or mailroom (the destination)
    assert tm.take_give_ways() == []
    assert "no free post to move it to" in tm.reserve("mailbot2", "t01", "t00", "mailroom").reason


def test_no_give_way_is_asked_of_a_robot_that_is_about_to_move_or_when_a_way_round_exists(tunnels):
    tm = TrafficManager(tunnels)
    assert tm.reserve("passing", "t10", "t00", "t01").granted       # on a grant through t00
    tm.reserve("mailbot2", "t01", "t00", "mailroom")
    assert tm.take_give_ways() == []
    tm = TrafficManager(tunnels)
    tm.reserve("parked", "t36", "", "")
    assert tm.reserve("carrier", "t26", "t36", "t35").granted      # round it instead
    assert tm.take_give_ways() == []


def crossing(with_loop_north: bool):
    """a - j - c - d west to east, spurs n (north) and s (south) at j, a way a - x - d south of it and,
    with_loop_north, a longer one n - y - d: from a at j, turn(left) finds n, turn(right) finds s."""
    posts = [("a", 0, 0), ("j", 1, 0), ("c", 2, 0), ("d", 3, 0), ("n", 1, 1), ("s", 1, -1), ("x", 1.5, -2)]
    edges = [("a", "j"), ("j", "c"), ("c", "d"), ("j", "n"), ("j", "s"), ("a", "x"), ("x", "d")]
    if with_loop_north:
        posts.append(("y", 1, 4))
        edges += [("n", "y"), ("y", "d")]
    return parse_map({"name": "cross", "posts": [{"name": n, "x": float(x), "y": float(y)} for n, x, y in posts],
                      "edges": [{"from": a, "to": b} for a, b in edges], "docks": []})


@pytest.mark.parametrize("loop", [False, True])
def test_no_way_round_starts_with_a_u_turn_no_turn_can_make(loop):
    # r2 stands on c; the cheapest way round it for r1 (come from a to the crossing j) is back by a,
    # but at j both turns find a spur first: never that way. With a way north it goes that way.
    tm = TrafficManager(crossing(with_loop_north=loop))
    tm.reserve("r2", "c", "", "")
    assert tm.reserve("r1", "a", "j", "d").granted
    tm.reserve("r1", "j", "", "d")
    assert tm.came_from["r1"] == "a"
    answer = tm.reserve("r1", "j", "c", "d")
    if loop:
        assert answer.granted and answer.route[:2] == ("j", "n"), answer
    else:
        assert not answer.granted and "a" not in answer.route, answer
    # a stays r1's only while it turns left to n (overshooting, it would be back on a's tape)
    assert (("post", "a") in tm.holding("r1")) == loop


def test_a_u_turn_one_turn_makes_is_still_a_way_round(tunnels, analogue):
    # from t22 (north) at t12: t13 is on the left, nothing on the right, so turn(right) finds the way
    # back; on the analogue T from post2 at post3 both sides have a tape
    tm = TrafficManager(tunnels)
    assert tm.reserve("r1", "t22", "t12", "t02").granted
    tm.reserve("r1", "t12", "", "t02")
    assert tm._no_way_back("r1", "t12") == set()
    tm = TrafficManager(analogue)
    assert tm.reserve("r1", "post2", "post3", "post5").granted
    tm.reserve("r1", "post3", "", "post5")
    assert tm._no_way_back("r1", "post3") == {"post2"}


def test_a_turn_overshoots_onto_the_tape_it_came_by_on_the_grid_and_a_straight_move_onto_none(tunnels):
    # the fleet bench's two overshoots: turn(right) at t24 (from t23, for t14) and at t14 (from t24,
    # for t13) each left back on the tape they came by
    assert overshoot(tunnels, "t23", "t24", "t14") == "t23"
    assert overshoot(tunnels, "t24", "t14", "t13") == "t24"
    assert overshoot(tunnels, "t02", "t12", "t13") == "t02"     # the T at t12, from its stem
    assert overshoot(tunnels, "t23", "t24", "t25") is None      # straight on
    assert overshoot(tunnels, "t22", "t12", "t02") is None


def test_a_robot_turning_at_a_post_keeps_the_tape_behind_until_it_reports_the_next_post(tunnels):
    # fleet bench seed 0: mailbot1 waited at t14 to turn for t13, mailbot2 was let onto t24 behind it,
    # and mailbot1's turn(right) swept past t13's tape and drove back into it
    tm = TrafficManager(tunnels)
    assert tm.reserve("r3", "t12", "t13", "t03").granted        # on its way through t13
    assert tm.reserve("r1", "t24", "t14", "t00").granted
    assert not tm.reserve("r1", "t14", "t13", "t00").granted    # waits to turn at t14
    assert {post_resource("t24"), edge_resource("t14", "t24")} <= tm.holding("r1")
    answer = tm.reserve("r2", "t23", "t24", "t12")
    assert not answer.granted and "t24 is held by r1" in answer.reason
    tm.reserve("r3", "t13", "t03", "t03")
    tm.reserve("r3", "t03", "", "t03")                          # r3 is off t13: r1 turns, still keeping t24
    assert tm.grant["r1"] == ("t14", "t13") and not tm.reserve("r2", "t23", "t24", "t12").granted
    tm.reserve("r1", "t13", "", "t00")                          # r1 on t13: t24 is r2's
    assert post_resource("t24") in tm.holding("r2")
    assert tm.counts.strays == 0


def test_a_robot_reporting_a_post_it_was_not_granted_is_counted_as_a_stray(tunnels):
    tm = TrafficManager(tunnels)
    assert tm.reserve("r1", "t14", "t13", "t00").granted
    tm.reserve("r1", "t24", "", "t00")                          # its turn took it to t24 instead
    assert tm.counts.strays == 1 and tm.holding("r1") == {post_resource("t24")}


def test_two_robots_each_keeping_the_tape_the_other_needs_give_it_up_not_back_off_for_ever(tunnels):
    tm = TrafficManager(tunnels)
    assert tm.reserve("r4", "t03", "t02", "t32").granted
    assert not tm.reserve("r1", "t12", "t13", "t04").granted    # t13 is beside r4's way out of t03
    assert not tm.reserve("r4", "t02", "t12", "t32").granted    # turning at t02: keeps t03; r1 gets t13
    assert tm.grant["r1"] == ("t12", "t13")
    answer = tm.reserve("r1", "t13", "t03", "t04")              # turning at t13 keeps t12: a cycle
    assert answer.granted and answer.next == "t03" and not answer.rerouted, answer
    assert tm.counts.yields == 1 and tm.counts.deadlocks == 1 and tm.counts.backoffs == 0
    assert tm.waits_for("r4") == {"r1"}                         # r4 waits for t03 again before it turns


def test_a_robot_waiting_for_a_gridlocked_cycle_steps_aside_to_make_room(tunnels):
    # round the T at t12: r2 on it and r5 on t22 want each other's post; neither can U-turn there
    # (both turns meet another tape first) and t02 (r3) and t32 (r0) are taken
    tm = TrafficManager(tunnels)
    tm.reserve("r0", "t32")
    tm.reserve("r3", "t02")
    assert tm.reserve("r2", "t13", "t12", "t21").granted
    assert tm.reserve("r5", "t21", "t22", "t13").granted
    assert not tm.reserve("r2", "t12", "t22", "t21").granted
    assert not tm.reserve("r5", "t22", "t12", "t13").granted
    assert not tm.reserve("r2", "t12", "t22", "t21").granted and tm.counts.unbroken == 2
    answer = tm.reserve("r3", "t02", "t12", "t22")              # waits for r2, in that cycle: steps aside
    assert answer.granted and answer.route == ("t02", "t03"), answer
    tm.reserve("r3", "t03", "", "t22")
    answer = tm.reserve("r2", "t12", "t22", "t21")
    assert answer.granted and answer.route == ("t12", "t02"), answer


def test_the_posts_beside_a_robot_leaving_a_post_are_not_given_to_another_until_it_arrives(tunnels):
    # fleet bench seed 2: mailbot2 granted t24 -> t14 left on t23's tape, and mailbot1 had just been
    # let onto t23 from t33: they met there
    tm = TrafficManager(tunnels)
    assert tm.reserve("r2", "t25", "t24", "t41").granted
    assert tm.reserve("r2", "t24", "t14", "t41").granted
    answer = tm.reserve("r1", "t33", "t23", "t30")
    assert not answer.granted and "t23 is held by r2" in answer.reason
    tm.reserve("r2", "t14", "t13", "t41")
    assert tm.reserve("r1", "t33", "t23", "t30").granted


def test_a_robot_never_waits_for_the_posts_beside_its_way(tunnels):
    tm = TrafficManager(tunnels)
    tm.reserve("r3", "t23")                                     # stands beside t24
    assert tm.reserve("r2", "t25", "t24", "t14").granted
    assert tm.reserve("r2", "t24", "t14", "t14").granted
    assert tm.holders[post_resource("t23")] == {"r3"}


def test_a_way_round_goes_round_the_posts_other_robots_are_parked_on_too(tunnels):
    # fleet bench seed 0: round one parked robot into another, then back round that one, to and fro
    tm = TrafficManager(tunnels)
    tm.reserve("parked", "t36")
    tm.reserve("other", "t24")                                  # on the way round t36 by t25 and t24
    answer = tm.reserve("carrier", "t26", "t36", "t35")
    assert not answer.granted and "asked parked to give way" in answer.reason
    tm = TrafficManager(tunnels)
    tm.reserve("parked", "t31")
    tm.reserve("other", "t21")
    assert tm.reserve("r", "t22", "t32", "t01").granted
    answer = tm.reserve("r", "t32", "t31", "t01")               # not back by t22 and t21, where other is
    assert answer.granted and "t21" not in answer.route and answer.route[-1] == "t01", answer


def test_a_parked_robot_is_not_sent_aside_into_a_dead_end_while_another_post_is_free(tunnels):
    # fleet bench seed 0 (first idle): mailbot3 parked on t00 was sent into the mailroom (nearer than
    # t10), and mailbot1, collecting at t00 for the mailroom, then waited there to the sim timeout
    tm = TrafficManager(tunnels)
    tm.reserve("mailbot3", "t00")
    answer = tm.reserve("mailbot1", "t01", "t00", "t00")
    assert not answer.granted and "asked mailbot3 to give way to t10" in answer.reason
    tm = TrafficManager(tunnels)
    tm.reserve("third", "t10")                                  # t10 taken: the dead end is all there is
    tm.reserve("mailbot3", "t00")
    assert "give way to mailroom" in tm.reserve("mailbot1", "t01", "t00", "t00").reason


def test_a_robot_that_reaches_a_post_having_asked_for_no_way_is_counted_unasked():
    tm = TrafficManager(square())
    tm.reserve("r1", "a")                       # it holds a, asks for nothing
    tm.reserve("r1", "b")                       # and reports b: it moved with no grant
    assert tm.counts.unasked == 1 and tm.counts.strays == 0
    assert tm.reserve("r1", "b", "c").granted
    tm.reserve("r1", "c")                       # granted: not counted
    tm.reserve("r1", "c", "d")
    tm.reserve("r1", "b")                       # granted c -> d, it reported b: a stray, not unasked
    assert tm.counts.unasked == 1 and tm.counts.strays == 1
    tm.release("r1")
    tm.reserve("r1", "a")                       # after a release it starts again: nothing to count
    assert tm.counts.unasked == 1


def test_a_robot_moved_out_of_a_deadlock_is_not_sent_back_to_the_robot_it_made_way_for(tunnels):
    # the fleet bench's livelock (seed 4, first idle, 1557-1600 s of the lockstep; the robots' questions
    # in their order): mailbot1 on t26 between mailbot3 (t25, for t26) and mailbot2 (t35, for t36 and
    # the lab). Rerouted round mailbot3 by t36 (keeping t26 behind it for its turn there), it met
    # mailbot2, was rerouted back round it by t26, met mailbot3 again, and so on for 1500 s
    tm = TrafficManager(tunnels)
    tm.reserve("mailbot1", "t26", "t36", "t36")
    tm.reserve("mailbot3", "t14", "t15", "t26")
    tm.reserve("mailbot2", "t45", "t35", "lab")
    tm.reserve("mailbot1", "t36", "", "t36")
    tm.reserve("mailbot1", "t36", "t26", "t20")
    tm.reserve("mailbot3", "t15", "t25", "t26")
    assert not tm.reserve("mailbot2", "t35", "t36", "lab").granted
    assert not tm.reserve("mailbot3", "t25", "t26", "t26").granted
    first = tm.reserve("mailbot1", "t26", "t25", "t20")
    assert first.granted and first.next == "t36" and "deadlock mailbot1 -> mailbot3" in first.reason
    # at t36, in a deadlock with mailbot2: not back to t26 (it was: reroute t36 -> t26 -> t25 ...)
    second = tm.reserve("mailbot1", "t36", "t35", "t20")
    assert not second.granted and "another robot of the cycle must give way" in second.reason, second.reason
    # so mailbot2, asking again, backs off, and mailbot1 goes on, leaving t26 to mailbot3
    third = tm.reserve("mailbot2", "t35", "t36", "lab")
    assert third.granted and third.route == ("t35", "t45")
    assert not tm.reserve("mailbot2", "t45", "t35", "lab").granted
    assert tm.reserve("mailbot1", "t36", "t35", "t20").next == "t35"
    tm.reserve("mailbot1", "t35", "t45", "t20")
    assert tm.grant["mailbot3"] == ("t25", "t26")
    tm.reserve("mailbot3", "t26", "", "t26")
    assert "mailbot1" not in tm._going_back_for or "mailbot3" not in tm._going_back_for["mailbot1"][1]
    assert tm.counts.to_and_fro == 0


def test_a_waiter_steps_back_for_a_robot_parked_in_the_dead_end_it_waits_for_and_goes_in_once_it_is_out(analogue):
    # the simplest version of the fleet bench's stall (seed 4, first idle): parked delivered into the
    # dead end post4, whose only way out is post3, where waiter stands to go into post4
    tm = TrafficManager(analogue)
    tm.reserve("parked", "post4")
    assert tm.reserve("waiter", "post2", "post3", "post4").granted
    answer = tm.reserve("waiter", "post3", "post4", "post4")
    # post2 is a U-turn no turn makes at post3: it steps back to post5
    assert answer.granted and answer.route == ("post3", "post5"), answer
    assert answer.reason.startswith("waiter steps back post3 -> post5 for parked, parked on post4")
    [ask] = tm.take_give_ways()
    assert (ask.robot, ask.to, ask.waiter) == ("parked", "post2", "waiter")
    assert not tm.reserve("parked", "post4", "post3", "post2").granted     # waiter is on post3 yet
    # at post5, waiter asks to go back in at once: post3 is held for the parked robot's way out
    answer = tm.reserve("waiter", "post5", "post3", "post4")
    assert not answer.granted and "post3 is held by parked" in answer.reason
    assert tm.grant["parked"] == ("post4", "post3") and tm.standing_give_ways() == [ask]
    assert tm.reserve("parked", "post3", "post2", "post2").granted
    assert not tm.reserve("waiter", "post5", "post3", "post4").granted     # parked is on post3
    tm.reserve("parked", "post2", "", "post2")
    assert tm.reserve("waiter", "post5", "post3", "post4").granted
    assert tm.reserve("waiter", "post3", "post4", "post4").granted
    assert tm.counts.step_backs == 1 and tm.counts.give_ways == 1
    assert (tm.counts.strays, tm.counts.unasked, tm.counts.to_and_fro, tm.counts.deadlocks) == (0, 0, 0, 0)
    assert tm._stepped_back == {} and tm.standing_give_ways() == []


def test_a_step_back_that_lapses_gives_up_the_way_out_held_for_the_parked_robot(analogue):
    tm = TrafficManager(analogue)
    tm.reserve("parked", "post4")
    tm.reserve("waiter", "post2", "post3", "post4")
    assert tm.reserve("waiter", "post3", "post4", "post4").route == ("post3", "post5")
    assert tm.holding("parked") > {post_resource("post4")}
    tm.reserve("waiter", "post5", "", "post5")                   # its mission changed: it stays on post5
    assert tm.holding("parked") == {post_resource("post4")} and tm.standing_give_ways() == []
    assert tm.reserve("other", "post2", "post3", "post3").granted       # post3 is free again


# fleet bench seed 4, first idle, 2602-2715 s of the lockstep (before the step back): the robots'
# questions in their order (robot, at, next, destination, granted), each repeat left out. mailbot2
# delivers into the mailroom and stays; mailbot1, sent to collect there, comes to t00 behind it
MAILROOM_STALL = [
    ("mailbot2", "t22", "t21", "t00", True),
    ("mailbot1", "t14", "t13", "t02", True),
    ("mailbot3", "t15", "t25", "t34", True),
    ("mailbot3", "t25", "t24", "t34", False),
    ("mailbot2", "t21", "t11", "t00", True),
    ("mailbot1", "t13", "t03", "t02", True),
    ("mailbot3", "t25", "t24", "t34", True),
    ("mailbot1", "t03", "t02", "t02", True),
    ("mailbot2", "t11", "t01", "t00", True),
    ("mailbot3", "t24", "t34", "t34", True),
    ("mailbot2", "t01", "t00", "t00", True),
    ("mailbot1", "t02", "", "t02", True),
    ("mailbot1", "t02", "t12", "t12", True),
    ("mailbot3", "t34", "", "t34", True),
    ("mailbot3", "t34", "t24", "t31", True),
    ("mailbot2", "t00", "", "t00", True),
    ("mailbot2", "t00", "mailroom", "mailroom", True),
    ("mailbot1", "t12", "", "t12", True),
    ("mailbot1", "t12", "t22", "mailroom", True),
    ("mailbot3", "t24", "t14", "t31", True),
    ("mailbot2", "mailroom", "", "mailroom", True),
    ("mailbot1", "t22", "t21", "mailroom", True),
    ("mailbot3", "t14", "t13", "t31", True),
    ("mailbot1", "t21", "t11", "mailroom", True),
    ("mailbot3", "t13", "t12", "t31", True),
    ("mailbot1", "t11", "t01", "mailroom", True),
    ("mailbot3", "t12", "t22", "t31", True),
    ("mailbot1", "t01", "t00", "mailroom", True),
    ("mailbot3", "t22", "t21", "t31", True),
]


def test_the_fleet_benchs_mailroom_stall_is_broken_by_the_waiter_stepping_back_then_going_in(tunnels):
    tm = TrafficManager(tunnels)
    for robot, at, nxt, destination, granted in MAILROOM_STALL:
        assert tm.reserve(robot, at, nxt, destination).granted == granted, (robot, at, nxt)
    # mailbot1 on t00 for the mailroom, where mailbot2 is parked: it waited there to the end of the run
    # (no free post for mailbot2: its only way out is t00). It steps back (t01, where it came from, is
    # a U-turn no turn makes at t00) and mailbot2 is asked out to t01, off both of mailbot1's ways
    answer = tm.reserve("mailbot1", "t00", "mailroom", "mailroom")
    assert answer.granted and answer.route == ("t00", "t10"), answer
    assert "mailbot1 steps back t00 -> t10 for mailbot2" in answer.reason
    [ask] = tm.take_give_ways()
    assert (ask.robot, ask.to, ask.waiter) == ("mailbot2", "t01", "mailbot1")
    assert not tm.reserve("mailbot2", "mailroom", "t00", "t01").granted       # mailbot1 is on t00 yet
    assert not tm.reserve("mailbot1", "t10", "t00", "mailroom").granted       # not straight back in
    assert tm.grant["mailbot2"] == ("mailroom", "t00")
    assert tm.reserve("mailbot2", "t00", "t01", "t01").granted
    assert not tm.reserve("mailbot1", "t10", "t00", "mailroom").granted       # mailbot2 is on t00
    tm.reserve("mailbot2", "t01", "", "t01")
    assert tm.reserve("mailbot1", "t10", "t00", "mailroom").granted
    assert tm.reserve("mailbot1", "t00", "mailroom", "mailroom").granted
    tm.reserve("mailbot1", "mailroom", "", "mailroom")
    assert tm.counts.step_backs == 1 and tm.counts.give_ways == 1
    assert (tm.counts.strays, tm.counts.unasked, tm.counts.to_and_fro) == (0, 0, 0)


def test_a_robot_moved_out_of_a_deadlock_waits_to_go_back_until_the_robot_it_made_way_for_has_passed(tunnels):
    # the fleet bench's livelock (seed 0, least cost, 1410 s to the end of the run, the robots' questions
    # in their order): mailbot2 on t12 (come from t02) for t13, and for t02 behind it (its turn at t12 may
    # overshoot onto the tape it came by); mailbot3 on the ring's t02 and mailbot1 on t13 both for t12.
    # Each backed off (t02 -> t03, t13 -> t14) and its own way on, asked from there, took it straight
    # back, granted as soon as the post was free: each was back on its post before the other had left
    # its own, and mailbot2 never had t13 and t02 free at once (243 deadlocks, 238 to and fro, 13/30)
    tm = TrafficManager(tunnels)
    assert tm.reserve("mailbot2", "t02", "t12", "t12").granted
    tm.reserve("mailbot2", "t12", "", "t12")
    assert tm.reserve("mailbot1", "t14", "t13", "t11").granted
    assert tm.reserve("mailbot3", "t03", "t02", "t00").granted
    assert not tm.reserve("mailbot2", "t12", "t13", "t36").granted
    first = tm.reserve("mailbot3", "t02", "t12", "t00")
    assert first.route == ("t02", "t03") and "deadlock mailbot3 -> mailbot2" in first.reason, first
    second = tm.reserve("mailbot1", "t13", "t12", "t11")
    assert second.route == ("t13", "t14") and "deadlock mailbot1 -> mailbot2" in second.reason, second
    # mailbot3 on t03 asks for t02 again: it was granted (t02 free); it waits for mailbot2 now
    back = tm.reserve("mailbot3", "t03", "t02", "t00")
    assert not back.granted and "t02 is kept for mailbot2" in back.reason, back
    # mailbot1 on t14 frees t13: mailbot2 has t13 and t02 at once and goes; mailbot1 waits for t13
    assert not tm.reserve("mailbot1", "t14", "t13", "t11").granted
    assert tm.grant["mailbot2"] == ("t12", "t13")
    assert tm.counts.to_and_fro == 0
    # once mailbot2 has passed (reported t13), mailbot3 goes back onto t02
    tm.reserve("mailbot2", "t13", "", "t13")
    assert tm.reserve("mailbot3", "t03", "t02", "t00").granted
    assert "mailbot3" not in tm._going_back_for and tm.counts.to_and_fro == 0


def test_a_robot_parked_on_the_post_behind_a_waiter_that_must_turn_is_asked_to_give_way(tunnels):
    # fleet bench seed 16: mailbot3, sent aside from t03 to t02, is asked to collect at t11; its turn
    # at t02 towards t12 may overshoot onto t03, where mailbot1 had delivered and stood with nothing
    # more to do: no cycle, no way round, and nobody asked to move, so it waited for good
    tm = TrafficManager(tunnels)
    assert tm.reserve("mailbot3", "t03", "t02", "t02").granted
    tm.reserve("mailbot3", "t02", "", "t02")
    assert tm.reserve("mailbot1", "t04", "t03", "t03").granted
    tm.reserve("mailbot1", "t03", "", "t03")
    answer = tm.reserve("mailbot3", "t02", "t12", "t11")
    assert not answer.granted and "t03 is held by mailbot1" in answer.reason
    [ask] = tm.take_give_ways()
    assert ask.robot == "mailbot1" and ask.waiter == "mailbot3" and "turning by t03" in ask.reason
    assert ask.to not in plan_route(tunnels, "t02", "t11") + ["t03"]
    assert f"(asked mailbot1 to give way to {ask.to})" in answer.reason
    # it goes: t03 is free, and the waiter is let on
    assert tm.reserve("mailbot1", "t03", ask.to, ask.to).granted
    tm.reserve("mailbot1", ask.to, "", ask.to)
    assert tm.reserve("mailbot3", "t02", "t12", "t11").granted
