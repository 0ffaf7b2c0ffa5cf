"""action_translator on a real master: actions in, the Twist / Empty / String sequence out.

The timing rules (how long a drive lasts, when a turn gives up) are the core's, pinned with an
injected clock in test_action_translation.py. Here the node's wiring is checked on events: what it
sends and in which order, with real time only as causal bounds (a stop cannot come before the drive
was sent plus drive_time) and generous timeouts, so that a slow machine cannot fail a test.
"""
import itertools
import time
import uuid

import pytest

FORWARD = (0.2, 0.0)
STOPPED = (0.0, 0.0)
_pings = itertools.count()


class Recorder:
    def __init__(self, rospy, topic, msg_type, convert=lambda m: m):
        self.items = []
        self.convert = convert
        self.sub = rospy.Subscriber(topic, msg_type, lambda m: self.items.append((time.monotonic(), convert(m))),
                                    queue_size=200)

    def values(self):
        return [v for _, v in self.items]

    def close(self):
        self.sub.unregister()


def _twist(m):
    return (round(m.linear.x, 3), round(m.angular.z, 3))


class Translator:
    """The node under test and the test's end of its topics."""

    def __init__(self, rospy, proc, rec, actions, perceptions, wait):
        self.rospy, self.proc, self.rec, self.wait = rospy, proc, rec, wait
        self._actions, self._perceptions = actions, perceptions
        from std_msgs.msg import String
        self._string = String

    def act(self, text):
        self._actions.publish(self._string(text))

    def perceive(self, text):
        self._perceptions.publish(self._string(text))

    def twists(self):
        return self.rec["cmd_vel"].values()

    def destinations(self):
        return [d for d in self.rec["setDestination"].values() if not d.startswith("ping")]

    def sync_actions(self):
        """Returns once the node has handled every action sent so far.

        setDestination is answered at once, also during a turn, and actions are handled in order.
        """
        mark = f"ping{next(_pings)}"
        self.act(f"setDestination({mark})")
        assert self.wait(lambda: mark in self.rec["setDestination"].values(), 15), "setDestination never answered"

    def settled(self):
        """cmd_vel so far, once every command the node sent before a fresh drive(stop) has arrived.

        Only valid while no drive is under way (a drive(stop) is then obeyed at once): the stop it
        answers with is the last item, and anything the node sent before it has arrived.
        """
        n = len(self.rec["cmd_vel"].items)
        self.act("drive(stop)")
        assert self.wait(lambda: self.twists()[n:].count(STOPPED) >= 1, 15), "drive(stop) never answered"
        twists = self.twists()
        assert twists[-1] == STOPPED
        return twists[:-1]


@pytest.fixture
def translator(rospy_node, nodes, wait):
    from geometry_msgs.msg import Twist
    from std_msgs.msg import Empty, String
    started = []

    def start(**params):
        ns = "/t" + uuid.uuid4().hex[:8]
        params = dict(dict(drive_time=0.4, turn_timeout=1.5, rate=20.0), **params)
        proc = nodes.rosrun("mailbot_actions", "action_translator", f"__ns:={ns}", **params)
        rec = {
            "cmd_vel": Recorder(rospy_node, f"{ns}/cmd_vel", Twist, _twist),
            "dock": Recorder(rospy_node, f"{ns}/dock", Empty, lambda m: "dock"),
            "undock": Recorder(rospy_node, f"{ns}/undock", Empty, lambda m: "undock"),
            "setDestination": Recorder(rospy_node, f"{ns}/setDestination", String, lambda m: m.data),
        }
        actions = rospy_node.Publisher(f"{ns}/actions", String, queue_size=10)
        perceptions = rospy_node.Publisher(f"{ns}/perceptions", String, queue_size=10)
        assert wait(lambda: actions.get_num_connections() and perceptions.get_num_connections(), 15)
        assert wait(lambda: all(r.sub.get_num_connections() for r in rec.values()), 15)
        t = Translator(rospy_node, proc, rec, actions, perceptions, wait)
        started.append(t)

        # Until the node's publishers see our subscribers, what it sends is lost: ping until one
        # is answered. Pings are setDestination(pingN), left out of destinations(); nothing goes
        # out on cmd_vel meanwhile, so the tests see every Twist the node sends.
        def answered():
            t.act(f"setDestination(ping{next(_pings)})")
            return bool(rec["setDestination"].items)
        assert wait(answered, 15, period=0.1), "the node never answered"
        assert rec["cmd_vel"].items == []
        return t

    yield start
    for t in started:
        for r in t.rec.values():
            r.close()


def test_drive_forward_is_repeated_for_drive_time_then_stopped(translator, wait):
    t = translator(drive_time=1.0)          # not the default 0.5: the parameter must reach the core
    sent = time.monotonic()
    t.act("drive(forward)")
    t.act("drive(stop)")                    # ignored: the drive completes first
    assert wait(lambda: STOPPED in t.twists(), 15), t.twists()
    stop_received = [at for at, v in t.rec["cmd_vel"].items if v == STOPPED][0]
    assert stop_received - sent >= 1.0      # causal: no stop before drive_time has passed
    twists = t.settled()
    assert twists[-1] == STOPPED and twists.count(STOPPED) == 1     # stopped once, then nothing
    assert set(twists[:-1]) == {FORWARD} and len(twists[:-1]) >= 2   # repeated by the timer


def test_turn_runs_until_the_line_is_centred_again_ignoring_drive_actions(translator, wait):
    # a slow machine must not time the turn out; a centred line counts at any angle here (the
    # minimum angle before it does is the core's, tested without a master)
    t = translator(turn_timeout=60.0, turn_min_angle=0.0)
    t.perceive("line(center) battery(ok)")
    t.act("turn(left)")
    assert wait(lambda: t.twists().count((0.0, 0.6)) >= 3, 15), t.twists()   # turning, repeated
    for _ in range(3):
        t.act("drive(stop)")                # what the agent keeps sending while the post is in view
    t.perceive("line(lost)")                # the line leaves the centre ...
    t.act("drive(forward)")
    t.sync_actions()                        # every action above handled, during the turn
    assert STOPPED not in t.twists() and FORWARD not in t.twists(), t.twists()
    t.perceive("line(right) postPoint(post3,post4)")
    t.perceive("line(center)")              # ... and comes back: the turn is over
    # Centred: it drives on along the line to leave the post (~turn_exit_time), then stops once.
    assert wait(lambda: STOPPED in t.twists(), 15), t.twists()
    twists = t.settled()
    assert twists[-1] == STOPPED and twists.count(STOPPED) == 1
    turning = twists[:twists.index(FORWARD)]
    assert set(turning) == {(0.0, 0.6)} and len(turning) >= 3
    assert set(twists[len(turning):-1]) == {FORWARD} and len(twists) - len(turning) >= 2
    assert wait(lambda: "ignored meanwhile: drive(forward) x1, drive(stop) x3" in t.proc.log_path.read_text(), 10)


def test_turn_that_never_finds_the_line_times_out(translator, wait):
    t = translator()                        # turn_timeout 1.5 s, not the default 8 s
    t.perceive("line(lost)")
    sent = time.monotonic()
    t.act("turn(right)")
    assert wait(lambda: STOPPED in t.twists(), 15), t.twists()
    stop_received = [at for at, v in t.rec["cmd_vel"].items if v == STOPPED][0]
    assert stop_received - sent >= 1.5      # causal: the timeout cannot end it sooner
    twists = t.settled()
    assert twists[-1] == STOPPED and twists.count(STOPPED) == 1
    assert set(twists[:-1]) == {(0.0, -0.6)} and len(twists[:-1]) >= 2
    assert wait(lambda: "timed out after 1.5 s" in t.proc.log_path.read_text(), 10)


def test_station_and_set_destination(translator, wait):
    t = translator()
    t.act("station(dock)")
    t.act("setDestination(post4)")
    t.act("station(undock)")
    assert wait(lambda: t.rec["dock"].values() == ["dock"] and t.rec["undock"].values() == ["undock"]
                and t.destinations() == ["post4"], 15)
    assert t.settled() == [STOPPED]         # stopped before docking, nothing else


def test_unknown_action_stops_a_driving_robot(translator, wait):
    t = translator(drive_time=60.0)         # any stop within the test's timeouts is the refusal's
    t.act("drive(forward)")
    assert wait(lambda: FORWARD in t.twists(), 15)
    t.act("fly(up)")
    assert wait(lambda: STOPPED in t.twists(), 15), t.twists()
    twists = t.settled()
    assert twists[-1] == STOPPED and twists.count(STOPPED) == 1
    assert set(twists[:-1]) == {FORWARD}
    assert wait(lambda: "unknown action 'fly(up)'" in t.proc.log_path.read_text(), 10)
