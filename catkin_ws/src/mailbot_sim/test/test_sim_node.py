"""The mailbot_sim node with a real master: /clock, line readings, decodable frames, tf, and driving it."""
import itertools
import math
import time

import cv2
import numpy as np
import pytest
import serial

_ns = itertools.count()


class Topic:
    """Keeps the last message of a topic and how many arrived."""

    def __init__(self, rospy, name, cls):
        self.msgs = []
        self.received = []    # time.monotonic() at each arrival
        self.sub = rospy.Subscriber(name, cls, self._on_msg, queue_size=50)

    def _on_msg(self, msg):
        self.received.append(time.monotonic())
        self.msgs.append(msg)

    @property
    def last(self):
        return self.msgs[-1] if self.msgs else None

    def close(self):
        self.sub.unregister()


@pytest.fixture
def sim(nodes, rospy_node, wait):
    """Start the sim node in a namespace of its own; yields (namespace, start(**params))."""
    ns = f"/simtest{next(_ns)}"
    started = []

    def start(**params):
        """Start the node; `proc.not_ticking_at` is a time.monotonic() before its first tick."""
        proc = nodes.rosrun("mailbot_sim", "mailbot_sim", f"__ns:={ns}", **params)
        proc.not_ticking_at = time.monotonic()

        def param_set():
            # the node sets the parameter just before its first tick: a poll that still finds
            # it missing started before that tick
            asked = time.monotonic()
            if rospy_node.has_param(f"{ns}/create_driver/dev"):
                return True
            proc.not_ticking_at = asked
            return proc.poll() is not None

        assert wait(param_set, 15), proc.log_path.read_text()
        assert proc.poll() is None, proc.log_path.read_text()
        started.append(proc)
        return proc

    yield ns, start


def _tf_pose(buffer, rospy):
    t = buffer.lookup_transform("map", "base_footprint", rospy.Time(0), rospy.Duration(0.5)).transform
    return t.translation.x, t.translation.y, 2 * math.atan2(t.rotation.z, t.rotation.w)


@pytest.fixture
def tf_buffer(rospy_node):
    """A buffer per test: every sim run restarts sim time at 0, which an old buffer would mix up."""
    import tf2_ros
    buf = tf2_ros.Buffer()
    listener = tf2_ros.TransformListener(buf)
    yield buf
    del listener


def test_publishes_clock_line_frames_and_tf(sim, rospy_node, wait, tf_buffer):
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Image
    from std_msgs.msg import UInt8MultiArray
    ns, start = sim
    clock = Topic(rospy_node, "/clock", Clock)
    line = Topic(rospy_node, f"{ns}/line_sensor/raw", UInt8MultiArray)
    image = Topic(rospy_node, f"{ns}/camera/image_raw", Image)
    try:
        # Slower than the wall clock, so that ignoring rate_factor (x1) or not pacing at all shows.
        proc = start(start="post2", rate_factor=0.5)
        assert wait(lambda: len(clock.msgs) > 10 and image.msgs and line.msgs, 10)
        # A tick every 0.01 s of sim time, paced so that sim time never runs ahead of
        # rate_factor x wall time since the node began ticking. A loaded machine only slows it,
        # so this bound holds however slow the machine is; a faster sim breaks it.
        assert wait(lambda: clock.received[-1] - proc.not_ticking_at > 2.0, 15)
        stamps = [m.clock.to_sec() for m in list(clock.msgs)]
        steps = [round((b - a) / 0.01, 6) for a, b in zip(stamps, stamps[1:])]
        assert all(k >= 1 and k == int(k) for k in steps), steps   # >1: a message our queue dropped
        for sim_t, wall in zip(stamps, list(clock.received)):
            assert sim_t <= 0.5 * (wall - proc.not_ticking_at) + 0.011, (sim_t, wall - proc.not_ticking_at)
        # post2 (0, 1.5): the first edge is post1-post2, so the robot faces north on a straight tape
        assert tuple(line.last.data) == (1, 0, 1)
        frame = image.last
        assert (frame.width, frame.height, frame.encoding) == (320, 240, "mono8")
        pixels = np.frombuffer(frame.data, dtype=np.uint8).reshape(240, 320)
        assert cv2.QRCodeDetector().detectAndDecode(pixels)[0] == "post2"
        assert frame.header.stamp.to_sec() > 0
        assert wait(lambda: tf_buffer.can_transform("map", "base_footprint", rospy_node.Time(0)), 5)
        x, y, yaw = _tf_pose(tf_buffer, rospy_node)
        assert (x, y, yaw) == pytest.approx((0.0, 1.5, math.pi / 2), abs=1e-6)
    finally:
        for t in (clock, line, image):
            t.close()


def test_paused_sim_says_time_zero_until_unpaused_then_runs_and_pauses_again(sim, rospy_node, wait):
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import UInt8MultiArray
    from std_srvs.srv import Empty
    ns, start = sim
    clock = Topic(rospy_node, "/clock", Clock)
    line = Topic(rospy_node, f"{ns}/line_sensor/raw", UInt8MultiArray)
    try:
        start(start="post2", rate_factor=2.0, paused="true")
        # nodes under /use_sim_time hear a clock, and it says 0: no sensor reading, no battery drawn
        assert wait(lambda: len(clock.msgs) >= 5, 10)
        assert {m.clock.to_sec() for m in list(clock.msgs)} == {0.0}
        assert not line.msgs
        rospy_node.wait_for_service(f"{ns}/mailbot_sim/unpause", 5)
        rospy_node.ServiceProxy(f"{ns}/mailbot_sim/unpause", Empty)()
        assert wait(lambda: clock.last.clock.to_sec() > 0.5 and line.msgs, 10)
        # the first step after the pause is one tick, not a burst that catches up on the wall time
        stamps = [m.clock.to_sec() for m in list(clock.msgs)]
        first = next(t for t in stamps if t > 0)
        assert first == pytest.approx(0.01, abs=1e-9)
        rospy_node.ServiceProxy(f"{ns}/mailbot_sim/pause", Empty)()
        n = len(clock.msgs)
        assert wait(lambda: len(clock.msgs) >= n + 6, 10)
        held = [m.clock.to_sec() for m in list(clock.msgs)[-4:]]
        assert len(set(held)) == 1 and held[0] > 0.5, held
    finally:
        for t in (clock, line):
            t.close()


def test_open_loop_oi_commands_on_the_pty_move_the_true_pose(sim, rospy_node, wait, tf_buffer):
    from create_driver import oi
    from sensor_msgs.msg import Image
    ns, start = sim
    image = Topic(rospy_node, f"{ns}/camera/image_raw", Image)
    try:
        start(start="post1", rate_factor=2.0)
        port = serial.Serial(rospy_node.get_param(f"{ns}/create_driver/dev"), 115200, timeout=0.1)
        try:
            port.write(oi.start() + oi.full() + oi.drive_direct(250, 250))
            # 1.5 m at 0.25 m/s = 6 s sim = 2 s wall; stop when the bar is over post2's corner
            assert wait(lambda: _tf_pose(tf_buffer, rospy_node)[1] < 1.52, 10), _tf_pose(tf_buffer, rospy_node)
            port.write(oi.drive_direct(0, 0))
        finally:
            port.close()
        x, y, _ = _tf_pose(tf_buffer, rospy_node)
        assert abs(x) < 1e-6 and 1.35 < y < 1.52
        n = len(image.msgs)
        assert wait(lambda: len(image.msgs) > n + 2, 5)
        # Driving south onto post2, its whole code is in view from y = 1.575 to 1.43 (camera model):
        # about six frames of sim time however late the stop came, and all of them if it stopped there.
        # post1's code (the robot starts on it, if our subscription was up by then), floor, post2's
        detector = cv2.QRCodeDetector()
        codes = []
        for m in list(image.msgs):
            text = detector.detectAndDecode(np.frombuffer(m.data, dtype=np.uint8).reshape(240, 320))[0]
            if text and (not codes or codes[-1] != text):
                codes.append(text)
        assert codes in (["post1", "post2"], ["post2"]), codes
    finally:
        image.close()


def test_create_driver_drives_and_docks_the_simulated_robot(sim, nodes, rospy_node, wait, tf_buffer):
    from geometry_msgs.msg import Twist
    from std_msgs.msg import Empty, Float32
    ns, start = sim
    ratio = Topic(rospy_node, f"{ns}/battery/charge_ratio", Float32)
    rospy_node.set_param("/use_sim_time", True)
    try:
        # post5 is the dock; the robot starts on it facing post3 (south), battery at 50 %
        # the driver keeps its odom -> base_footprint; the sim closes the chain with map -> odom
        sim_proc = start(start="post5", rate_factor=4.0, battery=0.5, charge_factor=200.0, tf_via_odom="true")
        dev = rospy_node.get_param(f"{ns}/create_driver/dev")
        driver = nodes.rosrun("create_driver", "create_driver", f"__ns:={ns}", dev=dev)
        # a CI run once saw no reading in 15 s, and the driver's log alone did not say why
        assert wait(lambda: ratio.msgs, 15), (driver.log_path.read_text(), sim_proc.log_path.read_text()[-3000:])
        assert ratio.last.data == pytest.approx(0.5, abs=0.01)
        cmd = rospy_node.Publisher(f"{ns}/cmd_vel", Twist, queue_size=1)
        dock = rospy_node.Publisher(f"{ns}/dock", Empty, queue_size=1, latch=True)
        assert wait(lambda: cmd.get_num_connections() > 0, 5)
        assert wait(lambda: tf_buffer.can_transform("map", "base_footprint", rospy_node.Time(0)), 5)
        x0, y0, yaw0 = _tf_pose(tf_buffer, rospy_node)
        assert (x0, y0, yaw0) == pytest.approx((1.5, 3.0, -math.pi / 2), abs=0.01)
        twist = Twist()
        twist.linear.x = 0.2

        def moved():
            cmd.publish(twist)
            return _tf_pose(tf_buffer, rospy_node)[1] < y0 - 0.1

        assert wait(moved, 10, period=0.05), _tf_pose(tf_buffer, rospy_node)
        cmd.publish(Twist())
        x, y, yaw = _tf_pose(tf_buffer, rospy_node)
        assert abs(x - x0) < 0.01 and yaw == pytest.approx(-math.pi / 2, abs=0.01)
        assert y > 3.0 - 0.3                      # still within the dock's reach
        time.sleep(0.3)
        dock.publish(Empty())
        charging = lambda: ratio.last.data > 0.5 + 0.02   # noqa: E731
        assert wait(charging, 15), (ratio.last, driver.log_path.read_text()[-2000:])
    finally:
        rospy_node.delete_param("/use_sim_time")
        ratio.close()


def test_driver_started_first_on_the_link_path_connects_when_the_sim_comes_up(
        sim, nodes, rospy_node, wait, tmp_path):
    from std_msgs.msg import Float32
    ns, start = sim
    link_dir = tmp_path / "sim"          # does not exist yet: the sim makes it
    ratio = Topic(rospy_node, f"{ns}/battery/charge_ratio", Float32)
    try:
        driver = nodes.rosrun("create_driver", "create_driver", f"__ns:={ns}", dev=str(link_dir / "create2"),
                              publish_tf="false", reconnect_max_backoff=0.5)
        # the driver is up and trying: only then does "no charge yet" say anything
        assert wait(lambda: "cannot open port" in driver.log_path.read_text(), 20), driver.log_path.read_text()
        assert not ratio.msgs
        start(start="post3", battery=0.42, link_dir=str(link_dir))
        assert rospy_node.get_param(f"{ns}/create_driver/dev") == str(link_dir / "create2")
        assert wait(lambda: ratio.msgs, 15)
        assert ratio.last.data == pytest.approx(0.42, abs=0.01)
    finally:
        ratio.close()


def test_bad_map_is_refused_with_file_and_line(nodes, rospy_node, wait, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("posts:\n  - {name: a, x: 0, y: 0}\nedges:\n  - {from: a, to: nowhere}\n")
    proc = nodes.rosrun("mailbot_sim", "mailbot_sim", "__ns:=/simbad", map=str(bad))
    assert wait(lambda: proc.poll() is not None, 15)
    assert proc.returncode != 0
    assert f"{bad}:4: edge #1: unknown post 'nowhere'" in proc.log_path.read_text()


def test_sim_fault_pulls_the_cable_and_blanks_the_camera_for_their_sim_seconds_and_refuses_a_bad_one(
        sim, rospy_node, wait, tmp_path):
    import os
    import re
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Image
    from std_msgs.msg import String
    ns, start = sim
    link = tmp_path / "sim" / "create2"
    image = Topic(rospy_node, f"{ns}/camera/image_raw", Image)
    clock = Topic(rospy_node, "/clock", Clock)
    fault = rospy_node.Publisher(f"{ns}/sim/fault", String, queue_size=10)
    try:
        proc = start(start="post2", rate_factor=2.0, link_dir=str(link.parent))
        assert wait(lambda: fault.get_num_connections() > 0 and image.msgs, 10)
        assert os.path.exists(link)
        fault.publish(String("{kind: wheel, lasts: 1}"))
        fault.publish(String("{kind: cable, lasts: 2}"))
        assert wait(lambda: not os.path.exists(link), 10), proc.log_path.read_text()
        assert wait(lambda: os.path.exists(link), 10), proc.log_path.read_text()
        # the link is back a moment before the line that says so is in the log
        assert wait(lambda: "serial cable plugged back in" in proc.log_path.read_text(), 10), proc.log_path.read_text()
        log = proc.log_path.read_text()
        assert "sim/fault refused: kind 'wheel' is not one of cable, camera" in log
        # by pattern: tf2's own warnings share the log and may come between two lines
        pulled = re.search(r"t=(\d+\.\d+) s serial cable pulled", log)
        back = re.search(r"t=(\d+\.\d+) s serial cable plugged back in", log)
        assert pulled and back, log
        pulled, back = float(pulled.group(1)), float(back.group(1))
        assert back - pulled == pytest.approx(2.0, abs=0.05)    # sim seconds, however slow the machine
        asked = clock.last.clock.to_sec()
        fault.publish(String("{kind: camera, lasts: 1.5}"))
        assert wait(lambda: "camera back" in proc.log_path.read_text(), 10), proc.log_path.read_text()
        assert wait(lambda: image.last.header.stamp.to_sec() > asked + 2.0, 10)
        stamps = [m.header.stamp.to_sec() for m in list(image.msgs) if m.header.stamp.to_sec() >= asked - 0.3]
        gaps = [b - a for a, b in zip(stamps, stamps[1:])]
        assert max(gaps) == pytest.approx(1.6, abs=0.15), (asked, stamps)   # 1.5 s without frames at 10 Hz
        assert sorted(gaps)[-2] < 0.15, gaps                    # and only that one gap
        assert proc.poll() is None
    finally:
        fault.unregister()
        image.close()
        clock.close()
