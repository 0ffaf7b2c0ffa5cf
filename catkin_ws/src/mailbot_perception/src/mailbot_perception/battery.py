"""The battery's charge ratio as the agent's perceptions (paper section 5.1)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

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
