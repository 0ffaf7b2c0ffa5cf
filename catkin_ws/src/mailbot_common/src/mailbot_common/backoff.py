"""Delays between attempts to reach something that went away (a serial port, a camera)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Backoff:
    """initial, then multiplied by `factor` after each failure up to `maximum`; reset() after a success."""
    initial: float = 0.5
    maximum: float = 8.0
    factor: float = 2.0
    _next: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (0 < self.initial <= self.maximum) or self.factor < 1:
            raise ValueError(f"backoff needs 0 < initial <= maximum and factor >= 1 "
                             f"(got {self.initial}, {self.maximum}, {self.factor})")
        self._next = self.initial

    def next_delay(self) -> float:
        delay = self._next
        self._next = min(self._next * self.factor, self.maximum)
        return delay

    def reset(self) -> None:
        self._next = self.initial
