"""The sensor node's core under noise: line flicker outvoted, (no master)."""
from mailbot_perception.maps import default_map_path, load_map
from mailbot_perception.qr_camera import Decoded
from mailbot_perception.sensor_core import SensorCore


class Frames:
    """A decoder whose answer is the text given with each frame (None: a frame the code did not read in)."""

    def __init__(self) -> None:
        self.text = None

    def decode(self, grey):
        return Decoded(self.text, 0.1)


def core_with(decoder=None, **kw):
    return SensorCore(load_map(str(default_map_path())), decoder, **kw)


def test_one_flickering_sample_neither_loses_the_line_nor_corrects_it():
    core = core_with()
    said = []
    samples = [(1, 0, 1), (1, 0, 1), (1, 1, 1), (1, 0, 1), (0, 0, 1), (1, 0, 1)]   # 20 Hz, a tick per two
    for k, r in enumerate(samples):
        core.on_raw(bytes(r), 0.05 * k)
        if k % 2:
            said.append(core.tick(0.05 * k).perceptions)
    assert said == ["line(center)"] * 3
    unfiltered = core_with(line_window=1)
    unfiltered.on_raw(bytes((1, 1, 1)), 0.0)
    assert unfiltered.tick(0.0).perceptions == "line(lost)"     # what the agent saw before the filter


def test_the_line_that_really_moves_is_followed_one_sample_late():
    core = core_with()
    for k, r in enumerate([(1, 0, 1), (1, 0, 1), (1, 0, 0), (1, 0, 0)]):
        core.on_raw(bytes(r), 0.05 * k)
    assert core.tick(0.15).perceptions == "line(right)"


def test_readings_from_before_a_gap_do_not_vote():
    core = core_with()
    for k in range(3):
        core.on_raw(bytes((1, 1, 1)), 0.05 * k)
    core.on_raw(bytes((1, 0, 1)), 2.0)      # the sensor was silent for 2 s
    assert core.tick(2.0).perceptions == "line(center)"
