"""Per-user rate limit: at most `limit` actions in any `window_s` seconds (a sliding window)."""
from __future__ import annotations

import threading
import time
from collections import defaultdict, deque
from dataclasses import dataclass, field
from typing import Callable, Deque, Dict


def parse_rate(text: str) -> "RateLimit":
    """`10/60`: ten actions in any 60 s."""
    try:
        limit, window = text.split("/")
        rate = RateLimit(int(limit), float(window))
    except ValueError:
        raise ValueError(f"rate limit must be COUNT/SECONDS (e.g. 10/60), not {text!r}") from None
    if rate.limit < 1 or not rate.window_s > 0:
        raise ValueError(f"rate limit {text!r}: the count must be >= 1 and the seconds > 0")
    return rate


@dataclass
class RateLimit:
    limit: int
    window_s: float
    clock: Callable[[], float] = time.monotonic
    _seen: Dict[str, Deque[float]] = field(default_factory=lambda: defaultdict(deque), repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def allow(self, key: str) -> float:
        """0.0 when `key` may act now (and it is counted); else the seconds until it may."""
        with self._lock:
            now = self.clock()
            seen = self._seen[key]
            while seen and seen[0] <= now - self.window_s:
                seen.popleft()
            if len(seen) >= self.limit:
                return max(0.001, seen[0] + self.window_s - now)
            seen.append(now)
            return 0.0
