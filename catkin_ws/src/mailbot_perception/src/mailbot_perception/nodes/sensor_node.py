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
    ~camera (str, "topic"): "topic" (camera/image_raw), "v4l2" (~device) or "none".
    ~device (str, "0"): V4L2 device number or path (anything cv2.VideoCapture opens).
    ~width, ~height (int, 0): expected frame size; 0 accepts any size.
    ~detect_width (int, 400): wider frames are searched for the code at this width (then read at full
        size), which is what keeps a 640x480 frame cheap; 0 searches at full size.
    ~frame_timeout (float, 0.5): s after which a frame is too old to say a code is in view.
    ~reopen_min, ~reopen_max (float, 0.5, 8.0): backoff between attempts to reopen a lost device.
:Subscribes:
    line_sensor/raw (std_msgs/UInt8MultiArray): [left, centre, right], 0 = line under it (topic backend).
    camera/image_raw (sensor_msgs/Image): mono8, bgr8 or rgb8 frames (topic camera).
:Publishes:
    perceptions (std_msgs/String): e.g. ``line(center) postPoint(post3,post2)``.
    postPoint (std_msgs/String): ``postPoint(post3,post2)`` whenever a post is in view.
"""
import threading
import time
from typing import Optional, Tuple

import rospy
from jasonpy import wire
from sensor_msgs.msg import Image
from std_msgs.msg import String, UInt8MultiArray

from mailbot_common.node_main import run_node, until_stopped
from mailbot_perception.line_sensor import BadReading, GpioLineSensor, GpioUnavailable, line_literal, parse_reading
from mailbot_perception.maps import MapError, default_map_path, load_map
from mailbot_perception.post_tracker import PostTracker
from mailbot_perception.qr_camera import (Backoff, BadFrame, LogOnce, QrDecoder, V4l2Camera, frame_from_image,
                                          to_grey)


class SensorNode:
    def __init__(self) -> None:
        self.map = load_map(rospy.get_param("~map", str(default_map_path())))
        self.tracker = PostTracker(self.map)
        self.rate = float(rospy.get_param("~rate", 10.0))
        self.line_timeout = float(rospy.get_param("~line_timeout", 0.5))
        self.frame_timeout = float(rospy.get_param("~frame_timeout", 0.5))
        w, h = int(rospy.get_param("~width", 0)), int(rospy.get_param("~height", 0))
        self.expected_size = (w, h) if w and h else None
        self.once = LogOnce()
        self.lock = threading.Lock()
        self.raw: Optional[Tuple[Tuple[int, int, int], float]] = None
        self.image: Optional[Tuple[Image, float]] = None
        self.decoded_key: Optional[float] = None
        self.decoded_text: Optional[str] = None

        self.perceptions = rospy.Publisher("perceptions", String, queue_size=10)
        self.post_point = rospy.Publisher("postPoint", String, queue_size=10)

        backend = rospy.get_param("~line_backend", "topic")
        self.gpio = None
        if backend == "gpio":
            self.gpio = GpioLineSensor(rospy.get_param("~gpio_pins", [17, 27, 22]),
                                       int(rospy.get_param("~gpio_line_level", 0)))
        elif backend == "topic":
            rospy.Subscriber("line_sensor/raw", UInt8MultiArray, self.on_raw, queue_size=1)
        else:
            raise ValueError(f"~line_backend must be 'topic' or 'gpio', not {backend!r}")

        camera = rospy.get_param("~camera", "topic")
        self.decoder = QrDecoder(int(rospy.get_param("~detect_width", 400))) if camera != "none" else None
        self.v4l2 = None
        if camera == "topic":
            rospy.Subscriber("camera/image_raw", Image, self.on_image, queue_size=1, buff_size=2 ** 22)
        elif camera == "v4l2":
            backoff = Backoff(float(rospy.get_param("~reopen_min", 0.5)), float(rospy.get_param("~reopen_max", 8.0)))
            self.v4l2 = V4l2Camera(rospy.get_param("~device", "0"), backoff, log=_RospyLog()).start()
        elif camera != "none":
            raise ValueError(f"~camera must be 'topic', 'v4l2' or 'none', not {camera!r}")
        rospy.loginfo(f"sensor_node: map '{self.map.name}', line {backend}, camera {camera}, {self.rate:g} Hz")

    # -- callbacks: only store, the tick does the work --------------------------------------------
    def on_raw(self, msg: UInt8MultiArray) -> None:
        try:
            reading = parse_reading(msg.data)
        except BadReading as exc:
            if self.once.first(f"raw:{len(msg.data)}:{bytes(msg.data)[:3]!r}"):
                rospy.logwarn(f"line_sensor/raw: {exc}; skipped (logged once)")
            return
        with self.lock:
            self.raw = (reading, time.monotonic())

    def on_image(self, msg: Image) -> None:
        with self.lock:
            self.image = (msg, time.monotonic())

    # -- the tick ---------------------------------------------------------------------------------
    def line_now(self) -> Optional[str]:
        if self.gpio is not None:
            return line_literal(self.gpio.read())
        with self.lock:
            raw = self.raw
        if raw is None:
            return None
        reading, stamp = raw
        if time.monotonic() - stamp > self.line_timeout:
            rospy.logwarn_throttle(5.0, f"line_sensor/raw: no reading for over {self.line_timeout:g} s")
            return None
        return line_literal(reading)

    def code_now(self) -> Optional[str]:
        if self.decoder is None:
            return None
        if self.v4l2 is not None:
            got = self.v4l2.latest()
        else:
            with self.lock:
                got = self.image
        if got is None or time.monotonic() - got[1] > self.frame_timeout:
            return None
        if got[1] != self.decoded_key:  # the arrival time identifies the frame
            self.decoded_key = got[1]
            self.decoded_text = self._decode(got[0])
        return self.decoded_text

    def _decode(self, frame) -> Optional[str]:
        try:
            if isinstance(frame, Image):
                grey = frame_from_image(frame.encoding, frame.width, frame.height, frame.step, frame.data,
                                        self.expected_size)
            else:
                grey = to_grey(frame)
                size = (grey.shape[1], grey.shape[0])
                if self.expected_size and size != self.expected_size:
                    raise BadFrame(f"size:{size}", f"camera frame is {size[0]}x{size[1]}, expected "
                                                   f"{self.expected_size[0]}x{self.expected_size[1]}")
        except BadFrame as exc:
            if self.once.first(exc.kind):
                rospy.logwarn(f"camera: {exc}; such frames are skipped (logged once)")
            return None
        decoded = self.decoder.decode(grey)
        rospy.logdebug(f"qr decode {decoded.ms:.1f} ms: {decoded.text!r}")
        return decoded.text

    def tick(self) -> None:
        literals = []
        line = self.line_now()
        if line:
            literals.append(line)
        code = self.code_now()
        if code is not None:
            point = self.tracker.see(code)
            if point is None:
                if self.once.first(f"qr:{code}"):
                    rospy.loginfo(f"QR code {code!r} marks no post of map '{self.map.name}'; ignored")
            else:
                try:
                    text = point.literal
                except wire.WireError as exc:   # a map whose post names the agent cannot read
                    if self.once.first(f"post:{point}"):
                        rospy.logerr(f"postPoint not sent: {exc} (logged once)")
                else:
                    literals.append(text)
                    self.post_point.publish(String(text))
        if literals:
            self.perceptions.publish(String(wire.line(literals)))

    def spin(self) -> None:
        rate = rospy.Rate(self.rate)
        try:
            until_stopped(self.tick, rate)
        finally:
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
