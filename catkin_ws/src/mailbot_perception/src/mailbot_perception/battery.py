"""The battery's charge ratio as the agent's perceptions (paper section 5.1)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional, Tuple

from create_driver.battery_sanity import BatterySanity
from jasonpy import wire


class BadCharge(ValueError):
    """A charge ratio that is not a number in [0, 1]; it must not become a perception."""


@dataclass(frozen=True)
class BatteryThresholds:
    low: float = 0.25   # strictly below: battery(low)
    full: float = 0.99  # strictly above: battery(ok) battery(full)

    def __post_init__(self) -> None:
        if not (0.0 <= self.low < self.full <= 1.0):
            raise ValueError(f"battery thresholds need 0 <= low < full <= 1, got low={self.low} full={self.full}")


def battery_literals(ratio: float, thresholds: BatteryThresholds = BatteryThresholds()) -> Tuple[str, ...]:
    """battery(low) below `low`, battery(ok) battery(full) above `full`, else battery(ok)."""
    if not isinstance(ratio, (int, float)) or math.isnan(ratio) or ratio < 0.0 or ratio > 1.0:
        raise BadCharge(f"charge ratio {ratio!r} is not in [0, 1]")
    if ratio < thresholds.low:
        states = ("low",)
    elif ratio > thresholds.full:
        states = ("ok", "full")
    else:
        states = ("ok",)
    return tuple(str(wire.literal("battery", s)) for s in states)


def battery_message(ratio: float, thresholds: BatteryThresholds = BatteryThresholds()) -> str:
    """The perceptions message for one charge reading, e.g. ``battery(ok) battery(full)``; BadCharge."""
    return wire.line(battery_literals(ratio, thresholds))


# The ratio in thousandths, so that create_driver's rules apply unchanged. A real pack moves by
# under 2 thousandths a second, but the simulator's quick battery stories (charge_factor 200)
# charge by 40 a reading: a step of a tenth is allowed, a garbage 0.0 from 0.3 is not.
_PER_MILLE = 1000


def _ratio_sanity() -> BatterySanity:
    return BatterySanity(max_rate_mah_s=20.0, slack_mah=100.0, settle_frames=50)   # 5 s steady at 10 Hz


@dataclass
class ChargeFilter:
    """The battery translator's guard: a charge ratio that cannot be true makes no perception.

    A tired Create 2 reports garbage (nothing, more than its capacity, a wrapped counter, not a
    number) once its battery runs low; taken at its word, `0.0` would send the robot to the dock
    and `nan` would be perceived as nothing at all. A ratio outside [0, 1] or not a number is
    refused; one that jumps by more than a tenth from the last good one is refused unless it holds
    steady for 50 readings (create_driver.battery_sanity's rules, on thousandths of the ratio).
    """
    sanity: BatterySanity = field(default_factory=_ratio_sanity)
    last_kind: str = ""     # of the last refusal: "nan", "range" or "jump" (for a log throttled per kind)

    @property
    def dropped(self) -> int:
        return self.sanity.dropped

    def check(self, ratio: float, now: float) -> Optional[str]:
        """None when the reading is believable, else why it is not."""
        if not isinstance(ratio, (int, float)) or math.isnan(ratio) or math.isinf(ratio):
            self.sanity.dropped += 1
            self.last_kind = "nan"
            return f"charge ratio {ratio!r} is not a number"
        if ratio < 0.0 or ratio > 1.0:
            self.sanity.dropped += 1
            self.last_kind = "range"
            return f"charge ratio {ratio!r} is not in [0, 1]"
        if self.sanity.accept(round(ratio * _PER_MILLE), _PER_MILLE, now):
            return None
        self.last_kind = "jump"
        return f"charge ratio {ratio:.3f}: {self.sanity.last_reason} (thousandths)"

    def message(self, ratio: float, now: float, thresholds: BatteryThresholds) -> str:
        """battery_message() of a believable reading; BadCharge (with the reason) for one that is not."""
        why = self.check(ratio, now)
        if why is not None:
            raise BadCharge(why)
        return battery_message(ratio, thresholds)
