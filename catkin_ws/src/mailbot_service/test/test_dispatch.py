"""The dispatcher's decisions on a real store file and the project's real maps (A* costs from mailbot_perception)."""
import pytest

from mailbot_service.dispatch import Config, Dispatcher, Send
from mailbot_service.model import Priority, ServiceError, State
from mailbot_service.store import RequestStore

URGENT, NORMAL = Priority.URGENT, Priority.NORMAL


@pytest.fixture
def db(tmp_path):
    return tmp_path / "requests.db"


def make(db, map_, robots=("mailbot1",), **config):
    return Dispatcher(RequestStore(db), map_, list(robots), Config(**config), now=0.0)


def achieves(sends, robot=None):
    return [s.content for s in sends if s.performative == "achieve" and (robot is None or s.robot == robot)]


def test_bad_requests_are_refused_and_nothing_is_stored(db, analogue):
    d = make(db, analogue)
    with pytest.raises(ServiceError, match="sender: 'lab' is not a post of map 'analogue'; valid posts: post1"):
        d.request("lab", "post4", "u", NORMAL, 1.0)
    with pytest.raises(ServiceError, match="same post"):
        d.request("post4", "post4", "u", NORMAL, 1.0)
    with pytest.raises(ServiceError, match="requester"):
        d.request("post1", "post4", " ", NORMAL, 1.0)
    assert d.store.all() == []


def test_assignment_sends_dock_then_mission_to_the_robot(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=0.9)
    r, sends = d.request("post1", "post4", "alice", NORMAL, 2.0)
    assert sends == [Send("mailbot1", "tell", "dockStation(post5)"),
                     Send("mailbot1", "achieve", "collectAndDeliverMail(post1,post4)")]
    stored = d.store.get(r.id)
    assert (stored.state, stored.robot, stored.attempts) == (State.ASSIGNED, "mailbot1", 1)
    assert stored.eta_pickup == 2.0 and stored.eta_delivery == pytest.approx(2.0 + 3 / Config().speed)


def test_progress_moves_the_request_to_delivered_with_its_history(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post2", battery=0.9)
    r, _ = d.request("post1", "post4", "alice", NORMAL, 2.0)
    d.mission_started("mailbot1", "post1", "post4", 3.0)
    d.mail_collected("mailbot1", "post1", 4.0)
    assert d.store.get(r.id).state is State.CARRYING
    d.mail_delivered("mailbot1", "post3", 5.0)   # a milestone of some other post: no change
    assert d.store.get(r.id).state is State.CARRYING
    d.mail_delivered("mailbot1", "post4", 6.0)
    done = d.store.get(r.id)
    assert [t.state for t in done.history] == [State.QUEUED, State.ASSIGNED, State.COLLECTING, State.CARRYING,
                                               State.DELIVERED]
    assert done.history[-1].reason == "mailbot1 delivered the mail to post4"
    assert d.robots["mailbot1"].request is None


def test_urgent_first_then_oldest(db, analogue):
    d = make(db, analogue)   # the robot has not reported yet: requests queue up
    a, _ = d.request("post1", "post2", "u", NORMAL, 1.0)
    b, _ = d.request("post2", "post3", "u", NORMAL, 2.0)
    c, _ = d.request("post3", "post4", "u", URGENT, 3.0)
    order = []
    sends = d.robot_seen("mailbot1", 4.0, post="post1", battery=1.0)
    for _ in range(3):
        order.append(achieves(sends)[0])
        rid = d.robots["mailbot1"].request
        req = d.open[rid]
        sends = d.mail_delivered("mailbot1", req.receiver, 10.0)
    assert order == ["collectAndDeliverMail(post3,post4)", "collectAndDeliverMail(post1,post2)",
                     "collectAndDeliverMail(post2,post3)"]


def test_least_cost_robot_among_those_whose_battery_covers_the_trip(db, tunnels):
    d = make(db, tunnels, robots=("near", "far"))
    d.robot_seen("near", 1.0, post="t01", battery=0.9)
    d.robot_seen("far", 1.0, post="t46", battery=0.9)
    _, sends = d.request("mailroom", "t02", "u", NORMAL, 2.0)
    assert achieves(sends, "near") and not achieves(sends, "far")


def test_robot_whose_battery_does_not_cover_the_trip_is_passed_over(db, tunnels):
    d = make(db, tunnels, robots=("near", "far"), drain_per_cost=0.01, reserve=0.15)
    # near needs 0.01 * (3.5 + 13.5 + 8 to the dock t24) + 0.15 = 0.40; far needs 0.62 and has it
    d.robot_seen("near", 1.0, post="t01", battery=0.3)
    d.robot_seen("far", 1.0, post="t46", battery=1.0)
    _, sends = d.request("mailroom", "t02", "u", NORMAL, 2.0)
    assert achieves(sends, "far") and not achieves(sends, "near")


def test_no_robot_covers_it_so_the_cheapest_charges_first_at_the_nearest_free_dock(db, tunnels):
    d = make(db, tunnels, robots=("a", "b"))
    d.robot_seen("a", 1.0, post="t23", battery=0.2)
    d.robot_seen("b", 1.0, post="t45", battery=0.2)
    r, sends = d.request("t34", "t44", "u", NORMAL, 2.0)
    # a (t23) is the cheaper; its nearest dock is t24; b goes to the next free one, t46
    assert sends == [Send("a", "tell", "dockStation(t24)"), Send("a", "achieve", "chargeBattery"),
                     Send("b", "tell", "dockStation(t46)"), Send("b", "achieve", "chargeBattery")]
    assert d.store.get(r.id).state is State.QUEUED
    d.robot_seen("a", 50.0, post="t24", battery=1.0)
    sends = d.charged("a", 51.0)
    assert achieves(sends, "a") == ["collectAndDeliverMail(t34,t44)"]


def test_one_robot_per_dock(db, analogue):
    d = make(db, analogue, robots=("a", "b"))
    d.robot_seen("a", 1.0, post="post1", battery=0.1)
    d.robot_seen("b", 1.0, post="post2", battery=0.1)
    _, sends = d.request("post1", "post4", "u", NORMAL, 2.0)
    # a (at the sender) is the cheaper and charges; the only dock is then taken: b waits
    assert sends == [Send("a", "tell", "dockStation(post5)"), Send("a", "achieve", "chargeBattery")]
    assert d.robot_seen("b", 3.0) == []


def test_a_trip_no_full_battery_covers_is_failed_with_the_reason(db, analogue):
    d = make(db, analogue, drain_per_cost=0.5)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, sends = d.request("post1", "post4", "u", NORMAL, 2.0)
    assert sends == []
    assert d.store.get(r.id).state is State.FAILED
    assert "no robot's full battery covers this trip" in d.store.get(r.id).history[-1].reason


def test_failed_mission_is_reassigned_at_most_three_attempts(db, analogue):
    d = make(db, analogue, robots=("a", "b"))
    d.robot_seen("a", 1.0, post="post1", battery=1.0)
    d.robot_seen("b", 1.0, post="post4", battery=1.0)
    r, sends = d.request("post1", "post4", "u", NORMAL, 2.0)
    robots = []
    for attempt in range(3):
        holder = d.store.get(r.id).robot
        robots.append(holder)
        d.mission_failed(holder, "goTo(post1) failed", 3.0 + attempt)
    failed = d.store.get(r.id)
    assert failed.state is State.FAILED and failed.attempts == 3
    assert failed.history[-1].reason == f"{robots[-1]}: goTo(post1) failed; gave up after 3 attempts"
    assert [t.state for t in failed.history].count(State.ASSIGNED) == 3
    assert all(rb.request is None for rb in d.robots.values())


def test_failure_with_the_mail_on_board_resends_to_the_same_robot(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    d.mail_collected("mailbot1", "post1", 3.0)
    sends = d.mission_failed("mailbot1", "lost the line", 4.0)
    assert Send("mailbot1", "tell", "haveMail") in sends
    assert achieves(sends) == ["collectAndDeliverMail(post1,post4)"]
    assert d.store.get(r.id).state is State.CARRYING and d.store.get(r.id).attempts == 2


def test_cancel_before_pickup_frees_the_robot_for_the_next_request(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    first, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    second, _ = d.request("post2", "post3", "u", NORMAL, 3.0)
    d.mission_started("mailbot1", "post1", "post4", 3.5)
    cancelled, sends = d.cancel(first.id, "u", 4.0)
    assert cancelled.state is State.CANCELLED
    assert sends[0] == Send("mailbot1", "unachieve", "collectAndDeliverMail(post1,post4)")
    assert achieves(sends) == ["collectAndDeliverMail(post2,post3)"]
    assert d.store.get(second.id).robot == "mailbot1"


def test_cancel_after_pickup_takes_the_mail_back_to_the_sender(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    d.mail_collected("mailbot1", "post1", 3.0)
    back, sends = d.cancel(r.id, "u", 4.0)
    assert back.state is State.CARRYING and back.returning
    assert sends == [Send("mailbot1", "unachieve", "collectAndDeliverMail(post1,post4)"),
                     Send("mailbot1", "achieve", "collectAndDeliverMail(post1,post1)")]
    d.mail_delivered("mailbot1", "post4", 5.0)   # the old destination: not where the mail goes now
    assert d.store.get(r.id).state is State.CARRYING
    d.mail_delivered("mailbot1", "post1", 6.0)
    done = d.store.get(r.id)
    assert done.state is State.CANCELLED and done.history[-1].reason == "mailbot1 brought the mail back to post1"


def test_cancel_of_unknown_or_finished_request_is_refused_and_changes_nothing(db, analogue):
    d = make(db, analogue)
    with pytest.raises(ServiceError, match="no request 42"):
        d.cancel(42, "u", 1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 1.0)
    d.cancel(r.id, "u", 2.0)
    before = d.store.get(r.id)
    with pytest.raises(ServiceError, match=f"request {r.id} is already cancelled"):
        d.cancel(r.id, "u", 3.0)
    assert d.store.get(r.id).history == before.history


def test_unknown_robot_and_bad_reports_are_refused(db, analogue):
    d = make(db, analogue)
    with pytest.raises(ServiceError, match="unknown robot 'mailbot9'; the fleet is mailbot1"):
        d.robot_seen("mailbot9", 1.0, post="post1")
    with pytest.raises(ServiceError, match="not a post"):
        d.robot_seen("mailbot1", 1.0, post="nowhere")
    with pytest.raises(ServiceError, match="charge ratio of 1.5"):
        d.robot_seen("mailbot1", 1.0, battery=1.5)
    assert d.robots["mailbot1"].post is None and d.robots["mailbot1"].battery is None
    with pytest.raises(ServiceError, match="not an AgentSpeak atom"):
        make(db, analogue, robots=("Mailbot",))


def test_silent_robot_is_lost_and_its_request_reassigned(db, analogue):
    d = make(db, analogue, robots=("a", "b"), robot_timeout=10.0)
    d.robot_seen("a", 1.0, post="post1", battery=1.0)
    d.robot_seen("b", 1.0, post="post4", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    assert d.store.get(r.id).robot == "a"
    d.robot_seen("b", 12.0)
    sends = d.tick(12.0)   # a: silent since 1.0
    assert d.robots["a"].lost
    assert achieves(sends, "b") == ["collectAndDeliverMail(post1,post4)"]
    got = d.store.get(r.id)
    assert got.robot == "b" and got.attempts == 2
    assert "a silent for 11 s (lost); to be reassigned" in [t.reason for t in got.history]
    d.robot_seen("a", 13.0)
    assert not d.robots["a"].lost


def test_restart_keeps_what_a_busy_robot_holds(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    queued, _ = d.request("post2", "post3", "u", NORMAL, 3.0)
    d.store.close()
    again = make(db, analogue)   # the dispatcher restarted: store reloaded
    assert again.needs_reconcile() == ["mailbot1"]
    assert again.robot_seen("mailbot1", 4.0, post="post2", battery=1.0) == []   # not before it said what it does
    sends = again.reconcile("mailbot1", ("post1", "post4"), True, 5.0)
    assert sends == []   # it keeps its mission; nothing sent twice
    kept = again.store.get(r.id)
    assert kept.state is State.CARRYING and kept.history[-1].reason == "mailbot1 reports it is still on it, the mail on board"
    assert kept.attempts == 1
    assert again.open[queued.id].state is State.QUEUED


def test_restarted_robot_is_sent_its_request_again_with_what_the_dispatcher_knows(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    d.mail_collected("mailbot1", "post1", 3.0)
    sends = d.reconcile("mailbot1", None, False, 4.0)   # its reasoner restarted and lost its beliefs
    assert sends == [Send("mailbot1", "tell", "dockStation(post5)"), Send("mailbot1", "tell", "haveMail"),
                     Send("mailbot1", "achieve", "collectAndDeliverMail(post1,post4)")]
    assert d.store.get(r.id).history[-1].reason == "re-sent to mailbot1, which had lost it (the mail is on board)"
    # once delivered, the belief the dispatcher gave it goes too (-haveMail removes only the agent's own)
    assert d.mail_delivered("mailbot1", "post4", 5.0)[0] == Send("mailbot1", "untell", "haveMail")


def test_every_change_is_reported_once_for_the_request_states_topic(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    assert [(c.id, c.state) for c in d.take_changed()] == [(r.id, State.QUEUED), (r.id, State.ASSIGNED)]
    assert d.take_changed() == []


def test_every_state_change_is_in_the_file_before_the_messages_are_returned(db, analogue):
    d = make(db, analogue)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, sends = d.request("post1", "post4", "u", NORMAL, 2.0)
    assert sends
    other = RequestStore(db)   # a second connection sees only what was committed
    assert other.get(r.id).state is State.ASSIGNED


def test_config_is_checked():
    with pytest.raises(ServiceError, match="robot_timeout must be > 0"):
        Config(robot_timeout=0)
    with pytest.raises(ServiceError, match="reserve and full must be"):
        Config(reserve=1.0)


def test_a_restart_with_a_robot_gone_from_the_fleet_requeues_its_request(db, analogue):
    d = make(db, analogue, robots=("old",))
    d.robot_seen("old", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    d.store.close()
    again = make(db, analogue, robots=("new",))
    got = again.store.get(r.id)
    assert got.state is State.QUEUED and got.robot is None
    assert got.history[-1].reason == "robot 'old' is no longer in the fleet; to be reassigned"
    sends = again.robot_seen("new", 3.0, post="post4", battery=1.0)
    assert achieves(sends, "new") == ["collectAndDeliverMail(post1,post4)"]


def test_a_restart_on_a_map_without_a_requested_post_fails_that_request_only(db, analogue, tunnels):
    d = make(db, tunnels)
    lost, _ = d.request("t00", "lab", "u", NORMAL, 1.0)
    d.store.close()
    again = make(db, analogue)
    got = again.store.get(lost.id)
    assert got.state is State.FAILED and got.history[-1].reason == "post t00 is not on map 'analogue' any more"
    r, _ = again.request("post1", "post4", "u", NORMAL, 2.0)
    assert again.robot_seen("mailbot1", 3.0, post="post1", battery=1.0)   # the queue goes on


def _carrying_then_restart(db, analogue):
    d = make(db, analogue)
    d.reasoner_seen("mailbot1", "http://localhost:4001/", 0.5)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", NORMAL, 2.0)
    d.mail_collected("mailbot1", "post1", 3.0)
    d.store.close()
    return r, make(db, analogue)   # the dispatcher died here and came back


def test_a_mission_the_same_reasoner_finished_while_the_dispatcher_was_down_is_delivered_once(db, analogue):
    r, again = _carrying_then_restart(db, analogue)
    again.reasoner_seen("mailbot1", "http://localhost:4001/", 4.0)   # the same process as before
    sends = again.reconcile("mailbot1", None, False, 5.0)
    assert achieves(sends) == []   # not sent again: that would deliver it twice
    done = again.store.get(r.id)
    assert done.state is State.DELIVERED and "finished it while the dispatcher was away" in done.history[-1].reason


def test_a_new_reasoner_that_lost_the_mission_is_sent_it_again(db, analogue):
    r, again = _carrying_then_restart(db, analogue)
    again.reasoner_seen("mailbot1", "http://localhost:4999/", 4.0)   # a new process
    sends = again.reconcile("mailbot1", None, False, 5.0)
    assert Send("mailbot1", "tell", "haveMail") in sends
    assert achieves(sends) == ["collectAndDeliverMail(post1,post4)"]
    assert again.store.get(r.id).state is State.CARRYING


def test_a_reasoner_restart_seen_while_running_makes_the_dispatcher_ask(db, analogue):
    d = make(db, analogue)
    d.reasoner_seen("mailbot1", "http://localhost:4001/", 0.5)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    d.request("post1", "post4", "u", NORMAL, 2.0)
    assert d.needs_reconcile() == []
    d.reasoner_seen("mailbot1", "http://localhost:4002/", 3.0)
    assert d.needs_reconcile() == ["mailbot1"]
    assert d.store.reasoners() == {"mailbot1": "http://localhost:4002/"}


def test_route_costs_are_the_navigators_a_star_costs(tunnels):
    from mailbot_perception.navigation import plan_route
    from mailbot_service.routes import RouteCosts
    costs = RouteCosts(tunnels)
    assert costs.warm() == 39 * 38 // 2
    route = plan_route(tunnels, "mailroom", "lab")
    assert costs.cost("mailroom", "lab") == sum(tunnels.edge(a, b).cost for a, b in zip(route, route[1:]))
    assert costs.cost("lab", "mailroom") == costs.cost("mailroom", "lab") and costs.cost("t00", "t00") == 0
    assert costs.nearest("t23", tunnels.docks) == "t24"


def test_a_trip_that_needs_more_than_a_full_charge_fails_instead_of_sending_a_full_robot_to_charge(db, analogue):
    # need = 0.169 * (3 + 2 to the dock) + 0.15 = 0.995 with the robot at the sender: more than a
    # charge ends at (0.99), though less than 1
    d = make(db, analogue, drain_per_cost=0.169, reserve=0.15)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=0.992)
    r, sends = d.request("post1", "post4", "u", NORMAL, 2.0)
    assert sends == [] and d.store.get(r.id).state is State.FAILED
    assert d.robots["mailbot1"].charging_at is None


def test_with_reasoners_tracked_no_mission_goes_to_a_robot_whose_reasoner_is_not_recorded(db, analogue):
    d = make(db, analogue, track_reasoners=True)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, sends = d.request("post1", "post4", "u", NORMAL, 2.0)
    assert sends == [] and d.store.get(r.id).state is State.QUEUED
    sends = d.reasoner_seen("mailbot1", "http://localhost:4001/", 3.0) or d.dispatch(3.0)
    assert d.store.reasoners() == {"mailbot1": "http://localhost:4001/"}   # committed before the mission
    assert achieves(sends) == ["collectAndDeliverMail(post1,post4)"]


def test_an_idle_robot_asked_to_give_way_is_sent_aside_and_takes_no_mission_until_it_arrived(db, tunnels):
    d = make(db, tunnels, robots=("mailbot1", "mailbot2"))
    d.robot_seen("mailbot1", 1.0, post="t00", battery=0.9)
    d.robot_seen("mailbot2", 1.0, post="t03", battery=0.9)
    sends = d.give_way("mailbot1", "t10", "mailbot2", 2.0)
    assert sends == [Send("mailbot1", "achieve", "goTo(t10,1)")]
    assert d.give_way("mailbot1", "t10", "mailbot2", 2.5) == []     # already on its way
    # a request next to it goes to the other robot while it moves
    _, sends = d.request("t01", "t02", "alice", NORMAL, 3.0)
    assert achieves(sends) == ["collectAndDeliverMail(t01,t02)"] and sends[-1].robot == "mailbot2"
    d.robot_seen("mailbot1", 4.0, post="t10")
    assert d.arrived("mailbot1", "t20", 4.5) == [] and not d.robots["mailbot1"].available   # not its aside post
    d.arrived("mailbot1", "t10", 5.0)
    _, sends = d.request("t11", "t12", "bob", NORMAL, 6.0)
    assert achieves(sends, "mailbot1") == ["collectAndDeliverMail(t11,t12)"]


def test_a_busy_robot_is_not_sent_aside_and_an_ask_is_dropped_once_it_moved(db, tunnels):
    d = make(db, tunnels, robots=("mailbot1",))
    d.robot_seen("mailbot1", 1.0, post="t00", battery=0.9)
    d.request("t00", "t02", "alice", NORMAL, 2.0)                 # it holds a request: it moves by itself
    assert d.give_way("mailbot1", "t10", "mailbot2", 3.0) == []
    d.mail_collected("mailbot1", "t00", 3.5)
    d.robot_seen("mailbot1", 4.0, post="t01")
    d.mail_delivered("mailbot1", "t02", 5.0)
    assert achieves(d.dispatch(6.0)) == [] and d.robots["mailbot1"].give_way is None
    with pytest.raises(ServiceError, match="give way: robot 'mailbot1' asked to move to 'nowhere' is not a post"):
        d.give_way("mailbot1", "nowhere", "mailbot2", 7.0)


def test_a_robot_that_never_arrives_aside_is_given_missions_again_after_the_timeout(db, tunnels):
    d = make(db, tunnels, robots=("mailbot1",), aside_timeout=100.0)
    d.robot_seen("mailbot1", 1.0, post="t00", battery=0.9)
    d.give_way("mailbot1", "t10", "mailbot2", 2.0)
    _, sends = d.request("t01", "t02", "alice", NORMAL, 3.0)
    assert achieves(sends) == []
    d.robot_seen("mailbot1", 50.0, battery=0.9)
    assert achieves(d.tick(60.0)) == []
    d.robot_seen("mailbot1", 100.0, battery=0.9)
    assert achieves(d.tick(110.0)) == ["collectAndDeliverMail(t01,t02)"]


def test_a_robot_charging_on_the_way_to_the_sender_counts_against_the_robot_behind_it(db, tunnels):
    # t23 -> t14 runs through the dock t24 (4.0); t22's way is dearer (6.0) but clear
    for charger, chosen in ((True, "clear"), (False, "behind")):
        d = make(db.with_name(f"{charger}.db"), tunnels, robots=("behind", "clear", "charger"), drain_per_cost=0.005)
        d.robot_seen("behind", 1.0, post="t23", battery=0.9)
        d.robot_seen("clear", 1.0, post="t22", battery=0.9)
        d.robot_seen("charger", 1.0, post="t24" if charger else "t46", battery=0.3)
        d.charging("charger", "t24" if charger else "t46", 1.0)
        _, sends = d.request("t14", "t13", "u", NORMAL, 2.0)
        assert [s.robot for s in sends if s.performative == "achieve"] == [chosen], charger


def busy_near_and_idle_far(db, tunnels, **config):
    """`busy` carries t10 -> t00 (mailroom's corner); `idle` stands at t46, the far corner."""
    d = make(db, tunnels, robots=("busy", "idle"), drain_per_cost=0.005, **config)
    d.robot_seen("busy", 1.0, post="t10", battery=0.9)
    d.request("t10", "t00", "u", NORMAL, 2.0)
    d.mail_collected("busy", "t10", 3.0)
    d.robot_seen("idle", 4.0, post="t46", battery=0.9)
    return d


def test_a_request_waits_for_a_busy_robot_that_gets_to_its_sender_sooner_than_an_idle_one(db, tunnels):
    d = busy_near_and_idle_far(db, tunnels)
    r, sends = d.request("t01", "t02", "u", NORMAL, 5.0)        # t00 is next to t01; t46 is 12 posts away
    assert achieves(sends) == [] and r.state is State.QUEUED
    sends = d.mail_delivered("busy", "t00", 20.0)
    assert achieves(sends, "busy") == ["collectAndDeliverMail(t01,t02)"]
    # the baseline's way: the idle robot at once
    d = busy_near_and_idle_far(db.with_name("off.db"), tunnels, wait_for_busy=False)
    _, sends = d.request("t01", "t02", "u", NORMAL, 5.0)
    assert achieves(sends, "idle") == ["collectAndDeliverMail(t01,t02)"]


def test_the_requests_behind_one_that_waits_for_a_busy_robot_go_to_the_idle_ones(db, tunnels):
    d = busy_near_and_idle_far(db, tunnels)
    first, _ = d.request("t01", "t02", "u", NORMAL, 5.0)        # waits for busy
    second, sends = d.request("t11", "t21", "u", NORMAL, 6.0)   # busy is waited for already: idle goes
    assert achieves(sends, "idle") == ["collectAndDeliverMail(t11,t21)"]
    assert d.open[first.id].state is State.QUEUED and d.open[second.id].robot == "idle"
    sends = d.mail_delivered("busy", "t00", 20.0)
    assert achieves(sends, "busy") == ["collectAndDeliverMail(t01,t02)"]


def test_a_busy_robot_whose_battery_does_not_cover_both_trips_is_not_waited_for(db, tunnels):
    d = busy_near_and_idle_far(db, tunnels)
    d.robot_seen("busy", 4.5, battery=0.16)
    _, sends = d.request("t01", "t02", "u", NORMAL, 5.0)
    assert achieves(sends, "idle") == ["collectAndDeliverMail(t01,t02)"]


def test_config_from_params_reads_every_field_but_the_fixed_ones_and_refuses_a_wrong_type():
    asked = []

    def get(name, default):
        asked.append(name)
        return {"in_the_way": 7.5, "wait_for_busy": False, "stop_cost": 3, "lookahead": 2}.get(name, default)

    c = Config.from_params(get, track_reasoners=True)
    assert (c.in_the_way, c.wait_for_busy, c.stop_cost, c.lookahead) == (7.5, False, 3.0, 2)
    assert c.track_reasoners is True and "track_reasoners" not in asked
    assert {"robot_timeout", "full", "aside_timeout", "max_attempts"} <= set(asked)
    assert c.robot_timeout == Config().robot_timeout               # not given: the default
    with pytest.raises(ServiceError, match=r"~in_the_way must be a float, not 'far'"):
        Config.from_params(lambda name, default: "far" if name == "in_the_way" else default)
    with pytest.raises(ServiceError, match=r"~lookahead must be an int, not True"):
        Config.from_params(lambda name, default: True if name == "lookahead" else default)
    with pytest.raises(ServiceError, match=r"~wait_for_busy must be a bool, not 1"):
        Config.from_params(lambda name, default: 1 if name == "wait_for_busy" else default)
    with pytest.raises(ServiceError, match=r"lookahead must be >= 0, not -1"):
        Config.from_params(lambda name, default: -1 if name == "lookahead" else default)


def test_one_idle_robot_takes_the_queued_request_whose_sender_is_nearest_an_older_one_passed_over_at_most_max_skips(
        db, tunnels):
    d = make(db, tunnels, robots=("r",), max_skips=1)   # not reported yet: requests queue up
    far, _ = d.request("t46", "t45", "u", NORMAL, 1.0)
    near, _ = d.request("t02", "t03", "u", NORMAL, 2.0)
    near2, _ = d.request("t01", "t11", "u", NORMAL, 3.0)
    urgent_far, _ = d.request("t44", "t45", "u", URGENT, 3.5)
    sends = d.robot_seen("r", 4.0, post="t00", battery=0.95)
    assert achieves(sends) == ["collectAndDeliverMail(t44,t45)"]     # urgent first, wherever it is
    d.robot_seen("r", 9.0, post="t45")
    sends = d.mail_delivered("r", "t45", 10.0)
    # from t45, t46's sender is nearest: far, the oldest, goes first anyway
    assert achieves(sends) == ["collectAndDeliverMail(t46,t45)"]
    d.robot_seen("r", 19.0, post="t00")
    sends = d.mail_delivered("r", "t45", 20.0)
    # from t00 (where it was seen last): t01 is nearer than t02, so near2 goes before near
    assert achieves(sends) == ["collectAndDeliverMail(t01,t11)"]
    assert d._skipped == {near.id: 1}
    d.robot_seen("r", 29.0, post="t00")
    d.request("t00", "t10", "u", NORMAL, 29.5)
    sends = d.mail_delivered("r", "t11", 30.0)
    # near was passed over once (max_skips): it goes now, though the newer t00 is nearer still
    assert achieves(sends) == ["collectAndDeliverMail(t02,t03)"]


def test_with_several_robots_idle_the_oldest_request_goes_first(db, tunnels):
    d = make(db, tunnels, robots=("a", "b"))
    old, _ = d.request("t46", "t45", "u", NORMAL, 1.0)
    d.request("t02", "t03", "u", NORMAL, 2.0)
    a, b = d.robots["a"], d.robots["b"]
    a.post, a.battery, b.post, b.battery = "t00", 0.95, "t01", 0.95
    assert d.pick_request(old, [a, b]) is old
    assert d.pick_request(old, [a]).sender == "t02"
