"""The robot's safety chain and its signals for people, as real nodes against a virtual Create 2:
create_driver -> bumper/cliff/wheeldrop -> hazard_translator -> perceptions, and
battery/outbox -> signals -> power_led/define_song/play_song -> create_driver -> OI bytes."""
import itertools
import threading

import pytest

from create_driver.oi import Opcode
from create_driver.virtual_create import VirtualCreate

_ns = itertools.count()


class Lines:
    def __init__(self, rospy, topic):
        from std_msgs.msg import String
        self.items = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, String, self._cb, queue_size=200)

    def _cb(self, msg):
        with self._lock:
            self.items.append(msg.data)

    def snapshot(self):
        with self._lock:
            return list(self.items)


@pytest.fixture
def robot():
    vc = VirtualCreate(charge_ratio=0.5).start()
    yield vc
    vc.close()


@pytest.fixture
def chain(robot, nodes, rospy_node, wait):
    ns = f"/hz{next(_ns)}"
    driver = nodes.rosrun("create_driver", "create_driver", f"__ns:={ns}", dev=robot.port, loop_hz=20.0)
    translator = nodes.rosrun("mailbot_perception", "hazard_translator", f"__ns:={ns}")
    signals = nodes.rosrun("mailbot_actions", "signals", f"__ns:={ns}")
    perceptions = Lines(rospy_node, ns + "/perceptions")
    assert robot.wait_until(lambda r: r.frames_sent > 20, 20.0)
    return ns, driver, translator, signals, perceptions


def test_bumps_cliffs_and_lifting_become_perceptions_and_clear_with_one_empty_line(chain, robot, wait):
    ns, driver, translator, _, perceptions = chain
    assert wait(lambda: translator.log_path.exists(), 20.0)
    for make, clear, line in ((lambda: robot.set_bump(left=True, right=True), robot.set_bump, "obstacle(front)"),
                              (lambda: robot.set_cliff(left=True), robot.set_cliff, "cliff(left)"),
                              (lambda: robot.set_lifted(True), lambda: robot.set_lifted(False), "lifted")):
        make()
        assert wait(lambda: line in perceptions.snapshot(), 20.0), translator.log_path.read_text()
        clear()
        assert wait(lambda: perceptions.snapshot()[-1] == "", 10.0)
    seen = perceptions.snapshot()
    sent = robot.frames_sent
    assert robot.wait_until(lambda r: r.frames_sent > sent + 60, 10.0)     # ~0.9 s of updates, all clear
    # all clear, the translator says nothing more: one empty line per clearing, none in between
    assert perceptions.snapshot() == seen and seen.count("") == 3, seen
    assert all(seen[i - 1] != "" for i, line in enumerate(seen) if line == "" and i > 0)
    lifted = seen[seen.index("lifted") - 1:]
    assert not any("cliff" in line for line in lifted), seen      # a lift is no cliff


def test_power_led_follows_the_battery_and_songs_play_at_collect_and_deliver(chain, robot, wait, rospy_node):
    from std_msgs.msg import String
    ns = chain[0]
    # the battery at 0.5: half way from green (0) to red (255)
    assert robot.wait_until(lambda r: r.commands_with(Opcode.LEDS), 20.0)
    assert robot.commands_with(Opcode.LEDS)[-1].data[2:] == bytes([128, 255])
    robot.set_charge_ratio(0.1)
    assert robot.wait_until(lambda r: r.commands_with(Opcode.LEDS)[-1].data[2] == 230, 20.0)
    outbox = rospy_node.Publisher(ns + "/outbox", String, queue_size=10)
    assert wait(lambda: outbox.get_num_connections() > 0, 10.0)
    outbox.publish(String("<mid1,0,tell,BROADCAST,goTo(arrived,post1)>"))
    # until the driver's subscriptions to define_song/play_song are connected, a song may be lost:
    # the collect cue is repeated until one plays
    assert wait(lambda: outbox.publish(String("<mid2,0,tell,BROADCAST,mailUpdate(gotMail,post1)>"))
                or robot.wait_until(lambda r: r.commands_with(Opcode.PLAY), 0.5), 20.0)
    collect = len(robot.commands_with(Opcode.PLAY))
    outbox.publish(String("<mid3,0,tell,BROADCAST,mailUpdate(delivered,post4)>"))
    assert robot.wait_until(lambda r: r.commands_with(Opcode.PLAY)[-1].data == bytes([141, 1]), 20.0)
    plays = [c.data for c in robot.commands_with(Opcode.PLAY)]
    assert plays[:collect] == [bytes([141, 0])] * collect and plays[collect:] == [bytes([141, 1])]
    songs = robot.commands_with(Opcode.SONG)
    # each song is defined before it is played (collect's starts on C5 = 72)
    first_play = {p[1]: next(c.stamp for c in robot.commands_with(Opcode.PLAY) if c.data == p) for p in plays}
    for number, t in first_play.items():
        defined = [c for c in songs if c.data[1] == number]
        assert defined and defined[0].stamp <= t
    assert next(c for c in songs if c.data[1] == 0).data[3] == 72
