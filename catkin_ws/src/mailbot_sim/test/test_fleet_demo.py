"""The fleet demo's tally (no ROS): what counts as delivered exactly once, and the summary it prints."""
from mailbot_sim.fleet_demo import Tally, random_requests


def _deliver(t: Tally, rid: int, robot: str, sender: str, receiver: str, now: float) -> None:
    t.state(rid, sender, receiver, "assigned", robot, f"assigned to {robot}", now)
    t.state(rid, sender, receiver, "carrying", robot, f"{robot} collected the mail at {sender}", now + 10)
    t.outbox(robot, f"<m1,{robot},tell,broadcast,mailUpdate(delivered,{receiver})>", t.holder)
    t.state(rid, sender, receiver, "delivered", robot, f"{robot} delivered the mail to {receiver}", now + 30)


def test_requests_delivered_once_pass_and_the_summary_says_so():
    t = Tally()
    t.asked(1, "t00", "t01", 5.0)
    _deliver(t, 1, "mailbot1", "t00", "t01", 5.0)
    # request 2's state comes before the service's answer: still counted, asked when first seen
    _deliver(t, 2, "mailbot2", "t24", "lab", 8.0)
    t.asked(2, "t24", "lab", 9.0)
    assert t.finished and t.passed(2)
    lines = t.lines(2)
    assert lines[0] == "#1 t00 -> t01: delivered, by mailbot1, picked up after 10 s, delivered after 30 s"
    assert lines[-1] == "requests delivered: 2/2" and lines[-2] == "robot-to-robot collisions: 0"


def test_a_second_delivery_an_unknown_one_or_a_missing_request_fails_the_demo():
    t = Tally()
    _deliver(t, 1, "mailbot1", "t00", "t01", 0.0)
    assert t.passed(1)
    t.outbox("mailbot1", "<m9,mailbot1,tell,broadcast,mailUpdate(delivered,t01)>", t.holder)   # said twice
    assert not t.passed(1) and t.stray_deliveries == ["mailbot1 delivered to t01"]
    short = Tally()
    _deliver(short, 1, "mailbot1", "t00", "t01", 0.0)
    assert not short.passed(2)                       # one of two requests never made it into the store
    assert short.lines(2)[-1] == "requests delivered: 1/2"


def test_a_failed_request_is_not_finished_as_delivered_and_repeats_are_not_shown_twice():
    t = Tally()
    assert t.state(1, "t00", "t01", "queued", "", "requested by demo", 0.0) == "#1 t00 -> t01: queued: requested by demo"
    assert t.state(1, "t00", "t01", "queued", "", "requested by demo", 0.5) is None    # the latched repeat
    t.state(1, "t00", "t01", "failed", "mailbot1", "gave up after 3 attempts", 90.0)
    assert t.finished and not t.passed(1)
    assert t.lines(1)[0] == "#1 t00 -> t01: failed, by mailbot1 (gave up after 3 attempts)"


def test_random_requests_are_seeded_pairs_of_distinct_posts():
    posts = ["a", "b", "c", "d"]
    first = random_requests(posts, 10, seed=3)
    assert first == random_requests(posts, 10, seed=3) != random_requests(posts, 10, seed=4)
    assert all(s != r and {s, r} <= set(posts) for s, r in first)
