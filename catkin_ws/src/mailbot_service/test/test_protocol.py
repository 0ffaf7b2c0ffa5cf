"""The dispatcher's side of the robot's messages: inbox strings it sends, outbox strings it reads."""
import pytest

from jasonpy import parse_message
from mailbot_perception.maps import load_map, maps_dir
from mailbot_service.dispatch import Config, Dispatcher, Send
from mailbot_service.model import Priority, State
from mailbot_service.present import change_line, request_line
from mailbot_service.protocol import MessageError, MessageIds, RobotLink, apply_outbox, inbox_text
from mailbot_service.store import RequestStore


@pytest.fixture
def d(tmp_path):
    d = Dispatcher(RequestStore(tmp_path / "r.db"), load_map(maps_dir() / "analogue.yaml"), ["mailbot1"],
                   Config(), 0.0)
    d.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    return d


def test_inbox_text_is_a_jason_message_from_the_dispatcher_to_the_agent():
    text = inbox_text(Send("mailbot1", "achieve", "collectAndDeliverMail(post1,post4)"), "m7")
    assert text == "<m7,dispatcher,achieve,mailbot1,collectAndDeliverMail(post1,post4)>"
    msg = parse_message(text)
    assert (msg.sender, msg.ilf, msg.receiver, str(msg.content)) == \
        ("dispatcher", "achieve", "mailbot1", "collectAndDeliverMail(post1,post4)")


def test_message_ids_do_not_repeat_and_start_where_told():
    ids = MessageIds(5)
    assert [ids(), ids(), ids()] == ["m5", "m6", "m7"]


def test_the_robots_progress_broadcasts_move_the_request(d):
    r, _ = d.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    link = RobotLink("mailbot1")
    for text, state in [("<mid1,mailbot1,tell,BROADCAST,collectAndDeliverMail(receivedMission,post1,post4)>",
                         State.COLLECTING),
                        ("<mid2,mailbot1,tell,BROADCAST,goTo(arrived,post1)>", State.COLLECTING),
                        ("<mid3,mailbot1,tell,BROADCAST,mailUpdate(gotMail,post1)>", State.CARRYING),
                        ("<mid4,mailbot1,tell,BROADCAST,mailUpdate(delivered,post4)>", State.DELIVERED)]:
        apply_outbox(d, link, text, 3.0)
        assert d.store.get(r.id).state is state, text


def test_messages_of_another_agent_on_the_topic_are_ignored(d):
    r, _ = d.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    apply_outbox(d, RobotLink("mailbot1"), "<mid3,mailbot2,tell,BROADCAST,mailUpdate(gotMail,post1)>", 3.0)
    assert d.store.get(r.id).state is State.ASSIGNED


def test_a_string_that_is_not_a_message_is_refused(d):
    with pytest.raises(MessageError):
        apply_outbox(d, RobotLink("mailbot1"), "gotMail", 3.0)


def test_answers_to_the_two_questions_reconcile_the_robot(tmp_path):
    world = load_map(maps_dir() / "analogue.yaml")
    first = Dispatcher(RequestStore(tmp_path / "r.db"), world, ["mailbot1"], Config(), 0.0)
    first.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = first.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    d = Dispatcher(RequestStore(tmp_path / "r.db"), world, ["mailbot1"], Config(), 3.0)   # a restart
    link = RobotLink("mailbot1")
    ids = iter(["m1", "m2"])
    questions = link.questions(lambda: next(ids))
    assert [(s.performative, s.content, mid) for s, mid in questions] == \
        [("askOne", "mailMission(S,R)", "m1"), ("askOne", "haveMail", "m2")]
    # the replies of a robot whose reasoner restarted: it knows nothing
    assert apply_outbox(d, link, "<mid1->m1,mailbot1,untell,dispatcher,mailMission(S,R)>", 4.0) == []
    sends = apply_outbox(d, link, "<mid2->m2,mailbot1,untell,dispatcher,haveMail>", 4.0)
    assert [s.content for s in sends if s.performative == "achieve"] == ["collectAndDeliverMail(post1,post4)"]
    assert d.store.get(r.id).history[-1].reason == "re-sent to mailbot1, which had lost it"
    assert not link.asking


def test_a_robot_that_still_has_it_is_left_alone(tmp_path):
    world = load_map(maps_dir() / "analogue.yaml")
    first = Dispatcher(RequestStore(tmp_path / "r.db"), world, ["mailbot1"], Config(), 0.0)
    first.robot_seen("mailbot1", 1.0, post="post1", battery=1.0)
    r, _ = first.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    d = Dispatcher(RequestStore(tmp_path / "r.db"), world, ["mailbot1"], Config(), 3.0)
    link = RobotLink("mailbot1")
    ids = iter(["m1", "m2"])
    link.questions(lambda: next(ids))
    apply_outbox(d, link, "<mid2->m2,mailbot1,tell,dispatcher,haveMail>", 4.0)
    sends = apply_outbox(d, link, "<mid1->m1,mailbot1,tell,dispatcher,mailMission(post1,post4)>", 4.0)
    assert sends == []
    assert d.store.get(r.id).state is State.CARRYING


def test_request_and_change_lines(d):
    r, _ = d.request("post1", "post4", "alice", Priority.URGENT, 2.0)
    r = d.store.get(r.id)
    assert request_line(r).startswith(f"#{r.id} post1 -> post4 [urgent] assigned mailbot1 (attempt 1) pick-up ~")
    line = change_line(r, r.history[-1].reason, 0.0)
    assert line.endswith(f"#{r.id} post1 -> post4: assigned: assigned to mailbot1 (at post1, battery 1.00), attempt 1")


def test_a_cliff_stop_reassigns_the_request_and_benches_the_robot_until_it_is_set_down(tmp_path):
    world = load_map(maps_dir() / "analogue.yaml")
    d = Dispatcher(RequestStore(tmp_path / "r.db"), world, ["a", "b"], Config(), 0.0)
    d.robot_seen("a", 1.0, post="post1", battery=1.0)
    r, _ = d.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    d.robot_seen("b", 2.5, post="post4", battery=1.0)
    assert d.store.get(r.id).robot == "a"
    sends = apply_outbox(d, RobotLink("a"), "<mid9,a,tell,BROADCAST,mailUpdate(cliff,left)>", 3.0)
    assert [s.robot for s in sends if s.performative == "achieve"] == ["b"]
    got = d.store.get(r.id)
    assert got.robot == "b" and "a: stopped at a cliff edge (left); to be reassigned" in [t.reason for t in got.history]
    second, sends = d.request("post2", "post3", "u", Priority.NORMAL, 4.0)
    assert sends == [] and not d.robots["a"].available   # a waits for a person
    sends = apply_outbox(d, RobotLink("a"), "<mid10,a,tell,BROADCAST,mailUpdate(setDown)>", 5.0)
    assert [s.content for s in sends if s.performative == "achieve"] == ["collectAndDeliverMail(post2,post3)"]


def test_a_cliff_stop_with_the_mail_on_board_keeps_the_request_with_the_robot(d):
    r, _ = d.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    d.mail_collected("mailbot1", "post1", 3.0)
    assert apply_outbox(d, RobotLink("mailbot1"), "<mid9,mailbot1,tell,BROADCAST,mailUpdate(cliff,right)>", 4.0) == []
    got = d.store.get(r.id)
    assert got.state is State.CARRYING and got.history[-1].reason.endswith("waiting for a person")
    sends = apply_outbox(d, RobotLink("mailbot1"), "<mid10,mailbot1,tell,BROADCAST,mailUpdate(setDown)>", 5.0)
    assert sends == [] and d.needs_reconcile() == ["mailbot1"]   # asked what it still knows, then re-sent


def test_a_robot_charging_on_its_own_takes_no_request_and_holds_its_dock_until_it_undocks(d):
    link = RobotLink("mailbot1")
    apply_outbox(d, link, "<mid1,mailbot1,tell,BROADCAST,batteryLow(idle,post5)>", 2.0)
    r, sends = d.request("post1", "post4", "u", Priority.NORMAL, 3.0)
    assert sends == [] and d.robots["mailbot1"].charging_at == "post5"
    sends = apply_outbox(d, link, "<mid2,mailbot1,tell,BROADCAST,mailUpdate(undocked)>", 4.0)
    assert [s.content for s in sends if s.performative == "achieve"] == ["collectAndDeliverMail(post1,post4)"]


@pytest.mark.parametrize("sender", ["post2", "post1"])
def test_the_mission_complete_of_a_delivery_does_not_deliver_the_next_request_to_the_same_post(d, sender):
    # found by the fleet trials: delivered at post4, the robot is given a request to post4 at once;
    # the old mission's missionComplete(post1,post4) that follows must not mark that one delivered,
    # also when it is from the same sender, so that the message names it exactly (fleet bench seed 9:
    # it was marked delivered, its mail never collected)
    link = RobotLink("mailbot1")
    first, _ = d.request("post1", "post4", "u", Priority.NORMAL, 2.0)
    apply_outbox(d, link, "<mid1,mailbot1,tell,BROADCAST,mailUpdate(gotMail,post1)>", 3.0)
    second, _ = d.request(sender, "post4", "u", Priority.NORMAL, 4.0)
    apply_outbox(d, link, "<mid2,mailbot1,tell,BROADCAST,mailUpdate(delivered,post4)>", 5.0)
    assert d.store.get(first.id).state is State.DELIVERED
    assert d.store.get(second.id).state is State.ASSIGNED and d.robots["mailbot1"].request == second.id
    apply_outbox(d, link, "<mid3,mailbot1,tell,BROADCAST,mailUpdate(missionComplete,post1,post4)>", 5.1)
    assert d.store.get(second.id).state is State.ASSIGNED and d.robots["mailbot1"].request == second.id
    # its own missionComplete still closes it when the delivered was missed
    apply_outbox(d, link, f"<mid4,mailbot1,tell,BROADCAST,mailUpdate(gotMail,{sender})>", 6.0)
    apply_outbox(d, link, f"<mid5,mailbot1,tell,BROADCAST,mailUpdate(missionComplete,{sender},post4)>", 7.0)
    assert d.store.get(second.id).state is State.DELIVERED


def test_a_robot_sent_aside_is_free_again_once_its_goto_reports_arrived(d):
    assert d.give_way("mailbot1", "post2", "mailbot2", 2.0) == [Send("mailbot1", "achieve", "goTo(post2,1)")]
    link = RobotLink("mailbot1")
    _, sends = d.request("post1", "post4", "u", Priority.NORMAL, 3.0)
    assert sends == []
    apply_outbox(d, link, "<mid1,mailbot1,tell,BROADCAST,goTo(setDestination,post2)>", 4.0)
    assert not d.robots["mailbot1"].available
    sends = apply_outbox(d, link, "<mid2,mailbot1,tell,BROADCAST,goTo(arrived,post2)>", 5.0)
    assert Send("mailbot1", "achieve", "collectAndDeliverMail(post1,post4)") in sends
