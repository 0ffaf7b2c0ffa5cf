"""Battery readings that cannot be true are dropped, so the agent never docks on a glitch.

Create 2 users report charge above capacity, charges that read as 65535 (a negative number in an
unsigned packet) and one-frame jumps of hundreds of mAh near empty. The Create's charger gives at
most about 1.5 A and the motors draw a few A, so a change faster than `max_rate_mah_s` is a bad
reading, not the battery. If the "impossible" value then holds steady for `settle_frames` frames in
a row it is the new truth (a battery swapped, a reading fixed after a reset) and is taken.
Pure Python, no rospy.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass(frozen=True)
class BatteryReading:
    charge_mah: int
    capacity_mah: int
    stamp: float

    @property
    def ratio(self) -> float:
        return self.charge_mah / self.capacity_mah


@dataclass
class BatterySanity:
    max_rate_mah_s: float = 5.0       # ~18 A: more than motors and charger together can move
    slack_mah: float = 5.0            # rounding and the OI's own update steps
    settle_frames: int = 50           # 0.75 s of a steady new value at the 15 ms stream
    max_capacity_mah: int = 10000     # the largest Roomba/Create pack is 3300 mAh
    good: Optional[BatteryReading] = None
    dropped: int = 0
    last_reason: str = ""
    _candidate: Optional[BatteryReading] = None
    _candidate_frames: int = 0

    def accept(self, charge_mah: int, capacity_mah: int, stamp: float) -> bool:
        """True if the reading is believable (it becomes `good`); False counts it as dropped."""
        reading = BatteryReading(charge_mah, capacity_mah, stamp)
        reason = self._impossible(reading)
        if reason is None:
            self._take(reading)
            return True
        if reason.startswith("jump") and self._settled(reading):
            self._take(reading)
            return True
        self.dropped += 1
        self.last_reason = reason
        return False

    def _impossible(self, r: BatteryReading) -> Optional[str]:
        if r.capacity_mah <= 0 or r.capacity_mah > self.max_capacity_mah:
            return f"capacity {r.capacity_mah} mAh"
        if r.charge_mah < 0 or r.charge_mah >= 0x8000:
            return f"negative charge ({r.charge_mah} mAh as read)"
        if r.charge_mah > r.capacity_mah + self.slack_mah:
            return f"charge {r.charge_mah} mAh above capacity {r.capacity_mah} mAh"
        if self.good is None:
            return None
        dt = max(0.0, r.stamp - self.good.stamp)
        limit = self.slack_mah + self.max_rate_mah_s * dt
        if abs(r.charge_mah - self.good.charge_mah) > limit:
            return f"jump {self.good.charge_mah} -> {r.charge_mah} mAh in {dt:.3f} s"
        if abs(r.capacity_mah - self.good.capacity_mah) > self.slack_mah:
            return f"jump of capacity {self.good.capacity_mah} -> {r.capacity_mah} mAh"
        return None

    def _settled(self, r: BatteryReading) -> bool:
        c = self._candidate
        if c is not None and abs(r.charge_mah - c.charge_mah) <= self.slack_mah \
                and abs(r.capacity_mah - c.capacity_mah) <= self.slack_mah:
            self._candidate_frames += 1
        else:
            self._candidate, self._candidate_frames = r, 1
        return self._candidate_frames >= self.settle_frames

    def _take(self, reading: BatteryReading) -> None:
        self.good = reading
        self._candidate, self._candidate_frames = None, 0
