"""Two robots' navigators (mailbot_perception.traffic_gate) asking one traffic manager, without ROS."""
from mailbot_perception.maps import load_map, maps_dir, parse_map
from mailbot_perception.navigation import Navigator
from mailbot_perception.traffic_gate import Grant, TrafficGate
from mailbot_service.traffic import TrafficManager


def gate_for(tm: TrafficManager, robot: str, destination: str, calls=None) -> TrafficGate:
    def reserve(at, nxt, dest):
        if calls is not None:
            calls.append((robot, at, nxt))
        a = tm.reserve(robot, at, nxt, dest)
        return Grant(a.granted, a.next, a.route, a.reason)
    nav = Navigator(tm.map)
    nav.set_destination(destination)
    return TrafficGate(nav, reserve)


def direction(gate, current, previous="unknown"):
    return gate.on_post_point(f"postPoint({current},{previous})").literal


def test_two_robots_facing_each_other_wait_back_off_and_both_arrive(analogue):
    tm = TrafficManager(analogue)
    a, b = gate_for(tm, "a", "post4"), gate_for(tm, "b", "post1")
    assert direction(a, "post1") == "direction(post4,forward)"
    assert direction(b, "post4") == "direction(post1,forward)"
    assert direction(a, "post2", "post1") == "direction(post4,wait)"        # b holds post3
    # b at post3 wants post2, which a holds: a deadlock; b backs off to post5, off a's way
    assert direction(b, "post3", "post4") == "direction(post1,forward)"
    assert tm.counts.deadlocks == 1 and tm.counts.backoffs == 1
    assert b.nav.detour == ("post3", "post5")
    assert direction(a, "post2", "post1") == "direction(post4,wait)"        # b is still on post3
    assert direction(b, "post5", "post3") == "direction(post1,wait)"        # post3 went to a, who asked first
    assert direction(a, "post2", "post1") == "direction(post4,left)"
    assert direction(a, "post3", "post2") == "direction(post4,right)"
    assert direction(b, "post5", "post3") == "direction(post1,wait)"        # a is on post3 yet
    assert direction(a, "post4", "post3") == "direction(post4,arrived)"
    assert direction(b, "post5", "post3") == "direction(post1,behind)"
    assert direction(b, "post3", "post5") == "direction(post1,right)"
    assert direction(b, "post2", "post3") == "direction(post1,right)"
    assert direction(b, "post1", "post2") == "direction(post1,arrived)"


def test_a_granted_edge_is_not_asked_for_again_at_every_post_point(analogue):
    tm, calls = TrafficManager(analogue), []
    a = gate_for(tm, "a", "post4", calls)
    for _ in range(5):
        assert direction(a, "post1") == "direction(post4,forward)"
    assert calls == [("a", "post1", "post2")]


def test_a_waiting_robot_asks_again_at_every_post_point(analogue):
    tm, calls = TrafficManager(analogue), []
    tm.reserve("other", "post2")
    a = gate_for(tm, "a", "post4", calls)
    for _ in range(3):
        assert direction(a, "post1") == "direction(post4,wait)"
    assert len(calls) == 3
    tm.reserve("other", "post3")                   # gone on: post2 is free (and a's already)
    assert direction(a, "post1") == "direction(post4,forward)"


def test_a_rerouted_robot_follows_the_way_round_to_its_destination():
    ring = parse_map({"name": "ring", "posts": [
        {"name": "a", "x": 0.0, "y": 0.0}, {"name": "b", "x": 1.0, "y": 0.0}, {"name": "c", "x": 2.0, "y": 0.0},
        {"name": "d", "x": 2.0, "y": 1.2}, {"name": "e", "x": 0.0, "y": 1.2}],
        "edges": [{"from": "a", "to": "b"}, {"from": "b", "to": "c"}, {"from": "c", "to": "d"},
                  {"from": "d", "to": "e"}, {"from": "e", "to": "a"}], "docks": []})
    tm = TrafficManager(ring)
    r1, r2 = gate_for(tm, "r1", "c"), gate_for(tm, "r2", "e")
    assert tm.reserve("r1", "e", "a", "c").granted             # r1 on its way to a (not parked there)
    assert direction(r2, "b") == "direction(e,wait)"           # r2 at b for e by a: a is r1's
    # r1 at a for c by b, which r2 holds: a cycle, and r1 has a way round by e and d
    answer = direction(r1, "a")
    assert answer != "direction(c,wait)" and answer.startswith("direction(c,")
    assert r1.nav.detour == ("a", "e", "d", "c") and tm.counts.reroutes == 1
    assert direction(r2, "b") == "direction(e,wait)"           # r1 has not left a yet
    assert direction(r1, "e", "a").startswith("direction(c,")
    assert r1.nav.detour == ("a", "e", "d", "c")               # still on it at e: not re-planned
    assert direction(r2, "b") == "direction(e,wait)"           # r1 turns at e: it keeps a until d
    direction(r1, "d", "e")
    assert direction(r2, "b") == "direction(e,forward)"


def test_no_u_turn_at_a_junction_the_robot_goes_round_on_an_edge_it_was_granted():
    # behind is turn(left), which stops at the first tape counter-clockwise: from t25 at t26 that is
    # t36's, not t25's, so the gate must not send behind there (and must ask for the edge taken)
    tunnels = load_map(maps_dir() / "tunnels.yaml")
    nav = Navigator(tunnels)
    nav.set_destination("t31")
    assert nav.direction("t26", "t25").direction == "behind"      # the navigator alone would U-turn
    calls = []
    gate = gate_for(TrafficManager(tunnels), "a", "t31", calls)
    answer = gate.on_post_point("postPoint(t26,t25)")
    assert answer.direction in ("left", "right") and answer.route[1] != "t25"
    assert calls[-1] == ("a", "t26", answer.route[1]) and answer.route[-1] == "t31"


def test_a_u_turn_at_a_dead_end_is_kept(analogue):
    end = next(p for p in analogue.posts if len(analogue.neighbours(p)) == 1)
    back = analogue.neighbours(end)[0]
    goal = next(p for p in analogue.posts if p not in (end, back))
    gate = gate_for(TrafficManager(analogue), "a", goal)
    assert gate.on_post_point(f"postPoint({end},{back})").direction == "behind"


def t_junction():
    """a - j - c west to east, and n north of j: arriving at j from a, n is a left branch."""
    return parse_map({"name": "tee", "posts": [
        {"name": "a", "x": 0.0, "y": 0.0}, {"name": "j", "x": 1.0, "y": 0.0}, {"name": "c", "x": 2.0, "y": 0.0},
        {"name": "n", "x": 1.0, "y": 1.0}],
        "edges": [{"from": "a", "to": "j"}, {"from": "j", "to": "c"}, {"from": "j", "to": "n"}], "docks": []})


def test_a_back_off_that_turns_back_at_a_junction_is_sent_as_the_turn_that_finds_the_way_back():
    tm = TrafficManager(t_junction())
    r1 = gate_for(tm, "r1", "c")
    tm.reserve("r2", "c", "", "")                                  # r2 stands on c
    assert direction(r1, "a") == "direction(c,forward)"
    # r2 sets off for n while r1 is on its way to j (r2 parked on c, r1 at j would step back for it)
    assert not tm.reserve("r2", "c", "j", "n").granted
    # r1 at j: a cycle r2 cannot leave (c is a dead end); r1 is moved, backing off to a (n is on r2's
    # way), a U-turn at j. turn(left), which behind is, would find n's tape first; turn(right) finds a's
    answer = r1.on_post_point("postPoint(j,a)")
    assert tm.counts.backoffs == 1 and r1.nav.detour == ("j", "a")
    assert (answer.direction, answer.route[1]) == ("right", "a")


def test_a_step_back_for_a_robot_parked_in_a_dead_end_is_a_turn_back_and_waits_until_it_is_out():
    # r2 parked on c (a dead end): its only way out is j, where r1 comes to go to c. r1 steps back to
    # a (a U-turn at j, sent as turn(right) as a back-off is), r2 comes out to n, then r1 goes in
    tm = TrafficManager(t_junction())
    r1 = gate_for(tm, "r1", "c")
    tm.reserve("r2", "c", "", "")
    assert direction(r1, "a") == "direction(c,forward)"
    answer = r1.on_post_point("postPoint(j,a)")
    assert tm.counts.step_backs == 1 and r1.nav.detour == ("j", "a")
    assert (answer.direction, answer.route[1]) == ("right", "a")
    [ask] = tm.take_give_ways()
    assert (ask.robot, ask.to, ask.waiter) == ("r2", "n", "r1")
    assert direction(r1, "a", "j") == "direction(c,wait)"          # j is held for r2's way out
    assert tm.reserve("r2", "c", "j", "n").granted
    assert tm.reserve("r2", "j", "n", "n").granted
    assert direction(r1, "a", "j") == "direction(c,wait)"          # r2 is on j yet
    tm.reserve("r2", "n", "", "n")
    assert direction(r1, "a", "j") != "direction(c,wait)"
    assert direction(r1, "j", "a") == "direction(c,forward)"
    assert direction(r1, "c", "j") == "direction(c,arrived)"
    assert (tm.counts.strays, tm.counts.unasked, tm.counts.to_and_fro) == (0, 0, 0)


def test_the_turn_that_reaches_a_tape_is_the_first_one_it_sweeps_onto():
    from mailbot_perception.navigation import turn_that_reaches
    tee = t_junction()
    assert turn_that_reaches(tee, "a", "j", "a") == "right"     # n on the left: only turn(right) gets back
    assert turn_that_reaches(tee, "c", "j", "c") == "left"      # from c, n is on the right
    assert turn_that_reaches(tee, "n", "j", "n") is None        # a and c on both sides of the way back
    assert turn_that_reaches(tee, "a", "j", "n") == "left" and turn_that_reaches(tee, "a", "j", "c") is None


def test_a_u_turn_on_the_first_post_seen_is_sent_by_the_codes_facing_not_by_a_previous_post():
    # put down on j facing c (east, the QR code's facing): a is behind it, and there is no previous
    # post to reason about which turn finds a's tape (the gate used to look 'unknown' up on the map)
    tm = TrafficManager(t_junction())
    r1 = gate_for(tm, "r1", "a")
    r1.nav.on_facing("facing(j,0)")
    answer = r1.on_post_point("postPoint(j,unknown)")
    assert (answer.direction, answer.route[1]) == ("behind", "a")
    assert tm.reserve("r2", "a", "j", "c").granted is False       # r1 holds j -> a


def test_again_asks_for_a_new_destination_while_the_robot_stands_on_a_post_whose_code_is_out_of_view(analogue):
    # the stray: parked on post4 after delivering, the code out of view, the robot was sent on with no
    # post point to answer; its agent, perceiving no direction, drove on with no grant
    tm, calls = TrafficManager(analogue), []
    a = gate_for(tm, "a", "post4", calls)
    assert direction(a, "post4", "post3") == "direction(post4,arrived)"
    assert a.again() is None                          # a post point was just answered
    assert a.again().literal == "direction(post4,arrived)"    # none since: said again, nothing asked
    assert calls == [("a", "post4", "")] and tm.holding("a") == {("post", "post4")}   # held once
    a.nav.set_destination("post1")                    # its next mission
    assert a.again().literal == "direction(post1,behind)"
    assert calls[1:] == [("a", "post4", "post3")] and tm.grant["a"] == ("post4", "post3")
    assert a.again() is None and a.again() is None    # let go: it is leaving, the last post point is behind it
    assert direction(a, "post3", "post4") == "direction(post1,left)"
    assert a.again() is None


def test_again_asks_a_refused_request_again_until_it_is_granted(analogue):
    tm, calls = TrafficManager(analogue), []
    tm.reserve("other", "post2")
    a = gate_for(tm, "a", "post4", calls)
    assert direction(a, "post1") == "direction(post4,wait)"
    assert a.again() is None
    assert a.again().literal == "direction(post4,wait)" and len(calls) == 2
    tm.reserve("other", "post3")                      # post2 is free
    assert a.again().literal == "direction(post4,forward)" and len(calls) == 3   # granted when freed
    assert a.again() is None and len(calls) == 3      # let go: nothing more is asked or said
