"""The three-diode line sensor: raw readings -> line(center|left|right|across|lost) (paper section 5.2).

A reading is 0 where the line is under that diode and 1 over bare floor, in the order left, centre,
right. The interpretation is the paper's driver's. Backends give readings: the simulator's raw topic
(wired in the node) or the Raspberry Pi's GPIO pins (`GpioLineSensor`, which alone imports RPi.GPIO).
"""
from __future__ import annotations

from collections import deque
from typing import Deque, Optional, Sequence, Tuple

from jasonpy import wire

Reading = Tuple[int, int, int]

LINE_STATES = ("center", "left", "right", "across", "lost")

_RULE = {
    (1, 0, 1): "center",
    (1, 1, 0): "right",
    (1, 0, 0): "right",
    (0, 1, 1): "left",
    (0, 0, 1): "left",
    (0, 0, 0): "across",
}


class BadReading(ValueError):
    """A raw reading that is not three 0/1 values."""


def parse_reading(values: Sequence[int]) -> Reading:
    """Check a raw reading (e.g. UInt8MultiArray.data, which may arrive as bytes)."""
    values = list(values)
    if len(values) != 3:
        raise BadReading(f"line reading needs 3 values (left, centre, right), got {len(values)}: {values}")
    if any(v not in (0, 1) for v in values):
        raise BadReading(f"line reading values must be 0 (line) or 1 (floor), got {values}")
    return (int(values[0]), int(values[1]), int(values[2]))


def interpret(reading: Reading) -> str:
    """The line's position: center, left, right, across or lost."""
    return _RULE.get(tuple(reading), "lost")


def line_literal(reading: Reading) -> str:
    return str(wire.literal("line", interpret(reading)))


class MajorityFilter:
    """Each diode's majority over its last `window` readings.

    Flicker is per-sample noise: one diode of one sample reads the wrong way. Taken alone, such a
    sample turns a centred line into `lost` (the search begins) or into `left`/`right` (a correction
    the robot did not need). Over three samples (0.15 s at the simulator's 20 Hz, 1.5 cm at
    0.2 m/s) a single wrong sample is outvoted, at the cost of one sample's delay on a true change.
    """

    def __init__(self, window: int = 3) -> None:
        if window < 1 or window % 2 == 0:
            raise ValueError(f"line filter window must be an odd number >= 1 (a majority exists), got {window}")
        self.window = window
        self._recent: Deque[Reading] = deque(maxlen=window)

    def add(self, reading: Reading) -> Reading:
        """Take a reading; the filtered reading now."""
        self._recent.append(reading)
        return self.value()

    def value(self) -> Reading:
        n = len(self._recent)
        if n == 0:
            raise ValueError("no reading yet")
        # with fewer than `window` readings (the first ones) the majority is over those there are;
        # a tie (two readings) keeps the newest
        return tuple(_vote([r[i] for r in self._recent]) for i in range(3))  # type: ignore[return-value]

    def clear(self) -> None:
        self._recent.clear()


def _vote(values: Sequence[int]) -> int:
    ones = sum(values)
    zeros = len(values) - ones
    if ones == zeros:
        return values[-1]
    return 1 if ones > zeros else 0


class GpioUnavailable(RuntimeError):
    """The GPIO backend was chosen on a machine without the RPi.GPIO library."""


class GpioLineSensor:
    """Reads the three diodes from Raspberry Pi GPIO pins (BCM numbering).

    `line_level` is the pin level that means "line under this diode" (the paper's circuit pulls
    LOW over the tape, so 0 by default); readings are normalised to the 0 = line convention.
    """

    def __init__(self, pins: Sequence[int], line_level: int = 0, gpio=None) -> None:
        if len(pins) != 3:
            raise ValueError(f"gpio pins: need three (left, centre, right), got {list(pins)}")
        if gpio is None:
            try:
                import RPi.GPIO as gpio  # noqa: N813 -- only this backend may need the Pi's library
            except ImportError as exc:
                raise GpioUnavailable(
                    "line sensor backend 'gpio' needs the RPi.GPIO library (python3-rpi.gpio on the Pi); "
                    "use backend 'topic' off the robot") from exc
        self._gpio = gpio
        self.pins = tuple(int(p) for p in pins)
        self.line_level = line_level
        gpio.setmode(gpio.BCM)
        for pin in self.pins:
            gpio.setup(pin, gpio.IN)

    def read(self) -> Optional[Reading]:
        levels = [1 if self._gpio.input(pin) else 0 for pin in self.pins]
        return tuple(0 if lv == self.line_level else 1 for lv in levels)  # type: ignore[return-value]

    def close(self) -> None:
        self._gpio.cleanup(list(self.pins))
