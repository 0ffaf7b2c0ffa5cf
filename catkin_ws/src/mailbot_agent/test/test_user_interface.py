"""The user interface: progress lines from outbox contents, and the node against a real reasoner or a played outbox."""
import re
import subprocess
import threading
import time
import warnings
from pathlib import Path

import pytest
from std_msgs.msg import String

from jasonpy import parse_term
from mailbot_agent.progress import (DETAIL, MILESTONE, STEP, MissionWatch, describe, describe_message,
                                    format_line, mission_messages, shown, sim_stamp)
from mailbot_testing.toy_world import ToyWorld
from mailbot_perception.maps import load_map

REPO = Path(__file__).resolve().parents[4]
MAP = REPO / "maps" / "analogue.yaml"
STAMPED = re.compile(r"^\[\d\d:\d\d:\d\d\.\d{3}\] (.*)$")


# -- the progress-line core -------------------------------------------------------------------------

@pytest.mark.parametrize("content, level, text", [
    ("collectMail(goingToSender,post1)", STEP, "collecting mail at post1"),
    ("batteryLow(duringMission,post5)", MILESTONE, "battery low: going to dock at post5"),
    ("mailUpdate(delivered,post4)", MILESTONE, "delivered to post4"),
    ("mailUpdate(missionComplete,post1,post4)", MILESTONE, "mission complete: mail from post1 delivered to post4"),
    ("goTo(turn,post4,left)", STEP, "turning left towards post4"),
    ("goTo(watchdogOverflow,post4,21)", STEP, "no post point for 21 tries: moving on to find one (going to post4)"),
    ("batteryLow(noDockKnown)", MILESTONE, "battery low, but no dock station is known"),
    ("mailUpdate(undocked)", MILESTONE, "undocked: battery charged"),
    ("followPath(center)", DETAIL, "following the line"),
    ("goTo(default,post4,3)", DETAIL, "waiting for directions to post4 (try 3)"),
    ("mailUpdate(blocked,post4)", MILESTONE, "blocked on the way to post4: waiting for the way to clear"),
    ("mailUpdate(cliff,front)", MILESTONE, "stopped at a cliff edge (front sensor): mission abandoned, "
                                           "the robot needs a person"),
    ("mailUpdate(lifted)", MILESTONE, "lifted: everything stopped until set down"),
    ("mailUpdate(setDown)", MILESTONE, "set down: going on"),
    ("waitForWay(waiting,3)", DETAIL, "waiting for the way to clear (3 s)"),
    ("mailUpdate(failed,lineLost)", MILESTONE, "mission failed (lineLost): given up, the mail is still to deliver"),
])
def test_describe_known_contents(content, level, text):
    p = describe(parse_term(content))
    assert (p.level, p.text) == (level, text)


def test_nested_arguments_are_kept_whole():
    p = describe(parse_term("mailUpdate(delivered,room(b,[1,2]))"))
    assert p.text == "delivered to room(b,[1,2])" and p.args == ("room(b,[1,2])",)


def test_unknown_contents_are_shown_as_they_are():
    assert describe(parse_term("dance(tango,fast)")).text == "robot: dance(tango,fast)"
    assert describe(parse_term("hello")).text == "robot: hello"
    # a known plan name with too few arguments is not mistaken for its template
    assert describe(parse_term("goTo(turn)")).text == "robot: goTo(turn)"


def test_describe_message_reads_the_outbox_string():
    p = describe_message("<mid7,0,tell,BROADCAST,mailUpdate(gotMail,post1)>")
    assert p.text == "got the mail at post1" and format_line(sim_stamp(12.5), p) == "[t=   12.50s] got the mail at post1"


def test_levels():
    milestone, step, detail = (describe(parse_term(c)) for c in
                               ("mailUpdate(delivered,post4)", "goTo(arrived,post4)", "followPath(center)"))
    assert [shown(x, STEP) for x in (milestone, step, detail)] == [True, True, False]
    assert [shown(x, MILESTONE) for x in (milestone, step, detail)] == [True, False, False]
    assert shown(detail, DETAIL)


def test_mission_watch_ends_only_on_this_mission():
    w = MissionWatch("post1", "post4")
    assert not w.feed(describe(parse_term("mailUpdate(delivered,post2)")))
    assert not w.feed(describe(parse_term("mailUpdate(missionComplete,post3,post4)")))
    assert not w.delivered
    assert not w.feed(describe(parse_term("mailUpdate(delivered,post4)")))
    assert w.delivered and not w.complete
    assert w.feed(describe(parse_term("mailUpdate(missionComplete,post1,post4)")))


def test_mission_watch_ends_on_a_reported_failure_undelivered():
    w = MissionWatch("post1", "post4")
    assert not w.ended
    w.feed(describe(parse_term("mailUpdate(gotMail,post1)")))
    assert not w.ended and w.failed is None
    assert not w.feed(describe(parse_term("mailUpdate(failed,lineLost)")))
    assert w.ended and w.failed == "lineLost" and not w.delivered and not w.complete


def test_mission_messages_are_the_papers():
    assert mission_messages("post1", "post4", "post5") == (
        "<m1,user,tell,BROADCAST,dockStation(post5)>",
        "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>")


# -- the node ----------------------------------------------------------------------------------------

class Inbox:
    """The test listening on `inbox` (and optionally playing a robot's outbox in reply)."""

    def __init__(self, rospy, reply=None):
        self.got = []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.outbox = rospy.Publisher("outbox", String, queue_size=None)
        self.reply = reply or []
        self.sub = rospy.Subscriber("inbox", String, self.on_inbox)

    def on_inbox(self, msg):
        self.got.append(msg.data)
        if "achieve" in msg.data:
            for text in self.reply:
                self.outbox.publish(String(text))

    def close(self):
        self.sub.unregister()
        self.outbox.unregister()


def ui(nodes, *args, stdin=None):
    return nodes.run("rosrun", "mailbot_agent", "user_interface", *args, f"--map={MAP}", name="user_interface",
                     stdin=stdin)


def progress_lines(proc):
    return [m.group(1) for m in map(STAMPED.match, proc.log_path.read_text().splitlines()) if m]


def test_invalid_post_is_refused_before_anything_is_sent(nodes, rospy_node, wait):
    box = Inbox(rospy_node)
    try:
        proc = ui(nodes, "--sender", "post9", "--receiver", "post4", "--dock", "post5", "--wait")
        assert proc.wait(30) == 2
        log = proc.log_path.read_text()
        assert "'post9' is not a post" in log and "post1, post2, post3, post4, post5" in log
        # A process that exits early sends nothing whatever it meant to, so "nothing arrived" alone
        # proves nothing: the same listener must get a valid run's messages, and only those (the
        # refused run's, had it sent any, were on the wire before it exited and would be in front).
        good = ui(nodes, "--sender", "post1", "--receiver", "post4", "--dock", "post5")
        assert good.wait(30) == 0, good.log_path.read_text()
        assert wait(lambda: len(box.got) >= 2, 5)
        assert box.got == ["<m1,user,tell,BROADCAST,dockStation(post5)>",
                           "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"]
    finally:
        box.close()


def test_sends_the_dock_then_the_mission_and_exits_without_wait(nodes, rospy_node, wait):
    box = Inbox(rospy_node)
    try:
        proc = ui(nodes, "--sender", "post1", "--receiver", "post4", "--dock", "post5")
        assert proc.wait(30) == 0, proc.log_path.read_text()
        assert wait(lambda: len(box.got) == 2, 5)
        assert box.got == ["<m1,user,tell,BROADCAST,dockStation(post5)>",
                           "<m2,user,achieve,BROADCAST,collectAndDeliverMail(post1,post4)>"]
    finally:
        box.close()


def test_interactive_asks_again_for_a_bad_post_and_ends_when_delivered(nodes, rospy_node, wait):
    box = Inbox(rospy_node, reply=["<mid1,0,tell,BROADCAST,collectMail(goingToSender,post1)>",
                                   "<mid2,0,tell,BROADCAST,mailUpdate(delivered,post4)>",
                                   "<mid3,0,tell,BROADCAST,mailUpdate(missionComplete,post1,post4)>"])
    try:
        proc = ui(nodes, "--timeout", "30", stdin=subprocess.PIPE)
        proc.stdin.write(b"post9\npost1\npost4\n\n")  # a bad sender, then post1; receiver; the map's dock
        proc.stdin.close()
        assert proc.wait(40) == 0, proc.log_path.read_text()
        assert "'post9' is not a post of the map" in proc.log_path.read_text()
        assert box.got[0] == "<m1,user,tell,BROADCAST,dockStation(post5)>"
        assert progress_lines(proc)[-3:] == ["collecting mail at post1", "delivered to post4",
                                             "mission complete: mail from post1 delivered to post4"]
    finally:
        box.close()


def test_timeout_exits_non_zero(nodes, rospy_node, wait):
    box = Inbox(rospy_node)  # listens, but no robot ever answers
    try:
        proc = ui(nodes, "--sender", "post1", "--receiver", "post4", "--dock", "post5", "--wait", "--timeout", "3")
        assert proc.wait(30) == 1     # --timeout ignored would wait for ever
        assert "timed out after 3 s" in proc.log_path.read_text()
        assert wait(lambda: len(box.got) == 2, 5) and box.got[1].startswith("<m2,user,achieve,")
    finally:
        box.close()


def test_a_reported_failure_is_shown_and_exits_non_zero_at_once(nodes, rospy_node, wait):
    box = Inbox(rospy_node, reply=["<mid1,0,tell,BROADCAST,mailUpdate(gotMail,post1)>",
                                   "<mid2,0,tell,BROADCAST,mailUpdate(failed,lineLost)>"])
    try:
        # a --timeout long enough that ending by it would be told apart from ending on the report
        proc = ui(nodes, "--sender", "post1", "--receiver", "post4", "--dock", "post5", "--wait", "--timeout", "120")
        assert proc.wait(60) == 1, proc.log_path.read_text()
        log = proc.log_path.read_text()
        assert progress_lines(proc)[-1] == "mission failed (lineLost): given up, the mail is still to deliver"
        assert "the robot gave the mission up: lineLost" in log and "timed out" not in log
    finally:
        box.close()


def test_mission_on_a_real_reasoner_against_the_toy_world(nodes, rospy_node, wait):
    world = ToyWorld(load_map(MAP), "post1")
    lock = threading.Lock()

    def on_action(msg):
        with lock:
            world.act(msg.data)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        percepts = rospy_node.Publisher("perceptions", String, queue_size=None)
    actions = rospy_node.Subscriber("actions", String, on_action, tcp_nodelay=True)
    stop = threading.Event()

    def feed():  # the robot's perception nodes, at 100 Hz
        while not stop.is_set():
            with lock:
                text = " ".join(world.percepts())
                world.tick()
            percepts.publish(String(text))
            time.sleep(0.01)

    reasoner = nodes.rosrun("mailbot_agent", "reasoner", asl=str(REPO / "asl" / "mailbot.asl"))
    try:
        assert wait(lambda: percepts.get_num_connections() > 0 and actions.get_num_connections() > 0, 30)
        threading.Thread(target=feed, daemon=True).start()
        proc = ui(nodes, "--sender", "post1", "--receiver", "post4", "--dock", "post5", "--wait", "--timeout", "60")
        assert proc.wait(90) == 0, proc.log_path.read_text() + reasoner.log_path.read_text()
        lines = progress_lines(proc)
        for expected in ("collecting mail at post1", "got the mail at post1", "delivering mail to post4",
                         "delivered to post4"):
            assert expected in lines
        assert lines.index("collecting mail at post1") < lines.index("delivered to post4")
        assert lines[-1] == "mission complete: mail from post1 delivered to post4"
        assert world.at_post == "post4"
    finally:
        stop.set()
        actions.unregister()
        percepts.unregister()
