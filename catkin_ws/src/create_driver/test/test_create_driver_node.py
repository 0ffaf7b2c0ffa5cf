"""The real create_driver node (rosrun, real master) against a virtual Create 2 on a pty."""
import itertools
import math
import threading

import pytest

from create_driver import oi
from create_driver.oi import OIMode, Opcode
from create_driver.virtual_create import VirtualCreate

_ns = itertools.count()


class Topic:
    """Collects every message of one topic."""

    def __init__(self, rospy, name, msg_type):
        self.msgs = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(name, msg_type, self._cb, queue_size=100)

    def _cb(self, msg):
        with self._lock:
            self.msgs.append(msg)

    @property
    def last(self):
        with self._lock:
            return self.msgs[-1] if self.msgs else None

    def count(self):
        with self._lock:
            return len(self.msgs)


def diag_values(msg):
    return {kv.key: kv.value for kv in msg.status[0].values}


@pytest.fixture
def robot():
    vc = VirtualCreate(charge_ratio=0.7).start()
    yield vc
    vc.close()


@pytest.fixture
def driver(robot, nodes, rospy_node, wait):
    """A driver node in a namespace of its own, and its topics."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from std_msgs.msg import Empty, Float32

    from create_driver.msg import ChargingState, Mode
    rospy = rospy_node
    ns = f"/cd{next(_ns)}"
    proc = nodes.rosrun("create_driver", "create_driver", f"__ns:={ns}", dev=robot.port,
                        diagnostics_hz=10.0, stream_timeout=0.5, reconnect_max_backoff=0.4,
                        loop_hz=20.0, undock_distance=0.08, undock_speed=0.2, undock_turn=0.8,
                        undock_turn_speed=2.0)

    class D:
        pass
    d = D()
    d.proc, d.ns = proc, ns
    d.odom = Topic(rospy, ns + "/odom", Odometry)
    d.ratio = Topic(rospy, ns + "/battery/charge_ratio", Float32)
    d.charge = Topic(rospy, ns + "/battery/charge", Float32)
    d.capacity = Topic(rospy, ns + "/battery/capacity", Float32)
    d.current = Topic(rospy, ns + "/battery/current", Float32)
    d.charging = Topic(rospy, ns + "/battery/charging_state", ChargingState)
    d.mode = Topic(rospy, ns + "/mode", Mode)
    d.diag = Topic(rospy, ns + "/diagnostics", DiagnosticArray)
    d.cmd_vel = rospy.Publisher(ns + "/cmd_vel", Twist, queue_size=10)
    d.dock = rospy.Publisher(ns + "/dock", Empty, queue_size=1)
    d.undock = rospy.Publisher(ns + "/undock", Empty, queue_size=1)
    d.Twist, d.Empty = Twist, Empty
    # every topic a test reads `.last` of has had a message (subscribers connect one by one)
    assert wait(lambda: d.odom.count() > 3 and d.diag.count() > 0 and d.mode.count() > 0
                and d.charging.count() > 0 and d.ratio.count() > 0, 20.0), \
        f"driver never published; log: {proc.log_path.read_text()[-2000:]}"
    assert wait(lambda: all(p.get_num_connections() > 0 for p in (d.cmd_vel, d.dock, d.undock)), 10.0)
    return d


def test_startup_opcodes_and_mode(driver, robot):
    assert [c.data for c in robot.commands[:3]] == [oi.start(), oi.full(), oi.stream(robot.stream_ids)]
    assert driver.mode.last.mode == OIMode.FULL == robot.mode


def test_cmd_vel_gives_drive_direct_bytes_then_odom(driver, robot, wait, rospy_node):
    mark = len(robot.commands)
    twist = driver.Twist()
    twist.linear.x = 0.2
    for _ in range(10):                       # 1 s of cmd_vel at 10 Hz
        driver.cmd_vel.publish(twist)
        rospy_node.sleep(0.1)
    assert robot.wait_until(lambda r: r.commands_with(Opcode.DRIVE_DIRECT, mark), 10.0)
    drives = [c.data for c in robot.commands_with(Opcode.DRIVE_DIRECT, mark)]
    assert drives[0] == bytes([145, 0, 200, 0, 200])
    # no new cmd_vel: the latch stops the wheels (when exactly is the core's rule, tested on its clock)
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (0, 0), 10.0)
    assert wait(lambda: abs(driver.odom.last.pose.pose.position.x - robot.pose.x) < 0.01, 10.0)
    assert robot.pose.x > 0.03                                 # at 0.2 m/s for at least the latch time
    assert abs(driver.odom.last.pose.pose.position.y) < 1e-3

    mark = len(robot.commands)
    twist = driver.Twist()
    twist.angular.z = 1.0
    driver.cmd_vel.publish(twist)
    assert robot.wait_until(lambda r: len(r.commands_with(Opcode.DRIVE_DIRECT, mark)) > 0, 10.0)
    # right wheel first: +117.5 mm/s rounds to 118, left -118
    assert robot.commands_with(Opcode.DRIVE_DIRECT, mark)[0].data == bytes([145, 0, 118, 255, 138])
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (0, 0), 10.0)
    q = driver.odom.last.pose.pose.orientation
    assert wait(lambda: abs(2 * math.atan2(driver.odom.last.pose.pose.orientation.z,
                                           driver.odom.last.pose.pose.orientation.w)
                            - robot.pose.theta) < 0.02, 10.0), q


def test_dock_and_undock_opcodes_and_modes(driver, robot, wait):
    from create_driver.msg import ChargingState
    mark = len(robot.commands)
    driver.dock.publish(driver.Empty())
    assert robot.wait_until(lambda r: r.commands_with(Opcode.SEEK_DOCK, mark), 10.0)
    assert wait(lambda: driver.mode.last.mode == OIMode.PASSIVE, 10.0)
    assert wait(lambda: driver.charging.last.state == ChargingState.CHARGE_FULL, 10.0)
    assert robot.docked
    mark = len(robot.commands)
    driver.undock.publish(driver.Empty())
    assert wait(lambda: driver.mode.last.mode == OIMode.FULL, 10.0)
    assert robot.wait_until(lambda r: not r.docked, 10.0)
    after = [c.data for c in robot.commands[mark:]]
    assert after[0] == oi.full() and after[1] == oi.drive_direct(-200, -200)
    assert wait(lambda: driver.charging.last.state == ChargingState.CHARGE_NONE, 10.0)
    assert robot.wait_until(lambda r: r.commands[-1].data == oi.drive_direct(0, 0), 10.0)
    assert robot.pose.x < -0.07 and robot.pose.theta > 0.7


def test_bumper_and_tf_follow_the_virtual_robot(driver, robot, wait, rospy_node):
    import tf2_ros

    from create_driver.msg import Bumper
    bumper = Topic(rospy_node, driver.ns + "/bumper", Bumper)
    assert wait(lambda: bumper.last is not None and not bumper.last.is_left_pressed, 10.0)
    robot.set_bump(left=True)
    robot.light_bumper = 0b000100                  # center left
    assert wait(lambda: bumper.last.is_left_pressed and not bumper.last.is_right_pressed
                and bumper.last.is_light_center_left and not bumper.last.is_light_left, 10.0)
    buf = tf2_ros.Buffer()
    listener = tf2_ros.TransformListener(buf)      # noqa: F841 - must stay referenced (P12)
    t = buf.lookup_transform("odom", "base_footprint", rospy_node.Time(0), rospy_node.Duration(3.0))
    assert t.transform.rotation.w == pytest.approx(1.0, abs=1e-6)


def test_battery_topics_follow_the_virtual_battery(driver, robot, wait):
    assert wait(lambda: abs(driver.ratio.last.data - robot.charge_ratio) < 0.01, 10.0)
    robot.set_charge_ratio(0.31)
    assert wait(lambda: abs(driver.ratio.last.data - 0.31) < 0.002, 10.0)
    assert driver.capacity.last.data == pytest.approx(2.696, abs=1e-4)
    # the charge comes on a topic of its own, a moment after the ratio of the same reading
    assert wait(lambda: abs(driver.charge.last.data - 0.31 * 2.696) < 0.002, 10.0)
    assert driver.current.last.data < 0          # draining, not docked


def test_noise_checksum_burst_stall_and_pulled_link_are_survived(driver, robot, wait):
    count_ok = lambda: int(diag_values(driver.diag.last)["frames received"])  # noqa: E731
    robot.inject_noise(400)
    robot.corrupt_frames(20)
    assert wait(lambda: int(diag_values(driver.diag.last)["checksum errors"])
                + int(diag_values(driver.diag.last)["malformed frames"]) >= 20, 10.0)
    assert int(diag_values(driver.diag.last)["dropped bytes"]) >= 300
    n = count_ok()
    assert wait(lambda: count_ok() > n + 20, 10.0)

    robot.stall_stream()
    assert wait(lambda: int(diag_values(driver.diag.last)["stream re-requests"]) >= 1, 10.0)
    n = count_ok()
    assert wait(lambda: count_ok() > n + 20, 10.0)

    robot.pull_link()
    assert wait(lambda: diag_values(driver.diag.last)["connected"] == "False", 10.0)
    assert driver.diag.last.status[0].level == 2     # ERROR
    # it goes on trying to reopen the port that is not there
    assert wait(lambda: "cannot open port" in diag_values(driver.diag.last)["last error"], 10.0), \
        diag_values(driver.diag.last)
    assert driver.proc.poll() is None, "the node ended when the port vanished"
    robot.restore_link()
    assert wait(lambda: diag_values(driver.diag.last)["connected"] == "True", 10.0)
    n = count_ok()
    assert wait(lambda: count_ok() > n + 20 and driver.diag.last.status[0].level == 0, 10.0)
    assert diag_values(driver.diag.last)["connects"] == "2"
    # and it drives again
    twist = driver.Twist()
    twist.linear.x = 0.1
    driver.cmd_vel.publish(twist)
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (100, 100), 10.0)


def test_virtual_create_entry_publishes_its_port_and_takes_fault_commands(nodes, rospy_node, wait):
    import subprocess

    import serial
    proc = nodes.run("rosrun", "create_driver", "virtual_create", "--charge", "0.5",
                     "--param", "/vc_entry_test/port", stdin=subprocess.PIPE)
    assert wait(lambda: rospy_node.has_param("/vc_entry_test/port"), 10.0), proc.log_path.read_text()
    port = serial.Serial(rospy_node.get_param("/vc_entry_test/port"), 115200, timeout=0.05)
    try:
        port.write(oi.start() + oi.stream([25, 26]))
        dec = oi.StreamDecoder([25, 26])
        frames = []
        assert wait(lambda: frames.extend(dec.feed(port.read(64))) or len(frames) > 3, 10.0)
        assert abs(frames[-1][25] - 1348) <= 1
        proc.stdin.write(b"charge 0.25\nstatus\n")
        proc.stdin.flush()
        assert wait(lambda: frames.extend(dec.feed(port.read(64))) or abs(frames[-1][25] - 674) <= 1, 10.0)
        assert wait(lambda: "charge=0.250" in proc.log_path.read_text(), 10.0)
    finally:
        port.close()


def diag_status(msg, name):
    return next(s for s in msg.status if s.name == name)


def test_cliff_stops_cmd_vel_and_shows_in_topics_and_diagnostics(driver, robot, wait, rospy_node):
    from std_msgs.msg import Empty

    from create_driver.msg import Cliff
    cliff = Topic(rospy_node, driver.ns + "/cliff", Cliff)
    wheeldrop = Topic(rospy_node, driver.ns + "/wheeldrop", Empty)
    assert wait(lambda: cliff.last is not None and not cliff.last.is_cliff_front_right, 10.0)
    robot.set_cliff(front_right=True)
    assert wait(lambda: cliff.last.is_cliff_front_right and not cliff.last.is_cliff_left, 10.0)
    mark = len(robot.commands)
    twist = driver.Twist()
    twist.linear.x = 0.2
    for _ in range(5):
        driver.cmd_vel.publish(twist)
        rospy_node.sleep(0.05)
    assert robot.wait_until(lambda r: len(r.commands_with(Opcode.DRIVE_DIRECT, mark)) >= 3, 10.0)
    assert all(c.data == oi.drive_direct(0, 0) for c in robot.commands_with(Opcode.DRIVE_DIRECT, mark))
    safety = lambda: diag_status(driver.diag.last, "create_driver: safety stop")  # noqa: E731
    values = lambda: {kv.key: kv.value for kv in safety().values}  # noqa: E731
    # every cmd_vel that reached the robot was one blocked (the subscriber may coalesce some)
    assert wait(lambda: safety().level == 1 and "cliff_front_right" in safety().message
                and int(values()["forward commands blocked"])
                == len(robot.commands_with(Opcode.DRIVE_DIRECT, mark)), 10.0)
    assert values()["cliff_front_right events"] == "1"
    values = values()
    assert values["cliff_left events"] == "0" and wheeldrop.count() == 0
    robot.set_lifted(True)
    assert wait(lambda: wheeldrop.count() > 0 and all((cliff.last.is_cliff_left, cliff.last.is_cliff_right)), 10.0)
    robot.set_lifted(False)
    assert wait(lambda: safety().level == 0 and safety().message == "clear", 10.0)
    driver.cmd_vel.publish(twist)
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (200, 200), 10.0)


def test_leds_ascii_and_songs_reach_the_robot_as_oi_bytes(driver, robot, wait, rospy_node):
    from std_msgs.msg import Bool, UInt8MultiArray

    from create_driver.msg import DefineSong, PlaySong
    ns = driver.ns
    pubs = {name: rospy_node.Publisher(f"{ns}/{name}", t, queue_size=5) for name, t in (
        ("power_led", UInt8MultiArray), ("dock_led", Bool), ("set_ascii", UInt8MultiArray),
        ("define_song", DefineSong), ("play_song", PlaySong))}
    assert wait(lambda: all(p.get_num_connections() > 0 for p in pubs.values()), 10.0)
    pubs["power_led"].publish(UInt8MultiArray(data=[255, 128]))
    assert robot.wait_until(lambda r: r.commands_with(Opcode.LEDS), 10.0)
    pubs["dock_led"].publish(Bool(True))
    assert robot.wait_until(lambda r: len(r.commands_with(Opcode.LEDS)) == 2, 10.0)
    assert [c.data for c in robot.commands_with(Opcode.LEDS)] == [bytes([139, 0, 255, 128]), bytes([139, 4, 255, 128])]
    pubs["set_ascii"].publish(UInt8MultiArray(data=list(b"MAIL")))
    assert robot.wait_until(lambda r: r.commands_with(Opcode.DIGIT_LEDS_ASCII), 10.0)
    assert robot.commands_with(Opcode.DIGIT_LEDS_ASCII)[0].data == bytes([164]) + b"MAIL"
    pubs["define_song"].publish(DefineSong(song=1, length=2, notes=[72, 76], durations=[0.25, 0.5]))
    pubs["play_song"].publish(PlaySong(song=1))
    assert robot.wait_until(lambda r: r.commands_with(Opcode.PLAY), 10.0)
    assert robot.commands_with(Opcode.SONG)[0].data == bytes([140, 1, 2, 72, 16, 76, 32])
    assert robot.commands_with(Opcode.PLAY)[0].data == bytes([141, 1])


def test_bad_led_and_song_requests_are_refused_with_a_reason_and_the_node_goes_on(driver, robot, wait, rospy_node):
    from std_msgs.msg import UInt8MultiArray

    from create_driver.msg import DefineSong
    power = rospy_node.Publisher(driver.ns + "/power_led", UInt8MultiArray, queue_size=5)
    song = rospy_node.Publisher(driver.ns + "/define_song", DefineSong, queue_size=5)
    ascii_ = rospy_node.Publisher(driver.ns + "/set_ascii", UInt8MultiArray, queue_size=5)
    assert wait(lambda: power.get_num_connections() and song.get_num_connections()
                and ascii_.get_num_connections(), 10.0)
    power.publish(UInt8MultiArray(data=[]))
    song.publish(DefineSong(song=9, length=1, notes=[60], durations=[0.5]))
    song.publish(DefineSong(song=0, length=3, notes=[60], durations=[0.5]))
    ascii_.publish(UInt8MultiArray(data=[7]))
    log = driver.proc.log_path
    assert wait(lambda: all(s in log.read_text() for s in (
        "power_led takes [colour] or [colour, intensity], not []", "define_song 9 refused: song number 9",
        "define_song 0 refused: length 3 but 1 notes", "set_ascii [7] refused: character 7")), 10.0), \
        log.read_text()[-2000:]
    assert not robot.commands_with(Opcode.LEDS) and not robot.commands_with(Opcode.SONG)
    assert driver.proc.poll() is None
    twist = driver.Twist()
    twist.linear.x = 0.1
    driver.cmd_vel.publish(twist)
    assert robot.wait_until(lambda r: r.requested_wheel_speeds == (100, 100), 10.0)


def test_undock_result_says_done_and_battery_drops_are_in_diagnostics(driver, robot, wait, rospy_node):
    from std_msgs.msg import String
    result = Topic(rospy_node, driver.ns + "/undock_result", String)
    driver.dock.publish(driver.Empty())
    assert robot.wait_until(lambda r: r.docked, 10.0)
    driver.undock.publish(driver.Empty())
    assert wait(lambda: result.last is not None and result.last.data == "done", 15.0)
    assert wait(lambda: diag_values(driver.diag.last)["undocks completed"] == "1", 10.0)

    ratio = driver.ratio.last.data
    robot.battery_override = (5000, 2696)
    battery = lambda: diag_status(driver.diag.last, "create_driver: battery readings")  # noqa: E731
    assert wait(lambda: int({kv.key: kv.value for kv in battery().values}["readings dropped"]) > 5, 10.0)
    n = driver.ratio.count()
    assert wait(lambda: driver.ratio.count() > n + 5, 10.0)
    assert all(abs(m.data - ratio) < 0.01 for m in driver.ratio.msgs[n:])
    assert "above capacity" in {kv.key: kv.value for kv in battery().values}["last dropped"]


def test_hung_oi_is_reinitialised_and_counted_in_diagnostics(driver, robot, wait):
    count_ok = lambda: int(diag_values(driver.diag.last)["frames received"])  # noqa: E731
    assert diag_values(driver.diag.last)["OI re-inits"] == "0"
    robot.hang_oi()
    assert wait(lambda: diag_values(driver.diag.last)["OI re-inits"] == "1", 10.0), diag_values(driver.diag.last)
    n = count_ok()
    assert wait(lambda: count_ok() > n + 20, 10.0)
    values = diag_values(driver.diag.last)
    assert int(values["stream re-requests"]) >= 1 and values["port reopens"] == "0" and values["connects"] == "1"
    assert driver.mode.last.mode == OIMode.FULL


@pytest.mark.parametrize("param, value, message", [
    ("light_bumper_stop_mask", 99, "~light_bumper_stop_mask must be an integer 0..63"),
    ("brc_gpio", "/nonexistent/gpio23/value", "~brc_gpio: /nonexistent/gpio23/value is not a file; export the pin first"),
])
def test_a_bad_safety_parameter_is_one_fatal_line(nodes, wait, robot, param, value, message):
    proc = nodes.rosrun("create_driver", "create_driver", f"__ns:=/cdbad{next(_ns)}", dev=robot.port,
                        **{param: value})
    assert proc.wait(timeout=60) == 1
    log = proc.log_path.read_text()
    assert message in log and "Traceback" not in log, log[-2000:]
