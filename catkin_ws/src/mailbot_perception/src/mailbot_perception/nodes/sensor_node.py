"""ROS node: line sensor and QR camera together, one perceptions message per tick (paper 5.2, 5.3).

Each tick publishes ``line(X)`` and, while a post's code is in view, ``postPoint(CURRENT,PREVIOUS)``
(also alone on ``postPoint``), so the agent perceives both in the same reasoning cycle. At most one
frame is decoded per tick: the newest one, and only if it is new (a repeated frame reuses its answer).

:ROS Parameters:
    ~map (str, maps/analogue.yaml): the map; codes that mark none of its posts are ignored.
    ~rate (float, 10.0): ticks per second.
    ~line_backend (str, "topic"): "topic" (line_sensor/raw, the simulator's) or "gpio" (the Pi's pins).
    ~gpio_pins (int[3], [17, 27, 22]): BCM pins of the left, centre and right diodes.
    ~gpio_line_level (int, 0): the pin level that means "line under the diode".
    ~line_timeout (float, 0.5): s after which a raw reading is too old to report (no line literal then).
    ~line_window (int, 3): raw readings (topic backend) each diode's majority is taken over (1: unfiltered).
    ~camera (str, "topic"): "topic" (camera/image_raw), "v4l2" (~device) or "none".
    ~device (str, "0"): V4L2 device number or path (anything cv2.VideoCapture opens).
    ~width, ~height (int, 0): expected frame size; 0 accepts any size.
    ~decoder (str, "zxing"): the QR decoder, "zxing" (zxing-cpp) or "opencv" (QRCodeDetector).
    ~detect_width (int, 400): with the opencv decoder, wider frames are searched for the code at this width (then read at full
        size), which is what keeps a 640x480 frame cheap; 0 searches at full size.
    ~frame_timeout (float, 0.5): s after which a frame is too old to say a code is in view.
    ~reopen_min, ~reopen_max (float, 0.5, 8.0): backoff between attempts to reopen a lost device.
    ~resume (dict or "", ""): the post tracker's state, `{current: POST, previous: POST|unknown}`,
        written by the node whenever it changes; a respawned node goes on from it (the launch files
        set it to "" when they start, so that only a respawn resumes).
:Subscribes:
    line_sensor/raw (std_msgs/UInt8MultiArray): [left, centre, right], 0 = line under it (topic backend).
    camera/image_raw (sensor_msgs/Image): mono8, bgr8 or rgb8 frames (topic camera).
:Publishes:
    perceptions (std_msgs/String): e.g. ``line(center) postPoint(post3,post2)``.
    postPoint (std_msgs/String): ``postPoint(post3,post2)`` whenever a post is in view.
    postFacing (std_msgs/String): ``facing(post3,180)`` (degrees counter-clockwise from the map's +x,
        read from the code) just before each postPoint whose PREVIOUS is ``unknown``, for the navigator.
"""
import threading
import time

import rospy
from sensor_msgs.msg import Image
from std_msgs.msg import String, UInt8MultiArray

from mailbot_common.node_main import run_node, until_stopped
from mailbot_perception.line_sensor import GpioLineSensor, GpioUnavailable, line_literal
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.qr_camera import Backoff, V4l2Camera, frame_from_image, make_decoder
from mailbot_perception.sensor_core import SensorCore, grey_checked

_LOG = {"debug": rospy.logdebug, "info": rospy.loginfo, "warn": rospy.logwarn, "error": rospy.logerr,
        "warn_throttle": lambda msg: rospy.logwarn_throttle(5.0, msg)}


class SensorNode:
    def __init__(self) -> None:
        self.map = load_map(rospy.get_param("~map", str(default_map_path())))
        self.rate = float(rospy.get_param("~rate", 10.0))
        w, h = int(rospy.get_param("~width", 0)), int(rospy.get_param("~height", 0))
        self.expected_size = (w, h) if w and h else None
        camera = rospy.get_param("~camera", "topic")
        decoder = (make_decoder(str(rospy.get_param("~decoder", "zxing")), int(rospy.get_param("~detect_width", 400)))
                   if camera != "none" else None)
        # ROS time (simulated under /use_sim_time), so that timeouts mean what they do in lockstep
        self.core = SensorCore(self.map, decoder, float(rospy.get_param("~line_timeout", 0.5)),
                               float(rospy.get_param("~frame_timeout", 0.5)),
                               log=lambda level, msg: _LOG[level](msg),
                               line_window=int(rospy.get_param("~line_window", 3)))
        self.lock = threading.Lock()
        self.v4l2_stamp = None

        self.perceptions = rospy.Publisher("perceptions", String, queue_size=10)
        self.post_point = rospy.Publisher("postPoint", String, queue_size=10)
        self.post_facing = rospy.Publisher("postFacing", String, queue_size=10)

        backend = rospy.get_param("~line_backend", "topic")
        self.gpio = None
        if backend == "gpio":
            self.gpio = GpioLineSensor(rospy.get_param("~gpio_pins", [17, 27, 22]),
                                       int(rospy.get_param("~gpio_line_level", 0)))
        elif backend == "topic":
            rospy.Subscriber("line_sensor/raw", UInt8MultiArray, self.on_raw, queue_size=1)
        else:
            raise ValueError(f"~line_backend must be 'topic' or 'gpio', not {backend!r}")

        self.v4l2 = None
        if camera == "topic":
            rospy.Subscriber("camera/image_raw", Image, self.on_image, queue_size=1, buff_size=2 ** 22)
        elif camera == "v4l2":
            backoff = Backoff(float(rospy.get_param("~reopen_min", 0.5)), float(rospy.get_param("~reopen_max", 8.0)))
            self.v4l2 = V4l2Camera(rospy.get_param("~device", "0"), backoff, log=_RospyLog()).start()
        elif camera != "none":
            raise ValueError(f"~camera must be 'topic', 'v4l2' or 'none', not {camera!r}")
        rospy.loginfo(f"sensor_node: map '{self.map.name}', line {backend}, camera {camera}, {self.rate:g} Hz")
        # last in the constructor: rosout is latched, so a subscriber that connects late still gets this line
        self._resume()

    def _resume(self) -> None:
        state = rospy.get_param("~resume", "")
        if state in ("", None):
            self.saved = None
            return
        try:
            point = self.core.tracker.resume(state)
        except ValueError as exc:
            rospy.logwarn(f"sensor_node: ~resume not used: {exc}; starting with no post seen")
            self.saved = None
            return
        self.saved = self.core.tracker.state()
        rospy.loginfo(f"sensor_node: resumed: last post {point.current}, before it {point.previous}")

    def _save(self) -> None:
        state = self.core.tracker.state()
        if state is not None and state != self.saved:
            rospy.set_param("~resume", state)
            self.saved = state

    # -- callbacks: only store, the tick does the work --------------------------------------------
    def on_raw(self, msg: UInt8MultiArray) -> None:
        with self.lock:
            self.core.on_raw(msg.data, rospy.get_time())

    def on_image(self, msg: Image) -> None:
        size = self.expected_size
        with self.lock:
            self.core.on_frame(lambda: frame_from_image(msg.encoding, msg.width, msg.height, msg.step,
                                                        msg.data, size), rospy.get_time())

    # -- the tick ---------------------------------------------------------------------------------
    def tick(self) -> None:
        with self.lock:
            now = rospy.get_time()
            self._grab_v4l2(now)
            line = line_literal(self.gpio.read()) if self.gpio is not None else None
            out = self.core.tick(now, line)
        self._save()
        if out.facing is not None:
            self.post_facing.publish(String(out.facing))
        if out.post_point is not None:
            self.post_point.publish(String(out.post_point))
        if out.perceptions is not None:
            self.perceptions.publish(String(out.perceptions))

    def _grab_v4l2(self, now: float) -> None:
        """The grabber's newest frame into the core, once (its grab time identifies it)."""
        got = self.v4l2.latest() if self.v4l2 is not None else None
        if got is None or got[1] == self.v4l2_stamp:
            return
        self.v4l2_stamp = got[1]
        frame, size = got[0], self.expected_size
        # the grabber stamps with the monotonic clock: its age is added to ROS time's now
        age = max(0.0, time.monotonic() - got[1])
        self.core.on_frame(lambda: grey_checked(frame, size), now - age)

    def spin(self) -> None:
        rate = rospy.Rate(self.rate)
        try:
            until_stopped(self.tick, rate)
        finally:
            # zxing-cpp's objects still alive when the interpreter finalises make nanobind print
            # leak reports after the node's last log line
            self.core.decoder = None
            if self.v4l2 is not None:
                self.v4l2.stop()
            if self.gpio is not None:
                self.gpio.close()


class _RospyLog:
    """logging.Logger's warning/info as rospy's, for the camera's grabber thread."""

    @staticmethod
    def warning(fmt, *args):
        rospy.logwarn(fmt % args)

    @staticmethod
    def info(fmt, *args):
        rospy.loginfo(fmt % args)


def main() -> None:
    run_node("sensor_node", SensorNode, SensorNode.spin, refused=(MapError, GpioUnavailable, ValueError))
