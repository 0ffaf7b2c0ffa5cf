"""The reasoner node on a real master: conformance traces through ROS, bursts, trust, bad input, bad program, SIGINT."""
import json
import os
import signal
import threading
import time
import warnings
from pathlib import Path

import pytest
from std_msgs.msg import String

from jasonpy import ScriptedArchitecture
from mailbot_testing.ros_graph import messages_received

REPO = Path(__file__).resolve().parents[4]
MAILBOT_ASL = REPO / "asl" / "mailbot.asl"
SCENARIOS = ["a_full_mission_L", "b_low_battery_mission_L", "g_destination_change_L", "h_line_disturbances_L"]


class Graph:
    """The test's end of the reasoner's topics: publishers for its inputs, recorders of its outputs."""

    def __init__(self, rospy, node="/reasoner", ns=""):
        self.rospy = rospy
        self.actions, self.outbox, self.perf, self.cycles = [], [], [], []
        self.lock = threading.Lock()
        # synchronous publishers (queue_size=None): publish() returns when the message is written
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.perceptions = rospy.Publisher(f"{ns}/perceptions", String, queue_size=None)
            self.inbox = rospy.Publisher(f"{ns}/inbox", String, queue_size=None)
        self.subs = [rospy.Subscriber(topic, String, self._recorder(store), tcp_nodelay=True)
                     for topic, store in ((f"{ns}/actions", self.actions), (f"{ns}/outbox", self.outbox),
                                          (f"{ns}/reasoningPerformance", self.perf),
                                          (f"{ns}{node}/cycles", self.cycles))]

    def _recorder(self, store):
        def record(msg):
            with self.lock:
                store.append(msg.data)
        return record

    def connected(self) -> bool:
        return (self.perceptions.get_num_connections() > 0 and self.inbox.get_num_connections() > 0
                and all(s.get_num_connections() > 0 for s in self.subs))

    def reports(self):
        with self.lock:
            return [json.loads(c) for c in self.cycles]

    def close(self):
        for s in self.subs:
            s.unregister()
        self.perceptions.unregister()
        self.inbox.unregister()


@pytest.fixture
def graph(rospy_node):
    g = Graph(rospy_node)
    yield g
    g.close()


def start_reasoner(nodes, wait, graph, asl, *args, **params):
    proc = nodes.rosrun("mailbot_agent", "reasoner", *args, asl=str(asl), publish_cycles="true", **params)
    assert wait(lambda: graph.connected() or proc.poll() is not None, 30), "reasoner never connected"
    assert proc.poll() is None, proc.log_path.read_text()
    return proc


@pytest.mark.parametrize("name", SCENARIOS)
def test_conformance_scenario_through_ros(conformance_dir, nodes, wait, graph, name):
    conf = conformance_dir
    lines = (conf / "scenarios" / f"{name}.percepts").read_text().split("\n")
    if lines[-1] == "":
        lines.pop()
    inbox = ScriptedArchitecture.read_inbox((conf / "scenarios" / f"{name}.inbox").read_text())
    golden = (conf / "golden" / f"{name}.listings.trace").read_text().splitlines()
    # Jason's traces are one cycle per percepts line: the node in SAVI's cycling (no keep-up cycles
    # between lines) must give them cycle for cycle
    proc = start_reasoner(nodes, wait, graph, conf / "listings.asl", keep_up="false")
    rospy = graph.rospy
    for k, line in enumerate(lines, 1):
        if inbox.get(k):
            before = messages_received(rospy, "/reasoner", "/inbox")
            for msg in inbox[k]:
                graph.inbox.publish(String(msg))
            # inbox and perceptions are separate connections: the mail must be in before cycle k
            assert wait(lambda: messages_received(rospy, "/reasoner", "/inbox") >= before + len(inbox[k]), 15)
        graph.perceptions.publish(String(line))
        assert wait(lambda: len(graph.perf) >= k, 10), f"no reasoning cycle {k} ({proc.log_path})"
    assert wait(lambda: len(graph.cycles) >= len(lines), 5)
    reports = graph.reports()
    assert [r["cycle"] for r in reports] == list(range(1, len(lines) + 1))
    for k, msgs in inbox.items():
        assert reports[k - 1]["mail"] == msgs, f"inbox message of cycle {k} was taken at another cycle"
    trace = [f"cycle {r['cycle']} action {a}" for r in reports for a in r["actions"]]
    golden_actions = [g for g in golden if " action " in g]
    assert trace == golden_actions
    # what actually went out on `actions`, in order
    assert wait(lambda: len(graph.actions) >= len(golden_actions), 5)
    assert graph.actions == [g.split(" action ", 1)[1] for g in golden_actions]
    # one message per cycle (each line waited for its cycle), which had waited a non-negative time
    perf = [json.loads(p) for p in graph.perf]
    assert all(p["ms"] >= 0 and p["perceptions"] == 1 and p["oldest_age_ms"] >= 0 for p in perf), perf


def test_burst_of_perceptions_loses_nothing_and_keeps_order(nodes, wait, rospy_node, tmp_path):
    # A deliberately slow agent (a 100-deep rule per handled event) so messages pile up between cycles.
    # In a namespace of its own: no other test's publisher or subscriber of `perceptions` in this
    # process shares (and throttles) its connections.
    asl = tmp_path / "slow.asl"
    asl.write_text("count(0).\ncount(N) :- N > 0 & count(N-1).\n+b(N) : count(100) <- true.\n")
    graph = Graph(rospy_node, ns="/burst")
    try:
        _burst(nodes, wait, graph, asl)
    finally:
        graph.close()


def _burst(nodes, wait, graph, asl):
    start_reasoner(nodes, wait, graph, asl, "__ns:=/burst")
    # A subscriber counts its connection once the header is read; the publisher may add it to its
    # list a little later, and what it publishes meanwhile never reaches the subscriber. One cycle
    # seen on ~cycles and on reasoningPerformance shows both connections carry messages.
    graph.perceptions.publish(String("ready"))
    assert wait(lambda: any("ready" in r["percepts"] for r in graph.reports()) and len(graph.perf) >= 1, 30)
    assert wait(lambda: len(graph.perf) == len(graph.reports()), 10)
    before = len(graph.reports())
    n = 1000
    for i in range(n):
        graph.perceptions.publish(String(f"b({i})"))
    assert wait(lambda: sum(r["messages"] for r in graph.reports()[before:]) >= n, 90)
    reports = graph.reports()[before:]
    assert [lit for r in reports for lit in r["percepts"]] == [f"b({i})" for i in range(n)]
    assert sum(r["messages"] for r in reports) == n
    assert len(reports) < n, "every message got its own cycle: this was not a burst"
    assert wait(lambda: len(graph.perf) >= before + len(reports), 5)
    # the keep-up cycles that follow (one event each, no perception) go on meanwhile: the cycles
    # counted so far are compared, one performance message each, in the same order
    perf = [json.loads(p) for p in graph.perf][before:before + len(reports)]
    assert [p["ms"] for p in perf] == [r["ms"] for r in reports]
    # reasoningPerformance says what each cycle took, and that messages waited for the slow agent
    assert [p["perceptions"] for p in perf] == [r["arrived"] for r in reports] == [r["messages"] for r in reports]
    assert sum(p["perceptions"] for p in perf) == n
    assert any(p["perceptions"] > 1 and p["oldest_age_ms"] > 0 for p in perf)


def _feed(graph, text, stop, period=0.02):
    def run():
        while not stop.is_set():
            graph.perceptions.publish(String(text))
            time.sleep(period)
    th = threading.Thread(target=run, daemon=True)
    th.start()
    return th


def test_untrusted_achieve_and_malformed_messages_are_dropped(nodes, wait, graph):
    proc = start_reasoner(nodes, wait, graph, MAILBOT_ASL)
    stop = threading.Event()
    _feed(graph, "line(center) postPoint(post1,unknown) direction(unknown,unknown) battery(ok)", stop)
    try:
        before = messages_received(graph.rospy, "/reasoner", "/inbox")
        graph.inbox.publish(String("<m1,mallory,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"))
        graph.inbox.publish(String("<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1"))
        graph.inbox.publish(String("<m3,user,achieve,robot7,collectAndDeliverMail(post1,post4)>"))
        assert wait(lambda: messages_received(graph.rospy, "/reasoner", "/inbox") >= before + 3, 15)
        # the mail is in: the next cycle takes all of it; 20 cycles later it has had every chance to act
        base = len(graph.perf)
        assert wait(lambda: len(graph.perf) >= base + 20, 30)
        assert graph.actions == [] and graph.outbox == []
        assert wait(lambda: "untrusted sender 'mallory'" in proc.log_path.read_text(), 10)
        log = proc.log_path.read_text()
        assert "malformed message" in log and "collectAndDeliverMail(post1" in log
        assert proc.poll() is None
        # the same request from the trusted user is obeyed: the checks above could have failed
        graph.inbox.publish(String("<m4,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"))
        assert wait(lambda: "setDestination(post1)" in graph.actions, 10)
    finally:
        stop.set()


def test_bad_program_exits_non_zero_with_file_line_column(nodes, tmp_path):
    bad = tmp_path / "bad.asl"
    bad.write_text("+!g <- ok.\n+!h <- a(.\n")
    proc = nodes.rosrun("mailbot_agent", "reasoner", asl=str(bad))
    assert proc.wait(30) != 0
    assert f"{bad}:2:" in proc.log_path.read_text()
    missing = nodes.rosrun("mailbot_agent", "reasoner", asl=str(tmp_path / "none.asl"))
    assert missing.wait(30) != 0
    assert "none.asl: cannot read" in missing.log_path.read_text()
    # another name: private params of the runs above stay on the parameter server
    no_param = nodes.rosrun("mailbot_agent", "reasoner", "__name:=reasoner_without_asl")
    assert no_param.wait(30) != 0
    assert "~asl" in no_param.log_path.read_text()


def test_sigint_stops_within_seconds_with_every_action_delivered(nodes, wait, graph, tmp_path):
    asl = tmp_path / "go.asl"
    asl.write_text("+go(N) <- act(N).\n")
    proc = start_reasoner(nodes, wait, graph, asl)
    for i in range(1, 51):
        graph.perceptions.publish(String(f"go({i})"))
        assert wait(lambda: len(graph.perf) >= i, 10), (i, len(graph.perf), len(graph.actions),
                                                        proc.log_path.read_text()[-2000:])
    # the agent is now blocked waiting for perceptions: SIGINT must wake it (a loop that slept
    # until the next perception would never stop: none comes)
    os.killpg(proc.pid, signal.SIGINT)
    code = proc.wait(10)
    assert code == 0, proc.log_path.read_text()
    assert wait(lambda: len(graph.actions) >= 50, 10)
    assert graph.actions == [f"act({i})" for i in range(1, 51)]


def test_wait_lasts_in_ros_time_under_use_sim_time(nodes, wait, graph, rospy_node, tmp_path):
    """Under /use_sim_time a .wait(1000) ends after a second of /clock, however long that takes on the
    wall: on the wall clock it lasted a wall second, 3 simulated ones at the demo's rate factor."""
    from rosgraph_msgs.msg import Clock
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        clock = rospy_node.Publisher("/clock", Clock, queue_size=None)
    asl = tmp_path / "wait.asl"
    asl.write_text("!start.\n+!start <- .wait(1000); .broadcast(tell, waited).\n")

    def say_time(t):
        clock.publish(Clock(clock=rospy_node.Time.from_sec(t)))

    rospy_node.set_param("/use_sim_time", True)
    try:
        proc = start_reasoner(nodes, wait, graph, asl)
        assert wait(lambda: clock.get_num_connections() > 0, 10)
        say_time(0.2)
        # the clock stands at 0.5 s while cycles run (a perception each 0.1 s wall): no end of the wait
        for _ in range(30):
            say_time(0.5)
            graph.perceptions.publish(String("line(center)"))
            time.sleep(0.1)
        assert len(graph.perf) >= 10, "the agent ran no cycles"
        assert not graph.outbox, graph.outbox
        for _ in range(100):
            say_time(1.5)
            graph.perceptions.publish(String("line(center)"))
            if graph.outbox:
                break
            time.sleep(0.1)
        assert graph.outbox and "waited" in graph.outbox[0], proc.log_path.read_text()[-2000:]
    finally:
        rospy_node.delete_param("/use_sim_time")
        clock.unregister()
