"""A gap in a stream that should be steady: the node was stopped (SIGSTOP, a debugger) or starved of CPU.

The node cannot see its own pause while it lasts; the first message after it shows the gap, and
the log then says how long the node's perceptions were missing, which nothing else would tell.
Measured on the monotonic clock: ROS time comes from /clock, whose own subscriber was paused too.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass
class GapWatch:
    stream: str
    limit_s: float                  # a longer wait between two messages is a gap
    last: Optional[float] = None
    gaps: int = 0

    def arrived(self, now: float) -> Optional[str]:
        """What to log for a message arriving at `now` (monotonic s): None unless it ends a gap."""
        gap = None if self.last is None else now - self.last
        self.last = now
        if gap is None or gap <= self.limit_s:
            return None
        self.gaps += 1
        return f"{self.stream}: no message handled for {gap:.1f} s (node stopped or starved); going on"
