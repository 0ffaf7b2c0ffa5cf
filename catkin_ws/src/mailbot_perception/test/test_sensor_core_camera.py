"""The sensor node's core says once when the camera's frames stop, and once when they come back."""
import numpy as np

from mailbot_perception.maps import default_map_path, load_map
from mailbot_perception.qr_camera import make_decoder
from mailbot_perception.sensor_core import SensorCore


def test_frames_stopping_and_coming_back_are_each_logged_once():
    logged = []
    core = SensorCore(load_map(default_map_path()), make_decoder("zxing", 400), frame_timeout=0.5,
                      log=lambda level, msg: logged.append((level, msg)))
    blank = np.full((240, 320), 200, dtype=np.uint8)   # a floor with no code: the real decoder finds none
    t = 0.0
    for _ in range(5):                     # frames at 10 Hz
        core.on_frame(lambda: blank, t)
        core.tick(t)
        t += 0.1
    for _ in range(30):                    # 3 s with none
        core.tick(t)
        t += 0.1
    for _ in range(5):
        core.on_frame(lambda: blank, t)
        core.tick(t)
        t += 0.1
    camera = [(level, msg) for level, msg in logged if msg.startswith("camera:")]
    assert [level for level, _ in camera] == ["warn", "info"], camera
    assert "no frame for over 0.5 s" in camera[0][1] and "frames again after 3.1 s" in camera[1][1], camera
