"""When the simulator's next tick is due on the wall clock: one every `period` wall seconds.

A wake-up a little late (the OS's sleep overshoots) is made up by the next tick coming sooner; a
tick later than `catch_up` is not. The CPU was taken by others then, and making it up in a burst
of ticks would run the simulated world on at many times its speed-up while the robot's nodes,
starved as well, still act on what they saw before it: the graph's latency in sim time. Starved,
sim time runs slower instead.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass
class Pacer:
    period: float                    # wall s between ticks (the clock step over the speed-up)
    catch_up: float = 0.02           # wall s of lateness the next ticks make up
    due: Optional[float] = None      # wall time the next tick is due

    def restart(self, now: float) -> None:
        """Ticks from `now` on (the first, or the first after a pause: no burst for the pause)."""
        self.due = now

    def after_tick(self, now: float) -> float:
        """Wall s to sleep before the next tick, the one just done having ended at `now`."""
        if self.due is None:
            self.due = now
        self.due += self.period
        delay = self.due - now
        if delay < -self.catch_up:
            self.due = now
            return 0.0
        return max(0.0, delay)


__all__ = ["Pacer"]
