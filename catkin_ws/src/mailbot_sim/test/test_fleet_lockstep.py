"""The fleet in lockstep: robots' cores and the dispatcher core under one clock, a small seeded slice
of the fleet trials (the whole of them: bench/bench_fleet.py, `make bench`)."""
import dataclasses

import pytest

from mailbot_perception.maps import load_map
from mailbot_service.dispatch import Config
from mailbot_service.traffic import TrafficManager
from mailbot_sim.fleet_lockstep import (TUNNELS, CoreClient, FleetLockstep, FleetRobot, FleetSpec, Job, default_robots,
                                        random_jobs, run_fleet)

TUNNELS_MAP = load_map(str(TUNNELS))
# two robots far apart; the request is next to mailbot2, so the nearest robot and the first idle one differ
ROBOTS = (FleetRobot("mailbot1", "mailroom"), FleetRobot("mailbot2", "t46"))
NEAR_MAILBOT2 = (Job(2.0, "t45", "lab"),)


@pytest.fixture(scope="module")
def both_policies():
    return {p: run_fleet(FleetSpec(robots=ROBOTS, jobs=NEAR_MAILBOT2, policy=p, seed=3, sim_timeout=400.0))
            for p in ("least_cost", "first_idle")}


def test_the_dispatcher_core_sends_the_nearest_robot_and_it_delivers_exactly_once(both_policies):
    r = both_policies["least_cost"]
    assert r.all_delivered_once, r.line()
    [o] = r.outcomes
    assert o.robot == "mailbot2" and o.pickups == 1 and o.deliveries == 1
    assert o.created == pytest.approx(2.0) and o.created < o.picked_up < o.delivered_at
    assert r.collisions == [] and r.reason == "every request finished"


def test_the_first_idle_baseline_sends_the_robot_across_the_map_and_waits_longer(both_policies):
    near, first = both_policies["least_cost"], both_policies["first_idle"]
    assert first.all_delivered_once, first.line()
    assert first.outcomes[0].robot == "mailbot1"
    assert first.mean_wait > 2 * near.mean_wait, (near.line(), first.line())


def test_requests_are_seeded_and_robots_start_on_docks_first():
    a, b = random_jobs(TUNNELS_MAP, 30, seed=4), random_jobs(TUNNELS_MAP, 30, seed=4)
    assert a == b and a != random_jobs(TUNNELS_MAP, 30, seed=5)
    assert len(a) == 30 and all(j.sender != j.receiver for j in a)
    assert [j.at for j in a] == sorted(j.at for j in a)
    assert [r.start for r in default_robots(TUNNELS_MAP, 3)] == list(TUNNELS_MAP.docks)
    with pytest.raises(ValueError, match="policy"):
        run_fleet(FleetSpec(robots=ROBOTS, jobs=(), policy="random"))


def test_a_request_the_service_refuses_is_not_counted_and_the_run_still_ends():
    # a post off the map is refused by the core (ServiceError), as `mail request` would be
    r = run_fleet(FleetSpec(robots=ROBOTS[:1], jobs=(Job(1.0, "t00", "nowhere"), Job(1.0, "mailroom", "t00")),
                            seed=1, sim_timeout=200.0))
    assert [o.receiver for o in r.outcomes] == ["t00"] and r.all_delivered_once, r.line()


class RecordingClient:
    """The navigator's question answered by a real traffic manager core; records what was asked."""

    def __init__(self, manager, robot):
        self.client = CoreClient(manager, robot)
        self.asked = []

    def __call__(self, at, nxt, destination):
        self.asked.append((at, nxt, destination))
        return self.client(at, nxt, destination)


def test_the_core_client_answers_as_the_service_and_a_refused_request_makes_the_robot_wait():
    manager = TrafficManager(TUNNELS_MAP)
    one, two = CoreClient(manager, "mailbot1"), CoreClient(manager, "mailbot2")
    assert one("t00", "t01", "t45").granted
    g = two("t11", "t01", "t45")            # t01 is mailbot1's: the service's answer, not an exception
    assert not g.granted and "t01" in g.reason and "mailbot1" in g.reason
    bad = two("t11", "t45", "t45")          # no such edge: refused with the core's message, nothing taken
    assert not bad.granted and "no edge t11-t45" in bad.reason
    # its grant, and t00's other posts while it leaves (traffic: beside)
    assert manager.holding("mailbot1") == {("post", "t00"), ("post", "t01"), ("edge", "t00", "t01"),
                                           ("post", "t10"), ("post", "mailroom")}
    assert manager.holding("mailbot2") == {("post", "t11")}


def test_one_robot_through_the_traffic_gate_asks_for_every_edge_and_runs_as_without_it():
    from mailbot_perception.maps import default_map_path
    from mailbot_sim.lockstep import Lockstep, TrialSpec
    spec = TrialSpec(missions=(("post1", "post3"),), start="post2", battery=0.9, sim_timeout=200.0,
                     agent_name="mailbot1", trusted=("user",))
    manager = TrafficManager(load_map(str(default_map_path())))
    client = RecordingClient(manager, "mailbot1")
    with_gate = Lockstep(spec, traffic=client).run()
    alone = Lockstep(spec).run()
    assert with_gate.delivered, with_gate.line()
    # the edges it took, each asked once (the gate keeps a grant it holds), on the way post2, post1, post2, post3
    edges = [(at, nxt) for at, nxt, _ in client.asked if nxt]
    assert edges[:3] == [("post2", "post1"), ("post1", "post2"), ("post2", "post3")], client.asked
    assert manager.counts.granted == len(edges) and manager.counts.waits == 0
    assert with_gate.trace_digest == alone.trace_digest


# two robots at the two ends of the map, each sent (least cost: the nearer) along the same tapes the other way
FACING = (Job(2.0, "t01", "t45"), Job(2.0, "t45", "t01"))


@pytest.fixture(scope="module")
def facing():
    return {traffic: run_fleet(FleetSpec(robots=ROBOTS, jobs=FACING, seed=3, traffic=traffic, sim_timeout=500.0))
            for traffic in (False, True)}


def test_the_same_seeded_fleet_trial_run_again_is_the_same_run_and_another_is_not(facing):
    # the robots wait for the traffic manager with .wait(1000): timed on the wall clock, the same
    # seed gave another trace (and another count of waits) each run
    spec = FleetSpec(robots=ROBOTS, jobs=FACING, seed=3, traffic=True, sim_timeout=500.0)
    again = run_fleet(spec)
    first = facing[True]
    assert first.trace_digest and again.trace_digest == first.trace_digest, (first.line(), again.line())
    assert again.traffic == first.traffic and again.sim_time == first.sim_time
    # another run: one of the requests a second later (not another seed: on clean tapes the seed
    # draws only the floor's texture, which in this run changes nothing the robots see)
    other = run_fleet(dataclasses.replace(spec, jobs=(FACING[0], dataclasses.replace(FACING[1], at=3.0))))
    assert other.trace_digest != first.trace_digest


def test_without_a_traffic_manager_robots_facing_each_other_on_one_tape_collide(facing):
    r = facing[False]
    assert len(r.collisions) >= 1 and r.traffic is None, r.line()
    assert {(c.a, c.b) for c in r.collisions} == {("mailbot1", "mailbot2")}


def test_one_traffic_manager_for_the_fleet_breaks_the_deadlock_and_nobody_collides(facing):
    r = facing[True]
    assert r.collisions == [], r.line()
    assert r.all_delivered_once and r.reason == "every request finished", r.line()
    assert [o.robot for o in r.outcomes] == ["mailbot1", "mailbot2"]
    assert r.traffic.deadlocks >= 1 and r.deadlocks_broken == r.traffic.deadlocks and r.deadlocks_left == 0
    assert r.traffic.waits > 0


def test_a_robot_parked_on_the_only_way_to_the_mailroom_gives_way_and_both_requests_are_delivered():
    # the fleet demo's stall (CI, stop 19): mailbot1 delivers to t00 and stays there; mailbot2 (the
    # first idle) must pass t00 to reach the mailroom, a dead end, so there is no way round it
    robots = (FleetRobot("mailbot1", "mailroom"), FleetRobot("mailbot2", "t24"))
    jobs = (Job(2.0, "mailroom", "t00"), Job(60.0, "t10", "mailroom"))
    r = run_fleet(FleetSpec(robots=robots, jobs=jobs, policy="first_idle", seed=2, traffic=True, sim_timeout=400.0))
    assert r.all_delivered_once and r.reason == "every request finished", r.line()
    assert [o.robot for o in r.outcomes] == ["mailbot1", "mailbot2"]
    assert r.traffic.give_ways == 1 and r.collisions == [], r.line()


def test_a_robot_come_to_collect_in_the_mailroom_steps_back_for_the_robot_parked_there_and_both_deliver():
    # the fleet bench's stall (seed 4, first idle): mailbot1 delivers into the mailroom (a dead end)
    # and stays there; mailbot2 (the first idle) comes to collect there and stands on t00, the
    # mailroom's only way out: it steps back, mailbot1 is sent out, and mailbot2 goes in
    robots = (FleetRobot("mailbot1", "t10"), FleetRobot("mailbot2", "t24"))
    jobs = (Job(2.0, "t01", "mailroom"), Job(90.0, "mailroom", "t12"))
    r = run_fleet(FleetSpec(robots=robots, jobs=jobs, policy="first_idle", seed=2, traffic=True, sim_timeout=500.0))
    assert [o.robot for o in r.outcomes] == ["mailbot1", "mailbot2"], r.line()
    assert r.all_delivered_once and r.reason == "every request finished", r.line()
    assert r.traffic.step_backs == 1 and r.traffic.give_ways == 1, r.line()
    assert r.collisions == [] and r.traffic.unasked == 0 and r.traffic.to_and_fro == 0, r.line()


def test_an_ask_to_give_way_still_standing_is_said_again_every_give_way_period():
    # mailbot1 stands on t00, the only way from t10 to the mailroom; a robot outside the fleet waits at
    # t10 for it. The first ask was taken before the run (as by a dispatcher that missed it): only the
    # repeat, as the traffic manager node's ~give_way_period timer says it, reaches the dispatcher
    manager = TrafficManager(TUNNELS_MAP)
    manager.reserve("mailbot1", "t00")
    assert not manager.reserve("other", "t10", "t00", "mailroom").granted
    [ask] = manager.take_give_ways()
    assert ask.robot == "mailbot1"
    spec = FleetSpec(robots=(FleetRobot("mailbot1", "t00"),), jobs=(), seed=1, sim_timeout=6.0, give_way_period=5.0)
    fleet = FleetLockstep(spec, traffic=manager)
    fleet.run()
    assert fleet.dispatcher.robots["mailbot1"].moving_aside == ask.to
    with pytest.raises(ValueError, match="give_way_period"):
        FleetLockstep(dataclasses.replace(spec, give_way_period=0.0))


def test_a_robot_parked_where_it_sees_no_code_asks_before_it_leaves_on_its_next_mission():
    # the stray: parked on t01 after delivering there, its camera seeing no code (here a blackout from
    # 30 s to 62 s), the robot is sent a mission from t01 at 60 s; with no post point its agent
    # perceived no direction and drove on at once (goTo(betweenPosts)), holding no grant. The
    # navigator's again() keeps answering the last post point, so the agent asks first.
    from mailbot_sim.faults import FaultInjector, Faults
    spec = FleetSpec(robots=(FleetRobot("mailbot1", "mailroom"),), jobs=(Job(2.0, "mailroom", "t01"),
                                                                        Job(60.0, "t01", "t45")),
                     seed=1, traffic=True, sim_timeout=300.0)
    fleet = FleetLockstep(spec)
    fleet.members["mailbot1"].faults = FaultInjector(Faults(camera_blackout_at=30.0, camera_blackout_s=32.0), 1)
    r = fleet.run()
    assert r.all_delivered_once and r.collisions == [], r.line()
    assert r.outcomes[0].delivered_at < 30.0
    assert r.traffic.unasked == 0 and r.traffic.strays == 0, r.line()
