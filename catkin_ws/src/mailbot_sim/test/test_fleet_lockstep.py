"""The fleet in lockstep: robots' cores and the dispatcher core under one clock, a small seeded slice
of the fleet trials (the whole of them: scripts/fleet_trials.py, `make trials`)."""
import dataclasses

import pytest

from mailbot_perception.maps import load_map
from mailbot_service.dispatch import Config
from mailbot_sim.fleet_lockstep import (TUNNELS, FleetRobot, FleetSpec, Job, default_robots, random_jobs,
                                        run_fleet)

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


class RecordingGate:
    """A traffic core that grants every edge: records what the navigator asked."""

    def __init__(self):
        self.asked = []

    def direction(self, robot, perception, now):
        self.asked.append((robot, perception, now))
        return perception


def test_the_traffic_hook_is_asked_for_every_direction_and_a_grant_changes_nothing():
    from mailbot_sim.lockstep import Lockstep, TrialSpec
    spec = TrialSpec(missions=(("post1", "post3"),), start="post2", battery=0.9, sim_timeout=200.0,
                     agent_name="mailbot1", trusted=("user",))
    gate = RecordingGate()
    with_gate = Lockstep(spec, traffic=gate).run()
    alone = Lockstep(spec).run()
    assert with_gate.delivered, with_gate.line()
    assert {robot for robot, _, _ in gate.asked} == {"mailbot1"}
    # one question per direction the navigator gave: at least one per post on the way (post2, post1, post2, post3)
    assert len(gate.asked) >= 4 and all(p.startswith("direction(") for _, p, _ in gate.asked)
    assert [t for _, _, t in gate.asked] == sorted(t for _, _, t in gate.asked)
    assert with_gate.trace_digest == alone.trace_digest
