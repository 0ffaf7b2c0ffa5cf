"""The QR camera: frames -> the decoded post code, with the decode time (paper section 5.3).

Frames come as raw `sensor_msgs/Image` fields (`frame_from_image`, plain numpy, no cv_bridge needed)
or from a V4L2 device (`V4l2Camera`, a grabber thread that reopens a vanished device with backoff).
Decoding is zxing-cpp's (`ZxingQrDecoder`, the default: about 0.2 ms a 320x240 frame here; a code it
finds but cannot read goes to OpenCV's) or OpenCV's QRCodeDetector (`QrDecoder`, about 9 ms; it needs
the PyPI opencv build, Debian's cv2 has no QUIRC);
both read every frame the simulated camera renders (bench/bench_qr_decoders.py measures them).
"""
from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from typing import Callable, Optional, Tuple, Union

import numpy as np

from mailbot_common.backoff import Backoff  # noqa: F401 (V4l2Camera's, also named from here)

_CHANNELS = {"mono8": 1, "8UC1": 1, "bgr8": 3, "rgb8": 3, "bgra8": 4, "rgba8": 4}


class BadFrame(ValueError):
    """A frame that cannot be decoded: unexpected encoding or size. `kind` groups them for log-once."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


def frame_from_image(encoding: str, width: int, height: int, step: int, data: bytes,
                     expected_size: Optional[Tuple[int, int]] = None) -> np.ndarray:
    """A grey uint8 (height, width) array from an Image message's fields."""
    channels = _CHANNELS.get(encoding)
    if channels is None:
        raise BadFrame(f"encoding:{encoding}",
                       f"camera frame encoding '{encoding}' is not supported (mono8, bgr8, rgb8, bgra8, rgba8)")
    if expected_size and (width, height) != tuple(expected_size):
        raise BadFrame(f"size:{width}x{height}",
                       f"camera frame is {width}x{height}, expected {expected_size[0]}x{expected_size[1]}")
    if width <= 0 or height <= 0 or step < width * channels or len(data) < step * height:
        raise BadFrame(f"shape:{width}x{height}/{step}/{len(data)}",
                       f"camera frame {width}x{height} {encoding} with step {step} does not fit its "
                       f"{len(data)} bytes of data")
    buf = np.frombuffer(data, dtype=np.uint8, count=step * height).reshape(height, step)
    pixels = buf[:, :width * channels].reshape(height, width, channels)
    return to_grey(pixels, rgb=encoding.startswith("rgb"))


def to_grey(frame: np.ndarray, rgb: bool = False) -> np.ndarray:
    """Grey view of a mono, BGR(A) or RGB(A) frame (what V4L2 and the Image topic give)."""
    import cv2
    if frame.ndim == 2:
        return frame
    if frame.ndim != 3 or frame.shape[2] not in (1, 3, 4):
        raise BadFrame(f"shape:{frame.shape}", f"camera frame of shape {frame.shape} is not an image")
    if frame.shape[2] == 1:
        return frame[:, :, 0]
    code = {(3, False): cv2.COLOR_BGR2GRAY, (3, True): cv2.COLOR_RGB2GRAY,
            (4, False): cv2.COLOR_BGRA2GRAY, (4, True): cv2.COLOR_RGBA2GRAY}[(frame.shape[2], rgb)]
    return cv2.cvtColor(frame, code)


@dataclass(frozen=True)
class Decoded:
    text: Optional[str]   # None: no QR code decoded in the frame
    ms: float             # time spent detecting and decoding
    # the code's own top-left, top-right, bottom-right, bottom-left corners in the frame (pixels),
    # which say which way the code is turned (code_heading); None when not decoded
    corners: Optional[Tuple[Tuple[float, float], ...]] = None


class QrDecoder:
    """QRCodeDetector, finding the code on a downscaled copy of large frames.

    Finding the code (not reading it) is what costs on a big frame, most of all on bare floor, where
    the detector searches the whole noisy image; so frames wider than `detect_width` are searched at
    that width and the code is then read at full resolution where it was found. 0 searches at full
    size (for codes too small to find at the reduced size).
    """

    def __init__(self, detect_width: int = 400) -> None:
        import cv2
        self._cv2 = cv2
        self._detector = cv2.QRCodeDetector()
        self.detect_width = detect_width

    def decode(self, grey: np.ndarray) -> Decoded:
        start = time.perf_counter()
        try:
            text, points = self._decode(grey)
        except self._cv2.error:
            text, points = "", None  # OpenCV raises on some degenerate detections: "no code this frame"
        corners = None
        if text and points is not None:
            corners = tuple((float(u), float(v)) for u, v in np.asarray(points, dtype=float).reshape(-1, 2)[:4])
        return Decoded(text or None, (time.perf_counter() - start) * 1000.0, corners)

    def _decode(self, grey: np.ndarray):
        """(text, corners): OpenCV gives the corners in the code's own order, top-left first."""
        width = grey.shape[1]
        if not self.detect_width or width <= self.detect_width:
            return self._detector.detectAndDecode(grey)[:2]
        scale = width / self.detect_width
        small = self._cv2.resize(grey, (self.detect_width, round(grey.shape[0] / scale)),
                                 interpolation=self._cv2.INTER_AREA)
        found, points = self._detector.detect(small)
        if not found or points is None:
            return "", None
        points = (points * scale).astype(np.float32)
        text = self._detector.decode(grey, points)[0]
        # a code was found but not read from the scaled corners: worth the full-size search
        return (text, points) if text else self._detector.detectAndDecode(grey)[:2]


class ZxingQrDecoder:
    """zxing-cpp's reader, QR codes only: finds and reads a code in one pass, at any frame size.

    Not rotated or inverted tries (those are for 1D codes and light-on-dark prints, which the posts'
    sheets are not); its downscaled tries stay on, so large frames are read as well as small ones.
    """

    def __init__(self) -> None:
        import zxingcpp  # noqa: F401 (fails here, at start-up, when it is missing)
        self._had_code = False
        self._last_resort: Optional[QrDecoder] = None

    def decode(self, grey: np.ndarray) -> Decoded:
        start = time.perf_counter()
        code, unread = self._read(grey)
        scale = 1.0
        if code is None and (self._had_code or unread):
            # its local binarizer misses a sharp code in some warps, frame after frame while the robot
            # stands on the post (seen in trials). Of 2058 rendered frames of codes in view (7 posts,
            # 8 headings, +-6 cm), it missed 89; a global-histogram pass then reads all but 18, a
            # half-size one all but 16 of those (half size alone: all but 62, which left a dead
            # end's code out of view as the robot drove onto its post). Only right after a code was
            # read, or where a symbol was found (a code coming into view: read three frames late,
            # 6 cm, the robot stopped past its post, and the code left the view in the turn), so
            # that frames of bare floor (most of them) cost one pass
            code, unread_global = self._read(grey, binarizer="GlobalHistogram")
            unread = unread or unread_global
            if code is None:
                import cv2
                scale = 0.5
                code, _ = self._read(cv2.resize(grey, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA))
            if code is None and unread:
                return self._read_by_opencv(grey, start)
        self._had_code = code is not None
        ms = (time.perf_counter() - start) * 1000.0
        if code is None:
            return Decoded(None, ms)
        p = code.position
        corners = tuple((c.x / scale, c.y / scale) for c in (p.top_left, p.top_right, p.bottom_right, p.bottom_left))
        return Decoded(code.text, ms, corners)

    def _read_by_opencv(self, grey: np.ndarray, start: float) -> Decoded:
        """A code zxing found but could not read (a checksum error in every pass): OpenCV's detector
        reads it. 5 of 3000 rendered frames with a code fully in view, both maps, came to this; one
        of them lost post5 for a tick in `make demo` as the robot drove onto that dead end, its
        creeps used up, and the agent began a spiral search. About 9 ms, on those frames only."""
        if self._last_resort is None:
            self._last_resort = QrDecoder()
        found = self._last_resort.decode(grey)
        self._had_code = found.text is not None
        return Decoded(found.text, (time.perf_counter() - start) * 1000.0, found.corners)

    @staticmethod
    def _read(grey: np.ndarray, binarizer: str = "LocalAverage"):
        """(the code read or None, whether a QR symbol was found that did not read)."""
        import zxingcpp
        found = zxingcpp.read_barcodes(grey, formats=zxingcpp.BarcodeFormat.QRCode, try_rotate=False,
                                       try_invert=False, binarizer=getattr(zxingcpp.Binarizer, binarizer),
                                       return_errors=True)
        code = next((b for b in found if b.valid and b.text), None)
        return code, code is None and bool(found)


DECODERS = ("zxing", "opencv")


def make_decoder(name: str = "zxing", detect_width: int = 400):
    """A decoder by name (the sensor node's ~decoder); ValueError for an unknown one."""
    if name == "zxing":
        return ZxingQrDecoder()
    if name == "opencv":
        return QrDecoder(detect_width)
    raise ValueError(f"QR decoder must be one of {', '.join(DECODERS)}, not {name!r}")


def device_arg(device: Union[str, int]) -> Union[str, int]:
    """cv2.VideoCapture wants an int for /dev/videoN given as N, else a path (or a video file)."""
    s = str(device).strip()
    return int(s) if s.isdigit() else s


class V4l2Camera:
    """Grabs frames from a V4L2 device in a thread; a device that fails is reopened with backoff.

    `latest()` never blocks, so the caller's loop (the line perceptions) goes on while the camera
    is away.
    """

    def __init__(self, device: Union[str, int], backoff: Optional[Backoff] = None,
                 capture_factory: Optional[Callable] = None, log: Optional[logging.Logger] = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        import cv2
        self.device = device_arg(device)
        self.backoff = backoff or Backoff()
        self._factory = capture_factory or cv2.VideoCapture
        self._log = log or logging.getLogger(__name__)
        self._clock = clock
        self._lock = threading.Lock()
        self._latest: Optional[Tuple[np.ndarray, float]] = None
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self.opens = 0      # successful opens, for the log and the tests
        self.failures = 0   # failed opens and lost devices

    def start(self) -> "V4l2Camera":
        self._thread = threading.Thread(target=self._run, name="v4l2-grabber", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread:
            self._thread.join(timeout=2.0)

    def latest(self) -> Optional[Tuple[np.ndarray, float]]:
        """(frame, monotonic time grabbed) of the newest frame, or None before the first."""
        with self._lock:
            return self._latest

    def _run(self) -> None:
        cap = None
        fresh = False
        while not self._stop.is_set():
            if cap is None:
                cap = self._open()
                fresh = cap is not None
                if cap is None:
                    delay = self.backoff.next_delay()
                    self._log.warning("camera %s: cannot open; retrying in %.1f s", self.device, delay)
                    self._stop.wait(delay)
                    continue
            ok, frame = cap.read()
            if not ok or frame is None:
                self.failures += 1
                cap.release()
                cap = None
                delay = self.backoff.next_delay()
                self._log.warning("camera %s: stopped giving frames; reopening in %.1f s", self.device, delay)
                self._stop.wait(delay)
                continue
            if fresh:
                self.backoff.reset()  # only a frame proves the device is back, not a successful open
                fresh = False
            with self._lock:
                self._latest = (frame, self._clock())
        if cap is not None:
            cap.release()

    def _open(self):
        cap = self._factory(self.device)
        if cap is not None and cap.isOpened():
            self.opens += 1
            self._log.info("camera %s: opened", self.device)
            return cap
        self.failures += 1
        if cap is not None:
            cap.release()
        return None


class LogOnce:
    """Remembers which kinds of bad input were already logged, so a bad stream logs once, not at 10 Hz."""

    def __init__(self) -> None:
        self._seen = set()

    def first(self, kind: str) -> bool:
        if kind in self._seen:
            return False
        self._seen.add(kind)
        return True
