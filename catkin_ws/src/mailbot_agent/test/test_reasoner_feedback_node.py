"""The reasoner node in feedback mode (~action_feedback) on a real master, the test as its robot.

Each status kind must reach the agent as the right plan: SUCCEEDED resumes the intention, FAILED and
TIMED_OUT run the goal's -! plan with the reason; a robot that never answers times the action out.
"""
import threading
import time
import warnings

import pytest
from std_msgs.msg import String


class Graph:
    """The test's end of the reasoner's String topics (perceptions in; actions and cycles out)."""

    def __init__(self, rospy, ns):
        self.actions, self.perf = [], []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.perceptions = rospy.Publisher(f"{ns}/perceptions", String, queue_size=None)
        self.subs = [rospy.Subscriber(f"{ns}/actions", String, lambda m: self.actions.append(m.data)),
                     rospy.Subscriber(f"{ns}/reasoningPerformance", String, lambda m: self.perf.append(m.data))]

    def connected(self):
        return self.perceptions.get_num_connections() > 0 and all(s.get_num_connections() for s in self.subs)

    def close(self):
        for s in self.subs:
            s.unregister()
        self.perceptions.unregister()

PROGRAM = """
+go(N) <- !g(N).
+!g(N) <- act(N); done(N).
-!g(N)[error(action_failed), error_msg(M)] <- failed(N, M).
"""


class Robot:
    """Records action_requests; answers only what the test tells it to (`auto`: these at once)."""

    def __init__(self, rospy, ns, auto=()):
        from mailbot_agent.msg import Action, ActionStatus
        self.ActionStatus = ActionStatus
        self.requests = []
        self.auto = auto
        self.lock = threading.Lock()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.status = rospy.Publisher(f"{ns}/action_status", ActionStatus, queue_size=None)
        self.sub = rospy.Subscriber(f"{ns}/action_requests", Action, self._on_request, tcp_nodelay=True)

    def _on_request(self, msg):
        with self.lock:
            self.requests.append((msg.id, msg.action))
        if msg.action.startswith(self.auto):
            self.answer(msg.id, self.ActionStatus.SUCCEEDED)

    def answer(self, n, status, reason=""):
        self.status.publish(self.ActionStatus(id=n, status=status, reason=reason))

    def id_of(self, action):
        with self.lock:
            return next((n for n, a in self.requests if a == action), None)

    def connected(self):
        return self.status.get_num_connections() > 0 and self.sub.get_num_connections() > 0

    def close(self):
        self.sub.unregister()
        self.status.unregister()


@pytest.fixture
def feedback_graph(rospy_node, nodes, wait, tmp_path):
    asl = tmp_path / "feedback.asl"
    asl.write_text(PROGRAM)
    graph = Graph(rospy_node, ns="/fb")
    robot = Robot(rospy_node, "/fb", auto=("done(", "failed("))
    started = []

    def start(**params):
        proc = nodes.rosrun("mailbot_agent", "reasoner", "__ns:=/fb", asl=str(asl), action_feedback="true", **params)
        assert wait(lambda: (graph.connected() and robot.connected()) or proc.poll() is not None, 30)
        assert proc.poll() is None, proc.log_path.read_text()
        started.append(proc)
        return proc
    stop = threading.Event()

    def feed():   # the sensors' steady perceptions: cycles for the agent's own subgoals
        while not stop.is_set():
            graph.perceptions.publish(String("tick"))
            time.sleep(0.02)
    feeder = threading.Thread(target=feed, daemon=True)
    feeder.start()
    yield start, graph, robot
    stop.set()
    feeder.join(5)
    robot.close()
    graph.close()


def trigger(graph, robot, wait, n):
    graph.perceptions.publish(String(f"tick go({n})"))
    assert wait(lambda: robot.id_of(f"act({n})") is not None, 15), robot.requests
    return robot.id_of(f"act({n})")


def test_each_status_kind_reaches_the_agent_as_the_right_plan(feedback_graph, wait):
    start, graph, robot = feedback_graph
    proc = start(action_timeout=60.0)
    S = robot.ActionStatus
    first = trigger(graph, robot, wait, 1)
    # suspended: many cycles go by, done(1) is not asked for before act(1) is answered
    cycles = len(graph.perf)
    assert wait(lambda: len(graph.perf) >= cycles + 20, 15)
    assert robot.id_of("done(1)") is None
    robot.answer(first, S.SUCCEEDED)
    assert wait(lambda: robot.id_of("done(1)") is not None, 15)

    robot.answer(trigger(graph, robot, wait, 2), S.FAILED, "no line in sight")
    assert wait(lambda: robot.id_of('failed(2,"no line in sight")') is not None, 15), robot.requests
    robot.answer(trigger(graph, robot, wait, 3), S.TIMED_OUT, "after 8.0 s")
    assert wait(lambda: robot.id_of('failed(3,"timed out: after 8.0 s")') is not None, 15), robot.requests
    assert robot.id_of("done(2)") is None and robot.id_of("done(3)") is None
    # the plain actions topic still carries every action, in request order
    assert wait(lambda: len(graph.actions) == len(robot.requests), 10)
    assert graph.actions == [a for _, a in robot.requests]
    # a status nobody asked for is refused with a warning naming its id; the node goes on
    robot.answer(999, S.SUCCEEDED)
    assert wait(lambda: "id 999 is not pending" in proc.log_path.read_text(), 10)
    robot.answer(trigger(graph, robot, wait, 4), S.SUCCEEDED)
    assert wait(lambda: robot.id_of("done(4)") is not None, 15)
    assert proc.poll() is None


def test_a_robot_that_never_answers_times_the_action_out(feedback_graph, wait):
    start, graph, robot = feedback_graph
    start(action_timeout=1.0)
    trigger(graph, robot, wait, 5)
    assert wait(lambda: robot.id_of('failed(5,"no answer within 1 s")') is not None, 20), robot.requests
    assert robot.id_of("done(5)") is None


def test_a_useless_action_timeout_is_refused_naming_the_parameter(nodes, tmp_path):
    asl = tmp_path / "feedback.asl"
    asl.write_text(PROGRAM)
    proc = nodes.rosrun("mailbot_agent", "reasoner", "__name:=reasoner_bad_timeout", asl=str(asl),
                        action_feedback="true", action_timeout=-1.0)
    assert proc.wait(30) != 0
    assert "~action_timeout must be positive" in proc.log_path.read_text()
