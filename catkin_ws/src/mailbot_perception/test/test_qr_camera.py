"""The QR camera path on real images: segno codes drawn at a realistic size and angle, then decoded."""
import logging
import time

import cv2
import numpy as np
import pytest

from mailbot_common.polling import wait_for
from mailbot_perception.qr_camera import (Backoff, BadFrame, LogOnce, QrDecoder, V4l2Camera, device_arg,
                                          frame_from_image, to_grey)
from mailbot_testing.qr_scene import draw_qr_frame


@pytest.fixture(scope="module")
def decoder():
    return QrDecoder()


@pytest.mark.parametrize("kw", [
    dict(width=320, height=240, size=110, rotation_deg=15, tilt=0.2),
    dict(width=320, height=240, size=100, rotation_deg=-35, tilt=0.3, centre=(110, 140)),
    dict(width=640, height=480, size=180, rotation_deg=40, tilt=0.35, centre=(400, 200)),
    dict(width=640, height=480, size=140, rotation_deg=5, tilt=0.1),
])
def test_codes_seen_at_an_angle_decode_to_their_text(decoder, kw):
    for text in ("post3", "t24", "mailroom"):
        d = decoder.decode(draw_qr_frame(text, seed=sum(map(ord, text)), **kw))
        assert d.text == text
        assert d.ms > 0


def test_bare_floor_decodes_to_nothing(decoder):
    assert decoder.decode(draw_qr_frame(None)).text is None


def test_image_fields_convert_for_every_accepted_encoding(decoder):
    grey = draw_qr_frame("post2")
    h, w = grey.shape
    bgr = cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR)
    rgb = bgr[:, :, ::-1].copy()
    padded = np.pad(grey, ((0, 0), (0, 16)))  # a step wider than the row, as some drivers send
    for enc, img, step in (("mono8", grey, w), ("bgr8", bgr, 3 * w), ("rgb8", rgb, 3 * w), ("mono8", padded, w + 16)):
        frame = frame_from_image(enc, w, h, step, img.tobytes())
        assert frame.shape == (h, w)
        assert decoder.decode(frame).text == "post2"


@pytest.mark.parametrize("args, kind", [
    (("yuv422", 320, 240, 640, bytes(640 * 240)), "encoding:yuv422"),
    (("mono8", 320, 240, 320, bytes(100)), "shape:"),
    (("mono8", 160, 120, 160, bytes(160 * 120), (320, 240)), "size:160x120"),
])
def test_bad_frames_are_refused_with_a_kind_for_logging_once(args, kind):
    with pytest.raises(BadFrame) as exc:
        frame_from_image(*args)
    assert exc.value.kind.startswith(kind)
    once = LogOnce()
    assert once.first(exc.value.kind) and not once.first(exc.value.kind)


def test_to_grey_refuses_non_images():
    with pytest.raises(BadFrame):
        to_grey(np.zeros((4, 4, 2), np.uint8))


def test_backoff_doubles_up_to_its_cap_and_resets():
    b = Backoff(0.5, 3.0)
    assert [b.next_delay() for _ in range(5)] == [0.5, 1.0, 2.0, 3.0, 3.0]
    b.reset()
    assert b.next_delay() == 0.5


def test_device_numbers_and_paths():
    assert device_arg("0") == 0 and device_arg(2) == 2 and device_arg("/dev/video1") == "/dev/video1"


class RecordingBackoff(Backoff):
    """A Backoff that remembers the delays it handed out."""

    def __init__(self, *args):
        super().__init__(*args)
        self.given = []

    def next_delay(self):
        self.given.append(super().next_delay())
        return self.given[-1]


def test_vanished_device_is_retried_with_growing_delays(tmp_path):
    backoff = RecordingBackoff(0.05, 0.2)
    attempts = []

    def capture(device):
        attempts.append(time.monotonic())
        return cv2.VideoCapture(device)

    cam = V4l2Camera(str(tmp_path / "video9"), backoff=backoff, capture_factory=capture, log=logging.getLogger("t"))
    cam.start()
    try:
        wait_for(lambda: len(attempts) >= 5, 20, period=0.02)
    finally:
        cam.stop()
    assert len(attempts) >= 5, attempts
    assert cam.latest() is None and cam.opens == 0 and cam.failures == len(attempts)
    # after every failed attempt, the next delay of the backoff: backing off, not spinning
    assert backoff.given[:4] == [0.05, 0.1, 0.2, 0.2]
    gaps = [b - a for a, b in zip(attempts, attempts[1:])]
    assert all(gap >= delay - 0.005 for gap, delay in zip(gaps, backoff.given)), (gaps, backoff.given)


def test_a_device_that_ends_is_reopened_and_frames_come_again(tmp_path, decoder):
    # A video file stands in for the device: cv2.VideoCapture reads both, and at the file's end it
    # stops giving frames exactly as an unplugged camera does.
    path = str(tmp_path / "cam.avi")
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 10, (320, 240))
    assert writer.isOpened()
    for _ in range(3):
        writer.write(cv2.cvtColor(draw_qr_frame("post5"), cv2.COLOR_GRAY2BGR))
    writer.release()
    cam = V4l2Camera(path, backoff=Backoff(0.05, 0.05)).start()
    try:
        wait_for(lambda: cam.opens >= 2, 5)
    finally:
        cam.stop()
    assert cam.opens >= 2 and cam.failures >= 1
    frame, _stamp = cam.latest()
    assert decoder.decode(to_grey(frame)).text == "post5"


@pytest.mark.parametrize("detect_width", [400, 320, 0])
def test_large_frames_are_searched_scaled_down_and_read_at_full_size(detect_width):
    d = QrDecoder(detect_width)
    for angle in (-30, 0, 25):
        frame = draw_qr_frame("library", 640, 480, size=180, rotation_deg=angle, tilt=0.3, seed=angle + 40)
        assert d.decode(frame).text == "library"
    assert d.decode(draw_qr_frame(None, 640, 480)).text is None



def test_zxing_misses_a_dead_ends_code_in_at_most_one_frame_as_the_robot_drives_onto_its_post():
    # tunnels mission 16: driving onto the mailroom's post (a dead end), zxing's local binarizer and
    # then its half-size pass missed the code in 3 of the frames with the axle within 3 cm of the
    # post; the agent, seeing no post, drove on 5 cm past the tape's end. With the global-histogram
    # pass between them one frame (1 cm short) is still missed. The frames are the simulator's camera's
    # (the robot's camera model, its floor textures in turn, the code drawn in perspective)
    import math
    from mailbot_perception.maps import default_map_path, load_map
    from mailbot_perception.qr_camera import ZxingQrDecoder
    from mailbot_sim.camera import CameraModel, CameraRenderer
    from mailbot_sim.kinematics import Pose
    post = load_map(str(default_map_path().parent / "tunnels.yaml")).posts["mailroom"]
    camera = CameraRenderer(CameraModel(), 0.12, seed=0)
    zxing = ZxingQrDecoder()
    read = []
    for cm in range(10, -10, -1):    # 10 cm short of the post to 9 cm past it, heading down the tape
        pose = Pose(post.x - 0.01, post.y + cm / 100.0, math.radians(-92.18))
        in_view = camera.fully_in_view(pose, post)
        frame = camera.render(pose, post if in_view else None)
        if in_view:
            read.append(zxing.decode(frame).text)
    assert len(read) >= 12
    assert read[0] == "mailroom" and read.count(None) <= 1
    assert set(read) <= {"mailroom", None}


def test_a_code_zxing_finds_but_cannot_read_in_any_pass_is_read_by_opencv():
    # make demo: driving onto post5 (a dead end) with the line lost, the sensor missed post5's code for
    # one frame; the agent, its creeps used up, began a spiral search. zxing had found the symbol in
    # that frame, with a checksum error in every pass. The pose here is such a frame of the simulator's.
    from mailbot_perception.maps import default_map_path, load_map
    from mailbot_perception.qr_camera import ZxingQrDecoder
    from mailbot_sim.camera import CameraRenderer
    from mailbot_sim.kinematics import Pose
    post = load_map(str(default_map_path())).posts["post5"]
    pose = Pose(1.493, 3.049, 0.028)
    frame = CameraRenderer(seed=1).render(pose, post).copy()
    passes = [ZxingQrDecoder._read(frame, binarizer) for binarizer in ("LocalAverage", "GlobalHistogram")]
    passes.append(ZxingQrDecoder._read(cv2.resize(frame, None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA)))
    assert all(code is None for code, _ in passes)         # the case itself: no zxing pass reads it...
    assert passes[0][1] and passes[1][1]                   # ...though each full-size pass finds a symbol
    zxing = ZxingQrDecoder()
    assert zxing.decode(CameraRenderer(seed=1).render(Pose(post.x, post.y - 0.02, 0.0), post).copy()).text == "post5"
    decoded = zxing.decode(frame)
    assert decoded.text == "post5" and len(decoded.corners) == 4
    # bare floor after a code: no symbol found, so no OpenCV pass (its 9 ms are for the rare frame)
    floor = CameraRenderer(seed=1).render(pose, None).copy()
    assert ZxingQrDecoder._read(floor) == (None, False)
    assert zxing.decode(floor).text is None


def test_a_code_coming_into_view_that_zxing_finds_but_cannot_read_is_read_on_its_first_frame():
    # tunnels trials: driving west onto t25, the code came into view three frames (6 cm) before it
    # was read, as only frames right after a read got the extra passes; the robot stopped past the
    # post and the code left the view as it turned there (a spiral search in a clean mission)
    from mailbot_perception.maps import load_map, maps_dir
    from mailbot_perception.qr_camera import ZxingQrDecoder
    from mailbot_sim.camera import CameraRenderer
    from mailbot_sim.kinematics import Pose
    post = load_map(str(maps_dir() / "tunnels.yaml")).posts["t25"]
    frame = CameraRenderer(seed=1).render(Pose(10.05, 3.9918, -3.1235), post).copy()
    assert ZxingQrDecoder._read(frame) == (None, True)       # the case: a symbol found, not read
    decoded = ZxingQrDecoder().decode(frame)                 # a decoder that has read no code yet
    assert decoded.text == "t25" and len(decoded.corners) == 4
