"""The dispatcher node and the `mail` CLI on a real master: services, refusals, the store file, and
one robot of the simulator (the whole sim.launch graph in namespace /mailbot1) served end to end,
with a kill -9 of the dispatcher on the way."""
import os
import signal
import subprocess

import pytest

from mailbot_service.model import State
from mailbot_service.store import RequestStore
from mailbot_sim.processes import wait_for
from mailbot_testing.ros_graph import node_pid, one_robot_launch, own_graph

pytestmark = pytest.mark.timeout(600)


@pytest.fixture
def graph(tmp_path):
    """A master of this test's own (sim.launch sets /use_sim_time on it) and a launcher of nodes."""
    with own_graph(tmp_path) as launcher:
        yield launcher


def mail(graph, *args, timeout=60):
    return subprocess.run(["rosrun", "mailbot_service", "mail", *args], env=graph.master.env,
                          capture_output=True, text=True, timeout=timeout)


def start_dispatcher(graph, db, robots="[mailbot1]", **params):
    params = dict(db=str(db), robots=robots, **params)
    return graph.rosrun("mailbot_service", "dispatcher", **params)


def test_requests_are_stored_listed_and_cancelled_through_the_cli(graph, tmp_path):
    db = tmp_path / "requests.db"
    start_dispatcher(graph, db)   # its robot never reports: requests stay queued
    assert mail(graph, "list").stdout.strip() == "no requests open"
    watch = graph.run("rosrun", "mailbot_service", "mail", "watch", name="watch")
    assert wait_for(lambda: "watching /dispatcher/request_states" in watch.log_path.read_text(), 30)
    first = mail(graph, "request", "post1", "post4", "--requester", "alice")
    assert first.returncode == 0, first.stderr
    assert first.stdout.startswith("request 1: #1 post1 -> post4 queued")
    urgent = mail(graph, "request", "post2", "post3", "--urgent")
    assert urgent.returncode == 0 and "#2 post2 -> post3 [urgent] queued" in urgent.stdout

    listed = mail(graph, "list")
    assert listed.returncode == 0
    assert [line.split()[0] for line in listed.stdout.splitlines()] == ["#1", "#2"]

    cancelled = mail(graph, "cancel", "1")
    assert cancelled.returncode == 0 and "cancelled" in cancelled.stdout
    again = mail(graph, "cancel", "1")
    assert again.returncode == 2 and "request 1 is already cancelled" in again.stderr
    watched = lambda: watch.log_path.read_text()   # noqa: E731
    assert wait_for(lambda: "#1 post1 -> post4: cancelled: cancelled by" in watched(), 30), watched()
    lines = [line.split("] ", 1)[1] for line in watched().splitlines() if line.startswith("[")]
    assert lines[:2] == ["#1 post1 -> post4: queued: requested by alice", "#2 post2 -> post3: queued: requested by root"]
    store = RequestStore(db)   # what the file holds, read beside the running dispatcher
    assert [(r.id, r.state) for r in store.all()] == [(1, State.CANCELLED), (2, State.QUEUED)]
    reason = store.get(1).history[-1].reason
    assert reason.startswith("cancelled by ") and reason.endswith(" before it was assigned")


def test_bad_requests_are_refused_with_the_reason_and_nothing_is_stored(graph, tmp_path):
    db = tmp_path / "requests.db"
    start_dispatcher(graph, db)
    off_map = mail(graph, "request", "post1", "lab")
    assert off_map.returncode == 2
    assert "receiver: 'lab' is not a post of map 'analogue'; valid posts: post1, post2" in off_map.stderr
    twice = mail(graph, "request", "post3", "post3")
    assert twice.returncode == 2 and "same post" in twice.stderr
    unknown = mail(graph, "cancel", "7")
    assert unknown.returncode == 2 and "no request 7" in unknown.stderr
    assert RequestStore(db).all() == []


def test_malformed_robot_messages_are_logged_and_the_dispatcher_goes_on(graph, tmp_path):
    db = tmp_path / "requests.db"
    proc = start_dispatcher(graph, db)
    assert mail(graph, "list").returncode == 0   # up
    for topic, text in (("/mailbot1/outbox", "gotMail post1"), ("/mailbot1/postPoint", "postPoint(nowhere,post1)")):
        pub = subprocess.run(["rostopic", "pub", "-1", topic, "std_msgs/String", f"data: '{text}'"],
                             env=graph.master.env, capture_output=True, text=True, timeout=60)
        assert pub.returncode == 0, pub.stderr
    log = proc.log_path
    assert wait_for(lambda: "/mailbot1/outbox: message must start with '<'" in log.read_text(), 30), log.read_text()
    assert wait_for(lambda: "/mailbot1/postPoint: robot 'mailbot1' reports post 'nowhere' is not a post"
                    in log.read_text(), 30), log.read_text()
    assert proc.poll() is None
    assert mail(graph, "request", "post1", "post4").returncode == 0


def test_a_corrupt_database_stops_the_dispatcher_naming_the_file(graph, tmp_path):
    db = tmp_path / "requests.db"
    db.write_bytes(b"\x00garbage that is not SQLite\n" * 64)
    before = db.read_bytes()
    proc = start_dispatcher(graph, db)
    assert proc.wait(timeout=60) == 1
    log = proc.log_path.read_text()
    assert f"cannot use the request store: {db}: not a usable SQLite database" in log
    assert db.read_bytes() == before


def test_sigint_stops_the_dispatcher_and_its_store_keeps_every_request(graph, tmp_path):
    db = tmp_path / "requests.db"
    proc = start_dispatcher(graph, db)
    assert mail(graph, "request", "post1", "post4").returncode == 0
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=20) == 0
    assert "dispatcher: stopped by SIGINT" in proc.log_path.read_text()
    assert [r.state for r in RequestStore(db).all()] == [State.QUEUED]


@pytest.mark.parametrize("robots, why", [("[]", "the fleet is empty"),
                                         ("[Mailbot1]", "robot name 'Mailbot1' is not an AgentSpeak atom")])
def test_a_bad_fleet_stops_the_dispatcher_with_the_reason(graph, tmp_path, robots, why):
    proc = start_dispatcher(graph, tmp_path / "requests.db", robots=robots)
    assert proc.wait(timeout=60) == 1
    assert why in proc.log_path.read_text()


def test_no_dispatcher_is_exit_3(graph):
    out = mail(graph, "--timeout", "1", "list")
    assert out.returncode == 3 and "no dispatcher answers at /dispatcher/list" in out.stderr


def _state(db, rid):
    r = RequestStore(db).get(rid)
    return r.state if r else None


def test_one_simulated_robot_delivers_a_request_with_a_dispatcher_killed_on_the_way(graph, tmp_path):
    launch = tmp_path / "fleet.launch"
    db = tmp_path / "requests.db"
    launch.write_text(one_robot_launch(dispatcher={"db": db}))
    graph.run("roslaunch", str(launch), name="fleet")
    asked = mail(graph, "--timeout", "60", "request", "post1", "post4")
    assert asked.returncode == 0, asked.stderr
    # the robot takes it (it reports a post and its battery first)
    assert wait_for(lambda: _state(db, 1) in (State.COLLECTING, State.CARRYING, State.DELIVERED), 240), \
        RequestStore(db).get(1)
    first = node_pid(graph.master.uri, "/dispatcher")
    os.kill(first, signal.SIGKILL)   # no clean-up of any kind; roslaunch respawns it
    assert wait_for(lambda: node_pid(graph.master.uri, "/dispatcher") not in (None, first), 60)
    assert wait_for(lambda: _state(db, 1) in (State.DELIVERED, State.FAILED, State.CANCELLED), 300), \
        RequestStore(db).get(1)
    done = RequestStore(db).get(1)
    assert done.state is State.DELIVERED, done.history
    states = [t.state for t in done.history]
    assert states.count(State.DELIVERED) == 1 and states.count(State.ASSIGNED) == 1, done.history
    assert done.robot == "mailbot1" and done.attempts == 1
    # the restarted dispatcher asked the robot, which kept its mission: nothing was sent twice
    reasons = [t.reason for t in done.history]
    assert "mailbot1 reports it is still on it" in reasons or \
        "mailbot1 reports it is still on it, the mail on board" in reasons, reasons
    assert not [t for t in reasons if t.startswith("re-sent")], reasons
    # a second request after the restart is served by the same robot
    second = mail(graph, "request", "post4", "post1", "--wait", timeout=400)
    assert second.returncode == 0, second.stdout + second.stderr
    assert "#2 post4 -> post1: delivered: mailbot1 delivered the mail to post1" in second.stdout


def start_robot(graph, tmp_path):
    """mailbot1 on the simulator, with no dispatcher (the test starts its own); its store's path."""
    launch = tmp_path / "robot.launch"
    launch.write_text(one_robot_launch())
    graph.run("roslaunch", str(launch), name="robot")
    return tmp_path / "requests.db"


def test_a_delivery_made_while_the_dispatcher_was_dead_is_recorded_once_not_sent_again(graph, tmp_path):
    db = start_robot(graph, tmp_path)
    outbox = graph.run("rostopic", "echo", "/mailbot1/outbox", name="outbox")
    dispatcher = start_dispatcher(graph, db)
    assert mail(graph, "--timeout", "60", "request", "post1", "post4").returncode == 0
    assert wait_for(lambda: _state(db, 1) in (State.COLLECTING, State.CARRYING), 240), RequestStore(db).get(1)
    os.kill(dispatcher.pid, signal.SIGKILL)
    dispatcher.wait(timeout=10)
    # the robot goes on alone and finishes; nobody records it
    assert wait_for(lambda: "mailUpdate(missionComplete,post1,post4)" in outbox.log_path.read_text(), 300)
    assert _state(db, 1) in (State.COLLECTING, State.CARRYING)
    start_dispatcher(graph, db)
    assert wait_for(lambda: _state(db, 1) is State.DELIVERED, 60), RequestStore(db).get(1)
    done = RequestStore(db).get(1)
    assert "mailbot1 finished it while the dispatcher was away" in done.history[-1].reason
    text = outbox.log_path.read_text()
    assert text.count("collectAndDeliverMail(receivedMission,post1,post4)") == 1   # not sent again


def test_a_cancel_after_pickup_brings_the_mail_back_to_the_sender(graph, tmp_path):
    db = start_robot(graph, tmp_path)
    start_dispatcher(graph, db)
    assert mail(graph, "--timeout", "60", "request", "post1", "post4").returncode == 0
    assert wait_for(lambda: _state(db, 1) is State.CARRYING, 300), RequestStore(db).get(1)
    cancelled = mail(graph, "cancel", "1")
    assert cancelled.returncode == 0 and "(back to sender)" in cancelled.stdout, cancelled.stdout
    assert wait_for(lambda: _state(db, 1) is State.CANCELLED, 300), RequestStore(db).get(1)
    done = RequestStore(db).get(1)
    assert done.history[-1].reason == "mailbot1 brought the mail back to post1"
    assert [t.state for t in done.history].count(State.DELIVERED) == 0


def test_a_cancel_before_pickup_frees_the_robot_for_the_next_request(graph, tmp_path):
    db = start_robot(graph, tmp_path)
    start_dispatcher(graph, db)
    assert mail(graph, "--timeout", "60", "request", "post1", "post4").returncode == 0
    assert mail(graph, "request", "post3", "post5").returncode == 0   # queued behind it
    assert wait_for(lambda: _state(db, 1) is State.COLLECTING, 300), RequestStore(db).get(1)
    assert mail(graph, "cancel", "1").returncode == 0
    assert _state(db, 1) is State.CANCELLED
    assert wait_for(lambda: _state(db, 2) in (State.DELIVERED, State.FAILED), 300), RequestStore(db).get(2)
    second = RequestStore(db).get(2)
    assert second.state is State.DELIVERED and second.robot == "mailbot1", second.history


def test_the_choice_settings_are_private_params_that_reach_the_core(graph, tmp_path):
    proc = start_dispatcher(graph, tmp_path / "requests.db", in_the_way=7.5, wait_for_busy="false", stop_cost=3,
                            lookahead=2)
    assert mail(graph, "list").returncode == 0   # up
    log = proc.log_path.read_text()
    assert "in_the_way=7.5, wait_for_busy=False, stop_cost=3.0, lookahead=2" in log, log
    assert "robot_timeout=60.0," in log          # not given: the core's default


@pytest.mark.parametrize("param, value, why", [("in_the_way", "far", "~in_the_way must be a float, not 'far'"),
                                               ("lookahead", -1, "lookahead must be >= 0, not -1")])
def test_a_bad_choice_setting_stops_the_dispatcher_naming_it(graph, tmp_path, param, value, why):
    proc = start_dispatcher(graph, tmp_path / "requests.db", **{param: value})
    assert proc.wait(timeout=60) == 1
    assert why in proc.log_path.read_text()
