"""The line sensor's interpretation (the paper's driver) and its backends."""
import sys

import pytest

from mailbot_perception.line_sensor import (BadReading, GpioLineSensor, GpioUnavailable, MajorityFilter, interpret,
                                            line_literal, parse_reading)


@pytest.mark.parametrize("reading, state", [
    ((1, 0, 1), "center"),
    ((1, 1, 0), "right"), ((1, 0, 0), "right"),
    ((0, 1, 1), "left"), ((0, 0, 1), "left"),
    ((0, 0, 0), "across"),
    ((1, 1, 1), "lost"), ((0, 1, 0), "lost"),
])
def test_every_reading_has_the_papers_meaning(reading, state):
    assert interpret(reading) == state
    assert line_literal(reading) == f"line({state})"


def test_raw_bytes_from_uint8multiarray_are_accepted():
    assert parse_reading(b"\x01\x00\x01") == (1, 0, 1)


@pytest.mark.parametrize("raw, why", [([1, 0], "3 values"), ([1, 0, 1, 1], "3 values"), ([1, 2, 1], "0 \\(line\\)")])
def test_bad_raw_readings_are_refused(raw, why):
    with pytest.raises(BadReading, match=why):
        parse_reading(raw)


def test_the_majority_filter_outvotes_one_flickering_sample_and_follows_a_real_change():
    f = MajorityFilter(3)
    assert f.add((1, 0, 1)) == (1, 0, 1)
    assert f.add((1, 1, 1)) == (1, 1, 1)      # two readings tie: the newest (no delay at the start)
    f.clear()
    for r in [(1, 0, 1)] * 2:
        f.add(r)
    assert interpret(f.add((1, 1, 1))) == "center"   # one centre diode flipped: not lost
    assert interpret(f.add((1, 0, 0))) == "center"   # and the next flicker on another diode neither
    assert interpret(f.add((1, 0, 0))) == "right"    # two in a row is the line moving: followed
    assert interpret(f.add((1, 0, 0))) == "right"


def test_the_majority_is_per_diode_not_per_reading():
    f = MajorityFilter(3)
    # no two readings agree, but each diode's majority does
    for r in [(1, 0, 1), (0, 0, 1), (1, 1, 1)]:
        out = f.add(r)
    assert out == (1, 0, 1)


@pytest.mark.parametrize("window", [0, 2, -1])
def test_a_window_without_a_majority_is_refused(window):
    with pytest.raises(ValueError, match="odd"):
        MajorityFilter(window)


def test_gpio_backend_without_the_library_is_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "RPi", None)  # as on any machine that is not a Pi
    monkeypatch.setitem(sys.modules, "RPi.GPIO", None)
    with pytest.raises(GpioUnavailable, match="RPi.GPIO"):
        GpioLineSensor([17, 27, 22])


class _Pins:
    """A stand-in for RPi.GPIO's module interface (the library itself cannot run off a Pi)."""
    BCM, IN = "bcm", "in"

    def __init__(self, levels):
        self.levels, self.setup_calls, self.mode = levels, [], None

    def setmode(self, mode):
        self.mode = mode

    def setup(self, pin, direction):
        self.setup_calls.append((pin, direction))

    def input(self, pin):
        return self.levels[pin]

    def cleanup(self, pins):
        self.cleaned = pins


def test_gpio_backend_maps_pin_levels_to_the_line_convention():
    pins = _Pins({17: 1, 27: 0, 22: 1})
    sensor = GpioLineSensor([17, 27, 22], gpio=pins)
    assert pins.mode == "bcm" and [p for p, _ in pins.setup_calls] == [17, 27, 22]
    assert interpret(sensor.read()) == "center"
    inverted = GpioLineSensor([17, 27, 22], line_level=1, gpio=pins)  # a circuit that drives HIGH over tape
    assert inverted.read() == (0, 1, 0)
