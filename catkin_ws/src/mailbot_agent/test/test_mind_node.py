"""The mind inspector on a real master: the reasoner's ~mind and ~mind_request, `rosrun mailbot_agent
mind` live (text, --json, --watch, stopped by SIGINT) and on a bag recorded by `rosbag record`."""
import json
import os
import signal
import subprocess
import threading
import warnings
import xmlrpc.client
from pathlib import Path

import pytest
from std_msgs.msg import String

from jasonpy import ScriptedArchitecture
from mailbot_agent.mind import MindTrack
from mailbot_testing.ros_graph import messages_received

REPO = Path(__file__).resolve().parents[4]
CONF = REPO / "catkin_ws" / "src" / "jasonpy" / "test" / "conformance"
SCENARIO = "a_full_mission_L"


class Feeder:
    """The reasoner's inputs of one namespace, and a count of its cycles (reasoningPerformance)."""

    def __init__(self, rospy, ns):
        self.ns = ns
        self.rospy = rospy
        self.cycles = 0
        self.minds = []
        self.lock = threading.Lock()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.perceptions = rospy.Publisher(f"{ns}/perceptions", String, queue_size=None)
            self.inbox = rospy.Publisher(f"{ns}/inbox", String, queue_size=None)
        self.subs = [rospy.Subscriber(f"{ns}/reasoningPerformance", String, self._cycle),
                     rospy.Subscriber(f"{ns}/reasoner/mind", String, self._mind, queue_size=None)]
        lines = (CONF / "scenarios" / f"{SCENARIO}.percepts").read_text().split("\n")
        self.lines = lines[:-1] if lines[-1] == "" else lines
        self.mail = ScriptedArchitecture.read_inbox((CONF / "scenarios" / f"{SCENARIO}.inbox").read_text())

    def _cycle(self, _msg):
        with self.lock:
            self.cycles += 1

    def _mind(self, msg):
        with self.lock:
            self.minds.append(msg.data)

    def connected(self):
        return all(p.get_num_connections() > 0 for p in (self.perceptions, self.inbox)) and \
            all(s.get_num_connections() > 0 for s in self.subs)

    def feed(self, wait, first, last):
        """Lines first..last (1-based), each after the previous one's cycle; the mail goes in first."""
        for k in range(first, last + 1):
            if self.mail.get(k):
                before = messages_received(self.rospy, f"{self.ns}/reasoner", f"{self.ns}/inbox")
                for m in self.mail[k]:
                    self.inbox.publish(String(m))
                # inbox and perceptions are separate connections: the mail must be in before cycle k
                assert wait(lambda: messages_received(self.rospy, f"{self.ns}/reasoner", f"{self.ns}/inbox")
                            >= before + len(self.mail[k]), 15)
            self.perceptions.publish(String(self.lines[k - 1]))
            assert wait(lambda: self.cycles >= k, 15), f"no cycle {k}"

    def close(self):
        for s in self.subs:
            s.unregister()
        self.perceptions.unregister()
        self.inbox.unregister()


def _reasoner(nodes, wait, feeder, **params):
    proc = nodes.rosrun("mailbot_agent", "reasoner", f"__ns:={feeder.ns}", asl=str(CONF / "listings.asl"), **params)
    assert wait(lambda: feeder.connected() or proc.poll() is not None, 30), "reasoner never connected"
    assert proc.poll() is None, proc.log_path.read_text()
    return proc


def _mind_tool(ns, *args, timeout=60):
    env = dict(os.environ)
    return subprocess.run(["rosrun", "mailbot_agent", "mind", "--reasoner", f"{ns}/reasoner", *args],
                          capture_output=True, text=True, timeout=timeout, env=env)


@pytest.fixture
def feeder(rospy_node, request):
    f = Feeder(rospy_node, f"/mind_{request.node.name.split('[')[0][-12:]}")
    yield f
    f.close()


def test_the_tool_asks_the_reasoner_even_before_its_first_cycle(nodes, wait, feeder):
    _reasoner(nodes, wait, feeder)
    res = _mind_tool(feeder.ns, "--json")
    assert res.returncode == 0, res.stderr
    mind = json.loads(res.stdout)
    assert mind["cycle"] == 0 and mind["intentions"] == [] and mind["events"] == []
    feeder.feed(wait, 1, 12)
    res = _mind_tool(feeder.ns, "--json")
    mind = json.loads(res.stdout)
    assert mind["cycle"] == 12
    beliefs = {b["literal"]: b["sources"] for b in mind["beliefs"]}
    assert beliefs["dockStation(post5)"] == ["user"]
    for lit in feeder.lines[11].split():
        assert beliefs[lit] == ["percept"]
    assert [im["trigger"].split("[")[0] for im in mind["intentions"][0]["stack"]][-1] == \
        "+!collectAndDeliverMail(post1,post4)"
    text = _mind_tool(feeder.ns).stdout
    assert text.startswith("agent 0, cycle 12\n") and "  dockStation(post5)[source(user)]\n" in text


def test_the_tool_says_when_no_reasoner_answers(rospy_node):
    res = _mind_tool("/nobody_here", "--timeout", "2")
    assert res.returncode == 1
    assert "no answer on /nobody_here/reasoner/mind within 2 s" in res.stderr


def test_watch_follows_the_mind_and_stops_on_sigint(nodes, wait, feeder):
    _reasoner(nodes, wait, feeder, mind_rate=1000000)        # a message after every cycle
    watch = nodes.run("rosrun", "mailbot_agent", "mind", "--reasoner", f"{feeder.ns}/reasoner", "--watch", "--json",
                      name="mind_watch")

    def printed():
        return [json.loads(line) for line in watch.log_path.read_text().splitlines() if line.startswith("{")]
    assert wait(lambda: len(printed()) >= 1 or watch.poll() is not None, 30)
    feeder.feed(wait, 1, 20)
    assert wait(lambda: printed() and printed()[-1]["cycle"] == 20, 15), watch.log_path.read_text()
    cycles = [m["cycle"] for m in printed()]
    assert cycles == sorted(cycles) and set(range(1, 21)) <= set(cycles)
    os.killpg(watch.pid, signal.SIGINT)
    assert watch.wait(timeout=10) == 0


def test_a_bag_of_diffs_rebuilds_the_mind_of_any_cycle(nodes, wait, feeder, tmp_path):
    _reasoner(nodes, wait, feeder, mind_rate=1000000, mind_keyframe=10)   # every cycle
    bag = tmp_path / "run.bag"
    topic = f"{feeder.ns}/reasoner/mind"
    record = nodes.run("rosbag", "record", "-O", str(bag), topic, name="record")
    import rosgraph
    master = rosgraph.Master("/pytest")
    assert wait(lambda: any(t == topic and len(s) >= 2 for t, s in master.getSystemState()[1]), 30)
    # registered is not connected: wait until the reasoner itself has the recorder's connection up
    reasoner = xmlrpc.client.ServerProxy(master.lookupNode(f"{feeder.ns}/reasoner"))
    assert wait(lambda: sum(1 for c in reasoner.getBusInfo("/pytest")[2]
                            if c[2] == "o" and c[4] == topic and c[5]) >= 2, 30)
    feeder.feed(wait, 1, 40)
    assert wait(lambda: len(feeder.minds) >= 40, 15), (len(feeder.minds), [json.loads(t)["cycle"] for t in feeder.minds])
    nodes.stop(record)
    assert bag.exists(), record.log_path.read_text()
    live = {}
    track = MindTrack()
    for text in feeder.minds:
        if track.feed(text):
            live[track.mind["cycle"]] = track.mind
    res = _mind_tool(feeder.ns, "--bag", str(bag), "--cycle", "27", "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout) == live[27]
    res = _mind_tool(feeder.ns, "--bag", str(bag), "--json")       # no cycle: the last one
    assert json.loads(res.stdout) == live[40]
    # diffs: the bag's minds are much smaller than the minds they rebuild
    recorded = [json.loads(t) for t in feeder.minds]
    assert sum(1 for m in recorded if m["keyframe"]) == 4
    assert sum(len(t) for t in feeder.minds) < 0.7 * sum(len(json.dumps(live[c])) for c in live)


@pytest.mark.parametrize("param,value", [("mind_rate", "fast"), ("mind_keyframe", "0")])
def test_a_bad_mind_parameter_stops_the_reasoner_with_one_line(nodes, param, value):
    # a namespace of its own: a private param stays on the session's master for later reasoners
    proc = nodes.rosrun("mailbot_agent", "reasoner", f"__ns:=/mind_bad_{param}", asl=str(CONF / "listings.asl"),
                        **{param: value})
    assert proc.wait(timeout=60) == 1
    log = proc.log_path.read_text()
    assert f"~{param} must be" in log and "Traceback" not in log


def test_the_bag_tool_refuses_what_it_cannot_use(tmp_path, feeder):
    res = _mind_tool(feeder.ns, "--bag", str(tmp_path / "none.bag"))
    assert res.returncode == 2 and "cannot read bag" in res.stderr
    res = _mind_tool(feeder.ns, "--cycle", "3")
    assert res.returncode == 2 and "--cycle needs --bag" in res.stderr
