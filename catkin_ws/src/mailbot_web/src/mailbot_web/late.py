"""When a request is late: its estimated pick-up (before it is carried) or delivery (while it is
carried) passed by more than a grace without it happening. Judged by the server on the clock the
dispatcher's estimates are in (wall time), not by each browser on its own clock."""
from __future__ import annotations

import time

from mailbot_web.views import RequestView

LATE_AFTER_S = 60.0     # estimates are minutes-grained guesses: a minute past one is news, seconds are not


def _clock(t: float) -> str:
    return time.strftime("%H:%M:%S", time.localtime(t))


def late_reason(r: RequestView, now: float, grace_s: float = LATE_AFTER_S) -> str:
    """Why the request is late ("" when it is not, or when nothing was estimated)."""
    if r.finished:
        return ""
    if r.state == "carrying":
        due, what = r.eta_delivery, "delivery"
    else:
        due, what = r.eta_pickup, "pick-up"
    if due <= 0.0 or now <= due + grace_s:
        return ""
    return f"{what} was due at {_clock(due)}"
