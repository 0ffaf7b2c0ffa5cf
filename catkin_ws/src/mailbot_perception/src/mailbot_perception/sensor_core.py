"""The sensor node's tick without ROS: the newest line reading and camera frame -> one perceptions message.

Each tick says ``line(X)`` (from a reading younger than `line_timeout`) and, while a post's code is in
view (a frame younger than `frame_timeout`), ``postPoint(CURRENT,PREVIOUS)``, so the agent perceives
both in the same reasoning cycle. While the post is the first one seen (PREVIOUS `unknown`), the tick
also says which way the robot faces on it, ``facing(CURRENT,DEG)`` (from the code's corners,
`code_heading`), for the navigator alone: the agent's perceptions are the paper's. The line is each diode's majority over its last `line_window` raw
readings (flicker is per sample). At most one frame is decoded per tick: the newest one, and only if
it is new (a repeated frame reuses its answer). Frames are handed in as a function that gives the
grey image, so a frame that is never decoded (replaced before the tick) is never converted.

The node (nodes/sensor_node.py) and the lockstep trial runner (mailbot_sim.lockstep) both call it,
with their own clock: ROS time in the node, the simulated clock in lockstep.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from jasonpy import wire

from .code_heading import facing_literal, robot_yaw
from .line_sensor import BadReading, MajorityFilter, Reading, line_literal, parse_reading
from .maps import Map
from .post_tracker import UNKNOWN, PostTracker
from .qr_camera import BadFrame, LogOnce, to_grey

Log = Callable[[str, str], None]   # (level: debug/info/warn/error, message)
GreyFrame = Callable[[], np.ndarray]


def _no_log(level: str, message: str) -> None:
    pass


@dataclass(frozen=True)
class SensorTick:
    perceptions: Optional[str] = None   # the perceptions message, None when there is nothing to say
    post_point: Optional[str] = None    # the postPoint message, when a post is in view
    facing: Optional[str] = None        # facing(CURRENT,DEG) with a post point whose PREVIOUS is unknown


class SensorCore:
    def __init__(self, map_: Map, decoder=None, line_timeout: float = 0.5, frame_timeout: float = 0.5,
                 log: Log = _no_log, line_window: int = 3) -> None:
        self.map = map_
        self.tracker = PostTracker(map_)
        self.decoder = decoder            # QrDecoder-like (decode(grey) -> .text, .ms), None: no camera
        self.line_timeout = line_timeout
        self.frame_timeout = frame_timeout
        self.log = log
        self.once = LogOnce()
        self.raw: Optional[Reading] = None   # the filtered reading (each diode's majority of the last few)
        self.line_filter = MajorityFilter(line_window)
        self.raw_time = 0.0
        self.frame: Optional[GreyFrame] = None
        self.frame_time = 0.0
        self.frame_seq = 0                # identifies a frame: two may arrive at one ROS time
        self.decoded_seq = -1
        self.decoded_text: Optional[str] = None
        self.decoded_corners = None       # the decoded code's corners in its frame
        self.camera_silent = False        # frames stopped coming: said once, and again when they are back

    # -- inputs: only stored, the tick does the work ----------------------------------------------
    def on_raw(self, values, now: float) -> None:
        """A raw reading (e.g. UInt8MultiArray.data); a bad one is logged once per kind and skipped."""
        try:
            reading = parse_reading(values)
        except BadReading as exc:
            if self.once.first(f"raw:{len(values)}:{bytes(values)[:3]!r}"):
                self.log("warn", f"line_sensor/raw: {exc}; skipped (logged once)")
            return
        if self.raw is not None and now - self.raw_time > self.line_timeout:
            self.line_filter.clear()   # readings from before a gap say nothing of the line now
        self.raw, self.raw_time = self.line_filter.add(reading), now

    def on_frame(self, grey: GreyFrame, now: float) -> None:
        if self.camera_silent:
            self.camera_silent = False
            self.log("info", f"camera: frames again after {now - self.frame_time:.1f} s without")
        self.frame, self.frame_time = grey, now
        self.frame_seq += 1

    # -- the tick ---------------------------------------------------------------------------------
    def line_now(self, now: float) -> Optional[str]:
        if self.raw is None:
            return None
        if now - self.raw_time > self.line_timeout:
            self.log("warn_throttle", f"line_sensor/raw: no reading for over {self.line_timeout:g} s")
            return None
        return line_literal(self.raw)

    def code_now(self, now: float) -> Optional[str]:
        if self.decoder is None or self.frame is None:
            return None
        if now - self.frame_time > self.frame_timeout:
            if not self.camera_silent:
                self.camera_silent = True
                self.log("warn", f"camera: no frame for over {self.frame_timeout:g} s; no post points until it is back")
            return None
        if self.frame_seq != self.decoded_seq:
            self.decoded_seq = self.frame_seq
            self.decoded_text, self.decoded_corners = self._decode(self.frame)
        return self.decoded_text

    def _decode(self, grey: GreyFrame):
        """(text, corners) of the frame's code, (None, None) for none."""
        try:
            image = grey()
        except BadFrame as exc:
            if self.once.first(exc.kind):
                self.log("warn", f"camera: {exc}; such frames are skipped (logged once)")
            return None, None
        decoded = self.decoder.decode(image)
        self.log("debug", f"qr decode {decoded.ms:.1f} ms: {decoded.text!r}")
        return decoded.text, getattr(decoded, "corners", None)

    def tick(self, now: float, line: Optional[str] = None) -> SensorTick:
        """This tick's messages; `line` is a literal read elsewhere (GPIO) instead of the stored raw."""
        literals = []
        line = line if line is not None else self.line_now(now)
        if line:
            literals.append(line)
        post_point = self._post_point(self.code_now(now))
        if post_point is not None:
            literals.append(post_point)
        return SensorTick(wire.line(literals) if literals else None, post_point, self._facing(post_point))

    def _facing(self, post_point: Optional[str]) -> Optional[str]:
        tracker = self.tracker
        if post_point is None or tracker.previous != UNKNOWN or not self.decoded_corners:
            return None
        try:
            return facing_literal(tracker.current, robot_yaw(self.decoded_corners))
        except wire.WireError:
            return None

    def _post_point(self, code: Optional[str]) -> Optional[str]:
        if code is None:
            return None
        point = self.tracker.see(code)
        if point is None:
            if self.once.first(f"qr:{code}"):
                self.log("info", f"QR code {code!r} marks no post of map '{self.map.name}'; ignored")
            return None
        try:
            return point.literal
        except wire.WireError as exc:   # a map whose post names the agent cannot read
            if self.once.first(f"post:{point}"):
                self.log("error", f"postPoint not sent: {exc} (logged once)")
            return None


def grey_checked(frame: np.ndarray, expected_size) -> np.ndarray:
    """A V4L2 frame as grey, refused (BadFrame) when it is not the expected (width, height)."""
    grey = to_grey(frame)
    size = (grey.shape[1], grey.shape[0])
    if expected_size and size != tuple(expected_size):
        raise BadFrame(f"size:{size}", f"camera frame is {size[0]}x{size[1]}, expected "
                                       f"{expected_size[0]}x{expected_size[1]}")
    return grey
