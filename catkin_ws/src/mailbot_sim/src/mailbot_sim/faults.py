"""Sensor faults a trial injects between the simulated hardware and the nodes' cores.

The simulator itself models the noise of a healthy robot (line flicker, unreadable frames, wheel
slip: `SimConfig`); these are the faults of a sick one, each on one sensor stream, in sim time:
a camera that gives no frames for a while, a line-sensor diode stuck at one value, and battery
readings that are garbage (the Create 2 reports impossible charges once its battery runs low).
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Optional, Tuple

Reading = Tuple[int, int, int]

# What a Create 2 with a tired battery has been seen to report as its charge ratio: nothing, more
# than its capacity, a 16-bit counter's wrap, not a number.
GARBAGE_CHARGES = (0.0, 1.5, 24.3, -0.2, math.nan)


@dataclass(frozen=True)
class Faults:
    camera_blackout_at: float = 0.0       # sim s when the camera stops giving frames
    camera_blackout_s: float = 0.0        # for how long (0: never)
    stuck_channel: Optional[int] = None   # 0 left, 1 centre, 2 right
    stuck_value: int = 1                  # what it reads meanwhile (1: floor, it never sees the tape)
    stuck_at: float = 0.0
    stuck_s: float = 0.0
    garbage_battery: float = 0.0          # probability that one charge reading is garbage...
    garbage_below: float = 0.35           # ...once the true charge is below this ratio

    @property
    def any(self) -> bool:
        return bool(self.camera_blackout_s or (self.stuck_channel is not None and self.stuck_s)
                    or self.garbage_battery)


class FaultInjector:
    """Applies one Faults to the streams, deterministically for a seed."""

    def __init__(self, faults: Faults, seed: int = 0) -> None:
        self.faults = faults
        self._rng = random.Random(seed * 104729 + 3)
        self.garbage_sent = 0
        self.frames_blacked_out = 0

    def camera_gives_frame(self, now: float) -> bool:
        f = self.faults
        out = not (f.camera_blackout_s and f.camera_blackout_at <= now < f.camera_blackout_at + f.camera_blackout_s)
        self.frames_blacked_out += not out
        return out

    def line(self, reading: Reading, now: float) -> Reading:
        f = self.faults
        if f.stuck_channel is None or not (f.stuck_at <= now < f.stuck_at + f.stuck_s):
            return reading
        stuck = list(reading)
        stuck[f.stuck_channel] = f.stuck_value
        return tuple(stuck)  # type: ignore[return-value]

    def charge(self, ratio: float) -> float:
        f = self.faults
        if f.garbage_battery <= 0.0 or ratio >= f.garbage_below or self._rng.random() >= f.garbage_battery:
            return ratio
        self.garbage_sent += 1
        return self._rng.choice(GARBAGE_CHARGES)
