"""action_translator with ~action_feedback on a real master: every request on action_requests is answered.

When each action succeeds or fails is the core's rule (test_action_translation.py, with an injected
clock); here: the node takes requests instead of plain actions, hears the Create's charging state,
and publishes one ActionStatus per request, with the right status kind.
"""
import threading
import uuid
import warnings

import pytest


class Feedback:
    def __init__(self, rospy, ns):
        from create_driver.msg import ChargingState
        from geometry_msgs.msg import Twist
        from mailbot_agent.msg import Action, ActionStatus
        from std_msgs.msg import String
        self.Action, self.S, self.ChargingState, self.String = Action, ActionStatus, ChargingState, String
        self.answers, self.twists = {}, []
        self.lock = threading.Lock()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.requests = rospy.Publisher(f"{ns}/action_requests", Action, queue_size=None)
            self.charging = rospy.Publisher(f"{ns}/battery/charging_state", ChargingState, queue_size=None)
            self.actions = rospy.Publisher(f"{ns}/actions", String, queue_size=None)
        self.subs = [rospy.Subscriber(f"{ns}/action_status", ActionStatus, self._on_status),
                     rospy.Subscriber(f"{ns}/cmd_vel", Twist, lambda m: self.twists.append(m.linear.x))]

    def _on_status(self, m):
        with self.lock:
            assert m.id not in self.answers, f"request {m.id} answered twice"
            self.answers[m.id] = (m.status, m.reason)

    def request(self, n, action):
        self.requests.publish(self.Action(id=n, action=action))

    def connected(self):
        return (self.requests.get_num_connections() and self.charging.get_num_connections()
                and all(s.get_num_connections() for s in self.subs))

    def close(self):
        for x in self.subs + [self.requests, self.charging, self.actions]:
            x.unregister()


@pytest.fixture
def feedback(rospy_node, nodes, wait):
    ns = "/f" + uuid.uuid4().hex[:8]
    proc = nodes.rosrun("mailbot_actions", "action_translator", f"__ns:={ns}", action_feedback="true",
                        drive_time=0.3, turn_timeout=1.0, station_timeout=1.0)
    f = Feedback(rospy_node, ns)
    assert wait(lambda: f.connected() or proc.poll() is not None, 30) and proc.poll() is None
    # until the node sees our status subscriber, answers are lost: ask until one is answered
    n = iter(range(10 ** 6, 2 * 10 ** 6))
    assert wait(lambda: f.request(next(n), "setDestination(ping)") or bool(f.answers), 15, period=0.1)
    f.answers.clear()
    yield f
    f.close()


def test_every_request_is_answered_with_its_status_kind(feedback, wait):
    f, S = feedback, feedback.S
    f.request(1, "setDestination(post4)")
    f.request(2, "fly(away)")
    assert wait(lambda: {1, 2} <= set(f.answers), 15)
    assert f.answers[1] == (S.SUCCEEDED, "") and f.answers[2][0] == S.FAILED and "fly(away)" in f.answers[2][1]
    f.request(3, "drive(forward)")
    assert wait(lambda: 3 in f.answers, 15) and f.answers[3] == (S.SUCCEEDED, "")
    assert 0.2 in [round(x, 3) for x in f.twists]       # it did drive before it said so
    f.request(4, "turn(left)")                          # no line ever seen: its timeout
    assert wait(lambda: 4 in f.answers, 15)
    assert f.answers[4][0] == S.TIMED_OUT and "timed out" in f.answers[4][1]
    f.request(5, "station(dock)")                       # the Create never reports charging
    assert wait(lambda: 5 in f.answers, 15)
    assert f.answers[5][0] == S.TIMED_OUT and "did not report charging" in f.answers[5][1]
    f.request(6, "station(dock)")
    f.charging.publish(f.ChargingState(state=f.ChargingState.CHARGE_FULL))
    assert wait(lambda: 6 in f.answers, 15) and f.answers[6] == (S.SUCCEEDED, "")


def test_plain_actions_are_not_read_in_feedback_mode_so_nothing_runs_twice(feedback, wait, rospy_node):
    import rosgraph
    # the reasoner publishes each action on both topics: the translator must listen to one only
    _, subscribers, _ = rosgraph.Master(rospy_node.get_name()).getSystemState()
    subs = dict((topic, nodes) for topic, nodes in subscribers)
    ns = feedback.requests.resolved_name.rsplit("/", 1)[0]
    assert f"{ns}/action_translator" in subs[f"{ns}/action_requests"]
    assert f"{ns}/action_translator" not in subs.get(f"{ns}/actions", [])
